#pragma once

// Internal: splitting record lines and parsing their numbers strictly.

#include <string>
#include <string_view>
#include <vector>

namespace omninav::io {

// Splits at spaces and tabs; a '#' starts a comment that runs to the end of the line.
std::vector<std::string_view> SplitFields(std::string_view line);

// Parses a whole field as a double (accepting nan, inf, and values beyond a double's
// range as +-inf or a denormal); false when it is not a number.
bool ParseDouble(std::string_view field, double* value);
// Parses a whole field as a non-negative integer.
bool ParseCount(std::string_view field, long* value);

// Thrown inside the readers for a bad record; they turn it into an InputError naming the
// file and line, or a skipped record.
struct BadRecord {
  std::string what;
};

// The field in quotes for a message, cut after 40 characters (its length said).
std::string Quoted(std::string_view field);

// The field as a number, or BadRecord naming `name` and the field: "y 'abc' is not a
// number", "time 'nan' is not finite" (unless `finite` is false: nan and inf pass).
double FieldNumber(std::string_view field, const char* name, bool finite = true);

// The field as a count of at most `max`, or BadRecord.
size_t FieldCount(std::string_view field, const char* name, long max = 100000);

}  // namespace omninav::io
