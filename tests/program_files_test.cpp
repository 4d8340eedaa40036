// The program's own files (issue 44): the launcher that starts panomap-core with huge pages,
// and OpenImageIO's module, opened only when a file needs it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_util.h"
#include "io/image_io.h"

namespace panomap {
namespace fs = std::filesystem;
using namespace test;

// `panomap` starts panomap-core beside it with malloc's huge pages (issue 44), the arguments
// as given; a user's own tunables stand, and one line says when the program is missing.
TEST(Cli, TheLauncherStartsTheProgramWithHugePages) {
  const std::string dir = fresh_dir("launcher");
  fs::copy_file(PANOMAP_BINARY, dir + "/panomap");
  std::ofstream(dir + "/panomap-core") << "#!/bin/sh\necho \"$GLIBC_TUNABLES|$*\"\n";
  fs::permissions(dir + "/panomap-core", fs::perms::owner_all);
  const std::string launcher = "env -u GLIBC_TUNABLES " + dir + "/panomap";
  EXPECT_EQ(run_binary(launcher, "render 'a b'").out, "glibc.malloc.hugetlb=1|render a b\n");
  EXPECT_EQ(run_binary("env GLIBC_TUNABLES=glibc.rtld.x=1 " + dir + "/panomap", "info").out,
            "glibc.rtld.x=1:glibc.malloc.hugetlb=1|info\n");
  EXPECT_EQ(run_binary("env GLIBC_TUNABLES=glibc.malloc.hugetlb=0 " + dir + "/panomap", "x").out,
            "glibc.malloc.hugetlb=0|x\n");
  fs::remove(dir + "/panomap-core");
  const CliRun gone = run_binary(launcher, "--version");
  EXPECT_EQ(gone.code, 1);
  ASSERT_EQ(gone.err.size(), 1u);
  EXPECT_NE(gone.err[0].find("panomap-core"), std::string::npos) << gone.err[0];
}

// OpenImageIO is opened only for the files that need it (core/oiio.h): the program does not
// link it, a PNG painting runs without the module, and a TIFF without it is one line, exit 1.
TEST(Cli, OpenImageIoIsLoadedOnlyForTheFilesThatNeedIt) {
  const std::string core = (fs::path(PANOMAP_BINARY).parent_path() / "panomap-core").string();
  const CliRun linked = run_binary("env LD_TRACE_LOADED_OBJECTS=1 " + core, "");
  ASSERT_EQ(linked.code, 0);
  EXPECT_NE(linked.out.find("libgdal"), std::string::npos) << linked.out;
  EXPECT_EQ(linked.out.find("libOpenImageIO"), std::string::npos) << linked.out;
  const std::string dir = fresh_dir("oiio_module");
  const std::string without = "env PANOMAP_OIIO_MODULE=" + dir + "/none.so " + PANOMAP_BINARY;
  EXPECT_EQ(run_binary(without, "render " + kZion + kSmall + " -o " + dir + "/a.png").code, 0);
  EXPECT_TRUE(fs::exists(dir + "/a.png"));
  // Not --quiet: the one line comes before any stage's, as the module is opened first.
  const CliRun tif =
      run_binary(without, "render " + kZion + " --size 160x110 -o " + dir + "/a.tif");
  EXPECT_EQ(tif.code, 1);
  ASSERT_EQ(tif.err.size(), 1u);
  EXPECT_NE(tif.err[0].find(dir + "/none.so"), std::string::npos) << tif.err[0];
  EXPECT_FALSE(fs::exists(dir + "/a.tif"));
  EXPECT_EQ(run("render " + kZion + kSmall + " -o " + dir + "/b.tif").code, 0);
  EXPECT_EQ(read_rgba(dir + "/b.tif").width(), read_rgba(dir + "/a.png").width());
}

}  // namespace panomap
