#include "strokes/coherent.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numeric>

#include "core/hash.h"

namespace panomap {
namespace {

constexpr uint64_t kPerCell = 4096;  // seeds a cell can hold; ids are cell * kPerCell + rank

// The R2 sequence (Roberts 2018): the first n points of it are spread evenly for every n, so
// a cell's seeds stay well apart however many a frame takes.
Vec2 r2(uint64_t k, float ox, float oy) {
  const double a = 0.7548776662466927, b = 0.5698402909980532;
  const double u = ox + a * double(k + 1), v = oy + b * double(k + 1);
  return {float(u - std::floor(u)), float(v - std::floor(v))};
}

struct Candidate {
  float rank;  // rank in the cell plus the cell's own offset: the priority
  SeenSeed s;
};

}  // namespace

std::vector<SeenSeed> seen_seeds(const Surface& S, const Camera& cam, const GBuffer& g,
                                 double per_px, uint64_t seed) {
  const size_t nv = S.position.size();
  std::vector<Vec2> img(nv);
  std::vector<uint8_t> front(nv, 0);
  tbb::parallel_for(size_t(0), nv, [&](size_t v) {
    double x = 0, y = 0;
    if (S.state[v] != CellState::outside && cam.project(to_d(S.position[v]), x, y)) {
      img[v] = {float(x), float(y)};
      front[v] = 1;
    }
  });
  const int cw = S.width - 1, ch = S.height - 1;
  std::vector<std::vector<Candidate>> rows(size_t(std::max(0, ch)));
  tbb::parallel_for(0, ch, [&](int j) {
    std::vector<Candidate>& out = rows[size_t(j)];
    for (int i = 0; i < cw; ++i) {
      const size_t a = S.index(i, j), b = S.index(i + 1, j), c = S.index(i + 1, j + 1),
                   d = S.index(i, j + 1);
      if (!front[a] || !front[b] || !front[c] || !front[d]) continue;
      const float x0 = std::min({img[a].x, img[b].x, img[c].x, img[d].x});
      const float x1 = std::max({img[a].x, img[b].x, img[c].x, img[d].x});
      const float y0 = std::min({img[a].y, img[b].y, img[c].y, img[d].y});
      const float y1 = std::max({img[a].y, img[b].y, img[c].y, img[d].y});
      if (x1 < 0 || y1 < 0 || x0 >= float(g.width) || y0 >= float(g.height)) continue;
      // The quad's area in the picture (shoelace; either winding).
      const double area = 0.5 * std::abs(double(img[a].x - img[c].x) * (img[b].y - img[d].y) -
                                         double(img[b].x - img[d].x) * (img[a].y - img[c].y));
      const uint64_t cell = uint64_t(j) * uint64_t(cw) + uint64_t(i);
      // A fraction of a seed is taken or not by the cell's own draw, so far cells smaller
      // than a pixel are thinned without a per-frame coin toss.
      const double want = area * per_px + hash_float(seed, cell, 21);
      const uint64_t n = std::min<uint64_t>(kPerCell, uint64_t(std::max(0.0, want)));
      const float ox = hash_float(seed, cell, 22), oy = hash_float(seed, cell, 23);
      const float offset = hash_float(seed, cell, 24);
      const Vec3 pa = S.position[a], pb = S.position[b], pc = S.position[c], pd = S.position[d];
      for (uint64_t k = 0; k < n; ++k) {
        const Vec2 uv = r2(k, ox, oy);
        const Vec3 w =
            (pa * (1 - uv.x) + pb * uv.x) * (1 - uv.y) + (pd * (1 - uv.x) + pc * uv.x) * uv.y;
        double x = 0, y = 0;
        if (!cam.project(to_d(w), x, y)) continue;
        const int px = int(std::floor(x)), py = int(std::floor(y));
        if (px < 0 || py < 0 || px >= g.width || py >= g.height) continue;
        const size_t p = g.flags.index(px, py);
        if (!g.is_terrain(p)) continue;
        // Hidden behind nearer terrain: farther than the depth there, by the G-buffer's own
        // continuity rule (two pixels' worth).
        const Vec3d e = to_d(w) - cam.eye;
        const float t = float(std::sqrt(dot(e, e)));
        if (t - g.distance[p] > 2 * g.jump_per_px * g.distance[p]) continue;
        const size_t nearest = uv.y < 0.5f ? (uv.x < 0.5f ? a : b) : (uv.x < 0.5f ? d : c);
        out.push_back({float(k) + offset,
                       {{float(x), float(y)},
                        uint32_t(p),
                        cell * kPerCell + k,
                        w,
                        {float(i) + uv.x, float(j) + uv.y},
                        t,
                        S.classes[nearest]}});
      }
    }
  });
  std::vector<Candidate> all;
  for (auto& r : rows) all.insert(all.end(), r.begin(), r.end());
  // Ids are unique, so the order is total and a parallel sort gives the one answer.
  tbb::parallel_sort(all.begin(), all.end(), [](const Candidate& a, const Candidate& b) {
    return a.rank != b.rank ? a.rank < b.rank : a.s.id < b.s.id;
  });
  std::vector<SeenSeed> out(all.size());
  tbb::parallel_for(size_t(0), all.size(), [&](size_t k) { out[k] = all[k].s; });
  return out;
}

SeedTone seed_tone(const SeenSeed& s, const GBuffer& g, const ToneCuts& cuts) {
  const double fx = s.pos.x - 0.5, fy = s.pos.y - 0.5;
  const int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
  struct Tap {
    size_t q;
    double w;
  };
  std::array<Tap, 4> taps{};
  int n = 0;
  double shade = 0, wsum = 0;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      const int x = x0 + i, y = y0 + j;
      if (x < 0 || y < 0 || x >= g.width || y >= g.height) continue;
      const size_t q = g.flags.index(x, y);
      if (!g.is_terrain(q) || !g.continuous(q, s.pixel)) continue;
      const double w = (i ? fx - x0 : 1 - (fx - x0)) * (j ? fy - y0 : 1 - (fy - y0));
      taps[size_t(n++)] = {q, w};
      shade += g.in_shade(q) ? w : 0;
      wsum += w;
    }
  SeedTone out;
  out.shade = wsum > 1e-6 ? shade > 0.5 * wsum : g.in_shade(s.pixel);
  double lum = 0, lw = 0;
  for (int k = 0; k < n; ++k)
    if (g.in_shade(taps[size_t(k)].q) == out.shade) {
      lum += taps[size_t(k)].w * g.luminance[taps[size_t(k)].q];
      lw += taps[size_t(k)].w;
    }
  const float l = lw > 1e-6 ? float(lum / lw) : g.luminance[s.pixel];
  // Ties in luminance (shade without occlusion is one value) fall to the distance, the
  // seed's own.
  out.tone = tone_of(cuts, s.cls, out.shade, {l, s.distance, 0});
  return out;
}

