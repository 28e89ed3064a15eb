#pragma once

#include <cstdarg>
#include <cstdio>
#include <string>

namespace omninav::pipeline {

// printf into a string, for the commands' summaries (a line or two; longer is cut at 1 KiB).
inline std::string Printf(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
inline std::string Printf(const char* fmt, ...) {
  char text[1024];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(text, sizeof(text), fmt, args);
  va_end(args);
  return text;
}

}  // namespace omninav::pipeline
