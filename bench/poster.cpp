// bench/poster (issue "Poster size in seconds"): the Rainier DEM resampled to 1889 x 1880,
// painted at 5284 x 3587 in the Berann style with 16 AO samples and the automatic light.
// Target: <= 20 s wall (median of 3) and <= 2 GB peak resident memory on 2 cores.
#include <benchmark/benchmark.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include "app/pipeline.h"
#include "bench_util.h"

namespace {

void BM_Poster(benchmark::State& state) {
  spdlog::set_level(spdlog::level::warn);
  panomap::RenderRequest rq;
  rq.dem = panomap::bench::rainier_resampled(1889, 1880);
  rq.config.width = 5284;
  rq.config.height = 3587;
  rq.output = (std::filesystem::temp_directory_path() / "panomap_poster.png").string();
  rq.quiet = true;
  for (auto _ : state) panomap::render_painting(rq);
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  state.counters["peak_rss_mb"] = double(u.ru_maxrss) / 1024.0;
}
BENCHMARK(BM_Poster)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3)->ReportAggregatesOnly(true)->UseRealTime();

void BM_Preview(benchmark::State& state) {
  spdlog::set_level(spdlog::level::warn);
  panomap::RenderRequest rq;
  rq.dem = panomap::bench::rainier_resampled(1889, 1880);
  rq.config.width = 1280;
  rq.config.height = 720;
  rq.dem_options.dem_max = 1000;  // as --preview does
  rq.output = (std::filesystem::temp_directory_path() / "panomap_preview.png").string();
  rq.quiet = true;
  for (auto _ : state) panomap::render_painting(rq);
}
BENCHMARK(BM_Preview)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3)->ReportAggregatesOnly(true)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
