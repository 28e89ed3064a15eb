#pragma once

// The benches' command-line enums: a name as core/enum_names.h spells it, or exit 64 with the
// list.

#include <cstdio>
#include <cstdlib>
#include <optional>

#include "omninav/core/enum_names.h"

namespace omninav::bench {

template <typename E>
E EnumArg(const char* flag, const char* text) {
  const std::optional<E> value = NamesOf<E>().Parse(text);
  if (!value) {
    std::fprintf(stderr, "%s: '%s' is not one of %s\n", flag, text, NamesOf<E>().List().c_str());
    std::exit(64);
  }
  return *value;
}

}  // namespace omninav::bench
