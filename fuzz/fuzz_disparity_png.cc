// libFuzzer target: disparity PNG and stereo-pair image decoding (any size, depth, channels, or
// no PNG at all).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "omninav/core/errors.h"
#include "omninav/io/disparity_png.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<uint8_t> bytes(data, data + size);
  try {
    omninav::io::DecodeDisparityPng(bytes, "fuzz.png", 0, 0);
    omninav::io::DecodeDisparityPng(bytes, "fuzz.png", 360, 50);
  } catch (const omninav::InputError&) {
  } catch (const omninav::IoError&) {
  }
  try {
    omninav::io::DecodeGrayPng(bytes, "fuzz_lower.png");
  } catch (const omninav::InputError&) {
  } catch (const omninav::IoError&) {
  }
  return 0;
}
