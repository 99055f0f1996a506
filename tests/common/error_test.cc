#include "common/error.h"

#include <gtest/gtest.h>

namespace brhpo {
namespace {

TEST(ErrorTest, FullLocation) {
  Error e(Location{"worlds/x.yaml", 4, 7, "layout"}, "unknown cell character 'x'");
  EXPECT_STREQ(e.what(), "worlds/x.yaml:4:7: error: layout: unknown cell character 'x'");
  EXPECT_EQ(e.message(), "unknown cell character 'x'");
  EXPECT_EQ(e.location().line, 4);
}

TEST(ErrorTest, PartialLocations) {
  EXPECT_STREQ(Error(Location{"a.urdf", 0, 0, ""}, "bad").what(), "a.urdf: error: bad");
  EXPECT_STREQ(Error(Location{"a.urdf", 3, 0, "link 'x'"}, "bad").what(),
               "a.urdf:3: error: link 'x': bad");
  EXPECT_STREQ(Error("plain").what(), "error: plain");
  EXPECT_STREQ(Error(Location{"", 0, 0, "--steps"}, "must be positive").what(),
               "error: --steps: must be positive");
}

}  // namespace
}  // namespace brhpo
