#include "omninav/stereo/panorama_matcher.h"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <vector>

#include "omninav/core/errors.h"

namespace omninav::stereo {
namespace {

// A panorama turned a quarter clockwise: row r, column c go to row c, column (rows - 1 - r),
// then padded on the left by `pad` columns of the image's mean grey (nothing to match).
cv::Mat Turned(const cv::Mat& image, int pad) {
  cv::Mat turned;
  cv::rotate(image, turned, cv::ROTATE_90_CLOCKWISE);
  cv::Mat padded;
  cv::copyMakeBorder(turned, padded, 0, 0, pad, 0, cv::BORDER_CONSTANT,
                     cv::Scalar(cv::mean(image)[0]));
  return padded;
}

// The standard deviation of the image over each pixel's block (CV_32FC1).
cv::Mat LocalDeviation(const cv::Mat& image, int block) {
  cv::Mat f, mean, mean2;
  image.convertTo(f, CV_32F);
  const cv::Size size(block, block);
  cv::blur(f, mean, size, cv::Point(-1, -1), cv::BORDER_REFLECT);
  cv::blur(f.mul(f), mean2, size, cv::Point(-1, -1), cv::BORDER_REFLECT);
  const cv::Mat variance = cv::max(mean2 - mean.mul(mean), 0.0);
  cv::Mat deviation;
  cv::sqrt(variance, deviation);
  return deviation;
}

cv::Ptr<cv::StereoMatcher> MakeMatcher(int min_disparity, int disparities,
                                       const StereoMatcherOptions& o) {
  if (o.kind == MatcherKind::kBm) {
    cv::Ptr<cv::StereoBM> bm = cv::StereoBM::create(disparities, std::max(5, o.block_size | 1));
    bm->setMinDisparity(min_disparity);
    bm->setUniquenessRatio(o.uniqueness_ratio);
    bm->setSpeckleWindowSize(o.speckle_window);
    bm->setSpeckleRange(o.speckle_range);
    bm->setDisp12MaxDiff(o.disp12_max_diff);
    return bm;
  }
  const int area = o.block_size * o.block_size;  // OpenCV's suggested smoothness penalties
  return cv::StereoSGBM::create(min_disparity, disparities, o.block_size, 8 * area, 32 * area,
                                o.disp12_max_diff, 0, o.uniqueness_ratio, o.speckle_window,
                                o.speckle_range, cv::StereoSGBM::MODE_SGBM);
}

// A point seen in lower-image row r lies d rows lower in the upper image (d its disparity),
// and nothing a pixel below the horizon sees is farther than the floor, so its disparity is
// at least the floor's, B (r - v0) / H. Where even that puts the match below the upper
// image's last row, the pixel's match is out of the upper camera's view: whatever the
// matcher found there is wrong (the bottom rows: 45-49 of the paper's 50 at H = 1 m,
// B = 0.25 m).
void DropUnmatchableRows(const StereoConfig& config, int scale, cv::Mat* disparity) {
  const double v0 = (config.v0_px + 0.5) * scale - 0.5;  // the images' (PanoramaRenderer::Scaled)
  const double last = disparity->rows - 1;
  for (int r = 0; r < disparity->rows; ++r) {
    if (r <= v0 || r + config.baseline_m * (r - v0) / config.mount.z <= last) continue;
    disparity->row(r).setTo(0.0f);
  }
}

cv::Mat Blur(const cv::Mat& image, const cv::Size& window) {
  cv::Mat out;
  cv::blur(image, out, window, cv::Point(-1, -1), cv::BORDER_REFLECT);
  return out;
}

// The sweep's geometry: the images' rows from `first` on (below the horizon, less the
// window's half), the lower viewpoint's height H and the baseline B. Lower row r meets the
// plane z = h where the upper camera sees it d = B (r - v0) / (H - h) rows lower.
struct SweepGeometry {
  double v0, H, B;
  int first;
  double Disparity(int r, double h) const { return B * (r - v0) / (H - h); }
};

// The upper image warped onto the lower one's rows [first, end) for the plane z = h;
// valid[i]: row first + i has its match within the upper image.
cv::Mat WarpForPlane(const cv::Mat& upper, const SweepGeometry& g, double h,
                     std::vector<uint8_t>* valid) {
  const int rows = upper.rows - g.first;
  cv::Mat warped(rows, upper.cols, CV_32FC1, cv::Scalar(0.0f));
  valid->assign(rows, 0);
  for (int i = 0; i < rows; ++i) {
    const int r = g.first + i;
    if (r <= g.v0) continue;
    const double y = r + g.Disparity(r, h);
    const int y0 = static_cast<int>(std::floor(y));
    if (y0 + 1 >= upper.rows) continue;
    const float a = static_cast<float>(y - y0);
    const float* p = upper.ptr<float>(y0);
    const float* q = upper.ptr<float>(y0 + 1);
    float* w = warped.ptr<float>(i);
    for (int c = 0; c < upper.cols; ++c) w[c] = p[c] + a * (q[c] - p[c]);
    (*valid)[i] = 1;
  }
  return warped;
}

// The lower image's side of the NCC, computed once.
struct LowerWindow {
  cv::Mat image, mean, var;
};

// NCC of the lower image against a warped upper one over the window, per pixel; -1 where
// a row of the window has no match.
cv::Mat Ncc(const LowerWindow& lower, const cv::Mat& warped, const std::vector<uint8_t>& valid,
            const cv::Size& window) {
  const cv::Mat mean = Blur(warped, window);
  const cv::Mat var = Blur(warped.mul(warped), window) - mean.mul(mean);
  const cv::Mat cov = Blur(lower.image.mul(warped), window) - lower.mean.mul(mean);
  cv::Mat denominator;
  cv::sqrt(cv::max(lower.var.mul(var), 1e-6), denominator);
  cv::Mat ncc = cov / denominator;
  const int half = window.height / 2;
  for (int r = 0; r < ncc.rows; ++r) {
    bool ok = true;
    for (int k = std::max(0, r - half); k <= std::min(ncc.rows - 1, r + half); ++k) ok &= valid[k];
    if (!ok) ncc.row(r).setTo(-1.0f);
  }
  return ncc;
}

// The best plane of one pixel, or none: unambiguous (beats every plane `separation` or more
// steps away, and the floor, by the margin) and good enough; its height refined between
// its neighbours.
struct Plane {
  double h;
  float ncc;
};
std::optional<Plane> BestPlane(const std::vector<const float*>& ncc, float floor_ncc, int c,
                               const std::vector<double>& heights, int separation,
                               const StereoMatcherOptions& o) {
  const int n = static_cast<int>(heights.size());
  int best = 0;
  for (int k = 1; k < n; ++k) {
    if (ncc[k][c] > ncc[best][c]) best = k;
  }
  const float b = ncc[best][c];
  if (b < o.sweep_min_ncc) return std::nullopt;
  float rival = floor_ncc;
  for (int k = 0; k < n; ++k) {
    if (std::abs(k - best) >= separation) rival = std::max(rival, ncc[k][c]);
  }
  if (b - rival < o.sweep_margin) return std::nullopt;
  double h = heights[best];
  if (best > 0 && best + 1 < n) {
    const double lo = ncc[best - 1][c], hi = ncc[best + 1][c];
    const double curvature = lo - 2.0 * b + hi;
    if (curvature < 0.0) h += 0.5 * (lo - hi) / curvature * o.sweep_step_m;
  }
  return Plane{h, b};
}

// NCC over the window around lower-image pixel (r, c) (band row i) for one disparity d
// (constant over the window, as the block matcher takes it); -1 where it leaves the images.
float DisparityNcc(const LowerWindow& lower, int i, const cv::Mat& upper, int r, int c, float d,
                   const cv::Size& window) {
  const int hr = window.height / 2, hc = window.width / 2;
  const int y0 = static_cast<int>(std::floor(r + d));
  const float a = r + d - y0;
  if (i - hr < 0 || i + hr >= lower.image.rows || y0 - hr < 0 || y0 + hr + 1 >= upper.rows ||
      c - hc < 0 || c + hc >= upper.cols) {
    return -1.0f;
  }
  double sl = 0, su = 0, sll = 0, suu = 0, slu = 0;
  for (int dr = -hr; dr <= hr; ++dr) {
    const float* l = lower.image.ptr<float>(i + dr);
    const float* p = upper.ptr<float>(y0 + dr);
    const float* q = upper.ptr<float>(y0 + dr + 1);
    for (int dc = -hc; dc <= hc; ++dc) {
      const double x = l[c + dc], y = p[c + dc] + a * (q[c + dc] - p[c + dc]);
      sl += x;
      su += y;
      sll += x * x;
      suu += y * y;
      slu += x * y;
    }
  }
  const double n = window.area();
  const double var = (sll - sl * sl / n) * (suu - su * su / n);
  return var > 1e-6 ? static_cast<float>((slu - sl * su / n) / std::sqrt(var)) : -1.0f;
}

// Whether the plane (disparity d, its NCC) explains lower pixel (r, c) better, by the
// margin, than every constant disparity a pixel or more from its own (the block matcher's
// hypotheses, its own answer among them): a repetitive texture's shifted copies, or the wall
// the matcher saw, do as well and stand.
bool PlaneBeatsConstantDisparities(const LowerWindow& lower, int i, const cv::Mat& upper, int r,
                                   int c, float d, float ncc, float min_d, float max_d,
                                   const cv::Size& window, float margin) {
  float rival = -1.0f;
  for (float e = min_d; e <= max_d && rival <= ncc - margin; e += 1.0f) {
    if (std::fabs(e - d) >= 1.0f)
      rival = std::max(rival, DisparityNcc(lower, i, upper, r, c, e, window));
  }
  return rival <= ncc - margin;
}

// The sweep's NCC volume: the lower image's rows from the horizon on (its window's side
// computed once), the upper image, and per plane (and the floor, z = 0) the NCC per pixel.
struct PlaneVolume {
  SweepGeometry g;
  cv::Size window;
  std::vector<double> heights;
  LowerWindow lower;
  cv::Mat upper;
  cv::Mat floor_ncc;
  std::vector<cv::Mat> ncc;
};

bool SweepVolume(const cv::Mat& lower8, const cv::Mat& upper8, const StereoConfig& config,
                 int scale, const StereoMatcherOptions& o, PlaneVolume* v) {
  v->window = cv::Size(o.sweep_window_cols, o.sweep_window_rows);
  SweepGeometry& g = v->g;
  g = {(config.v0_px + 0.5) * scale - 0.5, config.mount.z, config.baseline_m, 0};
  g.first = std::max(0, static_cast<int>(std::floor(g.v0)) + 1 - v->window.height / 2);
  for (double h = o.sweep_min_height_m; h <= o.sweep_max_height_m + 1e-9 && h < g.H - 0.05;
       h += o.sweep_step_m) {
    v->heights.push_back(h);
  }
  if (v->heights.empty() || g.first >= lower8.rows) return false;
  upper8.convertTo(v->upper, CV_32F);
  LowerWindow& lower = v->lower;
  lower8.rowRange(g.first, lower8.rows).convertTo(lower.image, CV_32F);
  lower.mean = Blur(lower.image, v->window);
  lower.var = Blur(lower.image.mul(lower.image), v->window) - lower.mean.mul(lower.mean);
  std::vector<uint8_t> valid;
  v->floor_ncc = Ncc(lower, WarpForPlane(v->upper, g, 0.0, &valid), valid, v->window);
  for (double h : v->heights) {
    v->ncc.push_back(Ncc(lower, WarpForPlane(v->upper, g, h, &valid), valid, v->window));
  }
  return true;
}

// Whether the matcher's answer d at lower pixel (r, c) (band row i) stands against the sweep
// (StereoMatcherOptions::sweep_min_match_ncc, sweep_veto_margin): its own window agrees
// with the upper image, and no plane that puts the pixel a pixel or more nearer explains it
// about as well.
bool MatcherAnswerStands(const PlaneVolume& v, const std::vector<const float*>& ncc, int i, int r,
                         int c, float d, int scale, const StereoMatcherOptions& o) {
  const float own = DisparityNcc(v.lower, i, v.upper, r, c, d, v.window);
  if (own < o.sweep_min_match_ncc) return false;
  if (o.sweep_veto_margin < 0.0) return true;
  float nearer = -1.0f;
  for (size_t k = 0; k < v.heights.size(); ++k) {
    if (v.g.Disparity(r, v.heights[k]) >= d + scale) nearer = std::max(nearer, ncc[k][c]);
  }
  return nearer < o.sweep_veto_min_ncc || nearer < own - o.sweep_veto_margin;
}

// Beyond SGBM (StereoMatcherOptions::plane_sweep): the horizontal plane that explains each
// pixel best, taken where it is unambiguous and nearer than the matcher's answer; the
// matcher's answers the sweep contradicts are dropped.
void SweepHorizontalPlanes(const cv::Mat& lower8, const cv::Mat& upper8, const StereoConfig& config,
                           int scale, const StereoMatcherOptions& o, cv::Mat* disparity) {
  PlaneVolume v;
  if (!SweepVolume(lower8, upper8, config, scale, o, &v)) return;
  const int separation =
      std::max(1, static_cast<int>(std::lround(o.sweep_separation_m / o.sweep_step_m)));
  const float min_var = static_cast<float>(o.min_texture * o.min_texture);
  const float min_d = static_cast<float>(config.min_disparity_px * scale);
  const float max_d = static_cast<float>(config.max_disparity_px * scale);
  std::vector<const float*> rows(v.heights.size());
  for (int i = 0; i < v.lower.image.rows; ++i) {
    const int r = v.g.first + i;
    if (r <= v.g.v0) continue;
    for (size_t k = 0; k < v.heights.size(); ++k) rows[k] = v.ncc[k].ptr<float>(i);
    const float* floor_row = v.floor_ncc.ptr<float>(i);
    const float* var_row = v.lower.var.ptr<float>(i);
    float* out = disparity->ptr<float>(r);
    for (int c = 0; c < v.lower.image.cols; ++c) {
      if (var_row[c] < min_var) continue;
      if (out[c] > 0.0f && !MatcherAnswerStands(v, rows, i, r, c, out[c], scale, o)) out[c] = 0.0f;
      const std::optional<Plane> plane = BestPlane(rows, floor_row[c], c, v.heights, separation, o);
      if (!plane) continue;
      const float d = static_cast<float>(v.g.Disparity(r, plane->h));
      if (d > max_d) continue;
      if (out[c] > 0.0f && out[c] >= d - scale) continue;  // the matcher's is as near
      if (!PlaneBeatsConstantDisparities(v.lower, i, v.upper, r, c, d, plane->ncc, min_d, max_d,
                                         v.window, static_cast<float>(o.sweep_margin))) {
        continue;
      }
      out[c] = d;
    }
  }
}

}  // namespace

cv::Mat MatchImagePair(const cv::Mat& lower, const cv::Mat& upper, double min_disparity_px,
                       double max_disparity_px, const StereoMatcherOptions& options) {
  if (lower.size() != upper.size() || lower.type() != CV_8UC1 || upper.type() != CV_8UC1) {
    throw InputError("stereo pair", "the two images differ in size or are not 8-bit grey");
  }
  const int min_d = std::max(0, static_cast<int>(std::floor(min_disparity_px)));
  const int span = static_cast<int>(std::ceil(max_disparity_px)) - min_d + 1;
  const int disparities = (span + 15) / 16 * 16;  // OpenCV: a multiple of 16
  const int pad = min_d + disparities;
  cv::Mat fixed;  // CV_16S, 16 x disparity
  MakeMatcher(min_d, disparities, options)->compute(Turned(lower, pad), Turned(upper, pad), fixed);
  cv::Mat turned = fixed(cv::Rect(pad, 0, fixed.cols - pad, fixed.rows));
  cv::Mat back;
  cv::rotate(turned, back, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Mat texture = LocalDeviation(lower, options.block_size);
  cv::Mat disparity(back.size(), CV_32FC1);
  for (int r = 0; r < back.rows; ++r) {
    for (int c = 0; c < back.cols; ++c) {
      const int16_t v = back.at<int16_t>(r, c);  // at or below min_d * 16: no match
      const bool textured = texture.at<float>(r, c) >= options.min_texture;
      disparity.at<float>(r, c) = v > min_d * 16 && textured ? v / 16.0f : 0.0f;
    }
  }
  return disparity;
}

DisparityImage ToPanorama(const cv::Mat& disparity, const StereoConfig& config, int scale,
                          const StereoMatcherOptions& options) {
  DisparityImage out(config.width, config.height);
  std::vector<float> block;
  for (int row = 0; row < config.height; ++row) {
    for (int col = 0; col < config.width; ++col) {
      block.clear();
      for (int r = row * scale; r < (row + 1) * scale && r < disparity.rows; ++r) {
        for (int c = col * scale; c < (col + 1) * scale && c < disparity.cols; ++c) {
          const float d = disparity.at<float>(r, c);
          if (d > 0.0f) block.push_back(d);
        }
      }
      if (block.empty() || block.size() < options.min_valid_share * scale * scale) continue;
      std::nth_element(block.begin(), block.begin() + block.size() / 2, block.end());
      const double d = block[block.size() / 2] / scale;
      if (d < config.min_disparity_px || d > config.max_disparity_px) continue;
      out.at(row, col) =
          static_cast<uint16_t>(std::clamp(std::lround(d * config.disparity_scale), 1L, 65535L));
    }
  }
  return out;
}

DisparityImage MatchScaledPair(const cv::Mat& lower, const cv::Mat& upper,
                               const StereoConfig& config, int scale,
                               const StereoMatcherOptions& options) {
  cv::Mat disparity = MatchImagePair(lower, upper, config.min_disparity_px * scale,
                                     config.max_disparity_px * scale, options);
  if (options.plane_sweep) SweepHorizontalPlanes(lower, upper, config, scale, options, &disparity);
  DropUnmatchableRows(config, scale, &disparity);
  return ToPanorama(disparity, config, scale, options);
}

DisparityImage MatchPair(const GrayImage& lower, const GrayImage& upper, const StereoConfig& config,
                         const StereoMatcherOptions& options) {
  const int scale = config.width > 0 ? lower.width / config.width : 0;
  if (scale < 1 || lower.width != scale * config.width || lower.height != scale * config.height ||
      upper.width != lower.width || upper.height != lower.height) {
    throw InputError("stereo pair", "the images are not one whole multiple of the panorama");
  }
  auto mat = [](const GrayImage& g) {
    return cv::Mat(g.height, g.width, CV_8UC1, const_cast<uint8_t*>(g.data.data()));
  };
  return MatchScaledPair(mat(lower), mat(upper), config, scale, options);
}

}  // namespace omninav::stereo
