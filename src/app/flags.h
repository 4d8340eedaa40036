// The CLI's strict parsing of numbers and sizes, shared by `panomap serve`'s query parameters
// (issue 41: a bad value gets the CLI's own one-line message).
#pragma once
#include <charconv>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "app/config.h"
#include "core/check.h"

namespace panomap {

// A whole number, all of `text`, in [lo, hi]; nullopt otherwise (overflow included).
template <typename Int>
std::optional<Int> whole(std::string_view text, Int lo, Int hi) {
  Int v{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || v < lo || v > hi) return {};
  return v;
}

// A finite number, all of `text`, in [lo, hi]; nullopt otherwise (NaN, inf, "1e999").
std::optional<double> real(std::string_view text, double lo, double hi);

// A whole-number flag: the value, or an error naming the flag, the value and the range.
template <typename Int>
Int whole_flag(const char* flag, const std::string& text, Int lo, Int hi) {
  const auto v = whole<Int>(text, lo, hi);
  if (!v)
    throw InputError(
        fmt::format("{} {}: expected a whole number from {} to {}", flag, text, lo, hi));
  return *v;
}

// A number flag that must be positive and finite, at most `hi`.
double positive_flag(const char* flag, const std::string& text, double hi, const char* unit);

// --size WIDTHxHEIGHT (each side 16 to 30000) into the config.
void parse_size(const std::string& s, Config& c);
// --print WxH with a unit (cm, mm or in), at `dpi`: the picture's size in pixels.
void parse_print(const std::string& s, double dpi, Config& c);

}  // namespace panomap
