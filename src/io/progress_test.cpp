// Progress: each stage's time, and a stage that ran beside the others (the base beside the
// strokes, issue 44) kept out of the next one's time and out of the observer's calls.
#include "io/progress.h"

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

namespace panomap {
namespace {

TEST(Progress, AStageBesideTheOthersKeepsItsOwnTimeAndTellsNoObserver) {
  Progress p(true);
  std::vector<std::string> told;
  p.observe([&](const std::string& stage, double) { told.push_back(stage); });
  p.stage("gbuffer");
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  p.beside("base", 7.5);
  p.stage("strokes");
  ASSERT_EQ(p.stages().size(), 3u);
  EXPECT_EQ(p.stages()[1].first, "base");
  EXPECT_EQ(p.stages()[1].second, 7.5);
  // The strokes' time runs from the gbuffer's mark, across the beside stage.
  EXPECT_EQ(p.stages()[2].first, "strokes");
  EXPECT_GE(p.stages()[2].second, 0.02);
  EXPECT_LT(p.stages()[2].second, 7.5);
  EXPECT_EQ(told, (std::vector<std::string>{"gbuffer", "strokes"}));
}

}  // namespace
}  // namespace panomap
