#include "strokes/fall_lines.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <bit>
#include <set>

#include "synthetic.h"

namespace panomap {
using namespace test;

namespace {

// A cone seen from straight above: downhill is radially outward in the image.
GBuffer cone_gbuffer(int w, int h) {
  GBuffer g = blank_gbuffer(w, h);
  const float cx = w / 2.0f, cy = h / 2.0f;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      Vec2 d{x + 0.5f - cx, y + 0.5f - cy};
      float r = length(d);
      g.gradient(x, y) = r > 0 ? d * (1 / r) : Vec2{0, 0};
      g.elevation(x, y) = -r;
    }
  return g;
}

// Converging and diverging flow, two classes: a harder case for pruning.
GBuffer wavy_gbuffer(int w, int h) {
  GBuffer g = blank_gbuffer(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float a = 1.3f + 0.8f * std::sin(x / 9.0f) * std::cos(y / 13.0f);
      g.gradient(x, y) = {std::cos(a), std::sin(a)};
      g.elevation(x, y) = -(std::cos(1.3f) * x + std::sin(1.3f) * y) + 3 * std::sin(x / 9.0f);
      if ((x / 40 + y / 50) % 2) g.classes(x, y) = Class::snow;
    }
  return g;
}

FallLineOptions caps(int len) {
  FallLineOptions o;
  o.max_length[size_t(Class::rock)] = len;
  o.max_length[size_t(Class::snow)] = len;
  return o;
}

}  // namespace

TEST(FallLines, RadialOnAConeFromAbove) {
  GBuffer g = cone_gbuffer(240, 240);
  FallField f = fall_field(g.gradient, g, g.classes, 0);
  FallLines lines = fall_lines(f, g.elevation, g, caps(60));
  double sum = 0;
  int n = 0;
  for (size_t k = 0; k < lines.count(); ++k) {
    if (lines.length(k) < 10) continue;
    std::vector<Vec2> p = path_positions(f, g, lines.path(k));
    Vec2 dir = p.back() - p.front();
    Vec2 mid = (p.front() + p.back()) * 0.5f - Vec2{120, 120};
    if (length(mid) < 5) continue;
    double c = dot(dir, mid) / (length(dir) * length(mid));
    sum += rad2deg(std::acos(std::clamp(c, -1.0, 1.0)));
    ++n;
  }
  ASSERT_GT(n, 100);
  EXPECT_LT(sum / n, 2.0);
}

TEST(FallLines, DisjointCoveringSortedConnected) {
  GBuffer g = wavy_gbuffer(230, 170);
  for (int x = 0; x < 230; ++x) g.flags(x, 0) = kSky;  // some sky, not covered
  FallField f = fall_field(g.gradient, g, g.classes, 2);
  FallLineOptions o = caps(50);
  o.block_px = 40;  // blocks of 40, seams to join across both ways
  FallLines lines = fall_lines(f, g.elevation, g, o);
  Image<int> cover(230, 170, 0);
  for (size_t k = 0; k < lines.count(); ++k) {
    auto p = lines.path(k);
    ASSERT_GE(p.size(), 1u);
    ASSERT_LE(p.size(), 50u);
    if (k > 0) {
      ASSERT_LE(lines.length(k), lines.length(k - 1)) << "sorted longest first";
    }
    const Class c = g.classes[p[0]];
    for (size_t i = 0; i < p.size(); ++i) {
      cover[p[i]]++;
      ASSERT_EQ(g.classes[p[i]], c) << "a path stays in its class";
      if (i > 0) {
        int dx = int(p[i] % 230) - int(p[i - 1] % 230), dy = int(p[i] / 230) - int(p[i - 1] / 230);
        ASSERT_TRUE(std::max(std::abs(dx), std::abs(dy)) == 1) << "8-connected chain";
      }
    }
  }
  for (size_t i = 0; i < cover.size(); ++i) ASSERT_EQ(cover[i], g.is_terrain(i) ? 1 : 0) << i;
}

