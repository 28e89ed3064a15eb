#include "omninav/core/errors.h"

namespace omninav {

InputError::InputError(const std::string& file, int line, const std::string& what)
    : std::runtime_error(file + ":" + std::to_string(line) + ": " + what),
      file_(file),
      line_(line) {}

InputError::InputError(const std::string& file, const std::string& what)
    : std::runtime_error(file + ": " + what), file_(file) {}

IoError::IoError(const std::string& path, const std::string& what)
    : std::runtime_error(path + ": " + what), path_(path) {}

}  // namespace omninav
