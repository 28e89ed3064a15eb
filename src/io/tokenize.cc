#include "tokenize.h"

#include <sstream>

#include <cerrno>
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
  errno = 0;
  const double v = std::strtod(buf, &end);
  if (end != buf + field.size() || errno == ERANGE) return false;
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

double FieldNumber(std::string_view field, const char* name, bool finite) {
  double v = 0.0;
  if (!ParseDouble(field, &v)) {
    throw BadRecord{std::string(name) + " '" + std::string(field) + "' is not a number"};
  }
  if (finite && !std::isfinite(v)) {
    throw BadRecord{std::string(name) + " '" + std::string(field) + "' is not finite"};
  }
  return v;
}

size_t FieldCount(std::string_view field, const char* name, long max) {
  long n = 0;
  if (!ParseCount(field, &n) || n > max) {
    throw BadRecord{std::string(name) + " '" + std::string(field) + "' is not a valid count"};
  }
  return static_cast<size_t>(n);
}

void CheckTimeOrder(double t, double* last_time_s) {
  if (t < *last_time_s) {
    std::ostringstream msg;
    msg.precision(10);
    msg << "time " << t << " goes backwards (the previous record is at " << *last_time_s << ")";
    throw BadRecord{msg.str()};
  }
  *last_time_s = t;
}

}  // namespace omninav::io
