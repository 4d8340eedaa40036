// The key registry: every scene and style key as a typed parameter with its unit, default,
// range and paper section, bound to its field of a Config. TOML files and --set go through
// it (config.cpp); docs/scene.md is generated from it.
#pragma once
#include <fmt/format.h>

#include <toml++/toml.h>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "app/config.h"
#include "core/check.h"
#include "core/fs.h"
#include "core/keys.h"

namespace panomap::registry {
namespace fs = std::filesystem;

// Where a value came from, for error messages and relative paths.
struct Origin {
  std::string file;  // "--set" for command-line overrides
  int line = 0;
  fs::path dir;  // relative brush and image paths resolve against this
  std::string where() const { return line > 0 ? fmt::format("{}:{}", file, line) : file; }
};

inline std::string show(const toml::node& n) {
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

[[noreturn]] inline void bad(const Origin& o, const std::string& key, const std::string& expected,
                             const toml::node& got) {
  throw InputError(
      fmt::format("{}: key '{}': expected {}, got {}", o.where(), key, expected, show(got)));
}

struct Param {
  std::string key, type, unit, section, meaning;
  std::function<void(const toml::node&, const Origin&)> set;
  std::function<std::string()> get;
  // A number's range (NaN for other types): `panomap keys --json` gives it to clients.
  double lo = std::nan(""), hi = std::nan("");
};

inline std::string num(double v) {
  if (v == std::floor(v) && std::abs(v) < 1e15) return fmt::format("{}", int64_t(v));
  return fmt::format("{:g}", v);
}

// Every stage's keys, declared on `keys` for the fields of `c`, in the order docs/scene.md
// lists them.
void declare_all(Keys& keys, Config& c);

class Registry : public Keys {
 public:
  explicit Registry(Config& c) : c_(c) { declare_all(*this, c_); }
  const Param* find(const std::string& key) const {
    auto it = index_.find(key);
    return it == index_.end() ? nullptr : &params_[it->second];
  }
  const std::vector<Param>& all() const { return params_; }

  // Keys: each binds a key to its field, for files and --set.
  void pixels(const std::string& key, double& ref, double lo, double hi, PixelScale,
              std::string section, std::string meaning) override {
    real(key, ref, lo, hi, "px", std::move(section), std::move(meaning));
  }
  void pixel_length(const std::string& key, int& ref, int64_t lo, int64_t hi, std::string section,
                    std::string meaning) override {
    integer(key, ref, lo, hi, "px", std::move(section), std::move(meaning));
  }
  void add(Param p) {
    index_[p.key] = params_.size();
    params_.push_back(std::move(p));
  }
  void range(double lo, double hi) {
    params_.back().lo = lo;
    params_.back().hi = hi;
  }
  static double number(const toml::node& n, const Origin& o, const std::string& key,
                       const std::string& expected) {
    if (auto i = n.as_integer()) return double(i->get());
    if (auto f = n.as_floating_point()) return f->get();
    bad(o, key, expected, n);
  }
  void real(const std::string& key, double& ref, double lo, double hi, std::string unit,
            std::string section, std::string meaning) override {
    std::string expected = fmt::format("a number from {} to {}", num(lo), num(hi));
    add({key, "number", unit, section, meaning,
         [&ref, key, lo, hi, expected](const toml::node& n, const Origin& o) {
           double v = number(n, o, key, expected);
           if (!(v >= lo && v <= hi)) bad(o, key, expected, n);
           ref = v;
         },
         [&ref] { return num(ref); }});
    range(lo, hi);
  }
  void real_auto(const std::string& key, std::optional<double>& ref, double lo, double hi,
                 std::string unit, std::string section, std::string meaning) override {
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
    range(lo, hi);
  }
  void integer(const std::string& key, int& ref, int64_t lo, int64_t hi, std::string unit,
               std::string section, std::string meaning, bool allow_auto = false) override {
    integer_of(key, ref, lo, hi, std::move(unit), std::move(section), std::move(meaning),
               allow_auto);
  }
  void integer(const std::string& key, uint64_t& ref, int64_t lo, int64_t hi, std::string unit,
               std::string section, std::string meaning) override {
    integer_of(key, ref, lo, hi, std::move(unit), std::move(section), std::move(meaning), false);
  }
  template <typename Int>
  void integer_of(const std::string& key, Int& ref, int64_t lo, int64_t hi, std::string unit,
                  std::string section, std::string meaning, bool allow_auto) {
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
    range(double(lo), double(hi));
  }
  void color(const std::string& key, Rgb& ref, std::string section, std::string meaning) override {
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
  void palette(const std::string& prefix, Palette& p, const std::string& what) override {
    triple(prefix + ".lit_near", p, 0, 0, what + " in light, foreground: light, medium, dark tone");
    triple(prefix + ".lit_far", p, 0, 1, what + " in light, background");
    triple(prefix + ".shade_near", p, 1, 0, what + " in shade, foreground");
    triple(prefix + ".shade_far", p, 1, 1, what + " in shade, background");
  }
  void paths(const std::string& key, std::vector<std::string>& ref, std::string section,
             std::string meaning) override {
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
                  std::string meaning) override {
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
              std::string meaning) override {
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
  void choice_of(const std::string& key, std::vector<std::string> options,
                 std::function<void(size_t)> set, std::function<size_t()> get, std::string section,
                 std::string meaning) override {
    std::string names;
    for (auto& n : options) names += (names.empty() ? "" : ", ") + ("\"" + n + "\"");
    add({key, "one of " + names, "", section, meaning,
         [key, options, names, set](const toml::node& n, const Origin& o) {
           auto s = n.as_string();
           if (s)
             for (size_t i = 0; i < options.size(); ++i)
               if (options[i] == s->get()) {
                 set(i);
                 return;
               }
           bad(o, key, "one of " + names, n);
         },
         [options, get] {
           const size_t i = get();
           return i < options.size() ? "\"" + options[i] + "\"" : std::string("?");
         }});
  }

  void text(const std::string& key, std::string& ref, std::string section,
            std::string meaning) override {
    add({key, "text", "", section, meaning,
         [&ref, key](const toml::node& n, const Origin& o) {
           auto s = n.as_string();
           if (!s) bad(o, key, "a string", n);
           ref = s->get();
         },
         [&ref] { return "\"" + ref + "\""; }});
  }
  void boolean(const std::string& key, bool& ref, std::string section,
               std::string meaning) override {
    add({key, "boolean", "", section, meaning,
         [&ref, key](const toml::node& n, const Origin& o) {
           auto b = n.as_boolean();
           if (!b) bad(o, key, "true or false", n);
           ref = b->get();
         },
         [&ref] { return std::string(ref ? "true" : "false"); }});
  }

 private:
  Config& c_;
  std::vector<Param> params_;
  std::map<std::string, size_t> index_;
};

}  // namespace panomap::registry
