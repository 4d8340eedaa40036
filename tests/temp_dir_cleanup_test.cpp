// Each test process writes its files into its own folder, test::temp_dir(). A poster-sized
// test leaves hundreds of MB there, and the runs add up until the disk is full. So when every
// test of the process has passed, the folder is removed at exit. After a failure it stays, so
// that its files can be looked at.
#include <gtest/gtest.h>

#include <filesystem>

#include "gdal_fixtures.h"

namespace {

class TempDirCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    if (!::testing::UnitTest::GetInstance()->Passed()) return;
    std::error_code ec;
    std::filesystem::remove_all(panomap::test::temp_dir(), ec);
  }
};

[[maybe_unused]] const ::testing::Environment* const kCleanup =
    ::testing::AddGlobalTestEnvironment(new TempDirCleanup);

}  // namespace
