#include "app/run.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <tbb/info.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/check.h"
#include "io/image_io.h"

namespace panomap {
namespace {

double available_memory_bytes() {
  std::ifstream f("/proc/meminfo");
  std::string k, unit;
  double v = 0;
  while (f >> k >> v >> unit)
    if (k == "MemAvailable:") return v * 1024.0;
  return 8e9;
}

// A file's identity: its resolved path (symlinks followed); GDAL's virtual paths as given.
std::string resolved(const std::string& path) {
  if (path.rfind("/vsi", 0) == 0) return path;
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::weakly_canonical(path, ec);
  return ec ? path : p.string();
}

}  // namespace

double estimate_memory(int64_t dem_cells, int width, int height, bool exact16) {
  const double px = double(width) * double(height);
  // G-buffer 38 B, transient hit coords 8, classes/tone/depth01 6, 6 layers of 4, fall lines
  // ~6, stroke occupancy 4 + scratch 1, final 4 and encoder copy 3.
  // The 16-bit TIFF adds the unquantised base (16) and the 16-bit painting (6).
  const double per_px = 38 + 8 + 6 + 24 + 6 + 5 + 7 + (exact16 ? 22 : 0);
  // Terrain and surface: heights, states, classes, positions, normals, gradients, elevation,
  // Embree's copy and BVH (about 60 B per grid cell).
  const double per_cell = 4 + 1 + 1 + 36 + 4 + 12 + 60;
  return px * per_px + double(dem_cells) * per_cell + 150e6;
}

Run::Run(int threads, bool quiet, double max_memory_gb)
    : threads_(threads), quiet_(quiet), max_memory_gb_(max_memory_gb), progress_(quiet) {
  if (threads > 0)
    limit_ = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                   size_t(threads));
}

void Run::check_clashes(const std::vector<NamedPath>& inputs,
                        const std::vector<NamedPath>& outputs) {
  for (size_t k = 0; k < outputs.size(); ++k) {
    const auto& [flag, out] = outputs[k];
    if (out.empty()) continue;
    for (const auto& [what, in] : inputs)
      if (!in.empty() && resolved(out) == resolved(in))
        throw InputError(
            fmt::format("{} {}: that is {}, which is never overwritten; choose another output name",
                        flag, out, what));
    for (size_t j = 0; j < k; ++j)
      if (resolved(out) == resolved(outputs[j].path))
        throw InputError(fmt::format("{} {} and {} {} name the same file; give each its own",
                                     outputs[j].what, outputs[j].path, flag, out));
  }
}

int Run::tile_size(int width, int height, int tile_size, const std::string& untileable) {
  if (tile_size > 0) {
    if (!untileable.empty())
      throw InputError(fmt::format("--tile-size {}: {}", tile_size, untileable));
    return tile_size;
  }
  if (double(width) * double(height) <= kAutoTilePixels || !untileable.empty()) return 0;
  return kAutoTileSize;
}

void Run::guard_memory(double bytes, const std::string& lower) const {
  const double limit = max_memory_gb_ > 0 ? max_memory_gb_ * 1e9 : available_memory_bytes();
  if (bytes <= limit) return;
  if (max_memory_gb_ > 0)
    throw InputError(fmt::format(
        "--max-memory {:g}: the render would need about {:.2g} GB; raise --max-memory, or lower "
        "{}",
        max_memory_gb_, bytes / 1e9, lower));
  throw InputError(
      fmt::format("the render would need about {:.1f} GB, more than the {:.1f} GB available; "
                  "lower {}",
                  bytes / 1e9, limit / 1e9, lower));
}

std::string Run::finish(Json j, uint64_t seed, const std::string& stats_path) const {
  j["timings_s"] = timing_report(progress_.stages(), progress_.total());
  j["peak_rss_mb"] = peak_rss_mb();
  j["threads"] = int64_t(threads_ > 0 ? threads_ : tbb::info::default_concurrency());
  j["seed"] = int64_t(seed);
  const std::string text = j.dump(2);
  if (!stats_path.empty()) write_text(stats_path, text + "\n");
  if (!quiet_ && !isatty(2))
    spdlog::info("total          {:7.2f} s, peak {:.0f} MB", progress_.total(), peak_rss_mb());
  return text;
}

}  // namespace panomap
