#include "app/config.h"

#include <fmt/format.h>
#include <unistd.h>

#include <toml++/toml.h>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "core/check.h"
#include "core/fs.h"

namespace panomap {
namespace fs = std::filesystem;
namespace {

// Where a value came from, for error messages and relative paths.
struct Origin {
  std::string file;  // "--set" for command-line overrides
  int line = 0;
  fs::path dir;  // relative brush and image paths resolve against this
  std::string where() const { return line > 0 ? fmt::format("{}:{}", file, line) : file; }
};

std::string show(const toml::node& n) {
  std::ostringstream os;
  if (auto s = n.as_string())
    os << '"' << s->get() << '"';
  else if (auto a = n.as_array())
    os << *a;
  else if (n.is_table())
    os << "a table";
  else if (auto i = n.as_integer())
    os << i->get();
  else if (auto f = n.as_floating_point())
    os << f->get();
  else if (auto b = n.as_boolean())
    os << (b->get() ? "true" : "false");
  else
    os << "a value";
  return os.str();
}

[[noreturn]] void bad(const Origin& o, const std::string& key, const std::string& expected,
                      const toml::node& got) {
  throw InputError(
      fmt::format("{}: key '{}': expected {}, got {}", o.where(), key, expected, show(got)));
}

struct Param {
  std::string key, type, unit, section, meaning;
  std::function<void(const toml::node&, const Origin&)> set;
  std::function<std::string()> get;
};

std::string num(double v) {
  if (v == std::floor(v) && std::abs(v) < 1e15) return fmt::format("{}", int64_t(v));
  return fmt::format("{:g}", v);
}

class Registry {
 public:
  explicit Registry(Config& c) : c_(c) { build(); }
  const Param* find(const std::string& key) const {
    auto it = index_.find(key);
    return it == index_.end() ? nullptr : &params_[it->second];
  }
  const std::vector<Param>& all() const { return params_; }

