#include "app/registry.h"

#include <limits>

namespace panomap::registry {

void Registry::build() {
  // Each stage declares its own keys beside itself; this is the order docs/scene.md lists them.
  Config& c = c_;
  declare_keys(*this, c.surface);
  declare_keys(*this, c.classify);
  declare_keys(*this, c.camera, c.heading_deg);
  declare_keys(*this, c.light);
  declare_keys(*this, c.render);
  // The pipeline's own: the seed, the output size, the class smoothing.
  integer("render.seed", c.seed, 0, std::numeric_limits<int64_t>::max(), "", "-",
          "seed of every random choice (--seed overrides)");
  integer("render.width", c.width, 16, 30000, "px", "5", "output width (--size overrides)");
  integer("render.height", c.height, 16, 30000, "px", "5", "output height (--size overrides)");
  integer("render.smoothing_radius_px", c.smoothing_radius_px, -1, 64, "px", "4.1",
          "class boundary smoothing radius; auto = one DEM cell in pixels", true);
  declare_keys(*this, c.base);
  declare_fall_line_keys(*this, c.tree_length_px, c.cliff_length_px, c.field_smoothing_px);
  declare_keys(*this, c.trees, c.brushes, c.stroke_colors);
  declare_keys(*this, Class::rock, c.rock, c.brushes[size_t(Class::rock)],
               c.stroke_colors[size_t(Class::rock)]);
  declare_keys(*this, Class::snow, c.snow, c.brushes[size_t(Class::snow)],
               c.stroke_colors[size_t(Class::snow)]);
  declare_keys(*this, c.water);
  declare_keys(*this, c.landcover);
  declare_transfer_keys(*this, c.transfer_space, c.transfer_target);
}

}  // namespace panomap::registry
