// panomap's land-cover classes (the paper's five texture categories, §3, with trees split in
// evergreen and deciduous as Niehues paints them).
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace panomap {

enum class Class : uint8_t { none = 0, water, snow, rock, evergreen, deciduous, grass };
constexpr int kClassCount = 7;  // including none
constexpr std::array<std::string_view, kClassCount> kClassNames = {
    "none", "water", "snow", "rock", "evergreen", "deciduous", "grass"};

inline std::string_view class_name(Class c) {
  return kClassNames[size_t(c)];
}
inline std::optional<Class> class_from_name(std::string_view name) {
  for (int i = 1; i < kClassCount; ++i)
    if (kClassNames[size_t(i)] == name) return Class(i);
  return std::nullopt;
}
inline bool is_forest(Class c) {
  return c == Class::evergreen || c == Class::deciduous;
}
// Classes that get fall-line strokes or trees (§4.3); grass gets base colour only.
inline bool takes_fall_lines(Class c) {
  return c == Class::rock || c == Class::snow || is_forest(c);
}

}  // namespace panomap
