// libFuzzer target: DEM loading from memory (GDAL's /vsimem/), e.g. small GeoTIFFs. Any input
// must load or throw InputError.
#include <cpl_vsi.h>

#include <cstdint>
#include <string>

#include "terrain/gdal_util.h"
#include "terrain/terrain.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  panomap::gdal_init();
  const std::string path = "/vsimem/fuzz.tif";
  VSILFILE* f =
      VSIFileFromMemBuffer(path.c_str(), const_cast<GByte*>(data), vsi_l_offset(size), FALSE);
  if (!f) return 0;
  VSIFCloseL(f);
  panomap::DemOptions o;
  o.max_cells = 1 << 20;
  o.pixel_size_m = 30;
  try {
    panomap::Terrain t = panomap::load_dem(path, o);
    (void)t;
  } catch (const panomap::InputError&) {
  }
  VSIUnlink(path.c_str());
  return 0;
}
