// The shapes the vector writers draw: brush profiles, stroke outlines, tree symbols.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "io/vector.h"

namespace panomap {

BrushProfile brush_profile(const Brush& b, int samples) {
  constexpr int kAcross = 64;
  BrushProfile p;
  p.lo.assign(size_t(samples), 0.5f);
  p.hi.assign(size_t(samples), 0.5f);
  float peak = 0, tone_min = 1e9f, tone_max = -1e9f;
  for (int k = 0; k < samples; ++k)
    for (int j = 0; j < kAcross; ++j)
      peak = std::max(peak, b.alpha_at((k + 0.5f) / samples, (j + 0.5f) / kAcross));
  const float threshold = 0.5f * peak;
  for (int k = 0; k < samples; ++k)
    for (int j = 0; j < kAcross; ++j) {
      const float u = (k + 0.5f) / samples, v = (j + 0.5f) / kAcross;
      if (b.alpha_at(u, v) < threshold) continue;
      tone_min = std::min(tone_min, b.tone_at(u, v));
      tone_max = std::max(tone_max, b.tone_at(u, v));
    }
  // A rim only where the tone really falls towards the edges.
  const bool rimmed = !b.tone.empty() && tone_max - tone_min > 0.1f;
  const float core_cut = (tone_min + tone_max) / 2;
  p.core_lo = p.lo;
  p.core_hi = p.hi;
  double sum = 0, core_sum = 0, rim_sum = 0, rim_v = 0;
  int n = 0, core_n = 0, rim_n = 0, rim_rows = 0;
  for (int k = 0; k < samples; ++k) {
    const float u = (k + 0.5f) / samples;
    int first = -1, last = -1, c0 = -1, c1 = -1;
    for (int j = 0; j < kAcross; ++j) {
      const float v = (j + 0.5f) / kAcross, a = b.alpha_at(u, v);
      sum += a;
      if (a < threshold) continue;
      if (first < 0) first = j;
      last = j;
      ++n;
      const float t = b.tone_at(u, v);
      if (rimmed && t < core_cut) {
        rim_sum += t, ++rim_n;
        continue;
      }
      core_sum += t, ++core_n;
      if (c0 < 0) c0 = j;
      c1 = j;
    }
    if (first < 0) continue;
    p.lo[size_t(k)] = float(first) / kAcross;
    p.hi[size_t(k)] = float(last + 1) / kAcross;
    const float mid = (p.lo[size_t(k)] + p.hi[size_t(k)]) / 2;
    p.core_lo[size_t(k)] = c0 >= 0 ? float(c0) / kAcross : mid;
    p.core_hi[size_t(k)] = c0 >= 0 ? float(c1 + 1) / kAcross : mid;
    if (rimmed && c0 >= 0) {
      rim_v +=
          (p.core_lo[size_t(k)] - p.lo[size_t(k)] + p.hi[size_t(k)] - p.core_hi[size_t(k)]) / 2;
      ++rim_rows;
    }
  }
  // The brush's whole alpha over the outline's area: the half-alpha outline at this opacity
  // lays the same ink as the raster painter (its soft edge outside balances the part inside).
  p.mean_alpha = n ? std::min(1.0f, float(sum / n)) : 0;
  if (core_n) p.core_tone = float(core_sum / core_n);
  if (core_n + rim_n) p.mean_tone = float((core_sum + rim_sum) / (core_n + rim_n));
  if (rimmed && rim_n && rim_rows) {
    p.rim = float(rim_v / rim_rows);
    p.rim_tone = float(rim_sum / rim_n);
  } else {
    p.core_lo = p.lo;
    p.core_hi = p.hi;
  }
  return p;
}

BrushProfile half_profile(const BrushProfile& p, bool upper) {
  BrushProfile h = p;
  for (size_t k = 0; k < p.lo.size(); ++k) {
    const float mid = (p.core_lo[k] + p.core_hi[k]) / 2;
    (upper ? h.lo[k] : h.hi[k]) = mid;
    (upper ? h.core_lo[k] : h.core_hi[k]) = mid;
  }
  return h;
}

std::vector<BrushProfile> brush_profiles(const std::vector<Brush>& brushes) {
  std::vector<BrushProfile> out;
  for (const Brush& b : brushes) out.push_back(brush_profile(b));
  return out;
}

namespace {

// A profile's [lo, hi] at u, linearly between its samples.
std::pair<float, float> profile_at(const std::vector<float>& lo, const std::vector<float>& hi,
                                   float u) {
  const float x = std::clamp(u * float(lo.size()) - 0.5f, 0.0f, float(lo.size() - 1));
  const size_t i = size_t(x), j = std::min(i + 1, lo.size() - 1);
  const float f = x - float(i);
  return {lo[i] + (lo[j] - lo[i]) * f, hi[i] + (hi[j] - hi[i]) * f};
}

// Douglas-Peucker: the fewest of the points that keep the line within `tol` pixels, so a
// stroke's outline carries a point per bend, not per pixel step (smaller files, faster PDF).
Ring simplify(const Ring& line, float tol) {
  if (line.size() < 3) return line;
  std::vector<uint8_t> keep(line.size(), 0);
  keep.front() = keep.back() = 1;
  std::vector<std::pair<size_t, size_t>> todo{{0, line.size() - 1}};
  while (!todo.empty()) {
    const auto [a, b] = todo.back();
    todo.pop_back();
    const Vec2 d = line[b] - line[a];
    const float len = std::max(1e-6f, length(d));
    float worst = -1;
    size_t at = a;
    for (size_t i = a + 1; i < b; ++i) {
      const Vec2 q = line[i] - line[a];
      const float dist = std::abs(q.x * d.y - q.y * d.x) / len;
      if (dist > worst) worst = dist, at = i;
    }
    if (worst > tol) {
      keep[at] = 1;
      todo.push_back({a, at});
      todo.push_back({at, b});
    }
  }
  Ring out;
  for (size_t i = 0; i < line.size(); ++i)
    if (keep[i]) out.push_back(line[i]);
  return out;
}

}  // namespace

std::vector<Ring> stroke_outline(const Stroke& st, const BrushProfile& profile, bool core) {
  const std::vector<float>& lo_v = core ? profile.core_lo : profile.lo;
  const std::vector<float>& hi_v = core ? profile.core_hi : profile.hi;
  const std::vector<Vec2>& pos = st.path;
  std::vector<Ring> out;
  if (pos.empty()) return out;
  std::vector<float> arc(pos.size(), 0);
  for (size_t i = 1; i < pos.size(); ++i) arc[i] = arc[i - 1] + length(pos[i] - pos[i - 1]);
  // As the raster painter: u runs over the whole path (visible or not), v across the width.
  const float total = std::max(1.0f, arc.back() + 1.0f), w = st.width, hw = w / 2;
  auto tangent = [&](size_t i) {
    const Vec2 a = pos[i];
    const Vec2 nb =
        i + 1 < pos.size() ? pos[i + 1] : (i > 0 ? a + (a - pos[i - 1]) : a + Vec2{0, 1});
    const Vec2 seg = nb - a;
    const float sl = std::max(1e-3f, length(seg));
    return std::pair{seg * (1.0f / sl), sl};
  };
  for (auto [first, last] : st.runs) {
    if (first >= last) continue;
    Ring left, right;
    auto add = [&](Vec2 c, Vec2 t, float s) {
      const Vec2 n{-t.y, t.x};
      const auto [lo, hi] = profile_at(lo_v, hi_v, (s + 0.5f) / total);
      left.push_back(c + n * (lo * w - hw));
      right.push_back(c + n * (hi * w - hw));
    };
    // Half a step before the first point and after the last, as the painter covers.
    auto [t0, sl0] = tangent(first);
    add(pos[first] - t0 * (0.5f * sl0), t0, arc[first] - 0.5f * sl0);
    for (uint32_t i = first; i < last; ++i) add(pos[i], tangent(i).first, arc[i]);
    auto [t1, sl1] = tangent(last - 1);
    add(pos[last - 1] + t1 * (0.5f * sl1), t1, arc[last - 1] + 0.5f * sl1);
    // Within a fiftieth of the width (a quarter pixel at most): the cut is always inward at a
    // bend or the brush's taper, and a fixed quarter pixel took a third off a 1.5 px core.
    const float tol = std::clamp(0.02f * w, 0.02f, 0.25f);
    Ring ring = simplify(left, tol);
    const Ring r = simplify(right, tol);
    ring.insert(ring.end(), r.rbegin(), r.rend());
    out.push_back(std::move(ring));
  }
  return out;
}

std::vector<Ring> water_outline(const Stroke& st) {
  if (st.path.empty()) return {};
  const float x0 = std::floor(st.path.front().x), x1 = std::floor(st.path.back().x);
  const float yc = std::floor(st.path.front().y) + 0.5f;
  // The raster bar fades linearly across its width: a solid bar half as wide holds the same
  // paint.
  const float h = (st.width / 2 + 0.5f) / 2;
  const float taper = std::min(st.taper_px, (x1 - x0) / 2);
  return {{{x0, yc},
           {x0 + taper, yc - h},
           {x1 - taper, yc - h},
           {x1, yc},
           {x1 - taper, yc + h},
           {x0 + taper, yc + h}}};
}

TreeSymbol tree_symbol(const Brush& b, int rows) {
  constexpr int kAcross = 48;
  TreeSymbol s;
  const float aspect = b.aspect();
  // The samples inside the silhouette (alpha >= 0.5), and the median tone among them.
  std::vector<float> tones;
  double alpha_all = 0;
  for (int r = 0; r < rows; ++r)
    for (int j = 0; j < kAcross; ++j) {
      const float u = (j + 0.5f) / kAcross, v = (r + 0.5f) / rows;
      const float a = b.alpha_at(u, v);
      alpha_all += a;
      if (a >= 0.5f) tones.push_back(b.tone_at(u, v));
    }
  if (tones.empty()) return s;
  std::vector<float> sorted = tones;
  std::nth_element(sorted.begin(), sorted.begin() + long(sorted.size() / 2), sorted.end());
  const float median = sorted[sorted.size() / 2];
  // Row by row, the extent of the silhouette and of its darker part (the brushes are lit from
  // one side, so the darker part is about one run a row).
  Ring sl, sr, dl, dr;
  double tone_sum = 0, tone_light = 0;
  int inside = 0, dark = 0;
  for (int r = 0; r < rows; ++r) {
    const float v = (r + 0.5f) / rows;
    int a0 = -1, a1 = -1, d0 = -1, d1 = -1;
    for (int j = 0; j < kAcross; ++j) {
      const float u = (j + 0.5f) / kAcross;
      if (b.alpha_at(u, v) < 0.5f) continue;
      if (a0 < 0) a0 = j;
      a1 = j;
      if (b.tone_at(u, v) < median) {
        if (d0 < 0) d0 = j;
        d1 = j;
      }
    }
    if (a0 < 0) continue;
    for (int j = a0; j <= a1; ++j) {
      const float t = b.tone_at((j + 0.5f) / kAcross, v);
      tone_sum += t;
      ++inside;
      if (d0 >= 0 && j >= d0 && j <= d1) {
        ++dark;
      } else {
        tone_light += t;
      }
    }
    const float y0 = float(r) / rows * aspect, y1 = float(r + 1) / rows * aspect;
    for (float y : {y0, y1}) {
      sl.push_back({float(a0) / kAcross, y});
      sr.push_back({float(a1 + 1) / kAcross, y});
      if (d0 >= 0) {
        dl.push_back({float(d0) / kAcross, y});
        dr.push_back({float(d1 + 1) / kAcross, y});
      }
    }
  }
  s.mean_tone = float(tone_sum / inside);
  // Coverage kept: the silhouette's opacity carries all of the brush's alpha.
  s.fill_opacity = std::min(1.0f, float(alpha_all / inside));
  // The darker part's overlay brings the light part's tone down to the mean over the whole.
  const float light = inside > dark ? float(tone_light / (inside - dark)) : s.mean_tone;
  const float share = float(dark) / float(inside);
  if (share > 0 && light > 0)
    s.shade_opacity = std::clamp((1 - s.mean_tone / light) / share, 0.0f, 1.0f);
  s.darkening = 1 - s.shade_opacity * share;
  s.silhouette = std::move(sl);
  s.silhouette.insert(s.silhouette.end(), sr.rbegin(), sr.rend());
  s.shade = std::move(dl);
  s.shade.insert(s.shade.end(), dr.rbegin(), dr.rend());
  return s;
}

}  // namespace panomap
