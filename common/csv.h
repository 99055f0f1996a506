// The project's CSV files (train.csv, eval.csv): one line split into its fields, a column found
// by name, and named columns of a whole file read as numbers.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace brhpo {

// Fields of one line, split at every comma (no quoting: the project never writes commas inside
// a field). Each field is trimmed of blanks, double quotes and a trailing CR; a line ending in a
// comma has an empty last field. `columns`, when given, receives the 1-based character column
// where each field starts, for error messages.
std::vector<std::string> SplitCsvLine(const std::string& line, std::vector<int>* columns = nullptr);

// The index of the first field of header equal to name (exactly), or nullopt when none is.
std::optional<size_t> FindCsvColumn(const std::vector<std::string>& header,
                                    const std::string& name);

// Named columns of a CSV file read as numbers (eval.csv, train.csv): the first line is the
// header, every later non-blank line holds as many fields as it.
struct CsvColumns {
  std::string path;
  std::vector<std::vector<double>> values;  // values[k][row] for the k-th name asked for
  std::vector<std::vector<int>> columns;    // the 1-based character column of each such field
  std::vector<int> lines;                   // the file line of each row
  size_t rows() const { return lines.size(); }
};

// Reads the columns `names` of the file at path; an empty field reads as NaN. `what` names the
// file in the message for one that cannot be opened ("cannot open the <what>"). Throws
// brhpo::Error located at the file, line, character column and column name: a missing or empty
// file, a column missing from the header (unless it is one of the `optional` names, which then
// read as NaN in every row, at character column 0: a column newer than the file), a row with
// another number of fields than the header, a field that is not a number, or an empty field in
// one of the `required` columns.
CsvColumns ReadCsvColumns(const std::string& path, const std::vector<std::string>& names,
                          const std::string& what, const std::vector<std::string>& required = {},
                          const std::vector<std::string>& optional = {});

}  // namespace brhpo
