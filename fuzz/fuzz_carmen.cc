// libFuzzer target: Carmen logs (FLASER, ROBOTLASER1, ODOM, PARAM lines; plain or gzipped)
// through io::CarmenReader, which reads a path: each input goes into an in-memory file
// (memfd) named by /proc/self/fd. Anything but InputError is a finding.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "omninav/core/errors.h"
#include "omninav/io/carmen_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const int fd = memfd_create("carmen", 0);
  if (fd < 0) return 0;
  size_t written = 0;
  while (written < size) {
    const ssize_t n = write(fd, data + written, size - written);
    if (n <= 0) break;
    written += static_cast<size_t>(n);
  }
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  try {
    omninav::io::CarmenReader reader(path);
    while (reader.Next()) {
    }
  } catch (const omninav::InputError&) {
  }
  close(fd);
  return 0;
}
