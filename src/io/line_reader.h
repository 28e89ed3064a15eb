#pragma once

// Internal: reads text lines from a plain or gzip-compressed file through zlib, with a
// bound on the length of a line so that a corrupt file cannot exhaust memory.

#include <zlib.h>

#include <string>

namespace omninav::io {

class LineReader {
 public:
  static constexpr size_t kMaxLineBytes = 1 << 20;

  // Throws IoError when the file cannot be opened.
  explicit LineReader(const std::string& path);
  ~LineReader();
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  // Reads the next line without its end-of-line characters. Returns false at the end of
  // the file. A line longer than kMaxLineBytes is consumed whole and returned truncated
  // with *too_long set. Throws IoError on a read error (e.g. a corrupt gzip stream).
  bool ReadLine(std::string* line, bool* too_long);
  // 1-based number of the line last returned.
  int line_number() const { return line_number_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  gzFile file_ = nullptr;
  int line_number_ = 0;
};

}  // namespace omninav::io
