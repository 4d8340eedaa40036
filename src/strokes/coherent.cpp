#include "strokes/coherent.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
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
        out.push_back(
            {float(k) + offset,
             {{float(x), float(y)}, uint32_t(p), cell * kPerCell + k, w, t, S.classes[nearest]}});
      }
    }
  });
  std::vector<Candidate> all;
  for (auto& r : rows) all.insert(all.end(), r.begin(), r.end());
  std::sort(all.begin(), all.end(), [](const Candidate& a, const Candidate& b) {
    return a.rank != b.rank ? a.rank < b.rank : a.s.id < b.s.id;
  });
  std::vector<SeenSeed> out;
  out.reserve(all.size());
  for (const Candidate& c : all) out.push_back(c.s);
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
                                    const std::vector<uint64_t>& previous) {
  std::vector<SeenSeed> out = seeds;
  std::stable_partition(out.begin(), out.end(), [&](const SeenSeed& s) {
    return std::binary_search(previous.begin(), previous.end(), s.id);
  });
  return out;
}

std::vector<TreeSeed> seeded_trees(const std::vector<SeenSeed>& all, const SeedLooks& previous,
                                   const GBuffer& g, const ToneCuts& cuts,
                                   const Image<float>& depth01, const TreeOptions& o, float keep) {
  const std::vector<SeenSeed> seeds = winners_first(all, previous.ids());
  auto stood = [&](uint64_t id) { return previous.find(id) != nullptr; };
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
  for (const SeenSeed& s : seeds) {
    const uint32_t p = s.pixel;
    // The seed's own class (its nearest DEM vertex's), not its pixel's: a pixel's class at a
    // boundary changes as the seed moves across pixels, and the tree would come and go.
    if (!is_forest(s.cls)) continue;
    const int cx = int(s.pos.x / cell), cy = int(s.pos.y / cell);
    const bool stands = stood(s.id);
    bool free = true;
    for (int y = std::max(0, cy - span); free && y <= std::min(gh - 1, cy + span); ++y)
      for (int x = std::max(0, cx - span); free && x <= std::min(gw - 1, cx + span); ++x)
        for (uint32_t k : grid[size_t(y) * size_t(gw) + size_t(x)]) {
          const Footprint& f = feet[k];
          const float dx = (s.pos.x - f.c.x) / f.r, dy = (s.pos.y - f.c.y) / f.ry;
          const float h = stands && f.stood ? keep : 1.0f;
          if (dx * dx + dy * dy <= h * h) {
            free = false;
            break;
          }
        }
    if (!free) continue;
    const float sc = tree_scale(o, depth01[p]);
    const float r = tree_radius(o, sc), ry = tree_footprint_ry(o, r, g.facing[p]);
    TreeSeed t;
    t.x = s.pos.x;
    t.y = s.pos.y;
    t.distance = g.distance[p];
    t.facing = g.facing[p];
    t.scale = sc;
    t.cls = s.cls;
    const SeedTone* was = previous.find(s.id);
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

StrokeSet seeded_strokes(Class cls, const std::vector<SeenSeed>& all, const SeedLooks& previous,
                         SeedLooks& painted, const FallField& field, const GBuffer& g,
                         const Image<uint8_t>& tone, const ToneCuts& cuts,
                         const Image<float>& depth01, size_t brush_count, const Palette& colors,
                         const StrokeOptions& o, const Haze& haze, uint64_t seed, int cap_px) {
  StrokeSet out;
  if (brush_count == 0 || o.widths_px.empty()) return out;
  const StrokeContext c{cls, field, g, tone, depth01, brush_count, colors, o, haze, seed};
  Image<uint32_t> occupancy(g.width, g.height, 0);
  std::vector<uint8_t> drawn;
  std::vector<Vec2> pos;
  uint32_t owner = 0;
  painted.looks.clear();
  for (const SeenSeed& s : winners_first(all, previous.ids())) {
    if (s.cls != cls || field.class_at(s.pixel) != cls || occupancy[s.pixel]) continue;
    // This frame's fall line from the seed, from its exact position, so the stroke moves with
    // the terrain by fractions of a pixel.
    pos.assign(1, s.pos);
    Vec2 p = s.pos;
    int px = int(s.pixel % uint32_t(g.width)), py = int(s.pixel / uint32_t(g.width));
    while (int(pos.size()) < cap_px && advance(field, g, cls, p, px, py)) pos.push_back(p);
    const SeedTone* was = previous.find(s.id);
    const SeedTone look = was && was->tone != kNoTone ? *was : seed_tone(s, g, cuts);
    const size_t before = out.strokes.size();
    add_stroke(c, pos, s.pixel, s.id, ++owner, occupancy, drawn, out, look.tone);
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
  for (const SeenSeed& s : winners_first(all, previous)) {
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
