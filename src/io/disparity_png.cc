#include "omninav/io/disparity_png.h"

#include <opencv2/imgcodecs.hpp>

#include "omninav/core/errors.h"
#include "omninav/io/atomic_output.h"

namespace omninav::io {
namespace {

const char* DepthName(int depth) {
  switch (depth) {
    case CV_8U:
      return "8-bit";
    case CV_16U:
      return "16-bit";
    default:
      return "non-integer";
  }
}

DisparityImage FromMat(const cv::Mat& m, const std::string& name, int w, int h) {
  if (m.empty()) throw InputError(name, "not a readable PNG image");
  if (m.depth() != CV_16U || m.channels() != 1) {
    throw InputError(name, std::string("expected a 16-bit single-channel PNG, got ") +
                               DepthName(m.depth()) + " with " + std::to_string(m.channels()) +
                               " channel(s)");
  }
  if ((w > 0 && m.cols != w) || (h > 0 && m.rows != h)) {
    throw InputError(name, "expected " + std::to_string(w) + "x" + std::to_string(h) +
                               " pixels (sensors.yaml), got " + std::to_string(m.cols) + "x" +
                               std::to_string(m.rows));
  }
  DisparityImage img(m.cols, m.rows);
  for (int r = 0; r < m.rows; ++r) {
    const uint16_t* row = m.ptr<uint16_t>(r);
    std::copy(row, row + m.cols, img.data.begin() + static_cast<size_t>(r) * m.cols);
  }
  return img;
}

}  // namespace

DisparityImage ReadDisparityPng(const std::string& path, int expected_width, int expected_height) {
  std::vector<uint8_t> bytes;
  {
    FILE* f = std::fopen(path.c_str(), "rb");
    if (f == nullptr) throw IoError(path, "cannot open the disparity image");
    uint8_t buf[65536];
    size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof(buf), f)) > 0) bytes.insert(bytes.end(), buf, buf + n);
    std::fclose(f);
  }
  return DecodeDisparityPng(bytes, path, expected_width, expected_height);
}

DisparityImage DecodeDisparityPng(const std::vector<uint8_t>& bytes, const std::string& name,
                                  int expected_width, int expected_height) {
  static const uint8_t kPngMagic[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() < 8 || !std::equal(kPngMagic, kPngMagic + 8, bytes.begin())) {
    throw InputError(name, "not a PNG file");
  }
  cv::Mat m;
  try {
    m = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    throw InputError(name, "corrupt PNG");
  }
  return FromMat(m, name, expected_width, expected_height);
}

std::vector<uint8_t> EncodeDisparityPng(const DisparityImage& image) {
  cv::Mat m(image.height, image.width, CV_16UC1, const_cast<uint16_t*>(image.data.data()));
  std::vector<uint8_t> bytes;
  cv::imencode(".png", m, bytes, {cv::IMWRITE_PNG_COMPRESSION, 6});
  return bytes;
}

void WriteDisparityPng(const std::string& path, const DisparityImage& image) {
  const std::vector<uint8_t> bytes = EncodeDisparityPng(image);
  WriteFileAtomic(path, std::string(bytes.begin(), bytes.end()));
}

}  // namespace omninav::io
