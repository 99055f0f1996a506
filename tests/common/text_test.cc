// common/text.h: the one did-you-mean rule of the loaders and the config, FormatNumber and
// FormatDuration.
#include "common/text.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace brhpo {
namespace {

TEST(EditDistance, CountsEditsIgnoringCase) {
  EXPECT_EQ(EditDistance("", ""), 0);
  EXPECT_EQ(EditDistance("abc", ""), 3);
  EXPECT_EQ(EditDistance("", "abc"), 3);
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3);
  EXPECT_EQ(EditDistance("AntMaze", "antmaze"), 0);
  EXPECT_EQ(EditDistance("cell_sise", "cell_size"), 1);
  EXPECT_EQ(EditDistance("boxes", "box"), 2);
}

TEST(DidYouMean, SuggestsTheClosestWithinTheLimit) {
  const std::vector<std::string> keys = {"cell_size", "lambda1", "lambda2", "mass", "box"};
  EXPECT_EQ(DidYouMean("cell_sise", keys), " (did you mean 'cell_size'?)");
  EXPECT_EQ(DidYouMean("lamda1", keys), " (did you mean 'lambda1'?)");
  EXPECT_EQ(DidYouMean("boxes", keys), " (did you mean 'box'?)");
  EXPECT_EQ(DidYouMean("MASS", keys), " (did you mean 'mass'?)");
  // max(2, length / 3) edits: 2 for short words, 3 from 9 characters on.
  EXPECT_EQ(DidYouMean("xyz", keys), "");
  EXPECT_EQ(DidYouMean("cexx_sixe", keys), " (did you mean 'cell_size'?)");
  EXPECT_EQ(DidYouMean("cexx_xixe", keys), "");
  EXPECT_EQ(DidYouMean("anything", {}), "");
}

TEST(DidYouMean, APrefixOfFourOrMoreCountsAsClose) {
  const std::vector<std::string> keys = {"batch_size", "buffer_size", "position"};
  EXPECT_EQ(DidYouMean("batch", keys), " (did you mean 'batch_size'?)");
  EXPECT_EQ(DidYouMean("buff", keys), " (did you mean 'buffer_size'?)");
  // Three letters are too few to count as a prefix ("pos" is no hint of "position").
  EXPECT_EQ(DidYouMean("pos", keys), "");
  EXPECT_EQ(DidYouMean("ba", keys), "");
}

TEST(DidYouMean, TiesGoToTheFirstCandidate) {
  EXPECT_EQ(DidYouMean("lambda", {"lambda1", "lambda2"}), " (did you mean 'lambda1'?)");
  EXPECT_EQ(DidYouMean("lambda", {"lambda2", "lambda1"}), " (did you mean 'lambda2'?)");
}

TEST(FormatNumber, PrintsLikeAStreamWithSixDigits) {
  for (double v : {0.0, 1.0, -2.5, 0.1, 1e-7, 123456789.0, 3.14159265358979, 1e300}) {
    std::ostringstream stream;
    stream << v;
    EXPECT_EQ(FormatNumber(v), stream.str()) << v;
  }
  EXPECT_EQ(FormatNumber(0.30000000000000004, 17), "0.30000000000000004");
  EXPECT_EQ(FormatNumber(2.0 / 3.0, 3), "0.667");
}

TEST(FormatNumber, NamesTheSpecialValues) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(FormatNumber(inf), "inf");
  EXPECT_EQ(FormatNumber(-inf), "-inf");
  EXPECT_EQ(FormatNumber(std::nan("")), "nan");
  EXPECT_EQ(FormatNumber(-std::nan("")), "nan");
}

TEST(FormatDuration, MinutesAndSecondsUnderAnHourHoursAndMinutesFromThere) {
  EXPECT_EQ(FormatDuration(0), "0m00s");
  EXPECT_EQ(FormatDuration(9.4), "0m09s");
  EXPECT_EQ(FormatDuration(9.5), "0m10s");  // rounded to the second
  EXPECT_EQ(FormatDuration(250), "4m10s");
  EXPECT_EQ(FormatDuration(3599.4), "59m59s");
  EXPECT_EQ(FormatDuration(3599.5), "1h00m");
  EXPECT_EQ(FormatDuration(3900), "1h05m");
  EXPECT_EQ(FormatDuration(1e7), "2777h46m");  // beyond the bound the app's copy had
  EXPECT_EQ(FormatDuration(1e8), "27777h46m");
}

TEST(FormatDuration, UnknownForNegativeNanAndHugeValues) {
  EXPECT_EQ(FormatDuration(-1), "?");
  EXPECT_EQ(FormatDuration(std::nan("")), "?");
  EXPECT_EQ(FormatDuration(1e8 + 1), "?");
  EXPECT_EQ(FormatDuration(std::numeric_limits<double>::infinity()), "?");
}

}  // namespace
}  // namespace brhpo
