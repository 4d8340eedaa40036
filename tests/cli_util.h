// Helpers for the tests that run the panomap binary.
#pragma once
#include <sys/wait.h>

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

struct BadCase {
  std::string name;
  std::string args;     // after "render", before -o
  std::string mention;  // the file, key or value the message must name
};

}  // namespace panomap::test
