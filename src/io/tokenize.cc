#include "tokenize.h"

#include <cmath>
#include <cstdlib>
#include <string>

namespace omninav::io {

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i >= line.size() || line[i] == '#') break;
    size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '#') ++j;
    fields.push_back(line.substr(i, j - i));
    i = j;
  }
  return fields;
}

bool ParseDouble(std::string_view field, double* value) {
  if (field.empty() || field.size() > 64) return false;
  char buf[65];
  field.copy(buf, field.size());
  buf[field.size()] = '\0';
  char* end = nullptr;
  // A number is a number: past the range of a double it is +-inf or a denormal (or 0),
  // and what such a value means is the caller's rule (strtod's ERANGE is no error here).
  const double v = std::strtod(buf, &end);
  if (end != buf + field.size()) return false;
  *value = v;
  return true;
}

bool ParseCount(std::string_view field, long* value) {
  if (field.empty() || field.size() > 18) return false;
  long v = 0;
  for (char c : field) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + (c - '0');
  }
  *value = v;
  return true;
}

std::string Quoted(std::string_view field) {
  constexpr size_t kMax = 40;
  if (field.size() <= kMax) return "'" + std::string(field) + "'";
  return "'" + std::string(field.substr(0, kMax)) + "...' (" + std::to_string(field.size()) +
         " characters)";
}

double FieldNumber(std::string_view field, const char* name, bool finite) {
  double v = 0.0;
  if (!ParseDouble(field, &v))
    throw BadRecord{std::string(name) + " " + Quoted(field) + " is not a number"};
  if (finite && !std::isfinite(v)) {
    throw BadRecord{std::string(name) + " " + Quoted(field) + " is not finite"};
  }
  return v;
}

size_t FieldCount(std::string_view field, const char* name, long max) {
  long n = 0;
  if (!ParseCount(field, &n) || n > max) {
    throw BadRecord{std::string(name) + " " + Quoted(field) + " is not a valid count"};
  }
  return static_cast<size_t>(n);
}

}  // namespace omninav::io
