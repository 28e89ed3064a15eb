#include "yaml_reader.h"

#include <cmath>
#include <fstream>
#include <sstream>

namespace omninav::io {

YAML::Node ParseYaml(const std::string& text, const std::string& file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file, e.mark.line + 1, "YAML syntax error: " + e.msg);
  }
}

YAML::Node LoadYamlFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "cannot open for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw IoError(path, "read failed");
  return ParseYaml(text.str(), path);
}

YamlMap::YamlMap(const YAML::Node& node, std::string file, std::string where)
    : node_(node), file_(std::move(file)), where_(std::move(where)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
    throw InputError(file_, line(),
                     (where_.empty() ? std::string("the document") : "'" + where_ + "'") +
                         " must be a mapping of key: value");
  }
}

std::string YamlMap::KeyPath(const std::string& key) const {
  return where_.empty() ? key : where_ + "." + key;
}

bool YamlMap::Has(const std::string& key) const { return node_.IsMap() && node_[key].IsDefined(); }

YAML::Node YamlMap::Lookup(const std::string& key) {
  if (!node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  YAML::Node n = node_[key];
  if (n.IsDefined()) used_.insert(key);
  return n;
}

void YamlMap::Fail(const std::string& key, const std::string& what) const {
  int at = line();
  if (Has(key)) at = node_[key].Mark().line + 1;
  throw InputError(file_, at, "'" + KeyPath(key) + "': " + what);
}

double YamlMap::ToDouble(const std::string& key, const YAML::Node& n) const {
  if (!n.IsScalar()) Fail(key, "expected a number");
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v)) Fail(key, "expected a finite number, got '" + n.Scalar() + "'");
  return v;
}

void YamlMap::Get(const std::string& key, double* value) {
  YAML::Node n = Lookup(key);
  if (n.IsDefined()) *value = ToDouble(key, n);
}

void YamlMap::Get(const std::string& key, int* value) {
  YAML::Node n = Lookup(key);
  if (!n.IsDefined()) return;
  const double v = ToDouble(key, n);
  if (v != std::floor(v) || std::fabs(v) > 1e9) {
    Fail(key, "expected a whole number, got '" + n.Scalar() + "'");
  }
  *value = static_cast<int>(v);
}

void YamlMap::Get(const std::string& key, uint64_t* value) {
  YAML::Node n = Lookup(key);
  if (!n.IsDefined()) return;
  if (!n.IsScalar()) Fail(key, "expected a whole number");
  try {
    *value = n.as<uint64_t>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected a whole number >= 0, got '" + n.Scalar() + "'");
  }
}

void YamlMap::Get(const std::string& key, bool* value) {
  YAML::Node n = Lookup(key);
  if (!n.IsDefined()) return;
  try {
    *value = n.as<bool>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected true or false, got '" + (n.IsScalar() ? n.Scalar() : "?") + "'");
  }
}

void YamlMap::Get(const std::string& key, std::string* value) {
  YAML::Node n = Lookup(key);
  if (!n.IsDefined()) return;
  if (!n.IsScalar()) Fail(key, "expected a string");
  *value = n.Scalar();
}

void YamlMap::GetVector(const std::string& key, size_t n_expected, std::vector<double>* value) {
  YAML::Node n = Lookup(key);
  if (!n.IsDefined()) return;
  if (!n.IsSequence() || n.size() != n_expected) {
    Fail(key, "expected a list of " + std::to_string(n_expected) + " numbers");
  }
  value->clear();
  for (const auto& item : n) value->push_back(ToDouble(key, item));
}

void YamlMap::Get(const std::string& key, Mount* value) {
  std::vector<double> v;
  GetVector(key, 4, &v);
  if (v.size() == 4) *value = Mount{v[0], v[1], v[2], v[3]};
}

YamlMap YamlMap::Child(const std::string& key) { return YamlMap(Lookup(key), file_, KeyPath(key)); }

YAML::Node YamlMap::Raw(const std::string& key) { return Lookup(key); }

void YamlMap::Require(const std::string& key) const {
  if (!Has(key)) throw InputError(file_, line(), "missing key '" + KeyPath(key) + "'");
}

void YamlMap::Finish() const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (!used_.count(key)) {
      throw InputError(file_, kv.first.Mark().line + 1, "unknown key '" + KeyPath(key) + "'");
    }
  }
}

void YamlMap::CheckRange(const std::string& key, double value, double lo, double hi) const {
  if (!(value >= lo && value <= hi)) {
    std::ostringstream msg;
    msg << "value " << value << " is outside [" << lo << ", " << hi << "]";
    Fail(key, msg.str());
  }
}

void YamlMap::CheckPositive(const std::string& key, double value) const {
  if (!(value > 0.0)) {
    std::ostringstream msg;
    msg << "value " << value << " must be > 0";
    Fail(key, msg.str());
  }
}

}  // namespace omninav::io
