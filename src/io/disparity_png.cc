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

void CheckKind(const cv::Mat& m, const std::string& name, int depth) {
  if (m.empty()) throw InputError(name, "not a readable PNG image");
  if (m.depth() != depth || m.channels() != 1) {
    throw InputError(name, std::string("expected a") + (depth == CV_8U ? "n " : " ") +
                               DepthName(depth) + " single-channel PNG, got " +
                               DepthName(m.depth()) + " with " + std::to_string(m.channels()) +
                               " channel(s)");
  }
}

std::vector<uint8_t> ReadBytes(const std::string& path, const char* what) {
  std::vector<uint8_t> bytes;
  FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw IoError(path, std::string("cannot open the ") + what);
  uint8_t buf[65536];
  size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof(buf), f)) > 0) bytes.insert(bytes.end(), buf, buf + n);
  std::fclose(f);
  return bytes;
}

cv::Mat DecodePng(const std::vector<uint8_t>& bytes, const std::string& name) {
  static const uint8_t kPngMagic[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() < 8 || !std::equal(kPngMagic, kPngMagic + 8, bytes.begin())) {
    throw InputError(name, "not a PNG file");
  }
  try {
    return cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    throw InputError(name, "corrupt PNG");
  }
}

DisparityImage FromMat(const cv::Mat& m, const std::string& name, int w, int h) {
  CheckKind(m, name, CV_16U);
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
  return DecodeDisparityPng(ReadBytes(path, "disparity image"), path, expected_width,
                            expected_height);
}

DisparityImage DecodeDisparityPng(const std::vector<uint8_t>& bytes, const std::string& name,
                                  int expected_width, int expected_height) {
  return FromMat(DecodePng(bytes, name), name, expected_width, expected_height);
}

GrayImage ReadGrayPng(const std::string& path) {
  return DecodeGrayPng(ReadBytes(path, "image"), path);
}

GrayImage DecodeGrayPng(const std::vector<uint8_t>& bytes, const std::string& name) {
  const cv::Mat m = DecodePng(bytes, name);
  CheckKind(m, name, CV_8U);
  GrayImage img{m.cols, m.rows, std::vector<uint8_t>(static_cast<size_t>(m.cols) * m.rows)};
  for (int r = 0; r < m.rows; ++r) {
    const uint8_t* row = m.ptr<uint8_t>(r);
    std::copy(row, row + m.cols, img.data.begin() + static_cast<size_t>(r) * m.cols);
  }
  return img;
}

void WriteGrayPng(const std::string& path, const GrayImage& image) {
  const cv::Mat m(image.height, image.width, CV_8UC1, const_cast<uint8_t*>(image.data.data()));
  std::vector<uint8_t> bytes;
  cv::imencode(".png", m, bytes, {cv::IMWRITE_PNG_COMPRESSION, 6});
  WriteFileAtomic(path, std::string(bytes.begin(), bytes.end()));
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
