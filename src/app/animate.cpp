#include "app/animate.h"

#include <fmt/format.h>
#include <spawn.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>

#include "app/paint.h"
#include "app/prepare.h"
#include "app/run.h"
#include "app/window.h"
#include "compose/composite.h"
#include "compose/flicker.h"
#include "io/image_io.h"
#include "io/report.h"
#include "strokes/coherent.h"
#include "view/path.h"

extern char** environ;

namespace panomap {
namespace {

namespace fs = std::filesystem;

// What every frame shares: the view built once, and the middle frame's statistics.
struct Shot {
  const TerrainScene& scene;
  const Surface& surface;
  double cell_m;
  const Brushes& brushes;
  PictureStats stats;  // of the middle frame
  bool coherent;
};

// A fly-through's frame is the product at its own size: trees at least kMinTreePx wide, so a
// moving forest stays trees instead of shimmering pixel noise (issue 19), unless the scene says.
constexpr double kMinTreePx = 4.5;
Config animation_config(Config c) {
  if (!c.trees.min_width_px) c.trees.min_width_px = kMinTreePx;
  return c;
}

ViewScene frame_view(const Shot& shot, const Camera& cam, const Light& light, AmbientCache& ao) {
  // A frame is never cropped to the terrain: what lies beyond it is the frame's own.
  return {&shot.scene, shot.surface, cam, light, false, shot.cell_m, shot.brushes, &ao};
}

// One frame: the window painting on this frame's camera, with the shot's statistics, its own
// horizon, a softened base, and the strokes from surface seeds (coherent) or from this
// frame's own fall lines (image space).
FrameView paint_frame(const Shot& shot, const Camera& cam, const Light& light,
                      const OutputConfig& c, AmbientCache& ao, SeedWinners& winners) {
  WindowRequest rq;
  rq.window = {0, 0, cam.width, cam.height};
  rq.placement = shot.coherent ? StrokePlacement::seeded : StrokePlacement::image_space;
  rq.winners = &winners;
  rq.soften_base = true;
  rq.own_horizon = true;  // the horizon moves with the camera
  rq.stats = &shot.stats;
  Progress quiet(true);
  PaintedWindow p = paint_window(frame_view(shot, cam, light, ao), rq, c, quiet);
  return {compose(p.paint, false), p.g.take_distance(), cam};
}

// The middle frame's statistics: what every frame's tones, distances and fall lines share.
PictureStats middle_stats(const Shot& shot, const Camera& cam, const Light& light,
                          const OutputConfig& c, AmbientCache& ao) {
  WindowRequest rq;
  rq.window = {0, 0, cam.width, cam.height};
  rq.depth = WindowDepth::statistics;
  Progress quiet(true);
  return paint_window(frame_view(shot, cam, light, ao), rq, c, quiet).stats;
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
      throw InternalError("--video: could not start " + ffmpeg);
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
      throw InternalError(fmt::format("--video {}: ffmpeg failed (status {})", out, status));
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
  // No input is ever overwritten, by the same rule as render's.
  std::vector<NamedPath> inputs{{"the --path file", a.path}};
  for (const std::string& l : rq.landcover) inputs.push_back({"the --landcover file", l});
  inputs.push_back({"the --tree-cover raster", rq.tree_cover});
  inputs.push_back({"the --imagery file", rq.imagery});
  for (const std::string& d : rq.dem) inputs.push_back({"the input DEM", d});
  Run::check_clashes(inputs, {{"--video", a.video}, {"--stats", rq.stats_path}});
}

// The frames along the path, each written as it is painted; the report's frame entries.
Json paint_frames(const AnimateRequest& a, const Shot& shot, const Prepared& s,
                  const CameraPath& path, const std::vector<double>& times, const Light& light,
                  const OutputConfig& c, AmbientCache& ao, double& flicker_sum) {
  SeedWinners winners;
  Json frames = Json::array();
  std::optional<FrameView> prev;
  for (size_t k = 0; k < times.size(); ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const PathView v = view_at(path, times[k], s.camera, light);
    FrameView f = paint_frame(shot, v.camera, v.light, c, ao, winners);
    write_rgba(frame_file(a.frames_dir, k), f.picture, false);
    Json fj = {{"index", int64_t(k)}, {"time_s", times[k]}};
    // Flicker is a figure for the report only: measured when --stats asks for one.
    const bool measure = !a.render.stats_path.empty();
    if (prev && measure) {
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
    if (!a.render.quiet) spdlog::info("frame {:4d}/{}  {:.2f} s", k + 1, times.size(), sec);
    frames.push_back(std::move(fj));
    if (measure) prev = std::move(f);
  }
  return frames;
}

}  // namespace

Report animate(const AnimateRequest& a) {
  const RenderRequest& rq = a.render;
  Run run(rq.threads, rq.quiet, rq.max_memory_gb);
  const CameraPath path = read_camera_path(a.path);  // before anything expensive
  const std::string ffmpeg = find_ffmpeg();
  check_request(a, ffmpeg);
  Progress& progress = run.progress();
  const OutputConfig c = at_output_size(animation_config(rq.config));
  run.guard_memory(estimate_memory(0, c.width, c.height), "--size or --dem-max");
  Prepared s = prepare(rq, progress);
  run.guard_memory(estimate_memory(int64_t(s.terrain.height.size()), c.width, c.height),
                   "--size or --dem-max");
  const std::vector<double> times = frame_times(path);
  // The automatic light is the middle frame's, chosen once.
  const PathView mid0 = view_at(path, times[times.size() / 2], s.camera, s.light.light);
  const Light auto_light = choose_light(*s.scene, s.surface, mid0.camera, c.light).light;
  const PathView mid = view_at(path, times[times.size() / 2], s.camera, auto_light);
  const Brushes brushes = load_style_brushes(c);
  Shot shot{*s.scene, s.surface, std::sqrt(s.terrain.dx * s.terrain.dy),
            brushes,  {},        !a.image_space};
  AmbientCache ao;
  shot.stats = middle_stats(shot, mid.camera, mid.light, c, ao);
  progress.stage("middle_frame");
  double flicker_sum = 0;
  Json frames = paint_frames(a, shot, s, path, times, auto_light, c, ao, flicker_sum);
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
  return {run.finish(std::move(j), c.seed, rq.stats_path), {}};
}

}  // namespace panomap
