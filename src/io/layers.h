// --layers DIR: the G-buffer channels, the paint layers and the stroke data, as files a
// retoucher opens (README "Layers"). Each file is written through a temporary name.
#pragma once
#include <string>
#include <vector>

#include "core/color.h"
#include "core/image.h"
#include "render/gbuffer.h"
#include "strokes/fall_lines.h"
#include "strokes/trees.h"
#include "terrain/terrain.h"

namespace panomap {

// Every file name --layers writes (so outputs can be checked against the inputs first).
const std::vector<std::string>& layer_file_names();

// luminance, normal, gradient, depth, class, shade, tone, facing, and all of them as one
// multichannel gbuffer.exr. The normal channel is consumed (nothing after needs it).
void write_gbuffer_layers(const std::string& dir, const GBuffer& g, Image<Vec3> normal,
                          const Image<Class>& classes, const Image<uint8_t>& tone,
                          const Image<float>& depth01);

// landcover.tif (issue 40): the painted classes on the prepared DEM grid, georeferenced with its
// CRS and geotransform, with a colour table and the class names as category names (0: no
// data), so it loads in QGIS over the DEM.
void write_landcover_grid(const std::string& dir, const Terrain& terrain);

// The paint layers in painting order, with their names (sky base water rock snow trees, and
// labels when names were asked for).
struct PaintLayer {
  const char* name;
  const Image<Rgba8>* image;
};
// The paint layers, final.png, the fall lines drawn over sky and base (the paper's Fig. 6 and
// 14) with fall_lines_id.tif, and tree_seeds.csv.
void write_paint_layers(const std::string& dir, const std::vector<PaintLayer>& layers,
                        const Image<Rgba8>& final_image, const FallLines& lines,
                        const std::vector<TreeSeed>& seeds, uint64_t seed);

}  // namespace panomap
