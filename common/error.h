// The one error type of the project: a message plus where it came from.
//
// Bad user input (files, config, command-line values) throws brhpo::Error carrying a Location.
// what() is formatted the way compilers and Drake's parsers do it, so a user sees one line:
//   worlds/my.yaml:4:7: error: layout: unknown cell character 'x' (expected one of "#.SG")
// Parts that are unknown are left out ("file: error: ..." or just "error: ...").
#pragma once

#include <stdexcept>
#include <string>

namespace brhpo {

// Where a problem is. line and column are 1-based; 0 means unknown.
struct Location {
  std::string file;   // path as given by the user; empty if not from a file
  int line = 0;       // 1-based, 0 = unknown
  int column = 0;     // 1-based, 0 = unknown
  std::string field;  // key, element or attribute, e.g. "cell_size" or "joint 'hip_1' <limit>"

  // "file:line:column" with the unknown parts left out; empty when nothing is known.
  std::string Prefix() const;
};

class Error : public std::runtime_error {
 public:
  // An error with no location (a logic or runtime failure that is still the user's to fix).
  explicit Error(const std::string& message);
  // An error at a location; the field, when given, is named in front of the message.
  Error(Location location, const std::string& message);

  const Location& location() const { return location_; }
  // The message without the location prefix.
  const std::string& message() const { return message_; }

 private:
  Location location_;
  std::string message_;
};

// Formats "prefix: error: field: message" exactly as Error::what() does.
std::string FormatError(const Location& location, const std::string& message);

}  // namespace brhpo
