#include "omninav/core/errors.h"

namespace omninav {
namespace {

// The length of the UTF-8 sequence starting at s[i] (2 to 4 bytes), or 0 when it is not
// a valid one.
size_t Utf8Length(const std::string& s, size_t i) {
  const auto byte = [&](size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = byte(i);
  const size_t n = c >= 0xf0 && c <= 0xf4 ? 4 : c >= 0xe0 ? 3 : c >= 0xc2 && c <= 0xdf ? 2 : 0;
  if (n == 0 || i + n > s.size()) return 0;
  for (size_t k = 1; k < n; ++k) {
    if ((byte(i + k) & 0xc0) != 0x80) return 0;
  }
  return n;
}

}  // namespace

std::string EscapeForMessage(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += text[i++];
      continue;
    }
    if (const size_t n = c >= 0x80 ? Utf8Length(text, i) : 0) {
      out.append(text, i, n);
      i += n;
      continue;
    }
    static const char* const kHex = "0123456789abcdef";
    out += "\\x";
    out += kHex[c >> 4];
    out += kHex[c & 15];
    ++i;
  }
  return out;
}

InputError::InputError(const std::string& file, int line, const std::string& what)
    : std::runtime_error(EscapeForMessage(file + ":" + std::to_string(line) + ": " + what)),
      file_(file),
      line_(line) {}

InputError::InputError(const std::string& file, const std::string& what)
    : std::runtime_error(EscapeForMessage(file + ": " + what)), file_(file) {}

IoError::IoError(const std::string& path, const std::string& what)
    : std::runtime_error(EscapeForMessage(path + ": " + what)), path_(path) {}

}  // namespace omninav