 private:
  void add(Param p) {
    index_[p.key] = params_.size();
    params_.push_back(std::move(p));
  }
  static double number(const toml::node& n, const Origin& o, const std::string& key,
                       const std::string& expected) {
    if (auto i = n.as_integer()) return double(i->get());
    if (auto f = n.as_floating_point()) return f->get();
    bad(o, key, expected, n);
  }
  void real(const std::string& key, double& ref, double lo, double hi, std::string unit,
            std::string section, std::string meaning) {
    std::string expected = fmt::format("a number from {} to {}", num(lo), num(hi));
    add({key, "number", unit, section, meaning,
         [&ref, key, lo, hi, expected](const toml::node& n, const Origin& o) {
           double v = number(n, o, key, expected);
           if (!(v >= lo && v <= hi)) bad(o, key, expected, n);
           ref = v;
         },
         [&ref] { return num(ref); }});
  }
  void real_auto(const std::string& key, std::optional<double>& ref, double lo, double hi,
                 std::string unit, std::string section, std::string meaning) {
    std::string expected = fmt::format("\"auto\" or a number from {} to {}", num(lo), num(hi));
    add({key, "number or \"auto\"", unit, section, meaning,
         [&ref, key, lo, hi, expected](const toml::node& n, const Origin& o) {
           if (auto s = n.as_string()) {
             if (s->get() == "auto") {
               ref.reset();
               return;
             }
             bad(o, key, expected, n);
           }
           double v = number(n, o, key, expected);
           if (!(v >= lo && v <= hi)) bad(o, key, expected, n);
           ref = v;
         },
         [&ref] { return ref ? num(*ref) : std::string("auto"); }});
  }
  template <typename Int>
  void integer(const std::string& key, Int& ref, int64_t lo, int64_t hi, std::string unit,
               std::string section, std::string meaning, bool allow_auto = false) {
    std::string expected =
        fmt::format("{}a whole number from {} to {}", allow_auto ? "\"auto\" or " : "", lo, hi);
    add({key, allow_auto ? "integer or \"auto\"" : "integer", unit, section, meaning,
         [&ref, key, lo, hi, expected, allow_auto](const toml::node& n, const Origin& o) {
           if (auto s = n.as_string(); s && allow_auto && s->get() == "auto") {
             ref = Int(-1);
             return;
           }
           auto i = n.as_integer();
           if (!i || i->get() < lo || i->get() > hi) bad(o, key, expected, n);
           ref = Int(i->get());
         },
         [&ref, allow_auto] {
           return allow_auto && int64_t(ref) < 0 ? std::string("auto") : fmt::format("{}", ref);
         }});
  }
  void color(const std::string& key, Rgb& ref, std::string section, std::string meaning) {
    add({key, "colour", "#rrggbb", section, meaning,
         [&ref, key](const toml::node& n, const Origin& o) {
           auto s = n.as_string();
           if (!s || !parse_hex_color(s->get(), ref)) bad(o, key, "a colour \"#rrggbb\"", n);
         },
         [&ref] { return fmt::format("\"{}\"", to_hex(ref)); }});
  }
  // Three colours, light/medium/dark, for one of a palette's {light, shade} x {near, far}.
  void triple(const std::string& key, Palette& p, int shade, int far, std::string meaning) {
    add({key, "3 colours", "#rrggbb", "4.2", meaning,
         [&p, key, shade, far](const toml::node& n, const Origin& o) {
           auto a = n.as_array();
           const char* expected = "an array of 3 colours [light, medium, dark] as \"#rrggbb\"";
           if (!a || a->size() != 3) bad(o, key, expected, n);
           for (size_t k = 0; k < 3; ++k) {
             auto s = a->get(k)->as_string();
             Rgb c;
             if (!s || !parse_hex_color(s->get(), c)) bad(o, key, expected, n);
             p.c[size_t(shade)][k][size_t(far)] = c;
           }
         },
         [&p, shade, far] {
           return fmt::format("[\"{}\", \"{}\", \"{}\"]",
                              to_hex(p.c[size_t(shade)][0][size_t(far)]),
                              to_hex(p.c[size_t(shade)][1][size_t(far)]),
                              to_hex(p.c[size_t(shade)][2][size_t(far)]));
         }});
  }
  void palette(const std::string& prefix, Palette& p, const std::string& what) {
    triple(prefix + ".lit_near", p, 0, 0, what + " in light, foreground: light, medium, dark tone");
    triple(prefix + ".lit_far", p, 0, 1, what + " in light, background");
    triple(prefix + ".shade_near", p, 1, 0, what + " in shade, foreground");
    triple(prefix + ".shade_far", p, 1, 1, what + " in shade, background");
  }
  void paths(const std::string& key, std::vector<std::string>& ref, std::string section,
             std::string meaning) {
    add({key, "array of paths", "file", section, meaning,
         [&ref, key](const toml::node& n, const Origin& o) {
           auto a = n.as_array();
           const char* expected = "a non-empty array of image paths";
           if (!a || a->empty()) bad(o, key, expected, n);
           std::vector<std::string> out;
           for (size_t k = 0; k < a->size(); ++k) {
             auto s = a->get(k)->as_string();
             if (!s || s->get().empty()) bad(o, key, expected, n);
             fs::path p(s->get());
             if (p.is_relative()) p = o.dir / p;
             if (!is_file(p))
               throw InputError(fmt::format("{}: key '{}': brush image {} not found", o.where(),
                                            key, p.string()));
             out.push_back(p.lexically_normal().string());
           }
           ref = out;
         },
         [&ref] {
           std::string s = "[";
           for (size_t k = 0; k < ref.size(); ++k)
             s += (k ? ", \"" : "\"") + fs::path(ref[k]).filename().string() + "\"";
           return s + "]";
         }});
  }
  void image_path(const std::string& key, std::string& ref, std::string section,
                  std::string meaning) {
    add({key, "path", "file", section, meaning,
         [&ref, key](const toml::node& n, const Origin& o) {
           auto s = n.as_string();
           if (!s) bad(o, key, "a path to an image (or \"\" for none)", n);
           if (s->get().empty()) {
             ref.clear();
             return;
           }
           fs::path p(s->get());
           if (p.is_relative()) p = o.dir / p;
           if (!is_file(p))
             throw InputError(
                 fmt::format("{}: key '{}': image {} not found", o.where(), key, p.string()));
           ref = p.string();
         },
         [&ref] { return "\"" + ref + "\""; }});
  }
  void widths(const std::string& key, std::vector<double>& ref, std::string section,
              std::string meaning) {
    add({key, "array of numbers", "px", section, meaning,
         [&ref, key](const toml::node& n, const Origin& o) {
           auto a = n.as_array();
           const char* expected = "a non-empty array of widths from 0.5 to 100 px";
           if (!a || a->empty()) bad(o, key, expected, n);
           std::vector<double> out;
           for (size_t k = 0; k < a->size(); ++k) {
             double v = number(*a->get(k), o, key, expected);
             if (!(v >= 0.5 && v <= 100)) bad(o, key, expected, n);
             out.push_back(v);
           }
           ref = out;
         },
         [&ref] {
           std::string s = "[";
           for (size_t k = 0; k < ref.size(); ++k) s += (k ? ", " : "") + num(ref[k]);
           return s + "]";
         }});
  }
  template <typename E>
  void choice(const std::string& key, E& ref, std::vector<std::pair<std::string, E>> options,
              std::string section, std::string meaning) {
    std::string names;
    for (auto& [n, v] : options) names += (names.empty() ? "" : ", ") + ("\"" + n + "\"");
    add({key, "one of " + names, "", section, meaning,
         [&ref, key, options, names](const toml::node& n, const Origin& o) {
           auto s = n.as_string();
           if (s)
             for (auto& [name, v] : options)
               if (name == s->get()) {
                 ref = v;
                 return;
               }
           bad(o, key, "one of " + names, n);
         },
         [&ref, options] {
           for (auto& [name, v] : options)
             if (v == ref) return "\"" + name + "\"";
           return std::string("?");
         }});
  }

