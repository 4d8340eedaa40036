// panomap serve's previews (issue 41) on the bundled Rainier DEM (1201 x 1201), as the page
// asks for them: the first preview after load (the load builds the default view's surface, BVH
// and AO, as serve does before it prints its address), a further one at
// the same heading (another light: the surface and the AO cache are kept), one after an orbit
// (a new heading: a new surface), and the coarse frame while dragging (480 x 270, base only,
// on the surface already built). Each encodes its PNG, as the server does. The process runs
// with the launcher's malloc setting (main, below).
#include <benchmark/benchmark.h>
#include <spdlog/spdlog.h>

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <memory>

#include "app/session.h"
#include "bench_util.h"
#include "io/image_io.h"

namespace {
using namespace panomap;

std::unique_ptr<ViewSession> session() {
  spdlog::set_level(spdlog::level::warn);
  ServeInputs in;
  in.request.dem = {bench::rainier()};
  Progress quiet(true);
  auto s = std::make_unique<ViewSession>(in, quiet);
  s->warm_up(quiet);  // as panomap serve loads: the default view's surface, BVH and AO
  return s;
}

ViewQuery query(std::vector<std::pair<std::string, std::string>> keys,
                WindowDepth depth = WindowDepth::full, int w = 960, int h = 540) {
  ViewQuery q;
  q.keys = std::move(keys);
  q.depth = depth;
  q.width = w;
  q.height = h;
  return q;
}

size_t paint(ViewSession& s, const ViewQuery& q) {
  Progress quiet(true);
  return encode_png(s.paint(q, quiet)).size();
}

void BM_FirstPreview(benchmark::State& state) {
  for (auto _ : state) {
    state.PauseTiming();
    auto s = session();
    state.ResumeTiming();
    benchmark::DoNotOptimize(paint(*s, query({})));
  }
}
BENCHMARK(BM_FirstPreview)->Apply(bench::median_of_3)->Unit(benchmark::kMillisecond);

void BM_FurtherPreview(benchmark::State& state) {
  auto s = session();
  paint(*s, query({}));
  int k = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        paint(*s, query({{"light.azimuth_deg", std::to_string(200 + 10 * (k++ % 8))}})));
}
BENCHMARK(BM_FurtherPreview)->Apply(bench::eight_in_a_row)->Unit(benchmark::kMillisecond);

// A further preview that moves the camera on the same surface (another tilt): framed and traced
// anew, where another light keeps the framing and the primary hits.
void BM_FurtherPreviewAnotherTilt(benchmark::State& state) {
  auto s = session();
  paint(*s, query({}));
  int k = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        paint(*s, query({{"camera.tilt_deg", std::to_string(26 + (k++ % 8))}})));
}
BENCHMARK(BM_FurtherPreviewAnotherTilt)
    ->Apply(bench::eight_in_a_row)
    ->Unit(benchmark::kMillisecond);

// The load itself: DEM, classes, names, the default view's surface, BVH and AO.
void BM_Load(benchmark::State& state) {
  for (auto _ : state) {
    auto s = session();
    benchmark::DoNotOptimize(s.get());
  }
}
BENCHMARK(BM_Load)->Apply(bench::median_of_3)->Unit(benchmark::kMillisecond);

void BM_PreviewAfterOrbit(benchmark::State& state) {
  auto s = session();
  paint(*s, query({}));
  int k = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        paint(*s, query({{"camera.heading_deg", std::to_string(200 + 15 * (++k))}})));
}
BENCHMARK(BM_PreviewAfterOrbit)->Apply(bench::median_of_3)->Unit(benchmark::kMillisecond);

void BM_CoarseFrame(benchmark::State& state) {
  auto s = session();
  paint(*s, query({}));
  int k = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        paint(*s, query({{"camera.heading_deg", std::to_string(260 + 2 * (++k))}},
                        WindowDepth::base, 480, 270)));
}
BENCHMARK(BM_CoarseFrame)->Apply(bench::eight_in_a_row)->Unit(benchmark::kMillisecond);

}  // namespace

// As `panomap serve` runs: started by the launcher, with glibc's malloc asking for huge pages
// (src/launcher/main.cpp).
int main(int argc, char** argv) {
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (!tunables || !std::strstr(tunables, "glibc.malloc.hugetlb")) {
    setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=1", 1);
    execv("/proc/self/exe", argv);  // glibc reads its tunables only at the start
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
