#include "app/config.h"

#include <nlohmann/json.hpp>

#include <fmt/format.h>
#include <unistd.h>

#include <toml++/toml.h>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "app/registry.h"
#include "core/check.h"
#include "core/fs.h"

namespace panomap {
namespace fs = std::filesystem;
namespace {
using registry::bad;
using registry::Origin;
using registry::Param;
using registry::Registry;

// A scene's [landcover.codes]: with a legend named beside it they amend the legend's table;
// without one they are the whole legend, as for a product panomap does not know.
// A code is a whole number (a raster's, or a numeric class field's) or any other text (a vector
// class field's value, issue 40).
void apply_codes(Config& c, const toml::table& t, const Origin& o, bool amend) {
  std::map<int, Class> codes;
  std::map<std::string, Class> names;
  for (auto&& [k, v] : t) {
    Origin at = o;
    at.line = int(v.source().begin.line);
    const std::string key = "landcover.codes." + std::string(k.str());
    const std::string text(k.str());
    if (text.empty())
      throw InputError(fmt::format("{}: key '{}': expected a land-cover code", at.where(), key));
    auto s = v.as_string();
    std::optional<Class> cls = s ? class_from_name(s->get()) : std::nullopt;
    if (!cls) bad(at, key, "a class name (" + class_name_list() + ")", v);
    char* end = nullptr;
    const long code = std::strtol(text.c_str(), &end, 10);
    if (end && *end == '\0')
      codes[int(code)] = *cls;
    else
      names[text] = *cls;
  }
  if (!amend) {
    c.landcover.codes.clear();
    c.landcover.names.clear();
    c.landcover.cover.clear();
    c.landcover.legend = Legend::none;
  }
  for (auto& [code, cls] : codes) c.landcover.codes[code] = cls;
  for (auto& [name, cls] : names) c.landcover.names[name] = cls;
}

// landcover.legend: its table replaces the codes (a later landcover.codes amends it).
void set_legend(Config& c, const Param& p, const toml::node& v, const Origin& o) {
  p.set(v, o);
  const LandcoverTable legend = legend_table(c.landcover.legend);
  c.landcover.codes = legend.codes;
  c.landcover.cover = legend.cover;
}

void walk(Config& c, Registry& reg, const toml::table& t, const std::string& prefix,
          const Origin& o) {
  // The legend first, whatever the keys' order: the codes beside it amend its table.
  const toml::node* legend = prefix == "landcover" ? t.get("legend") : nullptr;
  if (legend) {
    Origin at = o;
    at.line = int(legend->source().begin.line);
    set_legend(c, *reg.find("landcover.legend"), *legend, at);
  }
  for (auto&& [k, v] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    Origin at = o;
    at.line = int(v.source().begin.line);
    if (key == "base" && prefix.empty()) continue;  // handled by apply_file
    if (key == "landcover.legend") continue;        // set above
    if (key == "landcover.codes") {
      auto tt = v.as_table();
      if (!tt) bad(at, key, "a table of code = \"class\"", v);
      apply_codes(c, *tt, at, legend != nullptr);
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
  auto has_data = [](const fs::path& p) { return is_dir(p / "styles") && is_dir(p / "brushes"); };
  if (const char* env = std::getenv("PANOMAP_DATA_DIR"); env && *env) {
    if (!has_data(env))
      throw InternalError(fmt::format(
          "PANOMAP_DATA_DIR {}: holds no styles/ and brushes/; point it at panomap's data folder "
          "(share/panomap) or unset it",
          env));
    return env;
  }
  const fs::path exe = program_path();
  // Installed: <prefix>/bin/panomap finds <prefix>/share/panomap, wherever the prefix is.
  const fs::path prefix = install_prefix();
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
  bool parsed = false;
  try {
    t = toml::parse("v = " + value);
    // One value, not "1\nother.key = 2": the rest would be dropped without a word.
    parsed = t.size() == 1;
  } catch (const toml::parse_error&) {
  }
  if (!parsed) {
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
    apply_codes(c, one, o, true);
    return;
  }
  const Param* p = reg.find(key);
  if (!p)
    throw InputError(fmt::format("--set {}: unknown key; see docs/scene.md for the keys", key));
  if (key == "landcover.legend") return set_legend(c, *p, v, o);
  p->set(v, o);
}

OutputConfig at_output_size(Config c) {
  // Every pixel key, as each stage declares it (size, offset or whole length), once.
  const double scale = c.width / kReferenceWidth;
  c.rock = at_least_wide(c.rock, scale);
  c.snow = at_least_wide(c.snow, scale);
  PixelScaler scaler(scale);
  registry::declare_all(scaler, c);
  c.water.max_length_px = std::max(c.water.min_length_px, c.water.max_length_px);
  c.trees = at_least_wide(c.trees);
  // No shrub brushes, no bushes: nothing would paint their seeds (grows_bushes).
  if (c.brushes[size_t(Class::shrub)].empty()) c.trees.bush_density = 0;
  // Strokes go on down the fall line to the cap.
  for (StrokeOptions* o : {&c.rock, &c.snow}) o->extend_to_px = c.cliff_length_px;
  return OutputConfig(std::move(c));
}

FallLineOptions fall_line_options(const Config& c, bool shrub_trees) {
  FallLineOptions fo;
  for (Class k : {Class::evergreen, Class::deciduous}) fo.max_length[size_t(k)] = c.tree_length_px;
  if (shrub_trees) fo.max_length[size_t(Class::shrub)] = c.tree_length_px;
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
    out.push_back({p.key, p.type, p.unit, p.get(), p.section, p.meaning, p.lo, p.hi});
  out.push_back({"landcover.codes.<code>", "class name", "", "the legend's", "4.1",
                 "land-cover code -> class (" + class_name_list() +
                     "); beside landcover.legend they amend it, alone they are the whole table"});
  return out;
}

std::string keys_json() {
  nlohmann::json a = nlohmann::json::array();
  for (const KeyDoc& k : documented_keys()) {
    nlohmann::json j = {{"key", k.key},         {"type", k.type},
                        {"unit", k.unit},       {"default", k.default_value},
                        {"section", k.section}, {"meaning", k.meaning}};
    if (std::isfinite(k.min)) j["min"] = k.min;
    if (std::isfinite(k.max)) j["max"] = k.max;
    a.push_back(std::move(j));
  }
  return a.dump(1);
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
