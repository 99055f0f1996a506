// The project's CSV files (train.csv, eval.csv): one line split into its fields.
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

}  // namespace brhpo
