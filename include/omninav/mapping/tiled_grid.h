#pragma once

#include <algorithm>
#include <array>
#include <climits>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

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
    const Tile* tile = FindTile(c.x >> kTileBits, c.y >> kTileBits);
    return tile ? tile->cells[Offset(c)] : default_;
  }

  // The cell for writing, allocating its tile when needed.
  T& Mutable(const CellIndex& c) {
    const int tx = c.x >> kTileBits, ty = c.y >> kTileBits;
    Tile* tile = FindTile(tx, ty);
    if (tile == nullptr) tile = AddTile(tx, ty);
    return tile->cells[Offset(c)];
  }

  // The block of cells covered by allocated tiles (empty when nothing was written).
  CellBox Bounds() const {
    CellBox box{{1, 1}, {0, 0}};
    bool first = true;
    for (const auto& [key, tile] : tiles_) {
      const int tx = TileX(key), ty = TileY(key);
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
      const int tx = TileX(it->first), ty = TileY(it->first);
      const bool outside = (tx + 1) * kTileSize - 1 < keep.min.x || tx * kTileSize > keep.max.x ||
                           (ty + 1) * kTileSize - 1 < keep.min.y || ty * kTileSize > keep.max.y;
      it = outside ? tiles_.erase(it) : std::next(it);
    }
    Reindex();
  }

  size_t tile_count() const { return tiles_.size(); }
  size_t MemoryBytes() const {
    return tiles_.size() * sizeof(Tile) + index_.size() * sizeof(Tile*);
  }

 private:
  struct Tile {
    std::array<T, kTileSize * kTileSize> cells{};
  };

  static uint64_t TileKey(int tx, int ty) {
    return (static_cast<uint64_t>(static_cast<uint32_t>(tx)) << 32) | static_cast<uint32_t>(ty);
  }
  static int Offset(const CellIndex& c) {
    return ((c.y & (kTileSize - 1)) << kTileBits) | (c.x & (kTileSize - 1));
  }
  // Tiles are found through a dense index over the block of tiles written so far (one
  // pointer per tile; arithmetic shifts floor the cell coordinates): a lookup is a bounds
  // check and a load, where a hash map costs a division and two dependent loads, and every
  // ray of every observation reads the grid cell by cell.
  Tile* FindTile(int tx, int ty) const {
    const unsigned ix = static_cast<unsigned>(tx - tx0_), iy = static_cast<unsigned>(ty - ty0_);
    if (ix >= static_cast<unsigned>(nx_) || iy >= static_cast<unsigned>(ny_)) return nullptr;
    return index_[iy * nx_ + ix];
  }
  Tile* AddTile(int tx, int ty) {
    auto& slot = tiles_[TileKey(tx, ty)];
    slot = std::make_unique<Tile>();
    Tile* tile = slot.get();
    const unsigned ix = static_cast<unsigned>(tx - tx0_), iy = static_cast<unsigned>(ty - ty0_);
    if (ix < static_cast<unsigned>(nx_) && iy < static_cast<unsigned>(ny_)) {
      index_[iy * nx_ + ix] = tile;
    } else {
      Reindex();
    }
    return tile;
  }
  // The index rebuilt over the block of the tiles, with a margin of a quarter of the block
  // (at least two tiles) on each side, so that a growing map reindexes rarely and a window
  // that forgets keeps a small one.
  void Reindex() {
    index_.clear();
    nx_ = ny_ = 0;
    if (tiles_.empty()) return;
    int x0 = INT32_MAX, y0 = INT32_MAX, x1 = INT32_MIN, y1 = INT32_MIN;
    for (const auto& [key, tile] : tiles_) {
      const int tx = TileX(key), ty = TileY(key);
      x0 = std::min(x0, tx), x1 = std::max(x1, tx);
      y0 = std::min(y0, ty), y1 = std::max(y1, ty);
    }
    const int mx = (x1 - x0) / 4 + 2, my = (y1 - y0) / 4 + 2;
    tx0_ = x0 - mx;
    ty0_ = y0 - my;
    nx_ = x1 - x0 + 1 + 2 * mx;
    ny_ = y1 - y0 + 1 + 2 * my;
    index_.assign(static_cast<size_t>(nx_) * ny_, nullptr);
    for (const auto& [key, tile] : tiles_) {
      index_[(TileY(key) - ty0_) * nx_ + (TileX(key) - tx0_)] = tile.get();
    }
  }
  static int TileX(uint64_t key) { return static_cast<int32_t>(key >> 32); }
  static int TileY(uint64_t key) { return static_cast<int32_t>(key & 0xffffffffu); }

  std::unordered_map<uint64_t, std::unique_ptr<Tile>> tiles_;
  std::vector<Tile*> index_;
  int tx0_ = 0, ty0_ = 0, nx_ = 0, ny_ = 0;
  T default_{};
};

}  // namespace omninav::mapping
