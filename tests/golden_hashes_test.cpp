// Byte-identical output, guarded by SHA-256: the PNG, every --layers file and the --stats
// report (without timings, memory and thread count) of three real renders at 1600 x 1000 and
// of the synthetic golden terrain. A change that alters the picture updates
// tests/golden/hashes.txt in the same commit, after looking at the picture:
//   PANOMAP_UPDATE_HASHES=1 build/release/panomap_tests --gtest_filter='GoldenHashes.*'
// TIFF and EXR files carry the time they were written, so their decoded pixels are hashed.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "cli_util.h"

namespace panomap {
namespace fs = std::filesystem;
using namespace test;
namespace {

std::string sha256(const std::string& bytes) {
  const std::string tmp = write_text_file("sha256_input.bin", bytes);
  FILE* p = popen(("sha256sum " + tmp).c_str(), "r");
  char buf[65] = {};
  const size_t n = p ? std::fread(buf, 1, 64, p) : 0;
  if (p) pclose(p);
  return std::string(buf, n);
}

// What a file says, independent of when it was written.
std::string content(const fs::path& file) {
  const std::string ext = file.extension().string();
  if (file.filename() == "stats.json") {
    nlohmann::json j = nlohmann::json::parse(slurp(file.string()));
    for (const char* volatile_key : {"timings_s", "peak_rss_mb", "threads"}) j.erase(volatile_key);
    return j.dump();
  }
  if (ext == ".tif" || ext == ".exr") {
    auto in = OIIO::ImageInput::open(file.string());
    if (!in) return "unreadable";
    const OIIO::ImageSpec& spec = in->spec();
    std::string pixels(spec.image_bytes(true), '\0');
    in->read_image(0, 0, 0, spec.nchannels, spec.format, pixels.data());
    std::string names;
    for (const auto& n : spec.channelnames) names += n + ",";
    return std::to_string(spec.width) + "x" + std::to_string(spec.height) + ":" + names +
           spec.format.c_str() + ":" + pixels;
  }
  return slurp(file.string());
}

struct Case {
  std::string name, args;
};

const std::vector<Case>& cases() {
  static const std::vector<Case> c = {
      {"rainier", "render " + repo_data("mt_rainier_srtm3.tif")},
      {"zion",
       "render " + repo_data("zion_srtm.tif") + " --landcover " + repo_data("zion_nlcd2011.tif")},
      {"st_helens", "render " + repo_data("mt_st_helens_10m.dem")},
  };
  return c;
}

std::string hashes_file() {
  return std::string(PANOMAP_SOURCE_DIR) + "/tests/golden/hashes.txt";
}

std::map<std::string, std::string> read_hashes() {
  std::map<std::string, std::string> m;
  std::ifstream f(hashes_file());
  for (std::string name, hash; f >> name >> hash;) m[name] = hash;
  return m;
}

// Renders one case into a fresh folder and hashes every file it wrote.
std::map<std::string, std::string> render_and_hash(const std::string& name,
                                                   const std::string& args) {
  const std::string dir = fresh_dir("hashes_" + name);
  const CliRun r = run(args + " --threads 2 --quiet --layers " + dir + " -o " + dir +
                       "/out.png --stats " + dir + "/stats.json");
  EXPECT_EQ(r.code, 0) << name << ": " << (r.err.empty() ? "" : r.err[0]);
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::map<std::string, std::string> m;
  for (const fs::path& f : files) m[name + "/" + f.filename().string()] = sha256(content(f));
  return m;
}

void check_or_update(const std::map<std::string, std::string>& got) {
  std::map<std::string, std::string> want = read_hashes();
  if (std::getenv("PANOMAP_UPDATE_HASHES")) {
    for (const auto& [k, v] : got) want[k] = v;
    std::ofstream f(hashes_file());
    for (const auto& [k, v] : want) f << k << " " << v << "\n";
    return;
  }
  for (const auto& [k, v] : got) {
    auto it = want.find(k);
    ASSERT_NE(it, want.end()) << k << " has no hash in tests/golden/hashes.txt";
    EXPECT_EQ(v, it->second) << k << " changed";
  }
  const std::string prefix = got.begin()->first.substr(0, got.begin()->first.find('/') + 1);
  for (const auto& [k, v] : want) {
    if (k.rfind(prefix, 0) != 0) continue;
    EXPECT_TRUE(got.count(k)) << k << " is no longer written";
  }
}

}  // namespace

TEST(GoldenHashes, RealRendersAt1600x1000) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    check_or_update(render_and_hash(c.name, c.args + " --size 1600x1000"));
  }
}

TEST(GoldenHashes, SyntheticTerrain) {
  check_or_update(render_and_hash(
      "synthetic",
      "render " + write_tiff("hash_dem.tif", golden_terrain()) + " --size 320x220 --seed 3"));
}

// The hash check itself can fail: one changed byte changes the hash.
TEST(GoldenHashes, OneByteChangesTheHash) {
  EXPECT_NE(sha256("panomap"), sha256("panomaq"));
  EXPECT_EQ(sha256("panomap").size(), 64u);
}

}  // namespace panomap