// A plain reference of the same rule: trace every pixel's raw path first (Algorithm 1), then
// prune upstream-first, first arrival keeps a pixel.
TEST(FallLines, MatchesAPlainReferenceOn200x200) {
  GBuffer g = wavy_gbuffer(200, 200);
  FallField f = fall_field(g.gradient, g, g.classes, 1);
  const int L = 40;
  FallLineOptions o = caps(L);
  o.block_px = 256;  // one block: no seams
  FallLines lines = fall_lines(f, g.elevation, g, o);
  std::vector<std::vector<uint32_t>> raw(g.flags.size());
  for (uint32_t p = 0; p < raw.size(); ++p) {
    int x = int(p % 200), y = int(p / 200);
    Vec2 pos{x + 0.5f, y + 0.5f};
    raw[p].push_back(p);
    while (int(raw[p].size()) < L && advance(f, g, g.classes[p], pos, x, y))
      raw[p].push_back(uint32_t(y * 200 + x));
  }
  std::set<std::vector<uint32_t>> reference;
  for (Class c : {Class::rock, Class::snow}) {
    std::vector<uint32_t> members;
    float lo = 1e30f, hi = -1e30f;
    for (uint32_t i = 0; i < raw.size(); ++i)
      if (g.classes[i] == c) {
        members.push_back(i);
        lo = std::min(lo, g.elevation[i]);
        hi = std::max(hi, g.elevation[i]);
      }
    auto bucket = [&](uint32_t i) {
      return 1023 - std::min(1023, int((g.elevation[i] - lo) * 1024 / (hi - lo)));
    };
    std::stable_sort(members.begin(), members.end(),
                     [&](uint32_t a, uint32_t b) { return bucket(a) < bucket(b); });
    std::vector<char> claimed(raw.size(), 0);
    for (uint32_t p : members) {
      if (claimed[p]) continue;
      std::vector<uint32_t> path;
      for (uint32_t q : raw[p]) {
        if (claimed[q]) break;
        claimed[q] = 1;
        path.push_back(q);
      }
      reference.insert(path);
    }
  }
  std::set<std::vector<uint32_t>> ours;
  for (size_t k = 0; k < lines.count(); ++k)
    ours.insert({lines.path(k).begin(), lines.path(k).end()});
  EXPECT_EQ(ours.size(), reference.size());
  EXPECT_TRUE(ours == reference);
}

TEST(FallLines, SameForOneAndTwoThreads) {
  GBuffer g = wavy_gbuffer(180, 140);
  FallField f = fall_field(g.gradient, g, g.classes, 2);
  FallLineOptions o = caps(50);
  o.block_px = 32;
  FallLines a, b;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    a = fall_lines(f, g.elevation, g, o);
  }
  {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    b = fall_lines(f, g.elevation, g, o);
  }
  EXPECT_EQ(a.pixels, b.pixels);
  EXPECT_EQ(a.offset, b.offset);
}

TEST(FallLines, SeamsCutFewPaths) {
  // A constant downward field: joined across the seams, the banded paths are the same paths
  // (seams only cost where a join would break the length cap).
  GBuffer g = blank_gbuffer(120, 300);
  for (int y = 0; y < 300; ++y)
    for (int x = 0; x < 120; ++x) g.elevation(x, y) = -float(y);
  FallField f = fall_field(g.gradient, g, g.classes, 0);
  FallLineOptions one = caps(200), many = caps(200);
  one.block_px = 512;  // one block
  many.block_px = 50;
  FallLines a = fall_lines(f, g.elevation, g, one), b = fall_lines(f, g.elevation, g, many);
  EXPECT_EQ(b.count(), a.count());
  EXPECT_EQ(b.pixels, a.pixels);
}

TEST(FallLines, CleanMarksChangeNothingButTheSpeed) {
  // kClean lets a step skip the masks; it must vouch only for pixels whose 5x5 neighbourhood is
  // one class with defined directions, and the paths must be those of the masked steps.
  GBuffer g = wavy_gbuffer(180, 140);
  FallField f = fall_field(g.gradient, g, g.classes, 2);
  int clean = 0;
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x) {
      if (!(f.label(x, y) & FallField::kClean)) continue;
      ++clean;
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          ASSERT_TRUE(f.label.contains(x + dx, y + dy));
          ASSERT_EQ(f.class_at(f.label.index(x + dx, y + dy)), f.class_at(f.label.index(x, y)));
        }
    }
  EXPECT_GT(clean, f.width * f.height / 2);  // most of the picture takes the fast step
  EXPECT_FALSE(f.label(0, 0) & FallField::kClean);
  FallField masked = f;
  for (size_t i = 0; i < masked.label.size(); ++i) masked.label[i] &= ~FallField::kClean;
  const FallLines a = fall_lines(f, g.elevation, g, caps(50));
  const FallLines b = fall_lines(masked, g.elevation, g, caps(50));
  EXPECT_EQ(a.pixels, b.pixels);
  EXPECT_EQ(a.offset, b.offset);
  for (size_t k = 0; k < a.count(); k += 7)
    EXPECT_EQ(path_positions(f, g, a.path(k)).back().x,
              path_positions(masked, g, a.path(k)).back().x);
}

