#include "view/path.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <filesystem>

#include "core/check.h"

namespace panomap {
namespace {

struct Range {
  double lo, hi;
};
// What each key may be (headings and azimuths may wind past a turn: a spin).
constexpr std::array<Range, kPathKeys> kRanges{
    {{-1e5, 1e5}, {1, 89}, {0.5, 120}, {1, 1e8}, {-1e5, 1e5}, {1, 90}}};

std::string allowed() {
  std::string s = "time_s";
  for (const char* k : kPathKeyNames) s += fmt::format(", {}", k);
  return s;
}

[[noreturn]] void bad(const std::string& file, const toml::source_region& at,
                      const std::string& what) {
  throw InputError(fmt::format("{}:{}: {}", file, at.begin.line, what));
}

double number(const std::string& file, const std::string& key, const toml::node& n, Range r) {
  const auto v = n.value<double>();
  if (!v || !std::isfinite(*v) || *v < r.lo || *v > r.hi)
    bad(file, n.source(),
        fmt::format("{} = {}: expected a number from {:g} to {:g}", key,
                    n.is_string() ? *n.value<std::string>() : "that", r.lo, r.hi));
  return *v;
}

Keyframe read_keyframe(const std::string& file, const toml::table& t) {
  Keyframe k;
  bool has_time = false;
  for (const auto& [name, node] : t) {
    const std::string key(name.str());
    if (key == "time_s") {
      k.time_s = number(file, key, node, {0, 1e6});
      has_time = true;
      continue;
    }
    if (key == "camera" || key == "light") {  // [keyframe.camera] tables, as in a scene file
      const toml::table* sub = node.as_table();
      if (!sub) bad(file, node.source(), key + ": expected a table of keys or " + key + ".KEY");
      toml::table flat;
      for (const auto& [n2, v2] : *sub) {
        const std::string full = key + "." + std::string(n2.str());
        int i = 0;
        while (i < kPathKeys && full != kPathKeyNames[size_t(i)]) ++i;
        if (i == kPathKeys)
          bad(file, v2.source(),
              fmt::format("{}: not a key a keyframe can animate; expected {}", full, allowed()));
        k.value[size_t(i)] = number(file, full, v2, kRanges[size_t(i)]);
        k.set[size_t(i)] = true;
      }
      continue;
    }
    bad(file, node.source(),
        fmt::format("{}: not a key a keyframe can animate; expected {}", key, allowed()));
  }
  if (!has_time) bad(file, t.source(), "[[keyframe]] without time_s; give each its time");
  return k;
}

// Cubic Hermite through (t_i, p_i) with Catmull-Rom tangents, non-uniform in time.
double spline(const std::vector<double>& t, const std::vector<double>& p, double x) {
  const size_t n = t.size();
  if (n == 1 || x <= t.front()) return p.front();
  if (x >= t.back()) return p.back();
  size_t i = 0;
  while (i + 2 < n && x > t[i + 1]) ++i;
  auto tangent = [&](size_t k) {
    if (k == 0) return (p[1] - p[0]) / (t[1] - t[0]);
    if (k == n - 1) return (p[n - 1] - p[n - 2]) / (t[n - 1] - t[n - 2]);
    return (p[k + 1] - p[k - 1]) / (t[k + 1] - t[k - 1]);
  };
  const double h = t[i + 1] - t[i], s = (x - t[i]) / h, s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * p[i] + (s3 - 2 * s2 + s) * h * tangent(i) +
         (-2 * s3 + 3 * s2) * p[i + 1] + (s3 - s2) * h * tangent(i + 1);
}

}  // namespace

CameraPath read_camera_path(const std::string& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw InputError("--path " + file + ": file not found");
  toml::table t;
  try {
    t = toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}: TOML syntax error: {}", file, e.source().begin.line,
                                 std::string(e.description())));
  }
  CameraPath path;
  for (const auto& [name, node] : t) {
    const std::string key(name.str());
    if (key == "fps") {
      path.fps = number(file, key, node, {0.1, 240});
    } else if (key == "keyframe") {
      const toml::array* a = node.as_array();
      if (!a) bad(file, node.source(), "keyframe: expected [[keyframe]] tables");
      for (const toml::node& k : *a) {
        if (!k.is_table()) bad(file, k.source(), "keyframe: expected [[keyframe]] tables");
        path.keyframes.push_back(read_keyframe(file, *k.as_table()));
        const size_t n = path.keyframes.size();
        if (n > 1 && !(path.keyframes[n - 1].time_s > path.keyframes[n - 2].time_s))
          bad(file, k.source(),
              fmt::format("time_s = {:g}: keyframe times must increase (the one before is {:g})",
                          path.keyframes[n - 1].time_s, path.keyframes[n - 2].time_s));
      }
    } else {
      bad(file, node.source(), key + ": unknown key; a path file has fps and [[keyframe]] tables");
    }
  }
  if (path.keyframes.empty())
    throw InputError(file + ": no [[keyframe]] tables; give at least one, with time_s");
  const double frames = (path.keyframes.back().time_s - path.keyframes.front().time_s) * path.fps;
  if (frames > 100000)
    throw InputError(
        fmt::format("{}: {:.0f} frames; at most 100000 (lower fps or the times)", file, frames));
  return path;
}

std::vector<double> frame_times(const CameraPath& path) {
  const double t0 = path.keyframes.front().time_s, t1 = path.keyframes.back().time_s;
  const int n = int(std::floor((t1 - t0) * path.fps + 1e-6)) + 1;
  std::vector<double> t;
  for (int k = 0; k < n; ++k) t.push_back(t0 + k / path.fps);
  return t;
}

std::array<double, kPathKeys> still_values(const Camera& c, const Light& l) {
  return {c.heading_deg, c.tilt_deg, c.fov_deg, c.distance_m, l.azimuth_deg, l.altitude_deg};
}

PathView view_at(const CameraPath& path, double x, const Camera& still, const Light& light) {
  const std::array<double, kPathKeys> base = still_values(still, light);
  std::array<double, kPathKeys> v{};
  std::vector<double> t, p;
  for (const Keyframe& k : path.keyframes) t.push_back(k.time_s);
  for (int i = 0; i < kPathKeys; ++i) {
    p.clear();
    for (const Keyframe& k : path.keyframes)
      p.push_back(k.set[size_t(i)] ? k.value[size_t(i)] : base[size_t(i)]);
    v[size_t(i)] = spline(t, p, x);
    // The spline may overshoot between keyframes; keep each key in its range.
    v[size_t(i)] = std::clamp(v[size_t(i)], kRanges[size_t(i)].lo, kRanges[size_t(i)].hi);
  }
  PathView out;
  out.camera = orbit_camera(still, v[0], v[1], v[2], v[3]);
  out.light = {v[4], v[5]};
  return out;
}

}  // namespace panomap
