#include "common/csv.h"

namespace brhpo {
namespace {

bool Blank(char c) { return c == ' ' || c == '\t' || c == '"' || c == '\r'; }

}  // namespace

std::vector<std::string> SplitCsvLine(const std::string& line, std::vector<int>* columns) {
  std::vector<std::string> fields;
  if (columns) columns->clear();
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    size_t a = start, b = comma == std::string::npos ? line.size() : comma;
    while (a < b && Blank(line[a])) ++a;
    while (b > a && Blank(line[b - 1])) --b;
    fields.push_back(line.substr(a, b - a));
    if (columns) columns->push_back(static_cast<int>(start) + 1);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

std::optional<size_t> FindCsvColumn(const std::vector<std::string>& header,
                                    const std::string& name) {
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  return std::nullopt;
}

}  // namespace brhpo
