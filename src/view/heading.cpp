#include "view/heading.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace panomap {

// The automatic viewpoint: of the four compass headings, the one whose framed view fills the
// picture best with its high ground in the background, as panorama painters compose (the
// main range across the back, the main massif in the middle distance or behind, mountains
// rising against the sky, the foreground open): score = fill^2 * exp(high + summits - 1),
// fill = the share of the picture below the sky band that the terrain covers (squared: an
// empty margin beside a deep, narrow view spoils a panorama more than anything), high and
// summits = how far up the terrain's part of the picture the highest 10 % and 0.5 % of the
// cells stand on average (0 at the bottom or cropped, 1 at the top). Near-ties (5 %) go to
// north, then east, west, south: maps are read north-up.
double choose_heading(const Terrain& t, const SurfaceOptions& surface, const CameraOptions& camera,
                      int width, int height) {
  const int w = t.height.width(), h = t.height.height();
  const int step = std::max(1, std::max(w, h) / 128);
  // The high ground (highest 10 % of the sampled cells) and the summits (highest 0.5 %), in
  // framing_points' order.
  std::vector<float> sampled;
  for (int j = 0; j < h; j += step)
    for (int i = 0; i < w; i += step)
      if (t.state(i, j) != CellState::outside) sampled.push_back(t.height(i, j));
  auto quantile = [&](double q) {
    std::vector<float> v = sampled;
    const size_t k = std::min(v.size() - 1, size_t(double(v.size()) * q));
    std::nth_element(v.begin(), v.begin() + long(k), v.end());
    return v[k];
  };
  const float high_ground = quantile(0.9), summit_height = quantile(0.995);
  double best = 0, best_score = -1;
  for (double hd : {0.0, 90.0, 270.0, 180.0}) {
    SurfaceOptions so = surface;
    so.heading_deg = hd;
    CameraOptions co = camera;
    co.heading_deg = hd;
    const std::vector<Vec3> pts = framing_points(t, so, step);
    const Camera cam = make_camera(pts, width, height, co);
    // Coverage on a coarse 48 x 32 lattice of the picture below the sky band.
    constexpr int kGx = 48, kGy = 32;
    std::vector<uint8_t> hit(kGx * kGy, 0);
    const double top = co.sky_band * height;
    for (const Vec3& p : pts) {
      double x, y;
      if (!cam.project(to_d(p), x, y) || x < 0 || x >= width || y < top || y >= height) continue;
      hit[size_t(int((y - top) / (height - top) * kGy) * kGx + int(x / width * kGx))] = 1;
    }
    const double fill = double(std::count(hit.begin(), hit.end(), 1)) / double(hit.size());
    // How far back the high ground and the summits stand: 1 at the top of the terrain's part
    // of the picture, 0 at the bottom or cropped off. Berann and Niehues put the main range
    // across the back and the main massif in the middle distance or behind, never in the
    // foreground corner.
    auto far_share = [&](float above) {
      double sum = 0;
      int count = 0;
      for (size_t q = 0; q < sampled.size(); ++q) {
        if (sampled[q] < above) continue;
        ++count;
        double x, y;
        if (!cam.project(to_d(pts[q]), x, y) || x < 0 || x >= width || y >= height) continue;
        sum += std::clamp(1.0 - (y - top) / (height - top), 0.0, 1.0);
      }
      return count ? sum / count : 0.5;
    };
    const double high_far = far_share(high_ground), summit_far = far_share(summit_height);
    const double score = fill * fill * std::exp(high_far + summit_far - 1);
    spdlog::debug("heading {}: fill {:.3f}, high ground {:.3f}, summits {:.3f}, score {:.3f}", hd,
                  fill, high_far, summit_far, score);
    if (score > best_score * 1.05) {
      best_score = score;
      best = hd;
    }
  }
  return best;
}

}  // namespace panomap
