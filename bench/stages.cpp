// Per-stage benchmarks on the Rainier DEM (1201 x 1201) at 5284 x 3587:
// BVH + G-buffer (target <= 5 s), the surface, base shading (<= 0.5 s), fall lines (<= 3 s), the
// trees' walk and painting, names for 500 features (<= 0.3 s), and kernels.
#include <benchmark/benchmark.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <memory>

#include "app/config.h"
#include "app/paint.h"
#include "bench_util.h"
#include "compose/composite.h"
#include "core/hash.h"
#include "labels/labels.h"
#include "render/render.h"
#include "render/scene.h"
#include "shade/base_color.h"
#include "shade/tone.h"
#include "shade/tone_blend.h"
#include "strokes/fall_lines.h"
#include "strokes/painters.h"
#include "strokes/trees.h"
#include "view/light.h"

namespace {
using namespace panomap;

struct Poster {
  Terrain terrain;
  Surface surface;
  Camera camera;
  Light light;
  GBuffer g;
  std::unique_ptr<TerrainScene> scene;
  Config config = default_config();
  Poster() {
    spdlog::set_level(spdlog::level::warn);
    terrain = load_dem(bench::rainier(), DemOptions{});
    classify(terrain, config.classify);
    surface = build_surface(terrain, config.surface);
    camera = make_camera(surface, 5284, 3587, config.camera);
    scene = std::make_unique<TerrainScene>(surface);
    light = choose_light(*scene, surface, camera, config.light).light;
    g = render(*scene, surface, camera, light, config.render, config.seed);
  }
};
Poster& poster() {
  static Poster p;
  return p;
}

void BM_SceneAndGBuffer(benchmark::State& state) {
  Poster& p = poster();
  for (auto _ : state) {
    TerrainScene scene(p.surface);
    GBuffer g = render(scene, p.surface, p.camera, p.light, p.config.render, p.config.seed);
    benchmark::DoNotOptimize(g.luminance.data());
  }
}
BENCHMARK(BM_SceneAndGBuffer)->Unit(benchmark::kSecond)->Apply(panomap::bench::median_of_3);

// The curved, exaggerated surface of the poster's 1889 x 1880 grid (§4.1): the bend per vertex
// (Newton on the arc length, its angle), the gradients and the normals.
void BM_Surface(benchmark::State& state) {
  Config config = default_config();
  Terrain t = load_dem(bench::rainier_resampled(1889, 1880), DemOptions{});
  classify(t, config.classify);
  for (auto _ : state) {
    Surface s = build_surface(t, config.surface);
    benchmark::DoNotOptimize(s.normal.data());
  }
}
BENCHMARK(BM_Surface)->Unit(benchmark::kMillisecond)->Apply(panomap::bench::median_of_3);

void BM_BaseShading(benchmark::State& state) {
  Poster& p = poster();
  for (auto _ : state) {
    ToneResult t = tone(p.g, p.g.classes);
    Image<float> d = normalised_distance(p.g);
    Image<Rgba8> b = base_color(p.g, p.g.classes, t.tone, d, p.config.base);
    // The soft tone boundaries, at the poster's 6 px (issue "Brushwork that reads").
    soften_tone_edges(b, p.g, p.g.classes, t.tone, p.config.base.tone_blend_px);
    benchmark::DoNotOptimize(b.data());
  }
}
BENCHMARK(BM_BaseShading)->Unit(benchmark::kMillisecond)->Apply(panomap::bench::median_of_3);

// The CLI's parameters: the caps at the poster's width and the automatic field smoothing.
void BM_FallLines(benchmark::State& state) {
  Poster& p = poster();
  Config c = p.config;
  c.width = p.camera.width;
  const FallLineOptions o = fall_line_options(at_output_size(c));
  const int radius = one_cell_px(p.camera, std::sqrt(p.terrain.dx * p.terrain.dy));
  for (auto _ : state) {
    FallField f = fall_field(p.g.gradient, p.g, p.g.classes, radius);
    FallLines l = fall_lines(f, p.g.elevation, p.g, o);
    benchmark::DoNotOptimize(l.pixels.data());
  }
}
BENCHMARK(BM_FallLines)->Unit(benchmark::kMillisecond)->Apply(panomap::bench::median_of_3);

// The poster's fall lines, tones and depth once, for the tree stage's two halves.
struct Forest {
  FallLines lines;
  ToneResult tones;
  Image<float> depth01;
  Config c;
  Forest() {
    Poster& p = poster();
    c = p.config;
    c.width = p.camera.width;
    c = at_output_size(c);
    const int radius = one_cell_px(p.camera, std::sqrt(p.terrain.dx * p.terrain.dy));
    FallField f = fall_field(p.g.gradient, p.g, p.g.classes, radius);
    lines = fall_lines(f, p.g.elevation, p.g, fall_line_options(c));
    tones = tone(p.g, p.g.classes);
    depth01 = normalised_distance(p.g);
  }
};
Forest& forest() {
  static Forest f;
  return f;
}

// Algorithm 2's walk along the forest's fall lines: serial, as each path sees the trees
// placed before it.
void BM_TreeSeeds(benchmark::State& state) {
  Poster& p = poster();
  Forest& f = forest();
  for (auto _ : state) {
    auto seeds = tree_seeds(f.lines, p.g, p.g.classes, f.tones.tone, f.depth01, f.c.trees);
    benchmark::DoNotOptimize(seeds.data());
  }
}
BENCHMARK(BM_TreeSeeds)->Unit(benchmark::kMillisecond)->Apply(panomap::bench::median_of_3);

// The trees' records and their painting from the brushes' summed-area tables.
void BM_PaintTrees(benchmark::State& state) {
  Poster& p = poster();
  Forest& f = forest();
  const auto seeds = tree_seeds(f.lines, p.g, p.g.classes, f.tones.tone, f.depth01, f.c.trees);
  const Brushes brushes = load_style_brushes(f.c);
  const Vec2 toward_light = light_in_picture(p.light, p.camera);
  for (auto _ : state) {
    auto records = tree_records(seeds, f.depth01, brush_counts(brushes), f.c.stroke_colors,
                                f.c.trees, f.c.base.haze(), f.c.seed, toward_light);
    Image<Rgba8> layer = paint_trees(records, brushes, p.g.width, p.g.height);
    benchmark::DoNotOptimize(layer.data());
  }
}
BENCHMARK(BM_PaintTrees)->Unit(benchmark::kMillisecond)->Apply(panomap::bench::median_of_3);

// The labels stage for 500 features spread over the DEM: visibility rays, shaping, placement
// and the painted layer.
void BM_Labels500(benchmark::State& state) {
  Poster& p = poster();
  Config c = p.config;
  c.width = p.camera.width;
  c = at_output_size(c);
  std::vector<LabelFeature> f(500);
  for (size_t k = 0; k < f.size(); ++k) {
    f[k].name = "Summit " + std::to_string(k);
    f[k].kind = LabelKind(k % 7);
    f[k].ele_m = 1000 + double(k);
    f[k].gx = hash_float(1, k, 0) * float(p.surface.width - 1);
    f[k].gy = hash_float(1, k, 1) * float(p.surface.height - 1);
  }
  for (auto _ : state) {
    const auto anchors = label_anchors(f, p.surface, *p.scene, p.camera, c.labels.anchors);
    const LabelResult r = place_names(f, anchors, c.labels, p.camera.width, p.camera.height,
                                      px_per_pt(p.camera.width));
    Image<Rgba8> layer = paint_labels(r.records, p.camera.width, p.camera.height);
    benchmark::DoNotOptimize(layer.data());
  }
}
BENCHMARK(BM_Labels500)->Unit(benchmark::kMillisecond)->Apply(panomap::bench::median_of_3);

void BM_Composite(benchmark::State& state) {
  Image<Rgba8> a(5284, 3587, Rgba8{10, 20, 30, 255}), b(5284, 3587, Rgba8{200, 100, 0, 128});
  for (auto _ : state) {
    Image<Rgba8> c = composite({&a, &b, &b, &b});
    benchmark::DoNotOptimize(c.data());
  }
}
BENCHMARK(BM_Composite)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