  void build();
  Config& c_;
  std::vector<Param> params_;
  std::map<std::string, size_t> index_;
};

void Registry::build() {
  Config& c = c_;
  // terrain (§4.1)
  real("terrain.exaggeration_low", c.surface.exaggeration_low, 0.1, 20, "x", "4.1",
       "vertical exaggeration at the lowest terrain (paper: 1.5 to 5 typical)");
  real("terrain.exaggeration_high", c.surface.exaggeration_high, 0.1, 20, "x", "4.1",
       "vertical exaggeration at the highest terrain; blended linearly as a local scale");
  real("terrain.curvature", c.surface.curvature_deg, 0, 60, "deg", "4.1",
       "bend of the base plane at the far edge (y = a x^2, arc length kept); 0 = flat");
  // classifier
  real_auto("classify.snowline_m", c.classify.snowline_m, -500, 9000, "m", "-",
            "snowline of the automatic classifier; auto = the higher of min + fraction x relief "
            "and 0.8 x the climatic snowline at the DEM's latitude");
  real("classify.snowline_fraction", c.classify.snowline_fraction, 0, 1, "", "-",
       "auto snowline as a share of the relief above the lowest point");
  real("classify.snow_aspect_shift_m", c.classify.snow_aspect_shift_m, 0, 2000, "m", "-",
       "how much lower snow lies on slopes turned away from the sun");
  real("classify.snow_max_slope_deg", c.classify.snow_max_slope_deg, 0, 90, "deg", "-",
       "steeper than this no snow holds: rock");
  real("classify.treeline_below_snow_m", c.classify.treeline_below_snow_m, 0, 5000, "m", "-",
       "treeline as a height below the snowline");
  real("classify.rock_slope_deg", c.classify.rock_slope_deg, 0, 90, "deg", "-",
       "slopes steeper than this are rock (cliffs)");
  real("classify.cliff_slope_deg", c.classify.cliff_slope_deg, 0, 90, "deg", "-",
       "over a land cover: cells steeper than this are rock whatever their code; 90 = off");
  real("classify.grass_slope_deg", c.classify.grass_slope_deg, 0, 90, "deg", "-",
       "slopes gentler than this below the treeline are grass (valley floors)");
  real("classify.deciduous_fraction", c.classify.deciduous_fraction, 0, 1, "", "-",
       "lowest share of the forest belt that is deciduous");
  real("classify.lake_min_area_m2", c.classify.lake_min_area_m2, 0, 1e12, "m^2", "-",
       "smallest flat closed depression taken as a lake");
  real("classify.lake_flat_tolerance_m", c.classify.lake_flat_tolerance_m, 0, 50, "m", "-",
       "height tolerance within which a lake surface counts as flat");
  real("classify.sea_level_m", c.classify.sea_level_m, -500, 500, "m", "-",
       "cells at or below this are sea");
  // camera (§4.1, §5 "we view them from a far distance")
  real_auto("camera.heading_deg", c.heading_deg, -360, 360, "deg", "4.1",
            "compass direction the viewer looks toward (0 = north); auto = of north, east, "
            "west and south the one that fills the picture best, high ground in the back");
  real("camera.tilt_deg", c.camera.tilt_deg, 1, 89, "deg", "4.1", "angle of view below horizontal");
  real_auto("camera.fov_deg", c.camera.fov_deg, 0.5, 120, "deg", "4.1",
            "horizontal field of view; auto = framed so the terrain fills the width");
  real_auto("camera.distance_m", c.camera.distance_m, 1, 1e8, "m", "5",
            "eye to terrain centre; auto = distance_factor x terrain extent (far, as in §5)");
  real("camera.distance_factor", c.camera.distance_factor, 0.2, 100, "x", "5",
       "auto distance as a multiple of the terrain's extent");
  real("camera.sky_band", c.camera.sky_band, 0, 0.9, "", "4.2",
       "share of the picture height kept for sky above the terrain");
  real("camera.fill", c.camera.fill, 0, 1, "", "4.1",
       "0: the whole terrain fits the width; 1: its far band fills the width (sides cropped)");
  real("camera.crop_foreground", c.camera.crop_foreground, 0, 0.9, "", "4.1",
       "share of the terrain's picture height that may run off the bottom to fill the width");
  // light (principle 7)
  real_auto("light.azimuth_deg", c.light.azimuth_deg, -360, 360, "deg", "3.1",
            "compass direction the light comes from; auto = front-left, diagonal to the ridges");
  real_auto("light.altitude_deg", c.light.altitude_deg, 1, 90, "deg", "3.1",
            "light elevation above the horizon; auto = balance light and shade");
  real("light.target_shade", c.light.target_shade, 0.02, 0.9, "", "3.1",
       "share of terrain in shade the automatic light aims at");
  // render (§4.1)
  integer("render.ao_samples", c.render.ao_samples, 1, 1024, "rays", "4.1",
          "ambient-occlusion rays per DEM vertex in shade");
  real("render.ao_distance_m", c.render.ao_distance_m, 1, 1e7, "m", "4.1",
       "ambient-occlusion rays stop at this distance");
  real("render.ambient", c.render.ambient, 0, 1, "", "4.1", "shade luminance = ambient x AO");
  real("render.reflection_lowering_deg", c.render.reflection_lowering_deg, 0, 45, "deg", "4.1",
       "water: reflection rays lowered by this angle (paper: 10-15)");
  real("render.sky_luminance", c.render.sky_luminance, 0, 1, "", "4.1",
       "luminance of the sky seen in water reflections");
  integer("render.seed", c.seed, 0, std::numeric_limits<int64_t>::max(), "", "-",
          "seed of every random choice (--seed overrides)");
  integer("render.width", c.width, 16, 30000, "px", "5", "output width (--size overrides)");
  integer("render.height", c.height, 16, 30000, "px", "5", "output height (--size overrides)");
  integer("render.smoothing_radius_px", c.smoothing_radius_px, -1, 64, "px", "4.1",
          "class boundary smoothing radius; auto = one DEM cell in pixels", true);
  // base shading (§4.2)
  for (int k = 1; k < kClassCount; ++k) {
    std::string n(kClassNames[size_t(k)]);
    palette("colors." + n, c.base.colors[size_t(k)], "base colour of " + n);
  }
  real("aerial.strength", c.base.aerial.strength, 0, 1, "", "4.2",
       "aerial perspective: blend towards the horizon haze at the far end");
  real("aerial.desaturation", c.base.aerial.desaturation, 0, 1, "", "4.2",
       "aerial perspective: loss of saturation at the far end");
  color("sky.horizon", c.base.sky.horizon, "4.2", "sky at the horizon, also the haze colour");
  color("sky.zenith", c.base.sky.zenith, "4.2", "sky high above the horizon");
  real("sky.gradient_deg", c.base.sky.gradient_deg, 1, 90, "deg", "4.2",
       "elevation at which the sky reaches the zenith colour");
  image_path("sky.image", c.base.sky.image, "4.2",
             "sky image, fitted to the picture (\"\" = gradient)");
  choice("silhouette.mode", c.base.silhouette.mode,
         {{"halo", SilhouetteMode::halo},
          {"line", SilhouetteMode::line},
          {"none", SilhouetteMode::none}},
         "3.1", "silhouettes between overlapping ridges (principle 4)");
  real("silhouette.width_px", c.base.silhouette.width_px, 0.5, 100, "px", "3.1",
       "halo width at the reference width");
  real("silhouette.strength", c.base.silhouette.strength, 0, 1, "", "3.1", "halo or line strength");
  color("silhouette.line_color", c.base.silhouette.line_color, "3.1", "colour of silhouette lines");
  // fall lines (§4.3)
  integer("fall_lines.tree_length_px", c.tree_length_px, 1, 1000, "px", "5",
          "path length cap for the forest classes (paper: 50)");
  integer("fall_lines.cliff_length_px", c.cliff_length_px, 1, 1000, "px", "5",
          "path length cap for rock and snow (paper: 70)");
  integer("fall_lines.smoothing_px", c.field_smoothing_px, -1, 64, "px", "4.3",
          "direction-field smoothing radius; auto = one DEM cell in pixels", true);
  // trees (§4.3, Algorithm 2)
  real("trees.spacing_px", c.trees.spacing_px, 0.5, 500, "px", "4.3",
       "treeSpacing: stride after a seed on a surface facing the viewer");
  real("trees.brush_width_px", c.trees.brush_width_px, 0.5, 200, "px", "4.3",
       "tree brush width in the foreground");
  real("trees.pad_px", c.trees.pad_px, 0, 100, "px", "5", "padding of the tree shape (paper: 3-4)");
  real("trees.perspective", c.trees.perspective, 0.05, 1, "", "4.3",
       "texel-size perspective factor: scale of the farthest trees");
  real("trees.darken_max", c.trees.darken_max, 0, 1, "", "4.3",
       "random blend towards the next darker colour (paper: 0-30 %)");
  for (Class k : {Class::evergreen, Class::deciduous}) {
    std::string n(class_name(k));
    paths("trees." + n + "_brushes", c.brushes[size_t(k)], "4.3", n + " tree brushes");
    palette("strokes." + n, c.stroke_colors[size_t(k)], n + " tree colours");
  }
  // cliff and snow (§4.3)
  for (auto [k, opt] : {std::pair{Class::rock, &c.rock}, std::pair{Class::snow, &c.snow}}) {
    std::string n(class_name(k));
    widths(n + ".widths_px", opt->widths_px, "5",
           n + " stroke widths, one picked at random (paper: 3-6)");
    real(n + ".overlap_px", opt->overlap_px, 0, 50, "px", "4.3", n + " stroke overlap");
    real(n + ".min_run_px", opt->min_run_px, 0, 100, "px", "4.3",
         "visible runs shorter than this are dropped");
    real(n + ".darken_max", opt->darken_max, 0, 1, "", "4.3",
         "random blend towards the next darker colour (paper: 0-50 %)");
    real(n + ".opacity", opt->opacity, 0, 1, "", "4.3", n + " stroke opacity");
    paths(n + ".brushes", c.brushes[size_t(k)], "4.3", n + " stroke brushes (skeletal strokes)");
    palette("strokes." + n, c.stroke_colors[size_t(k)], n + " stroke colours");
  }
  // water (§4.3)
  real("water.row_spacing_px", c.water.row_spacing_px, 1, 500, "px", "4.3",
       "distance between rows of water strokes");
  real("water.min_length_px", c.water.min_length_px, 1, 5000, "px", "4.3", "shortest water stroke");
  real("water.max_length_px", c.water.max_length_px, 1, 5000, "px", "4.3", "longest water stroke");
  real("water.width_px", c.water.width_px, 0.5, 100, "px", "4.3", "water stroke width");
  real("water.opacity", c.water.opacity, 0, 1, "", "4.3", "water stroke opacity");
  // land cover
  choice("landcover.default", c.landcover.default_class,
         {{"auto", std::optional<Class>()},
          {"water", std::optional(Class::water)},
          {"snow", std::optional(Class::snow)},
          {"rock", std::optional(Class::rock)},
          {"evergreen", std::optional(Class::evergreen)},
          {"deciduous", std::optional(Class::deciduous)},
          {"grass", std::optional(Class::grass)}},
         "4.1", "class for land-cover codes not in landcover.codes (auto = classifier)");
  // colour transfer (§5)
  choice("transfer.space", c.transfer_space,
         {{"lab", TransferSpace::lab}, {"rgb", TransferSpace::rgb}}, "5",
         "colour transfer statistics space: l-alpha-beta (Reinhard) or RGB (the paper)");
  image_path("transfer.target", c.transfer_target, "5",
             "target painting for colour transfer (\"\" = none)");
}

void apply_codes(Config& c, const toml::table& t, const Origin& o) {
  std::map<int, Class> codes;
  for (auto&& [k, v] : t) {
    Origin at = o;
    at.line = int(v.source().begin.line);
    const std::string key = "landcover.codes." + std::string(k.str());
    const std::string text(k.str());
    char* end = nullptr;
    const long code = std::strtol(text.c_str(), &end, 10);
    if (!end || *end != '\0' || text.empty())
      throw InputError(
          fmt::format("{}: key '{}': expected a whole-number land-cover code", at.where(), key));
    auto s = v.as_string();
    std::optional<Class> cls = s ? class_from_name(s->get()) : std::nullopt;
    if (!cls) bad(at, key, "a class name (water, snow, rock, evergreen, deciduous, grass)", v);
    codes[int(code)] = *cls;
  }
  c.landcover.codes = codes;
}

void walk(Config& c, Registry& reg, const toml::table& t, const std::string& prefix,
          const Origin& o) {
  for (auto&& [k, v] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    Origin at = o;
    at.line = int(v.source().begin.line);
    if (key == "base" && prefix.empty()) continue;  // handled by apply_file
    if (key == "landcover.codes") {
      auto tt = v.as_table();
      if (!tt) bad(at, key, "a table of code = \"class\"", v);
      apply_codes(c, *tt, at);
      continue;
    }
    if (const Param* p = reg.find(key)) {
      p->set(v, at);
      continue;
    }
    if (auto tt = v.as_table()) {
      walk(c, reg, *tt, key, o);
      continue;
    }
    throw InputError(
        fmt::format("{}: unknown key '{}'; see docs/scene.md for the keys", at.where(), key));
  }
}

void apply_file_guarded(Config& c, const std::string& path, std::set<std::string>& seen) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path + ": file not found");
  std::string canon = fs::weakly_canonical(path, ec).string();
  if (!seen.insert(canon).second)
    throw InputError(path + ": style files form a cycle through 'base'");
  toml::table t;
  try {
    t = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}: TOML syntax error: {}", path, e.source().begin.line,
                                 std::string(e.description())));
  }
  Origin o{path, 0, fs::path(path).parent_path()};
  if (auto b = t.get("base"); b && !b->is_table()) {
    auto s = b->as_string();
    Origin at = o;
    at.line = int(b->source().begin.line);
    if (!s) bad(at, "base", "the name or path of a style to start from", *b);
    std::string base = s->get();
    fs::path bp(base);
    if (bp.extension() == ".toml" && bp.is_relative()) base = (o.dir / bp).string();
    apply_file_guarded(c, resolve_style(base), seen);
  }
  Registry reg(c);
  walk(c, reg, t, "", o);
}

}  // namespace

