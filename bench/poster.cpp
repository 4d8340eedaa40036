// bench/poster (issue "Poster size in seconds"): the Rainier DEM resampled to 1889 x 1880,
// painted at 5284 x 3587 in the Berann style with 16 AO samples and the automatic light.
// Target: <= 20 s wall (median of 3) and <= 2 GB peak resident memory on 2 cores.
#include <benchmark/benchmark.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include "app/pipeline.h"
#include "bench_util.h"

namespace {

// The Rainier DEM at the paper's Yellowstone size, painted at width x height.
panomap::RenderRequest request(int width, int height, int dem_max) {
  spdlog::set_level(spdlog::level::warn);
  panomap::RenderRequest rq;
  rq.config = panomap::default_config();
  rq.dem = {panomap::bench::rainier_resampled(1889, 1880)};
  rq.config.width = width;
  rq.config.height = height;
  rq.dem_options.dem_max = dem_max;
  rq.output = (std::filesystem::temp_directory_path() / "panomap_bench.png").string();
  rq.quiet = true;
  return rq;
}

void BM_Poster(benchmark::State& state) {
  const panomap::RenderRequest rq = request(5284, 3587, 0);
  for (auto _ : state) panomap::render_painting(rq);
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  state.counters["peak_rss_mb"] = double(u.ru_maxrss) / 1024.0;
}
BENCHMARK(BM_Poster)->Unit(benchmark::kSecond)->Apply(panomap::bench::median_of_3);

void BM_Preview(benchmark::State& state) {
  const panomap::RenderRequest rq = request(1280, 720, 1000);  // as --preview does
  for (auto _ : state) panomap::render_painting(rq);
}
BENCHMARK(BM_Preview)->Unit(benchmark::kSecond)->Apply(panomap::bench::median_of_3);

}  // namespace

BENCHMARK_MAIN();
