#include "line_reader.h"

#include <cstring>

#include "omninav/core/errors.h"

namespace omninav::io {

LineReader::LineReader(const std::string& path) : path_(path) {
  file_ = gzopen(path.c_str(), "rb");
  if (file_ == nullptr) throw IoError(path, std::string("cannot open: ") + std::strerror(errno));
  gzbuffer(file_, 1 << 16);
}

LineReader::~LineReader() {
  if (file_ != nullptr) gzclose(file_);
}

bool LineReader::ReadLine(std::string* line, bool* too_long) {
  line->clear();
  *too_long = false;
  char buf[8192];
  bool got_any = false;
  while (true) {
    if (gzgets(file_, buf, sizeof(buf)) == nullptr) {
      int err = 0;
      const char* msg = gzerror(file_, &err);
      if (err == Z_DATA_ERROR || err == Z_BUF_ERROR) {
        // Corrupt or truncated compressed data: the file's content is bad, not the disk.
        throw InputError(path_, line_number_ + 1,
                         std::string("corrupt or truncated gzip data: ") + msg);
      }
      if (err != Z_OK && err != Z_STREAM_END) {
        throw IoError(path_, std::string("read error after line ") + std::to_string(line_number_) +
                                 ": " + msg);
      }
      break;
    }
    got_any = true;
    const size_t n = std::strlen(buf);
    const bool ends_line = n > 0 && buf[n - 1] == '\n';
    if (!*too_long) {
      if (line->size() + n > kMaxLineBytes) {
        *too_long = true;
      } else {
        line->append(buf, n);
      }
    }
    if (ends_line) break;
  }
  if (!got_any) return false;
  ++line_number_;
  while (!line->empty() && (line->back() == '\n' || line->back() == '\r')) line->pop_back();
  return true;
}

}  // namespace omninav::io
