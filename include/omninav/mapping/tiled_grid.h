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

  // Calls f(cell, value) for every cell of `box` in a tile ever written, a tile at a time (one
  // lookup per tile); the cells of the others, which read T{}, are left out.
  template <typename F>
  void ForEachIn(const CellBox& box, F&& f) const {
    for (int ty = box.min.y >> kTileBits; ty <= box.max.y >> kTileBits; ++ty) {
      const int y0 = std::max(box.min.y, ty * kTileSize);
      const int y1 = std::min(box.max.y, ty * kTileSize + kTileSize - 1);
      for (int tx = box.min.x >> kTileBits; tx <= box.max.x >> kTileBits; ++tx) {
        const int x0 = std::max(box.min.x, tx * kTileSize);
        const int x1 = std::min(box.max.x, tx * kTileSize + kTileSize - 1);
        const Tile* tile = FindTile(tx, ty);
        if (tile == nullptr) continue;
        for (int y = y0; y <= y1; ++y) {
          for (int x = x0; x <= x1; ++x) {
            const CellIndex c{x, y};
            f(c, tile->cells[Offset(c)]);
          }
        }
      }
    }
  }

  // The block of cells covered by allocated tiles (empty when nothing was written).
  CellBox Bounds() const {
    if (tiles_.empty()) return CellBox{{1, 1}, {0, 0}};
    return CellBox{
        {block_.min.x * kTileSize, block_.min.y * kTileSize},
        {block_.max.x * kTileSize + kTileSize - 1, block_.max.y * kTileSize + kTileSize - 1}};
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
    if (tiles_.size() == 1) block_ = CellBox{{tx, ty}, {tx, ty}};
    GrowBlock(tx, ty);
    const unsigned ix = static_cast<unsigned>(tx - tx0_), iy = static_cast<unsigned>(ty - ty0_);
    if (ix < static_cast<unsigned>(nx_) && iy < static_cast<unsigned>(ny_)) {
      index_[iy * nx_ + ix] = tile;
    } else {
      Reindex();
    }
    return tile;
  }
  void GrowBlock(int tx, int ty) {
    block_.min.x = std::min(block_.min.x, tx), block_.max.x = std::max(block_.max.x, tx);
    block_.min.y = std::min(block_.min.y, ty), block_.max.y = std::max(block_.max.y, ty);
  }
  // The block of tiles and the index over it rebuilt, with a margin of a quarter of the block
  // (at least two tiles) on each side, so that a growing map reindexes rarely and a window
  // that forgets keeps a small one.
  void Reindex() {
    index_.clear();
    nx_ = ny_ = 0;
    if (tiles_.empty()) return;
    block_ = CellBox{{INT32_MAX, INT32_MAX}, {INT32_MIN, INT32_MIN}};
    for (const auto& [key, tile] : tiles_) GrowBlock(TileX(key), TileY(key));
    const int x0 = block_.min.x, y0 = block_.min.y, x1 = block_.max.x, y1 = block_.max.y;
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
  CellBox block_{{0, 0}, {-1, -1}};  // tile coordinates of the allocated tiles' block
  int tx0_ = 0, ty0_ = 0, nx_ = 0, ny_ = 0;
  T default_{};
};

}  // namespace omninav::mapping
