#include "io/progress.h"

#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace panomap {
namespace {

// Each stage's typical share of a poster render, for the ETA.
double weight(const std::string& n) {
  static const std::map<std::string, double> w = {
      {"dem", .06},        {"classes", .01},   {"surface", .03}, {"bvh", .02},     {"light", .01},
      {"gbuffer", .23},    {"smoothing", .03}, {"field", .03},   {"base", .03},    {"tones", .01},
      {"fall_lines", .18}, {"strokes", .25},   {"water", .01},   {"compose", .03}, {"write", .08}};
  auto it = w.find(n);
  return it == w.end() ? 0.0 : it->second;
}

}  // namespace

Progress::Progress(bool quiet)
    : quiet_(quiet), tty_(isatty(2) != 0), start_(Clock::now()), last_(start_) {}

Progress::~Progress() {
  if (tty_ && !quiet_ && drawn_) std::fputs("\n", stderr);
}

void Progress::stage(const std::string& name) {
  const auto now = Clock::now();
  const double s = std::chrono::duration<double>(now - last_).count();
  stages_.push_back({name, s});
  last_ = now;
  done_ += weight(name);
  if (observer_) observer_(name, std::min(1.0, done_));
  if (quiet_) return;
  if (!tty_) {
    spdlog::info("{:<14} {:7.2f} s", name, s);
    return;
  }
  const double elapsed = total();
  const double eta = done_ > 0 ? elapsed / done_ * std::max(0.0, 1 - done_) : 0;
  const int width = 30, fill = int(std::lround(std::min(1.0, done_) * width));
  std::fprintf(stderr, "\r[%s%s] %-12s %6.1f s  ETA %5.1f s ",
               std::string(size_t(fill), '#').c_str(),
               std::string(size_t(width - fill), '.').c_str(), name.c_str(), elapsed, eta);
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::beside(const std::string& name, double seconds) {
  stages_.push_back({name, seconds});
  done_ += weight(name);
  if (!quiet_ && !tty_) spdlog::info("{:<14} {:7.2f} s, beside the others", name, seconds);
}

double Progress::total() const {
  return std::chrono::duration<double>(Clock::now() - start_).count();
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;
}

}  // namespace panomap
