#pragma once

// Internal: splitting record lines and parsing their numbers strictly.

#include <string>
#include <string_view>
#include <vector>

namespace omninav::io {

// Splits at spaces and tabs; a '#' starts a comment that runs to the end of the line.
std::vector<std::string_view> SplitFields(std::string_view line);

// Parses a whole field as a double (accepting nan and inf); false when it is not one.
bool ParseDouble(std::string_view field, double* value);
// Parses a whole field as a non-negative integer.
bool ParseCount(std::string_view field, long* value);

}  // namespace omninav::io
