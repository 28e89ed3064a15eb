#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <unordered_map>

#include "omninav/mapping/grid_index.h"

namespace omninav::mapping {

// A sparse, unbounded 2D grid stored as square tiles allocated on first write, so memory
// grows with the explored area, not with the extent of the world. Cells never written
// read as `T{}`.
template <typename T, int kTileBits = 5>
class TiledGrid {
 public:
  static constexpr int kTileSize = 1 << kTileBits;

  // The cell for reading; a default cell when its tile was never written.
  const T& Get(const CellIndex& c) const {
    const Tile* tile = FindTile(TileKey(c));
    return tile ? tile->cells[Offset(c)] : default_;
  }

  // The cell for writing, allocating its tile when needed.
  T& Mutable(const CellIndex& c) {
    const uint64_t key = TileKey(c);
    if (key != last_key_ || last_tile_ == nullptr) {
      auto& slot = tiles_[key];
      if (!slot) slot = std::make_unique<Tile>();
      last_key_ = key;
      last_tile_ = slot.get();
    }
    return last_tile_->cells[Offset(c)];
  }

  // The block of cells covered by allocated tiles (empty when nothing was written).
  CellBox Bounds() const {
    CellBox box{{1, 1}, {0, 0}};
    bool first = true;
    for (const auto& [key, tile] : tiles_) {
      const int tx = static_cast<int32_t>(key >> 32);
      const int ty = static_cast<int32_t>(key & 0xffffffffu);
      const CellBox t{{tx * kTileSize, ty * kTileSize},
                      {tx * kTileSize + kTileSize - 1, ty * kTileSize + kTileSize - 1}};
      if (first) {
        box = t;
        first = false;
      } else {
        box.min.x = std::min(box.min.x, t.min.x);
        box.min.y = std::min(box.min.y, t.min.y);
        box.max.x = std::max(box.max.x, t.max.x);
        box.max.y = std::max(box.max.y, t.max.y);
      }
    }
    return box;
  }

  // Frees every tile that lies wholly outside `keep` (a moving window's memory stays flat).
  void EraseTilesOutside(const CellBox& keep) {
    for (auto it = tiles_.begin(); it != tiles_.end();) {
      const int tx = static_cast<int32_t>(it->first >> 32);
      const int ty = static_cast<int32_t>(it->first & 0xffffffffu);
      const bool outside = (tx + 1) * kTileSize - 1 < keep.min.x || tx * kTileSize > keep.max.x ||
                           (ty + 1) * kTileSize - 1 < keep.min.y || ty * kTileSize > keep.max.y;
      it = outside ? tiles_.erase(it) : std::next(it);
    }
    last_tile_ = nullptr;
  }

  size_t tile_count() const { return tiles_.size(); }
  size_t MemoryBytes() const { return tiles_.size() * sizeof(Tile); }

 private:
  struct Tile {
    std::array<T, kTileSize * kTileSize> cells{};
  };

  static uint64_t TileKey(const CellIndex& c) {
    const uint32_t tx = static_cast<uint32_t>(c.x >> kTileBits);  // arithmetic shift: floor
    const uint32_t ty = static_cast<uint32_t>(c.y >> kTileBits);
    return (static_cast<uint64_t>(tx) << 32) | ty;
  }
  static int Offset(const CellIndex& c) {
    return ((c.y & (kTileSize - 1)) << kTileBits) | (c.x & (kTileSize - 1));
  }
  const Tile* FindTile(uint64_t key) const {
    if (key == last_key_ && last_tile_ != nullptr) return last_tile_;
    const auto it = tiles_.find(key);
    return it == tiles_.end() ? nullptr : it->second.get();
  }

  std::unordered_map<uint64_t, std::unique_ptr<Tile>> tiles_;
  uint64_t last_key_ = ~0ull;
  Tile* last_tile_ = nullptr;
  T default_{};
};

}  // namespace omninav::mapping
