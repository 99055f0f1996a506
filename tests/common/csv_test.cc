// SplitCsvLine, FindCsvColumn and ReadCsvColumns: the one splitter of train.csv / eval.csv
// lines, the one look-up of a column by name, and the one numeric reader (agent/brhpo's best
// checkpoint and render/plot's curves).
#include "common/csv.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/error.h"

namespace brhpo {
namespace {

using Fields = std::vector<std::string>;

TEST(SplitCsvLine, SplitsAtEveryCommaAndTrims) {
  EXPECT_EQ(SplitCsvLine("step,success"), (Fields{"step", "success"}));
  EXPECT_EQ(SplitCsvLine(" 25000 , \"0.5\"\t,nan\r"), (Fields{"25000", "0.5", "nan"}));
  EXPECT_EQ(SplitCsvLine("7"), (Fields{"7"}));
}

TEST(SplitCsvLine, KeepsEmptyFieldsIncludingTheLast) {
  EXPECT_EQ(SplitCsvLine("1,,3"), (Fields{"1", "", "3"}));
  EXPECT_EQ(SplitCsvLine("1,2,"), (Fields{"1", "2", ""}));
  EXPECT_EQ(SplitCsvLine(""), (Fields{""}));
  EXPECT_EQ(SplitCsvLine(","), (Fields{"", ""}));
}

TEST(SplitCsvLine, ReportsWhereEachFieldStarts) {
  std::vector<int> columns{99};
  EXPECT_EQ(SplitCsvLine("ab, c,,d", &columns), (Fields{"ab", "c", "", "d"}));
  EXPECT_EQ(columns, (std::vector<int>{1, 4, 7, 8}));
}

TEST(FindCsvColumn, FindsTheFirstExactMatch) {
  const Fields header = {"step", "success", "success_final", "step"};
  EXPECT_EQ(FindCsvColumn(header, "step"), 0u);
  EXPECT_EQ(FindCsvColumn(header, "success_final"), 2u);
  EXPECT_FALSE(FindCsvColumn(header, "succ").has_value());
  EXPECT_FALSE(FindCsvColumn({}, "step").has_value());
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("brhpo_csv_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

std::string ErrorOf(const std::string& path, const std::vector<std::string>& required = {}) {
  try {
    ReadCsvColumns(path, {"step", "r"}, "log", required);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ReadCsvColumns, ReadsNamedColumnsInTheirOrderWithLinesAndNaNForEmpty) {
  const std::string path = WriteFile("ok.csv", "r,x,step\n0.5,a,10\n\n,b,20\n");
  const CsvColumns c = ReadCsvColumns(path, {"step", "r"}, "log");
  ASSERT_EQ(c.rows(), 2u);
  EXPECT_EQ(c.values[0], (std::vector<double>{10, 20}));
  EXPECT_EQ(c.values[1][0], 0.5);
  EXPECT_TRUE(std::isnan(c.values[1][1]));
  EXPECT_EQ(c.lines, (std::vector<int>{2, 4}));
  EXPECT_EQ(c.columns[0], (std::vector<int>{7, 4}));
}

// An optional column absent from the header reads as NaN in every row; present, as any other;
// a column that is not optional must still be there.
TEST(ReadCsvColumns, AnAbsentOptionalColumnReadsAsNaN) {
  const std::string old_file = WriteFile("old.csv", "step,r\n10,0.5\n20,0.25\n");
  const CsvColumns c = ReadCsvColumns(old_file, {"step", "new", "r"}, "log", {}, {"new"});
  ASSERT_EQ(c.rows(), 2u);
  EXPECT_EQ(c.values[0], (std::vector<double>{10, 20}));
  EXPECT_TRUE(std::isnan(c.values[1][0]));
  EXPECT_TRUE(std::isnan(c.values[1][1]));
  EXPECT_EQ(c.columns[1], (std::vector<int>{0, 0}));
  EXPECT_EQ(c.values[2], (std::vector<double>{0.5, 0.25}));
  const std::string new_file = WriteFile("new.csv", "step,new\n10,3\n");
  EXPECT_EQ(ReadCsvColumns(new_file, {"step", "new"}, "log", {}, {"new"}).values[1],
            (std::vector<double>{3}));
  EXPECT_THROW(ReadCsvColumns(old_file, {"step", "new"}, "log", {}, {"other"}), Error);
}

TEST(ReadCsvColumns, RefusalsNameTheFileLineColumnAndField) {
  EXPECT_EQ(ErrorOf("/nonexistent/x.csv"), "/nonexistent/x.csv: error: cannot open the log");
  const std::string empty = WriteFile("empty.csv", "");
  EXPECT_EQ(ErrorOf(empty), empty + ":1: error: empty file, expected a header (step,r)");
  const std::string missing = WriteFile("missing.csv", "step,q\n1,2\n");
  EXPECT_EQ(ErrorOf(missing), missing + ":1: error: r: missing column in the header 'step,q'");
  const std::string width = WriteFile("width.csv", "step,r\n1,2,3\n");
  EXPECT_EQ(ErrorOf(width), width + ":2: error: expected 2 fields like the header, got 3");
  const std::string word = WriteFile("word.csv", "step,r\n1,2\n2,x2\n");
  EXPECT_EQ(ErrorOf(word), word + ":3:3: error: r: expected a number, got 'x2'");
  const std::string hole = WriteFile("hole.csv", "step,r\n,2\n");
  EXPECT_EQ(ErrorOf(hole), "");
  EXPECT_EQ(ErrorOf(hole, {"step"}), hole + ":2:1: error: step: empty field");
}

}  // namespace
}  // namespace brhpo
