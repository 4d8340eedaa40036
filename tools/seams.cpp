// Issue 18's seam figure: how a tiled render differs from the untiled one near the seams and
// elsewhere. seams TILED.png UNTILED.png TILE_SIZE [BAND]
#include <cstdio>
#include <cstdlib>

#include "app/tiles.h"
#include "io/image_io.h"

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: seams TILED.png UNTILED.png TILE_SIZE [BAND]\n");
    return 2;
  }
  using namespace panomap;
  const Image<Rgba8> a = read_rgba(argv[1]), b = read_rgba(argv[2]);
  const TileGrid grid = tile_grid(a.width(), a.height(), std::atoi(argv[3]), 0, 1);
  const SeamDifference s = seam_difference(a, b, grid, argc > 4 ? std::atoi(argv[4]) : 16);
  std::printf("near_seams %.3f elsewhere %.3f ratio %.3f (pixels %lld / %lld)\n", s.near_seams,
              s.elsewhere, s.elsewhere > 0 ? s.near_seams / s.elsewhere : 0.0,
              (long long)s.near_pixels, (long long)s.other_pixels);
  return 0;
}
