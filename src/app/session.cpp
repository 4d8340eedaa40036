#include "app/session.h"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "app/flags.h"
#include "app/registry.h"
#include "labels/anchors.h"
#include "labels/labels.h"

namespace panomap {
namespace {

// The styles a client may name: the built-in ones only, never a path.
bool builtin_style(const std::string& s) {
  return s == "berann" || s == "niehues";
}

// Why a key cannot be set by a client, or empty: keys that name files (serve opens no path a
// client sends) and keys the terrain was classified with when serve started.
std::string refused(const std::string& key) {
  const auto ends = [&](const std::string& tail) {
    return key.size() >= tail.size() &&
           key.compare(key.size() - tail.size(), tail.size(), tail) == 0;
  };
  if (ends("brushes") || key == "transfer.target")
    return key +
           ": names a file, which panomap serve never opens for a client; set it in the "
           "--scene given to panomap serve";
  // The image is read onto the grid with the classes (imagery.strength is a style's).
  if (key.rfind("landcover.", 0) == 0 || key.rfind("classify.", 0) == 0 ||
      (key.rfind("imagery.", 0) == 0 && key != "imagery.strength"))
    return key +
           ": the land cover is classified once, when panomap serve starts; give it to "
           "panomap serve with --set " +
           key + "=...";
  if (key == "render.width" || key == "render.height")
    return key + ": give the picture's size as size=WIDTHxHEIGHT";
  return {};
}

// Shaded relief from the north-west, tinted by class: the overview map's ground.
Image<Rgba8> overview_map(const Terrain& t, int side, double& scale) {
  const int W = t.height.width(), H = t.height.height();
  scale = std::min(1.0, double(side) / std::max(W, H));
  const int w = std::max(1, int(std::lround(W * scale))),
            h = std::max(1, int(std::lround(H * scale)));
  scale = double(w) / W;
  static constexpr Rgba8 tint[] = {
      {230, 230, 225, 255},  // none
      {120, 160, 200, 255},  // water
      {245, 247, 250, 255},  // snow
      {175, 165, 150, 255},  // rock
      {110, 140, 95, 255},   // evergreen
      {140, 160, 100, 255},  // deciduous
      {190, 200, 140, 255},  // grass
      {200, 185, 140, 255},  // shrub
      {185, 190, 150, 255},  // alpine
  };
  static_assert(std::size(tint) == kClassCount);
  Image<Rgba8> out(w, h, Rgba8{0, 0, 0, 0});
  const double step = 1 / scale;
  tbb::parallel_for(0, h, [&](int y) {
    for (int x = 0; x < w; ++x) {
      const int i = std::min(W - 1, int((x + 0.5) * step)),
                j = std::min(H - 1, int((y + 0.5) * step));
      if (t.state(i, j) == CellState::outside) continue;
      const int s = std::max(1, int(step));
      const int i0 = std::max(0, i - s), i1 = std::min(W - 1, i + s);
      const int j0 = std::max(0, j - s), j1 = std::min(H - 1, j + s);
      const double gx = (t.height(i1, j) - t.height(i0, j)) / ((i1 - i0) * t.dx + 1e-9);
      const double gy = (t.height(i, j0) - t.height(i, j1)) / ((j1 - j0) * t.dy + 1e-9);
      // Lambert from the north-west at 45 degrees.
      const double nx = -gx, ny = -gy, nz = 1, len = std::sqrt(nx * nx + ny * ny + nz * nz);
      const double lambert = std::max(0.0, (-nx * 0.5 + ny * 0.5 + nz * 0.7071) / len);
      const double shade = 0.45 + 0.55 * lambert / 0.7071 * 0.85;
      const Rgba8 c = tint[size_t(t.classes(i, j))];
      const auto ch = [&](uint8_t v) { return uint8_t(std::clamp(v * shade, 0.0, 255.0)); };
      out(x, y) = {ch(c.r), ch(c.g), ch(c.b), 255};
    }
  });
  return out;
}

// A --set value as TOML: as it is when it parses (a number, an array, a quoted string), else
// the unquoted word as a string, as apply_set() takes it.
std::string toml_value(const std::string& v) {
  try {
    if (toml::parse("v = " + v).size() == 1) return v;
  } catch (const toml::parse_error&) {
  }
  std::ostringstream os;
  os << toml::value<std::string>(v);
  return os.str();
}
}  // namespace

bool is_view_parameter(const std::string& name) {
  return name == "size" || name == "style" || name == "labels" || name == "depth";
}

ViewQuery parse_view_query(const std::vector<std::pair<std::string, std::string>>& params,
                           int max_pixels) {
  ViewQuery q;
  for (const auto& [name, value] : params) {
    if (name == "size") {
      Config c;
      parse_size(value, c);
      if (int64_t(c.width) * c.height > max_pixels)
        throw InputError(
            fmt::format("size {}: at most {} pixels here; render the final picture at its size",
                        value, max_pixels));
      q.width = c.width;
      q.height = c.height;
    } else if (name == "style") {
      if (!builtin_style(value))
        throw InputError("style " + value + ": expected berann or niehues");
      q.style = value;
    } else if (name == "labels") {
      if (value != "on" && value != "off")
        throw InputError("labels " + value + ": expected on or off");
      q.labels = value == "on";
    } else if (name == "depth") {
      if (value != "full" && value != "base")
        throw InputError("depth " + value + ": expected full or base (the coarse frame)");
      q.depth = value == "base" ? WindowDepth::base : WindowDepth::full;
    } else {
      if (const std::string why = refused(name); !why.empty()) throw InputError(why);
      Config probe;  // checked now, with the CLI's own parsing and message
      apply_set(probe, name + "=" + value);
      q.keys.emplace_back(name, value);
    }
  }
  return q;
}

ViewSession::ViewSession(ServeInputs inputs, Progress& progress) : inputs_(std::move(inputs)) {
  RenderRequest& rq = inputs_.request;
  rq.config = style_config(inputs_.style);
  terrain_ = load_terrain(rq, progress);
  features_ = label_features(rq, terrain_);
  overview_ = overview_map(terrain_, kOverviewSide, overview_scale_);
}

void ViewSession::warm_up(Progress& progress) {
  const Config c = config_of(ViewQuery{});
  const View v = view_of(c, false, progress);
  fill_ambient(*v.geometry->scene, v.geometry->surface, c.render, c.seed, v.geometry->ao);
  progress.stage("ambient");
}

Config ViewSession::style_config(const std::string& style) const {
  Config c;
  apply_file(c, resolve_style(style));
  if (!inputs_.scene.empty()) apply_file(c, inputs_.scene);
  for (const std::string& s : inputs_.sets) apply_set(c, s);
  if (inputs_.seed) c.seed = *inputs_.seed;
  return c;
}

Config ViewSession::config_of(const ViewQuery& q) const {
  Config c = style_config(q.style.empty() ? inputs_.style : q.style);
  for (const auto& [k, v] : q.keys) apply_set(c, k + "=" + v);
  c.width = q.width;
  c.height = q.height;
  return c;
}

std::shared_ptr<ViewSession::Geometry> ViewSession::geometry(const Config& c, double heading,
                                                             bool nearest) {
  const SurfaceOptions so = surface_options(c, heading);
  const auto same_shape = [&](const Geometry& g) {
    const SurfaceOptions& o = g.options;
    return o.exaggeration_low == so.exaggeration_low &&
           o.exaggeration_high == so.exaggeration_high && o.curvature_deg == so.curvature_deg &&
           g.ao_samples == c.render.ao_samples && g.ao_distance_m == c.render.ao_distance_m;
  };
  std::lock_guard lock(mutex_);
  for (auto it = geometries_.rbegin(); it != geometries_.rend(); ++it)
    if (same_shape(**it) && ((*it)->options.heading_deg == heading || nearest)) return *it;
  auto g = std::make_shared<Geometry>();
  g->serial = ++serials_;
  g->options = so;
  g->ao_samples = c.render.ao_samples;
  g->ao_distance_m = c.render.ao_distance_m;
  g->surface = build_surface(terrain_, so);
  g->scene = std::make_unique<TerrainScene>(g->surface);
  // Two kept: the view being orbited, and the one before (undo, a style switch).
  if (geometries_.size() >= 2) geometries_.erase(geometries_.begin());
  geometries_.push_back(g);
  return g;
}

ViewSession::View ViewSession::view_of(const Config& c, bool nearest, Progress& progress) {
  View v;
  if (c.heading_deg) {
    v.heading_deg = *c.heading_deg;
  } else {
    const std::string key = fmt::format(
        "{}x{} {} {} {} {} {}", c.width, c.height, c.camera.tilt_deg, c.surface.exaggeration_low,
        c.surface.exaggeration_high, c.surface.curvature_deg, c.camera.fill);
    std::unique_lock lock(mutex_);
    if (auto it = headings_.find(key); it != headings_.end()) {
      v.heading_deg = it->second;
    } else {
      lock.unlock();
      v.heading_deg = view_heading(terrain_, c);
      lock.lock();
      headings_[key] = v.heading_deg;
    }
  }
  v.geometry = geometry(c, v.heading_deg, nearest);
  progress.stage("surface");
  // The framing depends on the camera's keys only, the automatic light on those and the
  // light's: each kept for the next view that changes nothing it reads (a light slider keeps
  // the framing; colours, strokes or names keep both).
  const CameraOptions& co = c.camera;
  const LightOptions& lo = c.light;
  const auto opt = [](const std::optional<double>& o) { return o ? fmt::format("{}", *o) : "-"; };
  const std::string camera_key =
      fmt::format("{} {} {}x{} {} {} {} {} {} {} {}", v.geometry->serial, v.heading_deg, c.width,
                  c.height, co.tilt_deg, opt(co.fov_deg), opt(co.distance_m), co.distance_factor,
                  co.sky_band, co.fill, co.crop_foreground);
  const std::string light_key = fmt::format("{} {} {} {}", camera_key, opt(lo.azimuth_deg),
                                            opt(lo.altitude_deg), lo.target_shade);
  v.camera_key = camera_key;
  std::optional<Framing> camera;
  {
    std::lock_guard lock(mutex_);
    if (auto it = framings_.find(light_key); it != framings_.end()) {
      v.framing = it->second;
      return v;
    }
    if (auto it = framings_.find(camera_key); it != framings_.end()) camera = it->second;
  }
  if (!camera)
    camera = frame_camera(*v.geometry->scene, v.geometry->surface, c, v.heading_deg, progress);
  v.framing = *camera;
  v.framing.light =
      choose_light(*v.geometry->scene, v.geometry->surface, v.framing.camera, c.light);
  progress.stage("light");
  std::lock_guard lock(mutex_);
  if (framings_.size() > 64) framings_.clear();
  framings_[camera_key] = *camera;
  framings_[light_key] = v.framing;
  return v;
}

std::shared_ptr<const PrimaryHits> ViewSession::kept_hits(const View& v) {
  std::lock_guard lock(mutex_);
  return primary_key_ == v.camera_key ? primary_ : nullptr;
}

std::shared_ptr<PrimaryHits> ViewSession::spare_hits() {
  // The kept hits of another camera, when no preview still reads them: their buffers take the
  // new camera's (a copy into pages already mapped).
  std::lock_guard lock(mutex_);
  std::shared_ptr<PrimaryHits> spare = std::move(primary_);
  primary_key_.clear();
  return spare && spare.use_count() == 1 ? spare : std::make_shared<PrimaryHits>();
}

void ViewSession::keep_hits(const View& v, std::shared_ptr<PrimaryHits> hits) {
  std::lock_guard lock(mutex_);
  primary_key_ = v.camera_key;
  primary_ = std::move(hits);
}

const Brushes& ViewSession::brushes_of(const Config& c, const std::string& style) {
  std::lock_guard lock(mutex_);
  auto it = brushes_.find(style);
  if (it == brushes_.end()) it = brushes_.emplace(style, load_style_brushes(c)).first;
  return it->second;
}

// A coarse frame's view: the last full preview's camera orbited to the new heading, tilt,
// field of view and distance (those the view sets; the others kept), at the frame's size, with
// the light the view sets or the last one's.
ViewSession::View ViewSession::coarse_view(const Config& c, const View& last) const {
  View v = last;
  const Camera& still = last.framing.camera;
  v.heading_deg = c.heading_deg.value_or(still.heading_deg);
  const double fov = c.camera.fov_deg.value_or(still.fov_deg);
  const double distance = c.camera.distance_m.value_or(still.distance_m);
  v.framing.camera = scaled_camera(
      orbit_camera(still, v.heading_deg, c.camera.tilt_deg, fov, distance), c.width, c.height);
  Light& l = v.framing.light.light;
  l.azimuth_deg = c.light.azimuth_deg.value_or(l.azimuth_deg);
  l.altitude_deg = c.light.altitude_deg.value_or(l.altitude_deg);
  return v;
}

Image<Rgba8> ViewSession::paint(const ViewQuery& q, Progress& progress) {
  const Config cfg = config_of(q);
  const OutputConfig c = at_output_size(cfg);
  const bool coarse = q.depth == WindowDepth::base;
  std::optional<View> last;
  {
    std::lock_guard lock(mutex_);
    last = last_;
  }
  const SurfaceOptions& so = cfg.surface;
  const Geometry* lg = last ? last->geometry.get() : nullptr;
  const bool orbit = coarse && lg && lg->options.exaggeration_low == so.exaggeration_low &&
                     lg->options.exaggeration_high == so.exaggeration_high &&
                     lg->options.curvature_deg == so.curvature_deg &&
                     lg->ao_samples == cfg.render.ao_samples &&
                     lg->ao_distance_m == cfg.render.ao_distance_m;
  View v = orbit ? coarse_view(cfg, *last) : view_of(cfg, coarse, progress);
  if (!coarse) {
    std::lock_guard lock(mutex_);
    last_ = v;
  }
  const Brushes& brushes = brushes_of(c, q.style.empty() ? inputs_.style : q.style);
  ViewScene view{v.geometry->scene.get(),
                 v.geometry->surface,
                 v.framing.camera,
                 v.framing.light.light,
                 v.framing.frame_filled,
                 std::sqrt(terrain_.dx * terrain_.dy),
                 brushes,
                 &v.geometry->ao};
  // The last full preview's primary hits, when it had this camera; otherwise this one keeps
  // its own. A coarse frame's camera moves with the mouse: it keeps none.
  std::shared_ptr<const PrimaryHits> kept = coarse ? nullptr : kept_hits(v);
  std::shared_ptr<PrimaryHits> fresh = coarse || kept ? nullptr : spare_hits();
  view.primary = kept.get();
  view.keep = fresh.get();
  // The sequence render_whole() runs (pipeline.cpp), so the preview is render's picture.
  LabelResult names;
  if (!coarse && q.labels && !features_.empty()) {
    const std::vector<LabelAnchor> anchors = label_anchors(
        features_, v.geometry->surface, *v.geometry->scene, v.framing.camera, c.labels.anchors);
    names = place_names(features_, anchors, c.labels, c.width, c.height, px_per_pt(c.width));
  }
  std::optional<PrePass> pre;
  if (needs_pre_pass(c.width)) pre = pre_pass(view, cfg, {}, progress);
  WindowBuffers b = window_buffers(view, {0, 0, c.width, c.height}, c, false, progress,
                                   q.depth == WindowDepth::full);
  SeedWinners winners;
  WindowRequest wr;
  wr.window = {0, 0, c.width, c.height};
  wr.depth = q.depth;
  wr.winners = &winners;
  if (pre) {
    wr.stats = &pre->stats;
    wr.shared = &*pre;
  }
  if (!names.records.empty()) wr.names = &names.records;
  PaintedWindow p = paint_window(view, std::move(b), wr, c, progress);
  if (view.keep) keep_hits(v, std::move(fresh));
  Image<Rgba8> out = compose(p.paint, false);
  progress.stage("compose");
  return out;
}

ViewFacts ViewSession::facts(const ViewQuery& q) {
  const Config cfg = config_of(q);
  Progress quiet(true);
  const View v = view_of(cfg, false, quiet);
  ViewFacts f;
  f.camera = v.framing.camera;
  f.light = v.framing.light.light;
  f.frame_filled = v.framing.frame_filled;
  f.exaggeration_low = cfg.surface.exaggeration_low;
  f.exaggeration_high = cfg.surface.exaggeration_high;
  const TerrainScene& scene = *v.geometry->scene;
  const Camera& cam = f.camera;
  const auto hit = [&](double x, double y, double& gx, double& gy) {
    const GridHit h = scene.intersect(to_f(cam.eye), to_f(cam.ray(x, y)));
    if (h.t < 0) return false;
    gx = h.gx;
    gy = h.gy;
    return true;
  };
  if (!hit(cam.width / 2.0, cam.height / 2.0, f.target_x, f.target_y) &&
      !hit(cam.width / 2.0, cam.height * 0.75, f.target_x, f.target_y)) {
    f.target_x = (terrain_.height.width() - 1) / 2.0;
    f.target_y = (terrain_.height.height() - 1) / 2.0;
  }
  // The eye above the plan: its offset from the target along the view's heading (the bend
  // moves the terrain, not the eye's bearing); north is up the grid.
  const double hd = deg2rad(cam.heading_deg);
  const double ground_m = cam.distance_m * std::cos(deg2rad(cam.tilt_deg));
  f.eye_x = f.target_x - std::sin(hd) * ground_m / terrain_.dx;
  f.eye_y = f.target_y + std::cos(hd) * ground_m / terrain_.dy;
  // The footprint: the picture's border, 16 points a side, where it meets the ground.
  constexpr int kPerSide = 16;
  const double W = cam.width, H = cam.height;
  std::vector<std::pair<double, double>> border;
  for (int k = 0; k < kPerSide; ++k) border.push_back({W * k / kPerSide, H - 0.5});
  for (int k = 0; k < kPerSide; ++k) border.push_back({W - 0.5, H * (kPerSide - k) / kPerSide});
  for (int k = 0; k < kPerSide; ++k) border.push_back({W * (kPerSide - k) / kPerSide, 0.5});
  for (int k = 0; k < kPerSide; ++k) border.push_back({0.5, H * k / kPerSide});
  for (auto [x, y] : border) {
    // Down the column to the first row that meets the terrain (the sky is above it).
    for (double yy = y, step = std::max(1.0, H / 64); yy < H; yy += step)
      if (double gx = 0, gy = 0; hit(x, yy, gx, gy)) {
        f.footprint.push_back({gx, gy});
        break;
      }
  }
  return f;
}

Json ViewSession::facts_json(const ViewQuery& q) {
  const ViewFacts f = facts(q);
  // Overview pixels: a vertex is the centre of its cell.
  const double s = overview_scale_;
  const auto px = [s](double g) { return (g + 0.5) * s; };
  Json fp = Json::array();
  for (auto [x, y] : f.footprint) fp.push_back({px(x), px(y)});
  return {{"camera",
           {{"heading_deg", f.camera.heading_deg},
            {"tilt_deg", f.camera.tilt_deg},
            {"distance_m", f.camera.distance_m},
            {"fov_deg", f.camera.fov_deg},
            {"eye", {px(f.eye_x), px(f.eye_y)}},
            {"target", {px(f.target_x), px(f.target_y)}}}},
          {"light", {{"azimuth_deg", f.light.azimuth_deg}, {"altitude_deg", f.light.altitude_deg}}},
          {"frame_filled", f.frame_filled},
          {"exaggeration", {f.exaggeration_low, f.exaggeration_high}},
          {"footprint", std::move(fp)},
          {"overview",
           {{"width", overview_.width()},
            {"height", overview_.height()},
            {"metres_per_px", terrain_.dx / overview_scale_}}},
          {"labels_available", !features_.empty()}};
}

std::string ViewSession::scene_toml(const ViewQuery& q) const {
  const std::string style = q.style.empty() ? inputs_.style : q.style;
  Config view = config_of(q), plain;
  apply_file(plain, resolve_style(style));
  registry::Registry rv(view), rp(plain);
  const RenderRequest& rq = inputs_.request;
  std::string cmd = "panomap render";
  for (const std::string& d : rq.dem) cmd += " " + d;
  for (const std::string& l : rq.landcover) cmd += " --landcover " + l;
  if (!rq.tree_cover.empty()) cmd += " --tree-cover " + rq.tree_cover;
  if (!rq.imagery.empty()) cmd += " --imagery " + rq.imagery;
  if (q.labels)
    for (const std::string& l : rq.labels) cmd += " --labels " + l;
  std::string out = fmt::format(
      "# A view chosen in panomap serve. Paint it with\n#   {} --scene view.toml\n"
      "# (the DEM options panomap serve was given, such as --dem-max, go there too).\n",
      cmd);
  const bool builtin = builtin_style(style);
  out += fmt::format("base = \"{}\"\n", builtin ? style : resolve_style(style));
  // The view's own keys as the client gave them (a number is kept to its last digit), the
  // rest as the registry reads them where they differ from the style.
  std::map<std::string, std::string> given;
  for (const auto& [k, v] : q.keys) given[k] = toml_value(v);
  for (const registry::Param& p : rv.all()) {
    const registry::Param* d = rp.find(p.key);
    const std::string v = p.get();
    if (auto it = given.find(p.key); it != given.end()) {
      out += fmt::format("{} = {}\n", p.key, it->second);
      continue;
    }
    if (d && d->get() == v) continue;
    // Unset optional keys read "auto"; every other value is already TOML.
    out += fmt::format("{} = {}\n", p.key, v == "auto" ? "\"auto\"" : v);
  }
  return out;
}

RenderRequest ViewSession::render_request(const ViewQuery& q) const {
  RenderRequest rq = inputs_.request;
  rq.config = config_of(q);
  if (!q.labels) rq.labels.clear();
  rq.quiet = true;
  return rq;
}

}  // namespace panomap
