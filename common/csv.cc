#include "common/csv.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "common/error.h"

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

CsvColumns ReadCsvColumns(const std::string& path, const std::vector<std::string>& names,
                          const std::string& what, const std::vector<std::string>& required,
                          const std::vector<std::string>& optional) {
  std::ifstream in(path);
  if (!in) throw Error(Location{path, 0, 0, ""}, "cannot open the " + what);
  CsvColumns out;
  out.path = path;
  out.values.resize(names.size());
  out.columns.resize(names.size());
  std::string line;
  const auto blank = [](const std::string& l) {
    return std::all_of(l.begin(), l.end(),
                       [](char c) { return c == ' ' || c == '\t' || c == '\r'; });
  };
  if (!std::getline(in, line) || blank(line)) {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ",") + n;
    throw Error(Location{path, 1, 0, ""}, "empty file, expected a header (" + list + ")");
  }
  std::vector<int> cols;
  std::vector<std::string> fields = SplitCsvLine(line, &cols);
  const auto listed = [](const std::vector<std::string>& list, const std::string& name) {
    return std::find(list.begin(), list.end(), name) != list.end();
  };
  std::vector<std::optional<size_t>> index(names.size());  // nullopt: an absent optional column
  std::vector<bool> needed(names.size());
  for (size_t k = 0; k < names.size(); ++k) {
    const std::optional<size_t> column = FindCsvColumn(fields, names[k]);
    if (!column && !listed(optional, names[k])) {
      std::string shown = line;
      if (!shown.empty() && shown.back() == '\r') shown.pop_back();
      throw Error(Location{path, 1, 0, names[k]}, "missing column in the header '" + shown + "'");
    }
    index[k] = column;
    needed[k] = listed(required, names[k]);
  }
  const size_t width = fields.size();
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    if (blank(line)) continue;
    fields = SplitCsvLine(line, &cols);
    if (fields.size() != width) {
      throw Error(Location{path, line_no, 0, ""}, "expected " + std::to_string(width) +
                                                      " fields like the header, got " +
                                                      std::to_string(fields.size()));
    }
    for (size_t k = 0; k < names.size(); ++k) {
      if (!index[k]) {
        out.values[k].push_back(std::nan(""));
        out.columns[k].push_back(0);
        continue;
      }
      const std::string& f = fields[*index[k]];
      const int col = cols[*index[k]];
      double v = std::nan("");
      if (!f.empty()) {
        char* end = nullptr;
        v = std::strtod(f.c_str(), &end);
        if (end == f.c_str() || *end != '\0') {
          throw Error(Location{path, line_no, col, names[k]}, "expected a number, got '" + f + "'");
        }
      } else if (needed[k]) {
        throw Error(Location{path, line_no, col, names[k]}, "empty field");
      }
      out.values[k].push_back(v);
      out.columns[k].push_back(col);
    }
    out.lines.push_back(line_no);
  }
  return out;
}

}  // namespace brhpo