std::vector<uint64_t> SeedLooks::ids() const {
  std::vector<uint64_t> v;
  v.reserve(looks.size());
  for (const auto& [id, look] : looks) v.push_back(id);
  return v;
}

const SeedTone* SeedLooks::find(uint64_t id) const {
  const auto it = std::lower_bound(looks.begin(), looks.end(), id,
                                   [](const auto& a, uint64_t b) { return a.first < b; });
  return it != looks.end() && it->first == id ? &it->second : nullptr;
}

void SeedLooks::sort() {
  std::sort(looks.begin(), looks.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
}

std::vector<SeenSeed> winners_first(const std::vector<SeenSeed>& seeds,
                                    const std::vector<uint64_t>& previous,
                                    const std::function<bool(Class)>& of_class, size_t* winners) {
  // Each seed's lot looked up in parallel (the binary searches are the cost), then the two
  // groups copied out in order.
  enum : uint8_t { kLeftOut, kWinner, kRest };
  std::vector<uint8_t> lot(seeds.size());
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, seeds.size(), 4096), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t k = r.begin(); k < r.end(); ++k) {
          const SeenSeed& s = seeds[k];
          lot[k] = of_class && !of_class(s.cls)                                 ? kLeftOut
                   : std::binary_search(previous.begin(), previous.end(), s.id) ? kWinner
                                                                                : kRest;
        }
      });
  std::vector<SeenSeed> out;
  out.reserve(size_t(std::count_if(lot.begin(), lot.end(), [](uint8_t l) { return l; })));
  for (uint8_t want : {kWinner, kRest}) {
    if (want == kRest && winners) *winners = out.size();
    for (size_t k = 0; k < seeds.size(); ++k)
      if (lot[k] == want) out.push_back(seeds[k]);
  }
  return out;
}

