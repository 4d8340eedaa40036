// How a stage declares its parameters, beside itself: each key's name, unit, range, paper
// section and meaning, bound to a field of the stage's options. The scene-file registry
// (app/registry.h) implements this and only collects what the stages declare; docs/scene.md
// is generated from it.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/color.h"

namespace panomap {

struct Palette;

// How a pixel size given at the reference width (the paper's 5284 px, notes A11) follows the
// output width: a size stays at least 1 px; an offset (an overlap, a pad) may shrink to 0.
enum class PixelScale { size, offset };

class Keys {
 public:
  virtual ~Keys() = default;
  // A size in pixels at the reference width (unit "px"), converted once to the output width.
  virtual void pixels(const std::string& key, double& ref, double lo, double hi, PixelScale rule,
                      std::string section, std::string meaning) = 0;
  // A length in whole pixels at the reference width, at least 1 px at any width.
  virtual void pixel_length(const std::string& key, int& ref, int64_t lo, int64_t hi,
                            std::string section, std::string meaning) = 0;
  virtual void real(const std::string& key, double& ref, double lo, double hi, std::string unit,
                    std::string section, std::string meaning) = 0;
  // A number, or "auto" (unset).
  virtual void real_auto(const std::string& key, std::optional<double>& ref, double lo, double hi,
                         std::string unit, std::string section, std::string meaning) = 0;
  // A whole number; with allow_auto also "auto", stored as -1.
  virtual void integer(const std::string& key, int& ref, int64_t lo, int64_t hi, std::string unit,
                       std::string section, std::string meaning, bool allow_auto = false) = 0;
  virtual void integer(const std::string& key, uint64_t& ref, int64_t lo, int64_t hi,
                       std::string unit, std::string section, std::string meaning) = 0;
  virtual void color(const std::string& key, Rgb& ref, std::string section,
                     std::string meaning) = 0;
  // prefix.{lit_near, lit_far, shade_near, shade_far}: three colours each (§4.2).
  virtual void palette(const std::string& prefix, Palette& ref, const std::string& what) = 0;
  // Brush images, relative to the file that names them.
  virtual void paths(const std::string& key, std::vector<std::string>& ref, std::string section,
                     std::string meaning) = 0;
  virtual void image_path(const std::string& key, std::string& ref, std::string section,
                          std::string meaning) = 0;
  // Stroke widths in pixels at the reference width (each a PixelScale::size).
  virtual void widths(const std::string& key, std::vector<double>& ref, std::string section,
                      std::string meaning) = 0;
  // Free text (a font family, a language code).
  virtual void text(const std::string& key, std::string& ref, std::string section,
                    std::string meaning) = 0;
  virtual void boolean(const std::string& key, bool& ref, std::string section,
                       std::string meaning) = 0;
  // One of `names`; set(i) stores the i-th, get() says which is stored (or names.size()).
  virtual void choice_of(const std::string& key, std::vector<std::string> names,
                         std::function<void(size_t)> set, std::function<size_t()> get,
                         std::string section, std::string meaning) = 0;

  // One of the named values of an enum (or any type with ==).
  template <typename E>
  void choice(const std::string& key, E& ref, std::vector<std::pair<std::string, E>> options,
              std::string section, std::string meaning) {
    std::vector<std::string> names;
    for (const auto& o : options) names.push_back(o.first);
    choice_of(
        key, names, [&ref, options](size_t i) { ref = options[i].second; },
        [&ref, options] {
          for (size_t i = 0; i < options.size(); ++i)
            if (options[i].second == ref) return i;
          return options.size();
        },
        std::move(section), std::move(meaning));
  }
};

// Visits only the pixel keys, and converts them from the reference width to a picture `scale`
// times as wide: how at_output_size converts every pixel key once.
class PixelScaler : public Keys {
 public:
  explicit PixelScaler(double scale) : s_(scale) {}
  void pixels(const std::string&, double& ref, double, double, PixelScale rule, std::string,
              std::string) override {
    ref = rule == PixelScale::size ? size(ref) : ref * s_;
  }
  void pixel_length(const std::string&, int& ref, int64_t, int64_t, std::string,
                    std::string) override {
    ref = std::max(1, int(std::lround(ref * s_)));
  }
  void widths(const std::string&, std::vector<double>& ref, std::string, std::string) override {
    for (double& w : ref) w = size(w);
  }
  void real(const std::string&, double&, double, double, std::string, std::string,
            std::string) override {}
  void real_auto(const std::string&, std::optional<double>&, double, double, std::string,
                 std::string, std::string) override {}
  void integer(const std::string&, int&, int64_t, int64_t, std::string, std::string, std::string,
               bool) override {}
  void integer(const std::string&, uint64_t&, int64_t, int64_t, std::string, std::string,
               std::string) override {}
  void color(const std::string&, Rgb&, std::string, std::string) override {}
  void palette(const std::string&, Palette&, const std::string&) override {}
  void paths(const std::string&, std::vector<std::string>&, std::string, std::string) override {}
  void image_path(const std::string&, std::string&, std::string, std::string) override {}
  void choice_of(const std::string&, std::vector<std::string>, std::function<void(size_t)>,
                 std::function<size_t()>, std::string, std::string) override {}
  void text(const std::string&, std::string&, std::string, std::string) override {}
  void boolean(const std::string&, bool&, std::string, std::string) override {}

 private:
  double size(double px) const { return std::max(1.0, px * s_); }
  double s_;
};

}  // namespace panomap
