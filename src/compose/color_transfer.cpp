#include "compose/color_transfer.h"

#include <cmath>

#include "core/check.h"

namespace panomap {
namespace {

// Reinhard et al.: RGB -> LMS -> log10 -> l-alpha-beta (decorrelated axes).
std::array<float, 3> rgb_to_lab(Rgb c) {
  auto lg = [](double v) { return std::log10(std::max(v, 1e-4)); };
  double L = lg(0.3811 * c.r + 0.5783 * c.g + 0.0402 * c.b);
  double M = lg(0.1967 * c.r + 0.7244 * c.g + 0.0782 * c.b);
  double S = lg(0.0241 * c.r + 0.1288 * c.g + 0.8444 * c.b);
  return {float((L + M + S) / std::sqrt(3.0)), float((L + M - 2 * S) / std::sqrt(6.0)),
          float((L - M) / std::sqrt(2.0))};
}
Rgb lab_to_rgb(const std::array<float, 3>& v) {
  double a = v[0] / std::sqrt(3.0), b = v[1] / std::sqrt(6.0), c = v[2] / std::sqrt(2.0);
  double L = std::pow(10.0, a + b + c), M = std::pow(10.0, a + b - c),
         S = std::pow(10.0, a - 2 * b);
  return {float(4.4679 * L - 3.5873 * M + 0.1193 * S), float(-1.2186 * L + 2.3809 * M - 0.1624 * S),
          float(0.0497 * L - 0.2439 * M + 1.2045 * S)};
}

}  // namespace

ChannelStats channel_stats(const std::vector<std::array<float, 3>>& px) {
  ChannelStats s;
  if (px.empty()) return s;
  for (const auto& p : px)
    for (int c = 0; c < 3; ++c) s.mean[size_t(c)] += p[size_t(c)];
  for (int c = 0; c < 3; ++c) s.mean[size_t(c)] /= double(px.size());
  for (const auto& p : px)
    for (int c = 0; c < 3; ++c) {
      double d = p[size_t(c)] - s.mean[size_t(c)];
      s.sigma[size_t(c)] += d * d;
    }
  for (int c = 0; c < 3; ++c)
    s.sigma[size_t(c)] = std::sqrt(s.sigma[size_t(c)] / double(px.size()));
  return s;
}

std::vector<std::array<float, 3>> to_space(const Image<Rgba8>& img, TransferSpace space) {
  std::vector<std::array<float, 3>> v(img.size());
  for (size_t i = 0; i < img.size(); ++i) {
    Rgb c = to_rgb(img[i]);
    v[i] = space == TransferSpace::lab ? rgb_to_lab(c) : std::array<float, 3>{c.r, c.g, c.b};
  }
  return v;
}

namespace {
void map_stats(std::vector<std::array<float, 3>>& v, const ChannelStats& from,
               const ChannelStats& to) {
  for (auto& p : v)
    for (size_t k = 0; k < 3; ++k) {
      const double scale = from.sigma[k] > 1e-9 ? to.sigma[k] / from.sigma[k] : 1.0;
      p[k] = float((p[k] - from.mean[k]) * scale + to.mean[k]);
    }
}
}  // namespace

std::vector<std::array<float, 3>> transfer_unclamped(const Image<Rgba8>& source,
                                                     const Image<Rgba8>& target,
                                                     TransferSpace space) {
  auto s = to_space(source, space);
  map_stats(s, channel_stats(s), channel_stats(to_space(target, space)));
  return s;
}

Image<Rgba8> apply_transfer(const Image<Rgba8>& img, const ChannelStats& from,
                            const ChannelStats& to, TransferSpace space) {
  auto v = to_space(img, space);
  map_stats(v, from, to);
  Image<Rgba8> out(img.width(), img.height());
  for (size_t i = 0; i < v.size(); ++i) {
    Rgb c = space == TransferSpace::lab ? lab_to_rgb(v[i]) : Rgb{v[i][0], v[i][1], v[i][2]};
    out[i] = to_rgba8(c, 1.0f);
    out[i].a = img[i].a;
  }
  return out;
}

Image<Rgba8> color_transfer(const Image<Rgba8>& source, const Image<Rgba8>& target,
                            TransferSpace space) {
  PANOMAP_CHECK(!source.empty() && !target.empty());
  return apply_transfer(source, channel_stats(to_space(source, space)),
                        channel_stats(to_space(target, space)), space);
}

void declare_transfer_keys(Keys& keys, TransferSpace& space, std::string& target) {
  // colour transfer (§5)
  keys.choice("transfer.space", space, {{"lab", TransferSpace::lab}, {"rgb", TransferSpace::rgb}},
              "5", "colour transfer statistics space: l-alpha-beta (Reinhard) or RGB (the paper)");
  keys.image_path("transfer.target", target, "5",
                  "target painting for colour transfer (\"\" = none)");
}

}  // namespace panomap