std::vector<TreeSeed> seeded_trees(const std::vector<SeenSeed>& all, const SeedLooks& previous,
                                   const GBuffer& g, const ToneCuts& cuts,
                                   const Image<float>& depth01, const TreeOptions& o, float keep) {
  // Open woodland (issue 40), as the still's tree_seeds: shrub with a canopy cover under 100 %
  // grows scattered trees, drawn as evergreens and thinned to the cover (thin_by_tree_cover).
  // Without a canopy cover, shrub grows bushes (TreeOptions::bush_density), as the still's.
  const bool woodland = !g.tree_cover.empty();
  const bool bushes = !woodland && grows_bushes(o);
  auto grows = [&](Class c) { return is_forest(c) || ((woodland || bushes) && c == Class::shrub); };
  auto sparse = [&](uint32_t p) {
    return bushes || (g.tree_cover[p] > 0 && g.tree_cover[p] < 100);
  };
  size_t winners = 0;  // the first `winners` seeds are the last frame's trees
  const std::vector<SeenSeed> seeds = winners_first(all, previous.ids(), grows, &winners);
  // Algorithm 2's test in continuous image coordinates: a seed is refused when it lies in an
  // earlier tree's footprint ellipse. On a pixel raster the outcome of a near conflict would
  // flip as the seeds' pixels change from frame to frame, and every flip cascades down the
  // order; continuous, it flips only when the two seeds' own geometry crosses the boundary.
  const float reach = tree_radius(o, 1.0f);  // the largest footprint (scale <= 1)
  const float cell = std::max(1.0f, reach);
  const int gw = int(std::ceil(float(g.width) / cell)) + 1;
  const int gh = int(std::ceil(float(g.height) / cell)) + 1;
  std::vector<std::vector<uint32_t>> grid(size_t(gw) * size_t(gh));
  struct Footprint {
    Vec2 c;
    float r, ry;
    bool stood;
  };
  std::vector<Footprint> feet;
  std::vector<TreeSeed> out;
  const int span = int(std::ceil(reach / cell));
  for (size_t k = 0; k < seeds.size(); ++k) {
    const SeenSeed& s = seeds[k];
    const uint32_t p = s.pixel;
    // The seed's own class (its nearest DEM vertex's), not its pixel's: a pixel's class at a
    // boundary changes as the seed moves across pixels, and the tree would come and go.
    if (!grows(s.cls) || (s.cls == Class::shrub && !sparse(p))) continue;
    const int cx = int(s.pos.x / cell), cy = int(s.pos.y / cell);
    const bool stands = k < winners;
    bool free = true;
    for (int y = std::max(0, cy - span); free && y <= std::min(gh - 1, cy + span); ++y)
      for (int x = std::max(0, cx - span); free && x <= std::min(gw - 1, cx + span); ++x)
        for (uint32_t e : grid[size_t(y) * size_t(gw) + size_t(x)]) {
          const Footprint& f = feet[e];
          const float dx = (s.pos.x - f.c.x) / f.r, dy = (s.pos.y - f.c.y) / f.ry;
          const float h = stands && f.stood ? keep : 1.0f;
          if (dx * dx + dy * dy <= h * h) {
            free = false;
            break;
          }
        }
    if (!free) continue;
    const bool bush = bushes && s.cls == Class::shrub;
    const float sc = tree_scale(o, depth01[p]) * (bush ? float(o.bush_scale) : 1.0f);
    const float r = tree_radius(o, sc), ry = tree_footprint_ry(o, r, g.facing[p]);
    TreeSeed t;
    t.x = s.pos.x;
    t.y = s.pos.y;
    t.distance = g.distance[p];
    t.facing = g.facing[p];
    t.scale = sc;
    t.cls = s.cls == Class::shrub && !bush ? Class::evergreen : s.cls;
    const SeedTone* was = stands ? previous.find(s.id) : nullptr;
    const SeedTone look = was && was->tone != kNoTone ? *was : seed_tone(s, g, cuts);
    t.tone = look.tone;
    t.shade = look.shade;
    t.index = uint32_t(out.size());
    t.id = s.id;
    out.push_back(t);
    grid[size_t(std::min(gh - 1, cy)) * size_t(gw) + size_t(std::min(gw - 1, cx))].push_back(
        uint32_t(feet.size()));
    feet.push_back({s.pos, r, ry, stands});
  }
  return out;
}

