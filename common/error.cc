#include "common/error.h"

namespace brhpo {

std::string Location::Prefix() const {
  std::string out = file;
  if (line > 0) {
    if (!out.empty()) out += ":";
    out += std::to_string(line);
    if (column > 0) out += ":" + std::to_string(column);
  }
  return out;
}

std::string FormatError(const Location& location, const std::string& message) {
  std::string out = location.Prefix();
  if (!out.empty()) out += ": ";
  out += "error: ";
  if (!location.field.empty()) out += location.field + ": ";
  out += message;
  return out;
}

Error::Error(const std::string& message)
    : std::runtime_error(FormatError(Location{}, message)), message_(message) {}

Error::Error(Location location, const std::string& message)
    : std::runtime_error(FormatError(location, message)),
      location_(std::move(location)),
      message_(message) {}

}  // namespace brhpo
