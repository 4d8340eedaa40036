// Identical output, guarded by SHA-256: the painting, every --layers file and the --stats
// report (without timings, memory and thread count) of three real renders at 1600 x 1000 and
// of the synthetic golden terrain. A change that alters the picture updates
// tests/golden/hashes.txt and the paintings tests/golden/<case>.png in the same commit, after
// looking at the picture:
//   PANOMAP_UPDATE_HASHES=1 build/release/panomap_tests --gtest_filter='GoldenHashes.*'
// Images are hashed by their decoded pixels, never their file bytes: a new zlib or libpng
// changes the bytes of the same pixels (issue 43), and TIFF and EXR carry the time they were
// written. When a painting changes, the test writes <case>_diff.png beside it (the changed
// pixels, amplified) and prints how many changed, by how much at most and on average.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "cli_util.h"
#include "io/image_io.h"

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
    // The sources' paths are the checkout's: only their names are the painting's.
    if (j.contains("landcover"))
      for (auto& src : j["landcover"]["sources"])
        src["path"] = fs::path(src["path"].get<std::string>()).filename().string();
    return j.dump();
  }
  if (ext == ".tif" || ext == ".exr" || ext == ".png") {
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

std::string golden_painting(const std::string& name) {
  return std::string(PANOMAP_SOURCE_DIR) + "/tests/golden/" + name + ".png";
}

// Where a painting differs from its golden one: a picture of the changed pixels (their
// difference times 8, over a faint copy of the golden painting) and a line saying how much.
std::string explain_difference(const std::string& name, const std::string& painting,
                               const std::string& dir) {
  if (!fs::exists(golden_painting(name))) return "no golden painting to compare with";
  const Image<Rgba8> got = read_rgba(painting), want = read_rgba(golden_painting(name));
  const PixelDifference d = pixel_difference(got, want);
  if (got.width() != want.width() || got.height() != want.height()) return "its size changed";
  Image<Rgba8> diff(got.width(), got.height());
  for (size_t i = 0; i < got.size(); ++i) {
    const int e = std::max({std::abs(got[i].r - want[i].r), std::abs(got[i].g - want[i].g),
                            std::abs(got[i].b - want[i].b), std::abs(got[i].a - want[i].a)});
    const uint8_t faint = uint8_t((want[i].r + want[i].g + want[i].b) / 12);
    diff[i] =
        e ? Rgba8{uint8_t(std::min(255, 64 + 8 * e)), 0, 0, 255} : Rgba8{faint, faint, faint, 255};
  }
  const std::string out = dir + "/" + name + "_diff.png";
  write_rgba(out, diff, false);
  return fmt::format("{} pixels of {} differ, by up to {} DN, {:.4f} DN on average; see {}",
                     d.pixels, got.size(), d.max, d.mean, out);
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

void check_or_update(const std::string& name, const std::map<std::string, std::string>& got) {
  std::map<std::string, std::string> want = read_hashes();
  const std::string painting = temp_dir() + "/hashes_" + name + "/out.png";
  if (std::getenv("PANOMAP_UPDATE_HASHES")) {
    for (const auto& [k, v] : got) want[k] = v;
    std::ofstream f(hashes_file());
    for (const auto& [k, v] : want) f << k << " " << v << "\n";
    fs::copy_file(painting, golden_painting(name), fs::copy_options::overwrite_existing);
    return;
  }
  for (const auto& [k, v] : got) {
    auto it = want.find(k);
    ASSERT_NE(it, want.end()) << k << " has no hash in tests/golden/hashes.txt";
    EXPECT_EQ(v, it->second) << k << " changed"
                             << (k == name + "/out.png"
                                     ? ": " + explain_difference(name, painting,
                                                                 temp_dir() + "/hashes_" + name)
                                     : std::string());
  }
  for (const auto& [k, v] : want) {
    if (k.rfind(name + "/", 0) != 0) continue;
    EXPECT_TRUE(got.count(k)) << k << " is no longer written";
  }
}

}  // namespace

TEST(GoldenHashes, RealRendersAt1600x1000) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    check_or_update(c.name, render_and_hash(c.name, c.args + " --size 1600x1000"));
  }
}

TEST(GoldenHashes, SyntheticTerrain) {
  check_or_update(
      "synthetic",
      render_and_hash("synthetic", "render " + write_tiff("hash_dem.tif", golden_terrain()) +
                                       " --size 320x220 --seed 3"));
}

// The hash check itself can fail: one changed byte changes the hash, and one changed pixel
// is found, drawn and measured.
TEST(GoldenHashes, OneByteChangesTheHash) {
  EXPECT_NE(sha256("panomap"), sha256("panomaq"));
  EXPECT_EQ(sha256("panomap").size(), 64u);
  const std::string dir = fresh_dir("hash_diff");
  Image<Rgba8> a = read_rgba(golden_painting("synthetic")), b = a;
  b[100].g = uint8_t(b[100].g ^ 8);
  write_rgba(dir + "/b.png", b, false);
  const std::string why = explain_difference("synthetic", dir + "/b.png", dir);
  EXPECT_NE(why.find("1 pixels of"), std::string::npos) << why;
  EXPECT_NE(why.find("up to 8 DN"), std::string::npos) << why;
  EXPECT_TRUE(fs::exists(dir + "/synthetic_diff.png"));
}

// The same pixels in other file bytes have the same content (issue 43: the goldens survive a
// new zlib or libpng).
TEST(GoldenHashes, PixelsNotFileBytesAreHashed) {
  const std::string dir = fresh_dir("hash_bytes");
  const Image<Rgba8> a = read_rgba(golden_painting("synthetic"));
  for (const char* level : {"1", "9"}) {  // the same pixels, deflated two ways
    auto out = OIIO::ImageOutput::create("png");
    OIIO::ImageSpec spec(a.width(), a.height(), 4, OIIO::TypeDesc::UINT8);
    spec.attribute("png:compressionLevel", std::stoi(level));
    ASSERT_TRUE(out->open(dir + "/" + level + ".png", spec));
    out->write_image(OIIO::TypeDesc::UINT8, a.data());
    out->close();
  }
  fs::rename(dir + "/1.png", dir + "/a.png");
  fs::rename(dir + "/9.png", dir + "/b.png");
  ASSERT_NE(slurp(dir + "/a.png"), slurp(dir + "/b.png")) << "written at another level";
  EXPECT_EQ(content(dir + "/a.png"), content(dir + "/b.png"));
}

}  // namespace panomap