std::string data_dir() {
  if (const char* env = std::getenv("PANOMAP_DATA_DIR"); env && *env) return env;
  auto has_data = [](const fs::path& p) { return is_dir(p / "styles") && is_dir(p / "brushes"); };
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  // Installed: <prefix>/bin/panomap finds <prefix>/share/panomap, wherever the prefix is.
  fs::path prefix = exe.parent_path();
  for (const auto& part : fs::path(PANOMAP_INSTALL_BINDIR))
    if (!part.empty()) prefix = prefix.parent_path();
  if (has_data(prefix / PANOMAP_INSTALL_DATADIR))
    return (prefix / PANOMAP_INSTALL_DATADIR).string();
  // Run from a build folder inside the source tree.
  for (fs::path p = exe.parent_path(); !p.empty() && p != p.root_path(); p = p.parent_path())
    if (has_data(p)) return p.string();
  if (has_data(PANOMAP_SOURCE_DIR)) return PANOMAP_SOURCE_DIR;
  throw InternalError("styles and brushes not found in " +
                      (prefix / PANOMAP_INSTALL_DATADIR).string() +
                      " nor beside the binary; reinstall panomap or set PANOMAP_DATA_DIR");
}

std::string resolve_style(const std::string& name) {
  fs::path p(name);
  if (p.extension() == ".toml") {
    if (!is_file(p)) throw InputError(name + ": style file not found");
    return p.string();
  }
  fs::path builtin = fs::path(data_dir()) / "styles" / (name + ".toml");
  if (!is_file(builtin))
    throw InputError(
        fmt::format("--style {}: no such style; expected berann, niehues or a .toml file", name));
  return builtin.string();
}

