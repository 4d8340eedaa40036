// panomap's land-cover classes (the paper's five texture categories, §3, with trees split in
// evergreen and deciduous as Niehues paints them, and shrubland apart from grass: desert scrub
// is dry open ground, which a painter tints tan and ochre, not meadow green; and alpine meadow
// above the treeline, which is never a lowland meadow).
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace panomap {

enum class Class : uint8_t {
  none = 0,
  water,
  snow,
  rock,
  evergreen,
  deciduous,
  grass,
  shrub,
  alpine,  // alpine meadow and tundra: open ground above the treeline (issue 40)
};
constexpr int kClassCount = 9;  // including none
constexpr std::array<std::string_view, kClassCount> kClassNames = {
    "none", "water", "snow", "rock", "evergreen", "deciduous", "grass", "shrub", "alpine"};

inline std::string_view class_name(Class c) {
  return kClassNames[size_t(c)];
}
inline std::optional<Class> class_from_name(std::string_view name) {
  for (int i = 1; i < kClassCount; ++i)
    if (kClassNames[size_t(i)] == name) return Class(i);
  return std::nullopt;
}
// The class names a scene file may use, for messages: "water, snow, ..., shrub".
inline std::string class_name_list() {
  std::string s;
  for (int i = 1; i < kClassCount; ++i) (s += i > 1 ? ", " : "") += kClassNames[size_t(i)];
  return s;
}
inline bool is_forest(Class c) {
  return c == Class::evergreen || c == Class::deciduous;
}
// Classes that get fall-line strokes or trees (§4.3); grass, shrub and alpine meadow get base
// colour only.
inline bool takes_fall_lines(Class c) {
  return c == Class::rock || c == Class::snow || is_forest(c);
}

}  // namespace panomap
