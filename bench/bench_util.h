// Shared set-up for the benchmarks: the Rainier DEM, optionally resampled, and the stages up
// to a G-buffer at poster size.
#pragma once
#include <gdal_priv.h>
#include <gdal_utils.h>

#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "terrain/gdal_util.h"

namespace panomap::bench {

// The bundled sample (data/), so the benchmarks run on a fresh clone.
inline std::string rainier() {
  return std::string(PANOMAP_SOURCE_DIR) + "/data/mt_rainier_srtm3.tif";
}

// The figures the README quotes: one whole run per repetition, the median of three, wall time.
inline void median_of_3(benchmark::internal::Benchmark* b) {
  b->Iterations(1)->Repetitions(3)->ReportAggregatesOnly(true)->UseRealTime();
}

// A run of eight in a row per repetition (each further preview, each frame while dragging):
// the mean of the eight, the median of three repetitions, wall time.
inline void eight_in_a_row(benchmark::internal::Benchmark* b) {
  b->Iterations(8)->Repetitions(3)->ReportAggregatesOnly(true)->UseRealTime();
}

// The Rainier tile resampled to w x h cells (the paper's 1889 x 1880 Yellowstone DEM size).
inline std::string rainier_resampled(int w, int h) {
  gdal_init();
  const std::string out = (std::filesystem::temp_directory_path() /
                           ("rainier_" + std::to_string(w) + "x" + std::to_string(h) + ".tif"))
                              .string();
  if (std::filesystem::exists(out)) return out;
  GDALDatasetH src = GDALOpen(rainier().c_str(), GA_ReadOnly);
  std::string ws = std::to_string(w), hs = std::to_string(h);
  // gdalwarp honours the SRTM nodata (a cubic gdal_translate would smear -32768 into voids).
  const char* argv[] = {"-ts", ws.c_str(), hs.c_str(), "-r", "cubic", "-of", "GTiff", nullptr};
  GDALWarpAppOptions* o = GDALWarpAppOptionsNew(const_cast<char**>(argv), nullptr);
  GDALDatasetH dst = GDALWarp(out.c_str(), nullptr, 1, &src, o, nullptr);
  GDALWarpAppOptionsFree(o);
  GDALClose(dst);
  GDALClose(src);
  return out;
}

}  // namespace panomap::bench
