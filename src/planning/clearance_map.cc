#include "omninav/planning/clearance_map.h"

#include <algorithm>
#include <cmath>

namespace omninav::planning {
std::vector<float> ChamferDistance(const std::vector<char>& source, int w, int h,
                                   bool border_is_source) {
  const float inf = 1e9f;
  std::vector<float> d(static_cast<size_t>(w) * h, inf);
  auto at = [&](int x, int y) -> float& { return d[static_cast<size_t>(y) * w + x]; };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (source[static_cast<size_t>(y) * w + x]) {
        at(x, y) = 0.0f;
      } else if (border_is_source) {
        // Distance to the outside: one step past the border.
        at(x, y) = 3.0f * static_cast<float>(1 + std::min({x, y, w - 1 - x, h - 1 - y}));
      }
    }
  }
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      float v = at(x, y);
      if (x > 0) v = std::min(v, at(x - 1, y) + 3.0f);
      if (y > 0) v = std::min(v, at(x, y - 1) + 3.0f);
      if (x > 0 && y > 0) v = std::min(v, at(x - 1, y - 1) + 4.0f);
      if (x + 1 < w && y > 0) v = std::min(v, at(x + 1, y - 1) + 4.0f);
      at(x, y) = v;
    }
  }
  for (int y = h - 1; y >= 0; --y) {
    for (int x = w - 1; x >= 0; --x) {
      float v = at(x, y);
      if (x + 1 < w) v = std::min(v, at(x + 1, y) + 3.0f);
      if (y + 1 < h) v = std::min(v, at(x, y + 1) + 3.0f);
      if (x + 1 < w && y + 1 < h) v = std::min(v, at(x + 1, y + 1) + 4.0f);
      if (x > 0 && y + 1 < h) v = std::min(v, at(x - 1, y + 1) + 4.0f);
      at(x, y) = v;
    }
  }
  for (float& v : d) v /= 3.0f;
  return d;
}

ClearanceMap::ClearanceMap(const FreeSpaceGrid& free_space) : map_(free_space) {
  const int w = map_.width, h = map_.height;
  const size_t n = static_cast<size_t>(w) * h;
  std::vector<char> blocked(n), unknown(n);
  for (size_t i = 0; i < n; ++i) {
    blocked[i] = map_.cells[i] != Space::kFree;
    unknown[i] = map_.cells[i] == Space::kUnknown;
  }
  clearance_m_ = ChamferDistance(blocked, w, h, true);
  unknown_m_ = ChamferDistance(unknown, w, h, true);
  for (std::vector<float>* field : {&clearance_m_, &unknown_m_}) {
    for (float& v : *field) v *= static_cast<float>(map_.resolution_m);
  }
}

bool ClearanceMap::Inside(const Eigen::Vector2d& p) const {
  const double u = (p.x() - map_.origin.x()) / map_.resolution_m;
  const double v = (p.y() - map_.origin.y()) / map_.resolution_m;
  return u >= 0 && v >= 0 && u < map_.width && v < map_.height;
}

double ClearanceMap::Lookup(const std::vector<float>& field, const Eigen::Vector2d& p) const {
  if (!Inside(p)) return 0.0;
  const int ix = static_cast<int>((p.x() - map_.origin.x()) / map_.resolution_m);
  const int iy = static_cast<int>((p.y() - map_.origin.y()) / map_.resolution_m);
  return field[static_cast<size_t>(iy) * map_.width + ix];
}

double ClearanceMap::Clearance(const Eigen::Vector2d& p) const { return Lookup(clearance_m_, p); }
double ClearanceMap::ToUnknown(const Eigen::Vector2d& p) const { return Lookup(unknown_m_, p); }

}  // namespace omninav::planning
