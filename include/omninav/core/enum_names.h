#pragma once

#include <initializer_list>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "omninav/core/options.h"
#include "omninav/core/pose_source.h"
#include "omninav/core/sensor_config.h"

namespace omninav {

// The names of an enum's values, as the configuration, sensors.yaml and the command line
// spell them: one table per enum (NamesOf<E>()), read by every parser and printer.
template <typename E>
class EnumNames {
 public:
  EnumNames(std::initializer_list<std::pair<E, const char*>> names) : names_(names) {}

  const char* Name(E value) const {
    for (const auto& [v, n] : names_) {
      if (v == value) return n;
    }
    return "?";
  }
  std::optional<E> Parse(const std::string& name) const {
    for (const auto& [v, n] : names_) {
      if (name == n) return v;
    }
    return std::nullopt;
  }
  // "a, b, c", for messages.
  std::string List() const {
    std::string list;
    for (const auto& [v, n] : names_) list += std::string(list.empty() ? "" : ", ") + n;
    return list;
  }
  const std::vector<std::pair<E, const char*>>& entries() const { return names_; }

 private:
  std::vector<std::pair<E, const char*>> names_;
};

// Defined for PoseSource, VisibilityMode, RouteUse, MatcherKind, egomotion::Method,
// egomotion::OdometryUse and StereoInput.
template <typename E>
const EnumNames<E>& NamesOf();

template <typename E>
const char* NameOf(E value) {
  return NamesOf<E>().Name(value);
}

}  // namespace omninav
