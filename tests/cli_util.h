// Helpers for the tests that run the panomap binary.
#pragma once
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "gdal_fixtures.h"
#include "synthetic.h"

namespace panomap::test {
namespace fs = std::filesystem;

struct CliRun {
  int code = -1;
  std::vector<std::string> err;
  std::string out;
};

inline std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// Runs `binary args`, its output and error captured.
inline CliRun run_binary(const std::string& binary, const std::string& args) {
  const std::string dir = temp_dir();
  const std::string o = dir + "/stdout.txt", e = dir + "/stderr.txt";
  const std::string cmd = binary + " " + args + " >" + o + " 2>" + e + " </dev/null";
  int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(o);
  std::istringstream es(slurp(e));
  for (std::string line; std::getline(es, line);) r.err.push_back(line);
  return r;
}

inline CliRun run(const std::string& args) {
  return run_binary(PANOMAP_BINARY, args);
}

inline std::string fresh_dir(const std::string& name) {
  fs::path d = fs::path(temp_dir()) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

inline std::string write_text_file(const std::string& name, const std::string& text) {
  std::string p = temp_dir() + "/" + name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

inline std::string truncated_copy(const std::string& src, const std::string& name, double keep) {
  std::string data = slurp(src);
  return write_text_file(name, data.substr(0, size_t(double(data.size()) * keep)));
}

inline std::string corrupt_copy(const std::string& src, const std::string& name) {
  std::string data = slurp(src);
  for (size_t i = 600; i < data.size(); i += 7) data[i] = char(i * 31);
  return write_text_file(name, data);
}

inline std::string huge_header() {
  gdal_init();
  std::string p = temp_dir() + "/huge.tif";
  char** opts = nullptr;
  opts = CSLSetNameValue(opts, "SPARSE_OK", "TRUE");
  opts = CSLSetNameValue(opts, "TILED", "YES");
  opts = CSLSetNameValue(opts, "BIGTIFF", "YES");
  GDALDataset* ds = GetGDALDriverManager()->GetDriverByName("GTiff")->Create(
      p.c_str(), 150000, 150000, 1, GDT_Int16, opts);
  CSLDestroy(opts);
  double gt[6] = {500000, 30, 0, 5200000, 0, -30};
  ds->SetGeoTransform(gt);
  OGRSpatialReference srs;
  srs.importFromEPSG(32610);
  ds->SetSpatialRef(&srs);
  GDALClose(ds);
  return p;
}

inline const std::string kZion = repo_data("zion_srtm.tif");
inline const std::string kSmall = " --size 160x110 --quiet";

// How two pictures differ: the pixels where any channel differs, and the largest and mean
// absolute difference over the RGBA channels (DN). Pictures of two sizes differ everywhere.
struct PixelDifference {
  int64_t pixels = 0;
  int max = 0;
  double mean = 0;
  bool same() const { return pixels == 0; }
};
inline PixelDifference pixel_difference(const Image<Rgba8>& a, const Image<Rgba8>& b) {
  PixelDifference d;
  if (a.width() != b.width() || a.height() != b.height()) {
    d.pixels = std::max<int64_t>(1, int64_t(a.size()) + int64_t(b.size()));
    d.max = 255;
    d.mean = 255;
    return d;
  }
  double sum = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const int e[4] = {std::abs(a[i].r - b[i].r), std::abs(a[i].g - b[i].g),
                      std::abs(a[i].b - b[i].b), std::abs(a[i].a - b[i].a)};
    const int m = std::max(std::max(e[0], e[1]), std::max(e[2], e[3]));
    d.pixels += m > 0;
    d.max = std::max(d.max, m);
    sum += e[0] + e[1] + e[2] + e[3];
  }
  d.mean = a.size() ? sum / (4.0 * double(a.size())) : 0;
  return d;
}

struct BadCase {
  std::string name;
  std::string args;     // after "render", before -o
  std::string mention;  // the file, key or value the message must name
};

}  // namespace panomap::test
