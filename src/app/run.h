// What every command's run shares (issue 43): the thread limit, the rule that no output
// overwrites an input or another output, the memory guard, the tile ladder and the report's
// tail. `render`, `plan`, a plan's tile, `animate` and `serve` each hold one Run.
#pragma once
#include <tbb/global_control.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/progress.h"
#include "io/report.h"

namespace panomap {

// A file a run reads or writes, with how the user named it ("the input DEM", "-o").
struct NamedPath {
  std::string what, path;
};

// Pictures with more pixels than this are painted in tiles when no --tile-size is given: a
// fixed threshold, never the machine's free memory, so the same command paints the same
// picture everywhere (issue 43). 64 Mpx is a 68 x 46 cm print at 300 dpi.
constexpr double kAutoTilePixels = 64e6;
// The tile size chosen for such a picture.
constexpr int kAutoTileSize = 4096;

// Estimated peak memory of a render, bytes: the picture (or a tile's window), the DEM grid.
double estimate_memory(int64_t dem_cells, int width, int height, bool exact16 = false);

class Run {
 public:
  // `threads` 0 = all cores; `max_memory_gb` 0 = what the machine has.
  Run(int threads, bool quiet, double max_memory_gb);
  Progress& progress() { return progress_; }

  // No input is ever overwritten, and no two outputs are one file: each output is checked, by
  // resolved path (symlinks followed), against every input and every other output.
  static void check_clashes(const std::vector<NamedPath>& inputs,
                            const std::vector<NamedPath>& outputs);

  // The tile size a picture is painted with: `tile_size` when given, kAutoTileSize above
  // kAutoTilePixels, else 0 (untiled). `untileable` is why the output cannot be tiled (or
  // empty): an InputError with --tile-size, untiled otherwise.
  static int tile_size(int width, int height, int tile_size, const std::string& untileable);

  // The memory guard: an InputError before anything big is allocated when `bytes` exceed the
  // limit, naming --max-memory when it was given, and what to lower.
  void guard_memory(double bytes, const std::string& lower) const;

  // The report's closing entries (timings, peak memory, threads, seed), written to
  // `stats_path` unless it is empty; the JSON text.
  std::string finish(Json j, uint64_t seed, const std::string& stats_path) const;

 private:
  std::unique_ptr<tbb::global_control> limit_;
  int threads_ = 0;
  bool quiet_ = false;
  double max_memory_gb_ = 0;
  Progress progress_;
};

}  // namespace panomap
