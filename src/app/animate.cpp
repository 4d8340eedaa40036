#include "app/animate.h"

#include <fmt/format.h>
#include <spawn.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>

#include "app/paint.h"
#include "app/prepare.h"
#include "compose/composite.h"
#include "compose/flicker.h"
#include "io/image_io.h"
#include "io/report.h"
#include "render/render.h"
#include "shade/boundary_smoothing.h"
#include "strokes/coherent.h"
#include "view/path.h"

extern char** environ;

namespace panomap {
namespace {

namespace fs = std::filesystem;

// What every frame shares.
struct Shot {
  const TerrainScene& scene;
  const Surface& surface;
  double cell_m;
  PictureStats stats;  // of the middle frame
  Brushes brushes;
  bool coherent;
};

// A fly-through's frame is the product at its own size: trees at least kMinTreePx wide, so a
// moving forest stays trees instead of shimmering pixel noise (issue 19), unless the scene says.
constexpr double kMinTreePx = 4.5;
Config animation_config(Config c) {
  if (!c.trees.min_width_px) c.trees.min_width_px = kMinTreePx;
  return c;
}

// A [1 2 1]^2 / 16 filter over the base's terrain (sky left as it is): the base's hard
// class and tone edges fall on whole pixels, and from frame to frame they would step by a pixel
// where the terrain moves by a fraction; softened by half a pixel they move with it.
Image<Rgba8> soften(const Image<Rgba8>& in) {
  Image<Rgba8> out = in;
  const int W = in.width(), H = in.height();
  tbb::parallel_for(1, H - 1, [&](int y) {
    for (int x = 1; x < W - 1; ++x) {
      if (in(x, y).a == 0) continue;
      float acc[4] = {0, 0, 0, 0}, wsum = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Rgba8 p = in(x + dx, y + dy);
          if (p.a == 0) continue;
          const float w = float((2 - std::abs(dx)) * (2 - std::abs(dy)));
          acc[0] += w * p.r;
          acc[1] += w * p.g;
          acc[2] += w * p.b;
          acc[3] += w * p.a;
          wsum += w;
        }
      out(x, y) = Rgba8{uint8_t(acc[0] / wsum + 0.5f), uint8_t(acc[1] / wsum + 0.5f),
                        uint8_t(acc[2] / wsum + 0.5f), in(x, y).a};
    }
  });
  return out;
}

// A frame's G-buffer (the AO from the cache), smoothed classes and fall-line field.
struct FrameBuffers {
  GBuffer g;
  Image<Class> classes;
  FallField field;
};
FrameBuffers frame_buffers(const Shot& shot, const Camera& cam, const Light& light, const Config& c,
                           AmbientCache& ao) {
  RenderOptions ro = c.render;
  ro.normal_channel = false;
  FrameBuffers b;
  b.g =
      render(shot.scene, shot.surface, cam, {0, 0, cam.width, cam.height}, light, ro, c.seed, &ao);
  const int auto_radius = one_cell_px(cam, shot.cell_m);
  b.classes = smooth_class_boundaries(b.g, or_auto(c.smoothing_radius_px, auto_radius));
  b.field = fall_field(std::move(b.g.gradient), b.g, b.classes,
                       or_auto(c.field_smoothing_px, auto_radius));
  return b;
}

// One frame: the still's stages on this frame's G-buffer with the shot's statistics, and the
// strokes from surface seeds (coherent) or from this frame's own fall lines (image space).
FrameView paint_frame(const Shot& shot, const Camera& cam, const Light& light, const Config& c,
                      AmbientCache& ao, SeedWinners& winners) {
  FrameBuffers b = frame_buffers(shot, cam, light, c, ao);
  GBuffer& g = b.g;
  const Image<Class>& classes = b.classes;
  const FallField& field = b.field;
  const ToneResult tones = tone(g, classes, shot.stats.tone_cuts);
  const Image<float> depth01 = normalised_distance(g, shot.stats.depth);
  PaintLayers paint;
  paint.base = base_layer(g, classes, tones.tone, depth01, c.base, false).base;
  paint.base = soften(paint.base);
  // The horizon moves with the camera: this frame's own.
  paint.sky = sky_layer(g, cam, c.base.sky, horizon_row(skyline(g)), false, {}, nullptr);
  Strokes st;
  if (shot.coherent) {
    const std::vector<SeenSeed> seeds = seen_seeds(shot.surface, cam, g, kSeedsPerPixel, c.seed);
    st =
        seeded_layers(g, field, classes, tones, depth01, shot.stats.elevation, shot.stats.tone_cuts,
                      light, shot.surface, cam, seeds, paint.sky, shot.brushes, c, winners);
  } else {
    std::vector<Stroke> water = water_strokes(g, classes, paint.sky, c.water, c.seed).strokes;
    Progress quiet(true);
    st = stroke_layers(g, field, classes, tones, depth01, shot.stats.elevation, std::move(water),
                       light_in_picture(light, cam), c, quiet);
  }
  paint.trees = std::move(st.trees);
  paint.rock = std::move(st.rock.layer);
  paint.snow = std::move(st.snow.layer);
  paint.water = std::move(st.water.layer);
  FrameView f{std::move(paint.sky), std::move(g.distance), cam};
  std::vector<const Image<Rgba8>*> over;
  for (Image<Rgba8>* l : paint.in_order())
    if (l != &paint.sky) over.push_back(l);
  composite_over(f.picture, over);
  return f;
}

// The middle frame's statistics: what every frame's tones, distances and fall lines share.
PictureStats middle_stats(const Shot& shot, const Camera& cam, const Light& light, const Config& c,
                          AmbientCache& ao) {
  const FrameBuffers b = frame_buffers(shot, cam, light, c, ao);
  return picture_stats(b.g, b.classes, b.field);
}

std::string find_ffmpeg() {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  size_t start = 0;
  while (start <= dirs.size()) {
    const size_t end = std::min(dirs.find(':', start), dirs.size());
    const fs::path p = fs::path(dirs.substr(start, end - start)) / "ffmpeg";
    std::error_code ec;
    if (fs::is_regular_file(p, ec) && access(p.c_str(), X_OK) == 0) return p.string();
    start = end + 1;
  }
  return {};
}

// The frames as an H.264 MP4 through ffmpeg, written to a temporary name and renamed.
void encode_video(const std::string& ffmpeg, const std::string& dir, double fps, size_t frames,
                  const std::string& out) {
  write_atomically(out, [&](const std::string& tmp) {
    std::vector<std::string> args{ffmpeg,
                                  "-nostdin",
                                  "-y",
                                  "-loglevel",
                                  "error",
                                  "-framerate",
                                  fmt::format("{:g}", fps),
                                  "-i",
                                  (fs::path(dir) / "frame_%04d.png").string(),
                                  "-frames:v",
                                  std::to_string(frames),
                                  "-c:v",
                                  "libx264",
                                  "-pix_fmt",
                                  "yuv420p",
                                  "-crf",
                                  "18",
                                  "-vf",
                                  "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                  "-f",
                                  "mp4",
                                  tmp};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawn(&pid, ffmpeg.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
      throw std::runtime_error("--video: could not start " + ffmpeg);
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
      throw std::runtime_error(fmt::format("--video {}: ffmpeg failed (status {})", out, status));
  });
}

std::string frame_file(const std::string& dir, size_t k) {
  return (fs::path(dir) / fmt::format("frame_{:04d}.png", k)).string();
}

void check_request(const AnimateRequest& a, const std::string& ffmpeg) {
  const RenderRequest& rq = a.render;
  std::error_code ec;
  if (a.frames_dir.empty()) throw InputError("animate: give -o DIR for the frames");
  if (fs::exists(a.frames_dir, ec) && !fs::is_directory(a.frames_dir, ec))
    throw InputError("-o " + a.frames_dir + ": is a file; animate writes frames into a folder");
  if (!fs::exists(a.frames_dir, ec) && !fs::create_directories(a.frames_dir, ec))
    throw InputError("-o " + a.frames_dir + ": cannot create the folder (" + ec.message() + ")");
  if (!a.video.empty()) {
    if (fs::path(a.video).extension() != ".mp4")
      throw InputError("--video " + a.video + ": expected a .mp4 file name");
    check_output_path(a.video);
    if (ffmpeg.empty())
      throw InputError("--video " + a.video +
                       ": ffmpeg is not on PATH; scripts/install-deps installs it");
  }
  if (!rq.stats_path.empty()) check_output_path(rq.stats_path);
  // No input is ever overwritten.
  std::vector<std::string> inputs = rq.dem;
  if (!rq.landcover.empty()) inputs.push_back(rq.landcover);
  inputs.push_back(a.path);
  for (const auto& [flag, out] :
       {std::pair<std::string, std::string>{"--video", a.video}, {"--stats", rq.stats_path}})
    for (const std::string& in : inputs)
      if (!out.empty() && fs::exists(out, ec) && fs::equivalent(out, in, ec))
        throw InputError(
            fmt::format("{} {}: that is the input {}, which is never overwritten; "
                        "choose another output name",
                        flag, out, in));
}

}  // namespace

Report animate(const AnimateRequest& a) {
  const RenderRequest& rq = a.render;
  std::unique_ptr<tbb::global_control> limit;
  if (rq.threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                  size_t(rq.threads));
  const CameraPath path = read_camera_path(a.path);  // before anything expensive
  const std::string ffmpeg = find_ffmpeg();
  check_request(a, ffmpeg);
  Progress progress(rq.quiet);
  const Config c = at_output_size(animation_config(rq.config));
  Prepared s = prepare(rq, progress);
  const std::vector<double> times = frame_times(path);
  // The automatic light is the middle frame's, chosen once.
  const PathView mid0 = view_at(path, times[times.size() / 2], s.camera, s.light.light);
  const Light auto_light = choose_light(*s.scene, s.surface, mid0.camera, c.light).light;
  const PathView mid = view_at(path, times[times.size() / 2], s.camera, auto_light);
  Shot shot{
      *s.scene,      s.surface, std::sqrt(s.terrain.dx * s.terrain.dy), {}, load_style_brushes(c),
      !a.image_space};
  AmbientCache ao;
  SeedWinners winners;
  shot.stats = middle_stats(shot, mid.camera, mid.light, c, ao);
  progress.stage("middle_frame");
  Json frames = Json::array();
  double flicker_sum = 0;
  std::optional<FrameView> prev;
  for (size_t k = 0; k < times.size(); ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const PathView v = view_at(path, times[k], s.camera, auto_light);
    FrameView f = paint_frame(shot, v.camera, v.light, c, ao, winners);
    write_rgba(frame_file(a.frames_dir, k), f.picture, false);
    Json fj = {{"index", int64_t(k)}, {"time_s", times[k]}};
    if (prev) {
      const Flicker fl = flicker(*prev, f);
      fj["flicker"] = fl.mean;
      fj["flicker_pixels"] = fl.pixels;
      fj["difference"] = mean_difference(prev->picture, f.picture);
      flicker_sum += fl.mean;
    } else {
      fj["flicker"] = nullptr;
    }
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    fj["seconds"] = sec;
    if (!rq.quiet) spdlog::info("frame {:4d}/{}  {:.2f} s", k + 1, times.size(), sec);
    frames.push_back(std::move(fj));
    prev = std::move(f);
  }
  progress.stage("frames");
  if (!a.video.empty()) {
    encode_video(ffmpeg, a.frames_dir, path.fps, times.size(), a.video);
    progress.stage("video");
  }
  double per_frame = 0;  // the frames and the video, not the terrain and scene built once
  for (const auto& [name, sec] : progress.stages())
    if (name == "frames" || name == "video") per_frame += sec / double(times.size());
  Json j = view_report(s.terrain, mid.camera, auto_light, s.light.shade_fraction);
  j["image"] = {{"width", c.width}, {"height", c.height}};
  j["mode"] = a.image_space ? "image-space" : "coherent";
  j["fps"] = path.fps;
  j["frame_count"] = int64_t(times.size());
  j["frames"] = std::move(frames);
  j["flicker_mean"] = times.size() > 1 ? Json(flicker_sum / double(times.size() - 1)) : Json();
  j["seconds_per_frame"] = per_frame;
  j["timings_s"] = timing_report(progress.stages(), progress.total());
  j["peak_rss_mb"] = peak_rss_mb();
  j["threads"] = int64_t(rq.threads > 0 ? rq.threads : tbb::info::default_concurrency());
  j["seed"] = int64_t(c.seed);
  const std::string text = j.dump(2);
  if (!rq.stats_path.empty()) write_text(rq.stats_path, text + "\n");
  return {text, {}};
}

}  // namespace panomap
