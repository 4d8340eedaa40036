#include "compose/flicker.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <cmath>
#include <utility>

#include "core/check.h"

namespace panomap {
namespace {

using Sum = std::pair<double, int64_t>;
Sum add(Sum a, Sum b) {
  return {a.first + b.first, a.second + b.second};
}
double dn(const Rgba8& p, double r, double g, double b) {
  return (std::abs(p.r - r) + std::abs(p.g - g) + std::abs(p.b - b)) / 3.0;
}

}  // namespace

Flicker flicker(const FrameView& prev, const FrameView& next, double tol, Image<uint8_t>* error) {
  if (error) *error = Image<uint8_t>(next.picture.width(), next.picture.height(), 0);
  const Image<Rgba8>&a = prev.picture, &b = next.picture;
  const Camera &ca = prev.camera, &cb = next.camera;
  const Sum s = tbb::parallel_reduce(
      tbb::blocked_range<int>(0, b.height()), Sum{0, 0},
      [&](const tbb::blocked_range<int>& rows, Sum acc) {
        for (int y = rows.begin(); y < rows.end(); ++y)
          for (int x = 0; x < b.width(); ++x) {
            const float t = next.distance(x, y);
            if (!std::isfinite(t)) continue;
            const Vec3d X = cb.eye + cb.ray(x + 0.5, y + 0.5) * double(t);
            double u = 0, v = 0;
            if (!ca.project(X, u, v)) continue;
            const int iu = int(std::floor(u)), iv = int(std::floor(v));
            if (iu < 0 || iv < 0 || iu >= a.width() || iv >= a.height()) continue;
            const Vec3d d = X - ca.eye;
            const double ta = std::sqrt(dot(d, d));
            if (std::abs(double(prev.distance(iu, iv)) - ta) > tol * ta) continue;  // hidden
            // Bilinear over the neighbours that see the same surface.
            const double fu = u - 0.5, fv = v - 0.5;
            const int x0 = int(std::floor(fu)), y0 = int(std::floor(fv));
            const Rgba8 q = b(x, y);
            double c[3] = {0, 0, 0}, wsum = 0;
            for (int j = 0; j < 2; ++j)
              for (int i = 0; i < 2; ++i) {
                const int xx = x0 + i, yy = y0 + j;
                if (xx < 0 || yy < 0 || xx >= a.width() || yy >= a.height()) continue;
                if (std::abs(double(prev.distance(xx, yy)) - ta) > tol * ta) continue;
                const double w = (i ? fu - x0 : 1 - (fu - x0)) * (j ? fv - y0 : 1 - (fv - y0));
                const Rgba8 p = a(xx, yy);
                c[0] += w * p.r;
                c[1] += w * p.g;
                c[2] += w * p.b;
                wsum += w;
              }
            if (wsum <= 1e-6) continue;
            const double e = dn(q, c[0] / wsum, c[1] / wsum, c[2] / wsum);
            if (error) (*error)(x, y) = uint8_t(std::min(255.0, e));
            acc.first += e;
            ++acc.second;
          }
        return acc;
      },
      add);
  return {s.second ? s.first / double(s.second) : 0.0, s.second};
}

double mean_difference(const Image<Rgba8>& a, const Image<Rgba8>& b) {
  PANOMAP_CHECK(a.width() == b.width() && a.height() == b.height());
  const Sum s = tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, a.size()), Sum{0, 0},
      [&](const tbb::blocked_range<size_t>& r, Sum acc) {
        for (size_t i = r.begin(); i < r.end(); ++i)
          acc.first +=
              (std::abs(a[i].r - b[i].r) + std::abs(a[i].g - b[i].g) + std::abs(a[i].b - b[i].b)) /
              3.0;
        acc.second += int64_t(r.size());
        return acc;
      },
      add);
  return s.second ? s.first / double(s.second) : 0.0;
}

}  // namespace panomap
