#include "app/flags.h"

namespace panomap {

std::optional<double> real(std::string_view text, double lo, double hi) {
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v) || v < lo ||
      v > hi)
    return {};
  return v;
}

double positive_flag(const char* flag, const std::string& text, double hi, const char* unit) {
  const auto v = real(text, 0, hi);
  if (!v || *v <= 0)
    throw InputError(
        fmt::format("{} {}: expected a positive number of {}, at most {:g}", flag, text, unit, hi));
  return *v;
}

void parse_size(const std::string& s, Config& c) {
  const size_t x = s.find_first_of("xX");
  const auto w = whole<int>(std::string_view(s).substr(0, x), 16, 30000);
  const auto h = x == std::string::npos ? std::nullopt
                                        : whole<int>(std::string_view(s).substr(x + 1), 16, 30000);
  if (!w || !h)
    throw InputError("--size " + s +
                     ": expected WIDTHxHEIGHT with each side from 16 to 30000, e.g. 1920x1080");
  c.width = *w;
  c.height = *h;
}

void parse_print(const std::string& s, double dpi, Config& c) {
  const std::string_view v(s);
  const size_t x = v.find_first_of("xX");
  std::string_view unit;
  for (const std::string_view u : {"cm", "mm", "in"})
    if (v.size() > u.size() && v.substr(v.size() - u.size()) == u) unit = u;
  double w = 0, h = 0;
  if (x != std::string::npos && !unit.empty()) {
    w = real(v.substr(0, x), 0, 1e5).value_or(0);
    h = real(v.substr(x + 1, v.size() - x - 1 - unit.size()), 0, 1e5).value_or(0);
  }
  if (!(w > 0) || !(h > 0))
    throw InputError("--print " + s +
                     ": expected WIDTHxHEIGHT and a unit, e.g. 50x35cm, 500x350mm or 20x14in");
  const double per_inch = unit == "cm" ? 2.54 : unit == "mm" ? 25.4 : 1.0;
  const long pw = std::lround(w / per_inch * dpi), ph = std::lround(h / per_inch * dpi);
  if (pw < 16 || ph < 16 || pw > 30000 || ph > 30000)
    throw InputError(fmt::format(
        "--print {} at --dpi {:g} is {}x{} pixels; each side must be 16 to 30000", s, dpi, pw, ph));
  c.width = int(pw);
  c.height = int(ph);
}

}  // namespace panomap
