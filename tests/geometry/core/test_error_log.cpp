#include <gtest/gtest.h>

#include <vector>

#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/log.h"

namespace tstn {
namespace {

TEST(Error, MessageNamesFileLineFrameAndHint) {
  const InvalidInput e("bad face", {"walk/f.obj", 12, 3}, "fix it");
  EXPECT_STREQ(e.what(), "walk/f.obj:12: frame 3: bad face. fix it");
  EXPECT_EQ(e.reason(), "bad face");
  EXPECT_EQ(e.where().line, 12);
  EXPECT_EQ(e.where().frame, 3);
  EXPECT_EQ(e.hint(), "fix it");
  EXPECT_STREQ(IoError("gone", {"a.ply"}).what(), "a.ply: gone");
  EXPECT_STREQ(ModelError("mismatch").what(), "mismatch");
}

TEST(Error, HierarchyIsCatchableAsError) {
  try {
    throw IoError("x");
  } catch (const Error& e) {
    EXPECT_NE(dynamic_cast<const IoError*>(&e), nullptr);
    return;
  }
  FAIL();
}

TEST(Log, SinkReceivesMessagesAtOrAboveTheLevel) {
  std::vector<std::pair<log::Level, std::string>> got;
  log::ScopedSink sink([&](log::Level l, std::string_view m) { got.emplace_back(l, m); });
  const log::Level before = log::level();
  log::set_level(log::Level::kWarn);
  log::info("hidden ", 1);
  log::warn("shown ", 2, " of ", 3.5);
  log::error("also shown");
  log::set_level(before);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].first, log::Level::kWarn);
  EXPECT_EQ(got[0].second, "shown 2 of 3.5");
  EXPECT_EQ(got[1].first, log::Level::kError);
}

TEST(Log, ScopedSinkRestoresThePreviousSink) {
  int outer = 0, inner = 0;
  log::ScopedSink a([&](log::Level, std::string_view) { ++outer; });
  {
    log::ScopedSink b([&](log::Level, std::string_view) { ++inner; });
    log::warn("to inner");
  }
  log::warn("to outer");
  EXPECT_EQ(inner, 1);
  EXPECT_EQ(outer, 1);
}

TEST(Log, OffSilencesEverything) {
  int count = 0;
  log::ScopedSink sink([&](log::Level, std::string_view) { ++count; });
  const log::Level before = log::level();
  log::set_level(log::Level::kOff);
  log::error("nothing");
  log::set_level(before);
  EXPECT_EQ(count, 0);
}

TEST(Log, ParseLevel) {
  EXPECT_EQ(log::parse_level("debug"), log::Level::kDebug);
  EXPECT_EQ(log::parse_level("warning"), log::Level::kWarn);
  EXPECT_THROW(log::parse_level("loud"), InvalidInput);
}

}  // namespace
}  // namespace tstn
