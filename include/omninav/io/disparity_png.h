#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "omninav/core/records.h"

namespace omninav::io {

// Disparity images are 16-bit single-channel PNGs (docs/formats.md).

// Reads and checks a disparity PNG. Throws IoError when the file is missing or
// unreadable and InputError when it is not a 16-bit single-channel PNG of the expected
// size (pass 0 to accept any size).
DisparityImage ReadDisparityPng(const std::string& path, int expected_width = 0,
                                int expected_height = 0);
// The same for PNG bytes held in memory; `name` is used in messages.
DisparityImage DecodeDisparityPng(const std::vector<uint8_t>& bytes, const std::string& name,
                                  int expected_width = 0, int expected_height = 0);

std::vector<uint8_t> EncodeDisparityPng(const DisparityImage& image);
// Writes atomically (temporary name, then rename). Throws IoError.
void WriteDisparityPng(const std::string& path, const DisparityImage& image);

// The images of a stereo pair are 8-bit single-channel PNGs (docs/formats.md). Reads and
// checks one; throws IoError when missing or unreadable and InputError when it is not an
// 8-bit single-channel PNG.
GrayImage ReadGrayPng(const std::string& path);
GrayImage DecodeGrayPng(const std::vector<uint8_t>& bytes, const std::string& name);
void WriteGrayPng(const std::string& path, const GrayImage& image);

}  // namespace omninav::io
