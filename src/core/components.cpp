#include "core/components.h"

#include <vector>

namespace panomap {

Components connected_components(const Image<uint8_t>& mask) {
  const int w = mask.width(), h = mask.height();
  Components c{Image<int32_t>(w, h, -1), 0};
  std::vector<int64_t> stack;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!mask(x, y) || c.label(x, y) >= 0) continue;
      const int id = c.count++;
      c.label(x, y) = id;
      stack.assign(1, int64_t(y) * w + x);
      while (!stack.empty()) {
        const int64_t i = stack.back();
        stack.pop_back();
        const int cx = int(i % w), cy = int(i / w);
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = cx + dx, ny = cy + dy;
            if (!mask.contains(nx, ny) || !mask(nx, ny) || c.label(nx, ny) >= 0) continue;
            c.label(nx, ny) = id;
            stack.push_back(int64_t(ny) * w + nx);
          }
      }
    }
  return c;
}

}  // namespace panomap
