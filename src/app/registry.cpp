#include "app/registry.h"

#include <limits>

namespace panomap::registry {

// Each stage declares its own keys beside itself; this only collects them.
void declare_all(Keys& keys, Config& c) {
  declare_keys(keys, c.surface);
  declare_keys(keys, c.classify);
  declare_keys(keys, c.camera, c.heading_deg);
  declare_keys(keys, c.light);
  declare_keys(keys, c.render);
  // The pipeline's own: the seed, the output size, the class smoothing.
  keys.integer("render.seed", c.seed, 0, std::numeric_limits<int64_t>::max(), "", "-",
               "seed of every random choice (--seed overrides)");
  keys.integer("render.width", c.width, 16, 30000, "px", "5", "output width (--size overrides)");
  keys.integer("render.height", c.height, 16, 30000, "px", "5", "output height (--size overrides)");
  keys.integer("render.smoothing_radius_px", c.smoothing_radius_px, -1, 64, "px", "4.1",
               "class boundary smoothing radius; auto = one DEM cell in pixels", true);
  declare_keys(keys, c.base);
  declare_fall_line_keys(keys, c.tree_length_px, c.cliff_length_px, c.field_smoothing_px);
  declare_keys(keys, c.trees, c.brushes, c.stroke_colors);
  declare_keys(keys, Class::rock, c.rock, c.brushes[size_t(Class::rock)],
               c.stroke_colors[size_t(Class::rock)]);
  declare_keys(keys, Class::snow, c.snow, c.brushes[size_t(Class::snow)],
               c.stroke_colors[size_t(Class::snow)]);
  declare_keys(keys, c.water);
  declare_keys(keys, c.landcover);
  declare_keys(keys, c.imagery);
  declare_transfer_keys(keys, c.transfer_space, c.transfer_target);
  declare_keys(keys, c.labels);
}

}  // namespace panomap::registry