namespace {

// The unit downhill direction at grid point q, in grid steps per metre (x along i, y along j),
// from the flat gradient at the cell's corners, bilinear (its +y is north, -j). False where
// the slope is below 1e-4 (flat: the direction is noise, as in the G-buffer).
bool downhill(const Surface& S, Vec2 q, Vec2& dir) {
  auto slope = [&](size_t v) {
    const Vec3 g = flat_gradient(S.elevation, S.width, S.height, S.dx, S.dy,
                                 int(v % size_t(S.width)), int(v / size_t(S.width)));
    return Vec2{g.x, -g.y};
  };
  const Vec2 gm = bilerp<Vec2>(S, cell_of(S, q.x, q.y), slope);
  const float len = length(gm);
  if (len < 1e-4f) return false;
  dir = {float(-gm.x / len / S.dx), float(-gm.y / len / S.dy)};
  return true;
}

}  // namespace

void surface_fall_line(const Surface& S, Vec2 q, Class cls, double length_m, double step_m,
                       const std::function<bool(Vec2)>& visit) {
  if (!visit(q) || S.width < 2 || S.height < 2 || step_m <= 0) return;
  const float h = float(step_m);
  auto on = [&](Vec2 p) {
    if (p.x < 0 || p.y < 0 || p.x > float(S.width - 1) || p.y > float(S.height - 1)) return false;
    const size_t v = S.index(int(p.x + 0.5f), int(p.y + 0.5f));
    return S.classes[v] == cls && S.state[v] != CellState::outside;
  };
  const int steps = int(std::ceil(length_m / step_m));
  for (int k = 0; k < steps; ++k) {
    Vec2 k1, k2, k3, k4;
    if (!downhill(S, q, k1) || !downhill(S, q + k1 * (h / 2), k2) ||
        !downhill(S, q + k2 * (h / 2), k3) || !downhill(S, q + k3 * h, k4))
      return;
    q = q + (k1 + k2 * 2 + k3 * 2 + k4) * (h / 6);
    if (!on(q) || !visit(q)) return;
  }
}

std::vector<Vec2> surface_fall_line(const Surface& S, Vec2 start, Class cls, double length_m,
                                    double step_m) {
  std::vector<Vec2> line;
  surface_fall_line(S, start, cls, length_m, step_m, [&](Vec2 q) {
    line.push_back(q);
    return true;
  });
  return line;
}

bool LineProjection::add(Vec2 grid) {
  if (int(pos.size()) >= cap_px) return false;
  const Vec3 w =
      bilerp<Vec3>(S, cell_of(S, grid.x, grid.y), [&](size_t v) { return S.position[v]; });
  double x = 0, y = 0;
  if (!cam.project(to_d(w), x, y)) return false;
  const int px = int(std::floor(x)), py = int(std::floor(y));
  if (px < 0 || py < 0 || px >= g.width || py >= g.height) return false;
  const size_t p = g.flags.index(px, py);
  if (!g.is_terrain(p)) return false;
  const Vec3d e = to_d(w) - cam.eye;
  if (float(std::sqrt(dot(e, e))) - g.distance[p] > 2 * g.jump_per_px * g.distance[p]) return false;
  const Vec2 cur{float(x), float(y)};
  if (pos.empty()) {
    pos.push_back(last_ = cur);
    return true;
  }
  // Points every pixel of arc length, as the image-space paths step.
  const Vec2 d = cur - last_;
  const float seg = length(d);
  float at = 1 - carry_;
  while (at <= seg && int(pos.size()) < cap_px) {
    pos.push_back(last_ + d * (at / seg));
    at += 1;
  }
  carry_ = seg - (at - 1);
  last_ = cur;
  return int(pos.size()) < cap_px;
}

