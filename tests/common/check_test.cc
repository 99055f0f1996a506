// BRHPO_CHECK: passes silently, or names the failure as an internal error and aborts.
#include "common/check.h"

#include <gtest/gtest.h>

namespace brhpo {
namespace {

TEST(BrhpoCheck, PassesWhenTheConditionHolds) {
  int evaluated = 0;
  BRHPO_CHECK(++evaluated == 1, "never shown");
  EXPECT_EQ(evaluated, 1);  // the condition is evaluated exactly once
}

TEST(BrhpoCheckDeathTest, AbortsNamingTheBugAndWhere) {
  EXPECT_DEATH(BRHPO_CHECK(1 + 1 == 3, "arithmetic broke"),
               "brhpo: internal error: .*check_test.cc:[0-9]+: arithmetic broke \\(a bug; please "
               "report it\\)");
}

}  // namespace
}  // namespace brhpo
