#include "io/footprint.h"

#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <memory>

#include "core/check.h"
#include "io/image_io.h"
#include "terrain/gdal_util.h"

namespace panomap {
namespace {

OGRLayer* layer(GDALDataset& ds, const char* name, OGRSpatialReference* srs,
                OGRwkbGeometryType type) {
  OGRLayer* l = ds.CreateLayer(name, srs, type, nullptr);
  if (!l) throw InternalError(std::string("could not create the layer ") + name);
  return l;
}

void add(OGRLayer& l, const OGRGeometry& g, const std::vector<std::pair<const char*, double>>& f) {
  OGRFeature* feature = OGRFeature::CreateFeature(l.GetLayerDefn());
  for (const auto& [name, v] : f) feature->SetField(name, v);
  feature->SetGeometry(&g);
  const OGRErr e = l.CreateFeature(feature);
  OGRFeature::DestroyFeature(feature);
  if (e != OGRERR_NONE) throw InternalError("could not write a feature of the view");
}

}  // namespace

void write_view_gpkg(const std::string& path, const ViewOnMap& v) {
  gdal_init();
  if (v.footprint.size() < 3) throw InputError(path + ": the view sees no terrain");
  write_atomically(path, [&](const std::string& tmp) {
    GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GPKG");
    PANOMAP_CHECK(drv != nullptr);
    std::unique_ptr<GDALDataset> ds(drv->Create(tmp.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
    if (!ds) throw InputError(path + ": cannot create the GeoPackage");
    OGRSpatialReference srs;
    OGRSpatialReference* s = nullptr;
    if (!v.crs_wkt.empty() && srs.importFromWkt(v.crs_wkt.c_str()) == OGRERR_NONE) s = &srs;
    OGRLayer* camera = layer(*ds, "camera", s, wkbPoint);
    for (const char* name :
         {"heading_deg", "tilt_deg", "distance_m", "fov_deg", "target_x", "target_y"}) {
      OGRFieldDefn field(name, OFTReal);
      camera->CreateField(&field);
    }
    add(*camera, OGRPoint(v.eye.first, v.eye.second),
        {{"heading_deg", v.heading_deg},
         {"tilt_deg", v.tilt_deg},
         {"distance_m", v.distance_m},
         {"fov_deg", v.fov_deg},
         {"target_x", v.target.first},
         {"target_y", v.target.second}});
    add(*layer(*ds, "target", s, wkbPoint), OGRPoint(v.target.first, v.target.second), {});
    OGRLinearRing ring;
    for (const auto& [x, y] : v.footprint) ring.addPoint(x, y);
    ring.closeRings();
    OGRPolygon poly;
    poly.addRing(&ring);
    add(*layer(*ds, "footprint", s, wkbPolygon), poly, {});
    ds.reset();  // closed before the rename
  });
}

}  // namespace panomap
