#pragma once

// Internal: strict reading of YAML mappings. Every key that is read is remembered, and
// Finish() rejects the rest, naming the key, the file and the line.

#include <yaml-cpp/yaml.h>

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "omninav/core/enum_names.h"
#include "omninav/core/errors.h"
#include "omninav/core/pose2.h"

namespace omninav::io {

// Parses YAML text; a syntax error becomes an InputError naming file and line.
YAML::Node ParseYaml(const std::string& text, const std::string& file);
// Reads a whole file (IoError when it cannot be read) and parses it.
YAML::Node LoadYamlFile(const std::string& path);

class YamlMap {
 public:
  // `node` must be a mapping (or null, read as empty); `where` is the dotted key path
  // used in messages ("" at the top).
  YamlMap(const YAML::Node& node, std::string file, std::string where = "");

  bool Has(const std::string& key) const;
  // Each Get*() leaves `value` untouched when the key is absent.
  void Get(const std::string& key, double* value);
  void Get(const std::string& key, int* value);
  void Get(const std::string& key, uint64_t* value);
  void Get(const std::string& key, bool* value);
  void Get(const std::string& key, std::string* value);
  void Get(const std::string& key, Mount* value);  // [x, y, z, yaw]
  // A sequence of `n` numbers.
  void GetVector(const std::string& key, size_t n, std::vector<double>* value);
  // An enum by its names (core/enum_names.h); another name fails with the list.
  template <typename E>
  void GetEnum(const std::string& key, E* value) {
    std::string name = NameOf(*value);
    Get(key, &name);
    const std::optional<E> parsed = NamesOf<E>().Parse(name);
    if (!parsed) Fail(key, "'" + name + "' is not one of " + NamesOf<E>().List());
    *value = *parsed;
  }

  // The child mapping (empty when absent).
  YamlMap Child(const std::string& key);
  // The raw node, marked as used (std::nullopt-like: IsDefined() false when absent).
  YAML::Node Raw(const std::string& key);
  // Throws InputError unless the key is present.
  void Require(const std::string& key) const;

  // Throws InputError naming the first unknown key.
  void Finish() const;

  // Error helpers that name the key, the file and the line of the node.
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;
  void CheckRange(const std::string& key, double value, double lo, double hi) const;
  void CheckPositive(const std::string& key, double value) const;

  const std::string& file() const { return file_; }
  int line() const { return node_.IsDefined() ? node_.Mark().line + 1 : 0; }
  std::string KeyPath(const std::string& key) const;

 private:
  YAML::Node Lookup(const std::string& key);
  double ToDouble(const std::string& key, const YAML::Node& n) const;

  YAML::Node node_;
  std::string file_;
  std::string where_;
  std::set<std::string> used_;
};

}  // namespace omninav::io