TEST(FallLines, FourLanesStepAsOne) {
  // The lanes must give advance()'s result to the bit, or the paths (and the golden pictures)
  // would depend on how the steps are grouped. A valley, where the two sides' steps stall
  // against each other; converging flow in two classes; and the same on a slope in depth
  // near the continuity rule's limits, where the masks test it.
  GBuffer sink = blank_gbuffer(120, 90), wavy = wavy_gbuffer(180, 140), cliff = wavy;
  for (int y = 0; y < sink.height; ++y)
    for (int x = 0; x < sink.width; ++x) sink.gradient(x, y) = {x < 60 ? 1.0f : -1.0f, 0.0f};
  for (int y = 30; y < cliff.height; ++y)
    for (int x = 71; x < cliff.width; ++x)  // 1.2 % a pixel: edges, some taps cut off
      cliff.distance(x, y) = 1000.0f * std::pow(1.012f, float(x - 70));
  int stalled = 0, moved_lanes = 0, edges = 0;
  for (GBuffer* g : {&sink, &wavy, &cliff}) {
    const FallField f = fall_field(g->gradient, *g, g->classes, g == &sink ? 0 : 1);
    // Every pixel with a class: clean ones, and masked ones at class edges and the border.
    std::vector<std::pair<int, int>> pixels;
    size_t masked = 0;
    for (int y = 0; y < f.height; ++y)
      for (int x = 0; x < f.width; ++x)
        if (f.label(x, y) & FallField::kClass) {
          pixels.push_back({x, y});
          masked += !(f.label(x, y) & FallField::kClean);
          edges += bool(f.label(x, y) & FallField::kEdge);
        }
    ASSERT_GT(masked, 500u);
    for (size_t i = 0; i + 4 <= pixels.size(); i += 4) {
      std::array<Vec2, 4> pos;
      std::array<int, 4> px, py;
      for (size_t l = 0; l < 4; ++l) {
        const auto [x, y] = pixels[i + l];
        // Off the pixel centre as well, as inside a path.
        const float ox = float((i + l) * 37 % 97) / 97, oy = float((i + l) * 53 % 89) / 89;
        pos[l] = {float(x) + ox, float(y) + oy};
        px[l] = x;
        py[l] = y;
      }
      std::array<Vec2, 4> lane_pos = pos;
      std::array<int, 4> lane_px = px, lane_py = py;
      const uint32_t moved = advance_lanes(f, *g, lane_pos, lane_px, lane_py);
      for (size_t l = 0; l < 4; ++l) {
        Vec2 p = pos[l];
        int x = px[l], y = py[l];
        const bool one = advance(f, *g, f.class_at(f.label.index(x, y)), p, x, y);
        ASSERT_EQ(bool(moved >> l & 1), one) << i + l;
        if (!one) {
          ++stalled;
          EXPECT_EQ(lane_pos[l], pos[l]);  // a lane that did not move keeps its place
          continue;
        }
        ++moved_lanes;
        ASSERT_EQ(std::bit_cast<uint64_t>(lane_pos[l]), std::bit_cast<uint64_t>(p)) << i + l;
        EXPECT_EQ(lane_px[l], x);
        EXPECT_EQ(lane_py[l], y);
      }
    }
  }
  EXPECT_GT(stalled, 0);
  EXPECT_GT(edges, 100);
  EXPECT_GT(moved_lanes, 10000);
}

TEST(FallLines, PositionsInLanesAreThePathsPositions) {
  GBuffer g = wavy_gbuffer(180, 140);
  FallField f = fall_field(g.gradient, g, g.classes, 2);
  FallLineOptions o = caps(50);
  o.block_px = 32;  // seams, where a re-traced path may leave its traced pixels
  const FallLines lines = fall_lines(f, g.elevation, g, o);
  std::vector<uint32_t> ids;
  for (uint32_t k = 0; k < lines.count(); k += 3) ids.push_back(k);
  const std::vector<std::vector<Vec2>> all = path_positions(f, g, lines, ids);
  ASSERT_EQ(all.size(), ids.size());
  for (size_t j = 0; j < ids.size(); ++j)
    ASSERT_EQ(all[j], path_positions(f, g, lines.path(ids[j]))) << ids[j];
}

}  // namespace panomap