std::vector<Vec2> project_surface_line(const Surface& S, const std::vector<Vec2>& line,
                                       const Camera& cam, const GBuffer& g, int cap_px) {
  LineProjection lp{S, cam, g, cap_px};
  for (Vec2 q : line)
    if (!lp.add(q)) break;
  return std::move(lp.pos);
}

namespace {

// Occupancy in continuous image coordinates (§4.3's footprints as discs of the stroke's
// width less its overlap): on a pixel raster a near conflict flips as the strokes move by
// fractions of a pixel, and the stroke comes and goes; continuous, it flips only when the two
// strokes' own geometry crosses. Two discs of pixels conflict where they share a pixel, about
// where their lens holds a pixel's area: at a reach of r1 + r2 less about half a pixel (and
// 0.56 for two single pixels, whose conflict area is one pixel), which keeps the raster's
// density. No hysteresis: with the last frame's winners first, the footprints a stroke meets
// are the ones it met, so a still camera repeats its strokes exactly; a smaller reach between
// strokes that stood would lengthen them frame after frame.
class DiscOccupancy {
 public:
  DiscOccupancy(int width, int height, float reach)
      : cell_(std::max(1.0f, 2 * reach)),
        gw_(int(std::ceil(float(width) / cell_)) + 1),
        gh_(int(std::ceil(float(height) / cell_)) + 1),
        grid_(size_t(gw_) * size_t(gh_)) {}
  bool free(Vec2 p, float r) const {
    const int cx = cell_x(p.x), cy = cell_y(p.y);
    for (int y = std::max(0, cy - 1); y <= std::min(gh_ - 1, cy + 1); ++y)
      for (int x = std::max(0, cx - 1); x <= std::min(gw_ - 1, cx + 1); ++x)
        for (uint32_t k : grid_[size_t(y) * size_t(gw_) + size_t(x)]) {
          const Disc& d = discs_[k];
          const float reach = std::max(0.56f, r + d.r - 0.45f);
          const Vec2 e = p - d.c;
          if (dot(e, e) < reach * reach) return false;
        }
    return true;
  }
  void add(Vec2 p, float r) {
    grid_[size_t(cell_y(p.y)) * size_t(gw_) + size_t(cell_x(p.x))].push_back(
        uint32_t(discs_.size()));
    discs_.push_back({p, r});
  }

 private:
  struct Disc {
    Vec2 c;
    float r;
  };
  int cell_x(float x) const { return std::clamp(int(x / cell_), 0, gw_ - 1); }
  int cell_y(float y) const { return std::clamp(int(y / cell_), 0, gh_ - 1); }
  float cell_;
  int gw_, gh_;
  std::vector<std::vector<uint32_t>> grid_;
  std::vector<Disc> discs_;
};

}  // namespace

