#include "common/log.h"

#include <gtest/gtest.h>

#include <vector>

namespace brhpo {
namespace {

TEST(LogTest, LevelFiltersAndSinkReceives) {
  std::vector<std::string> got;
  SetLogSink([&](LogLevel, const std::string& m) { got.push_back(m); });
  SetLogLevel(LogLevel::kWarn);
  LogInfo("dropped");
  LogWarn("kept");
  SetLogLevel(LogLevel::kInfo);
  SetLogSink(nullptr);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], "kept");
}

}  // namespace
}  // namespace brhpo