void apply_file(Config& c, const std::string& path) {
  std::set<std::string> seen;
  apply_file_guarded(c, path, seen);
}

void apply_set(Config& c, const std::string& a) {
  const size_t eq = a.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(fmt::format("--set {}: expected section.key=value", a));
  const std::string key = a.substr(0, eq), value = a.substr(eq + 1);
  Registry reg(c);
  Origin o{"--set " + key, 0, fs::current_path()};
  toml::table t;
  try {
    t = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    // An unquoted word is taken as a string ("--set silhouette.mode=line").
    toml::table s;
    s.insert("v", value);
    t = s;
  }
  const toml::node& v = *t.get("v");
  if (key == "landcover.codes")
    throw InputError("--set landcover.codes: set codes in a scene file");
  if (key.rfind("landcover.codes.", 0) == 0) {
    toml::table one;
    one.insert(key.substr(16), v);
    Config copy = c;
    apply_codes(copy, one, o);
    for (auto& [k, cls] : copy.landcover.codes) c.landcover.codes[k] = cls;
    return;
  }
  const Param* p = reg.find(key);
  if (!p)
    throw InputError(fmt::format("--set {}: unknown key; see docs/scene.md for the keys", key));
  p->set(v, o);
}

Config at_output_size(Config c) {
  const double s = c.width / kReferenceWidth;
  auto size = [s](double px) { return std::max(1.0, px * s); };
  auto length = [s](int px) { return std::max(1, int(std::lround(px * s))); };
  c.base.silhouette.width_px = size(c.base.silhouette.width_px);
  for (StrokeOptions* o : {&c.rock, &c.snow}) {
    o->seed = c.seed;
    o->aerial = c.base.aerial;
    o->haze = c.base.sky.horizon;
    for (auto& w : o->widths_px) w = size(w);
    o->overlap_px *= s;
    o->min_run_px = size(o->min_run_px);
    o->extend_to_px = length(c.cliff_length_px);
  }
  c.trees.seed = c.seed;
  c.trees.aerial = c.base.aerial;
  c.trees.haze = c.base.sky.horizon;
  c.trees.spacing_px = size(c.trees.spacing_px);
  c.trees.brush_width_px = size(c.trees.brush_width_px);
  c.trees.pad_px *= s;
  c.water.seed = c.seed;
  c.water.row_spacing_px = size(c.water.row_spacing_px);
  c.water.min_length_px = size(c.water.min_length_px);
  c.water.max_length_px = std::max(c.water.min_length_px, size(c.water.max_length_px));
  c.water.width_px = size(c.water.width_px);
  c.tree_length_px = length(c.tree_length_px);
  c.cliff_length_px = length(c.cliff_length_px);
  return c;
}

