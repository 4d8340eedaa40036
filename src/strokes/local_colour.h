// The strokes and trees in the place's colours (issue 45): each record takes its class's
// stroke palette's shift at its origin, after the aerial perspective (which is affine in the
// colour, so this is the record's colour as if its palette had been shifted before).
#pragma once
#include <algorithm>
#include <vector>

#include "shade/local_colour.h"
#include "strokes/records.h"

namespace panomap {

inline size_t record_pixel(const GBuffer& g, float x, float y) {
  const int px = std::clamp(int(x), 0, g.width - 1), py = std::clamp(int(y), 0, g.height - 1);
  return g.flags.index(px, py);
}

inline void follow_local_colour(std::vector<Tree>& trees, const PaletteShift& s, const GBuffer& g,
                                const Image<float>& depth01, const Haze& haze) {
  if (!s.any()) return;
  for (Tree& t : trees) {
    const size_t i = record_pixel(g, t.x, t.y);  // the seed pixel
    t.color = t.color + hazed_local_shift(s, g, i, t.cls, depth01[i], haze, PaletteOf::strokes);
  }
}

inline void follow_local_colour(std::vector<Stroke>& strokes, const PaletteShift& s,
                                const GBuffer& g, const Image<float>& depth01, const Haze& haze) {
  if (!s.any()) return;
  for (Stroke& st : strokes) {
    if (st.path.empty()) continue;
    const size_t i = record_pixel(g, st.path.front().x, st.path.front().y);
    st.color = st.color + hazed_local_shift(s, g, i, st.cls, depth01[i], haze, PaletteOf::strokes);
  }
}

}  // namespace panomap