StrokeSet seeded_strokes(Class cls, const std::vector<SeenSeed>& all, const SeedLooks& previous,
                         SeedLooks& painted, const Surface& surface, const Camera& camera,
                         const FallField& field, const GBuffer& g, const Image<uint8_t>& tone,
                         const ToneCuts& cuts, const Image<float>& depth01, size_t brush_count,
                         const Palette& colors, const StrokeOptions& o, const Haze& haze,
                         uint64_t seed, int cap_px, const Image<uint8_t>* height,
                         Vec2 toward_light) {
  StrokeSet out;
  if (brush_count == 0 || o.widths_px.empty()) return out;
  const StrokeContext c{cls,    field, g,    tone, depth01, brush_count,
                        colors, o,     haze, seed, height,  toward_light};
  float widest = 1;
  for (double w : o.widths_px) widest = std::max(widest, float(w - o.overlap_px));
  DiscOccupancy occupancy(g.width, g.height, widest / 2);
  std::vector<uint8_t> drawn;
  painted.looks.clear();
  const double cell_m = std::min(surface.dx, surface.dy);
  uint32_t owner = 0;
  for (const SeenSeed& s : winners_first(all, previous.ids(), [&](Class k) { return k == cls; })) {
    if (field.class_at(s.pixel) != cls) continue;
    const float r = std::max(0.5f, float(stroke_width(o, seed, s.id) - o.overlap_px) / 2);
    if (!occupancy.free(s.pos, 0.45f)) continue;  // the seed lies under a stroke
    // The fall line on the surface, twice cap_px at the seed's distance (foreshortened, it
    // projects shorter; the cap applies in the picture), in steps of a quarter cell (or half
    // a pixel, where cells are smaller).
    const double m_per_px = double(s.distance) / camera.focal_px;
    LineProjection lp{surface, camera, g, cap_px};
    surface_fall_line(surface, s.grid, cls, 2 * cap_px * m_per_px,
                      std::max(0.25 * cell_m, 0.5 * m_per_px), [&](Vec2 q) { return lp.add(q); });
    std::vector<Vec2> pos = std::move(lp.pos);
    if (pos.empty()) continue;
    pos[0] = s.pos;
    // A stroke never blocks itself: test every point first, drop the specks, then mark.
    drawn.assign(pos.size(), 0);
    for (size_t i = 0; i < pos.size(); ++i) drawn[i] = occupancy.free(pos[i], r);
    drop_specks(drawn, o.min_run_px);
    ++owner;
    for (size_t i = 0; i < pos.size(); ++i)
      if (drawn[i]) {
        occupancy.add(pos[i], r);
        out.footprints.push_back({pos[i].x, pos[i].y, r, owner});
      }
    const SeedTone* was = previous.find(s.id);
    const SeedTone look = was && was->tone != kNoTone ? *was : seed_tone(s, g, cuts);
    const size_t before = out.strokes.size();
    append_stroke(c, std::move(pos), drawn, s.pixel, s.id, out, look.tone, look.shade ? 1 : 0);
    if (out.strokes.size() > before) painted.looks.push_back({s.id, look});
  }
  painted.sort();
  return out;
}

StrokeSet seeded_water(const std::vector<SeenSeed>& all, const std::vector<uint64_t>& previous,
                       const GBuffer& g, const WaterTones& tones, const WaterOptions& o,
                       uint64_t seed) {
  StrokeSet out;
  if (tones.pixels == 0) return out;
  const int half = std::max(1, int(std::lround(o.row_spacing_px / 2)));
  Image<uint8_t> taken(g.width, g.height, 0);  // rows of earlier dashes
  for (const SeenSeed& s :
       winners_first(all, previous, [](Class k) { return k == Class::water; })) {
    if (s.cls != Class::water) continue;
    const float len =
        float(o.min_length_px + (o.max_length_px - o.min_length_px) * hash_float(seed, s.id, 8));
    const int xa = std::max(0, int(std::floor(s.pos.x - len / 2)));
    const int xb = std::min(g.width, int(std::ceil(s.pos.x + len / 2)));
    const int y = int(std::floor(s.pos.y));
    bool free = true;
    for (int yy = std::max(0, y - half); free && yy <= std::min(g.height - 1, y + half); ++yy)
      for (int x = xa; x < xb; ++x)
        if (taken(x, yy)) {
          free = false;
          break;
        }
    if (!free) continue;
    for (int x = xa; x < xb; ++x) taken(x, y) = 1;
    Stroke st;
    st.id = s.id;
    st.cls = Class::water;
    st.path = {{s.pos.x - len / 2, s.pos.y}, {s.pos.x + len / 2, s.pos.y}};
    st.runs = {{0u, 2u}};
    st.width = float(std::max(1.0, o.width_px));
    st.opacity = float(o.opacity);
    st.taper_px = std::max(1.0f, len * 0.25f);
    st.color = tones.at(g.luminance[s.pixel]);
    out.strokes.push_back(std::move(st));
  }
  return out;
}

}  // namespace panomap