FallLineOptions fall_line_options(const Config& c) {
  FallLineOptions fo;
  for (Class k : {Class::evergreen, Class::deciduous}) fo.max_length[size_t(k)] = c.tree_length_px;
  for (Class k : {Class::rock, Class::snow}) fo.max_length[size_t(k)] = c.cliff_length_px;
  return fo;
}

Config default_config() {
  Config c;
  apply_file(c, resolve_style("berann"));
  return c;
}

std::vector<KeyDoc> documented_keys() {
  Config c = default_config();
  Registry reg(c);
  std::vector<KeyDoc> out;
  for (const Param& p : reg.all())
    out.push_back({p.key, p.type, p.unit, p.get(), p.section, p.meaning});
  out.push_back({"landcover.codes.<code>", "class name", "", "NLCD table", "4.1",
                 "land-cover code -> class (water, snow, rock, evergreen, deciduous, grass)"});
  return out;
}

std::string scene_markdown() {
  std::string s =
      "# Scene and style keys\n\n"
      "Generated from the key registry (`panomap keys --markdown`); a test keeps this file in "
      "step with the code. Defaults are those of the default style, `berann`. Keys in px are for "
      "a 5284-pixel-wide painting (the paper's) and scale with the output width, at least 1 px. "
      "Set any key in a scene or style file (TOML, `[section]` then `key = value`) or with "
      "`--set section.key=value`.\n\n"
      "Tree seeds use the **centre** test for the paper's CircleAvailable (notes §1.6 (b)): a seed "
      "may go where its centre pixel is forest and unused; its disc of radius "
      "`brush_width_px/2 + pad_px` (scaled with the tree) is then marked used.\n\n"
      "| key | meaning | unit | default | paper § |\n|---|---|---|---|---|\n";
  for (const KeyDoc& k : documented_keys()) {
    std::string def = k.default_value;
    if (def.size() > 60) def = def.substr(0, 57) + "...";
    for (auto& ch : def)
      if (ch == '|') ch = '/';
    s += fmt::format("| `{}` | {} | {} | `{}` | {} |\n", k.key, k.meaning, k.unit, def, k.section);
  }
  return s;
}

}  // namespace panomap
