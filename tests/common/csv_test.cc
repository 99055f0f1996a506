// SplitCsvLine and FindCsvColumn: the one splitter of train.csv / eval.csv lines and the one
// look-up of a column by name (agent/brhpo and render/plot).
#include "common/csv.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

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

}  // namespace
}  // namespace brhpo
