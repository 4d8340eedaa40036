// `panomap serve`'s painting (issue 41), apart from HTTP: the terrain loaded once, and views of
// it painted on request through paint_window(), the function every picture is painted with.
// A preview is the picture `panomap render` paints from the scene file scene_toml() writes.
#pragma once
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/paint.h"
#include "app/pipeline.h"
#include "app/prepare.h"
#include "app/window.h"
#include "core/image.h"
#include "io/progress.h"
#include "io/report.h"
#include "labels/features.h"
#include "terrain/terrain.h"

namespace panomap {

// What `panomap serve` was started with: the render options of `render`, and the style, scene
// file and --set assignments every view starts from (a view's own keys go over them).
struct ServeInputs {
  RenderRequest request;  // dem, landcover, tree cover, labels, DEM options, threads
  std::string style = "berann";
  std::string scene;  // a scene .toml, or empty
  std::vector<std::string> sets;
  std::optional<uint64_t> seed;
};

// One view as a client asks for it: scene keys (any key of `panomap keys`) as given, and the
// few parameters that are not keys.
struct ViewQuery {
  std::vector<std::pair<std::string, std::string>> keys;  // in order, later wins
  std::string style;                                      // berann or niehues; empty: the server's
  bool labels = true;                                     // the names, when serve has --labels
  int width = 960, height = 540;
  WindowDepth depth = WindowDepth::full;  // base: the coarse frame while dragging
};

// The largest preview a request may ask for (bounds what one request costs).
constexpr int kMaxPreviewPixels = 1920 * 1200;

// A request's parameters, URL-decoded, as a view. Every value is checked as the CLI checks it:
// an InputError names the parameter or key and what would be right. `size` above max_pixels
// is refused. Keys that name files, or that the terrain was loaded with (landcover.*,
// classify.*), are refused with what to do instead.
ViewQuery parse_view_query(const std::vector<std::pair<std::string, std::string>>& params,
                           int max_pixels);
// The non-key parameters parse_view_query() takes (a render request adds its own).
bool is_view_parameter(const std::string& name);

// The camera and light a view was painted with, and what it sees, on the overview map.
struct ViewFacts {
  Camera camera;
  Light light;
  bool frame_filled = false;
  double exaggeration_low = 1, exaggeration_high = 1;
  // On the DEM's grid, in vertex coordinates (0 to width - 1, 0 to height - 1):
  double eye_x = 0, eye_y = 0;                       // the eye above the plan
  double target_x = 0, target_y = 0;                 // where the picture's centre meets the ground
  std::vector<std::pair<double, double>> footprint;  // the ground the picture sees
};

class ViewSession {
 public:
  // Loads the DEM and land cover, classifies them and reads the names, once.
  ViewSession(ServeInputs inputs, Progress& progress);

  // The view's config: the style, the server's scene and --set, then the query's keys.
  Config config_of(const ViewQuery& q) const;
  // The preview, painted as `render` paints the same scene (the coarse frame: base only,
  // on the nearest surface already built).
  Image<Rgba8> paint(const ViewQuery& q, Progress& progress);
  // The scene file of the view: `base` (the style), then each key that differs from the style.
  std::string scene_toml(const ViewQuery& q) const;
  // The camera, light and footprint a preview of the view is painted with.
  ViewFacts facts(const ViewQuery& q);
  Json facts_json(const ViewQuery& q);
  // The load's last step: the default view's surface, BVH and the AO of all its vertices
  // (the cache animate keeps), so the first preview costs what a further one does.
  void warm_up(Progress& progress);
  // The DEM from above (shaded relief tinted by class), at most kOverviewSide on its long side.
  static constexpr int kOverviewSide = 480;
  const Image<Rgba8>& overview() const { return overview_; }
  double overview_scale() const { return overview_scale_; }  // overview px per DEM cell
  // The render request of a final picture of the view (output and progress set by the caller).
  RenderRequest render_request(const ViewQuery& q) const;
  const ServeInputs& inputs() const { return inputs_; }
  const Terrain& terrain() const { return terrain_; }

 private:
  // A surface bent for one heading, its BVH and its AO cache: built for the first view that
  // needs it and kept for the next (orbiting at one heading, changing light or colours).
  struct Geometry {
    uint64_t serial = 0;  // the cache keys' name for it (an address can be reused)
    SurfaceOptions options;
    int ao_samples = 0;  // the AO cache holds values for these only
    double ao_distance_m = 0;
    Surface surface;
    std::unique_ptr<TerrainScene> scene;
    AmbientCache ao;
  };
  std::shared_ptr<Geometry> geometry(const Config& c, double heading_deg, bool nearest);
  struct View {
    std::shared_ptr<Geometry> geometry;
    Framing framing;
    double heading_deg = 0;
    std::string camera_key;  // what the camera was framed from
  };
  View view_of(const Config& c, bool nearest, Progress& progress);
  std::shared_ptr<const PrimaryHits> kept_hits(const View& v);  // null: none of this camera
  std::shared_ptr<PrimaryHits> spare_hits();
  void keep_hits(const View& v, std::shared_ptr<PrimaryHits> hits);
  View coarse_view(const Config& c, const View& last) const;
  const Brushes& brushes_of(const Config& c, const std::string& style);
  Config style_config(const std::string& style) const;

  ServeInputs inputs_;
  Terrain terrain_;
  std::vector<LabelFeature> features_;
  Image<Rgba8> overview_;
  double overview_scale_ = 1;
  std::mutex mutex_;                                   // the caches below
  std::vector<std::shared_ptr<Geometry>> geometries_;  // newest last
  std::map<std::string, Brushes> brushes_;
  std::map<std::string, double> headings_;  // the automatic heading per size and options
  // The last full preview's view: a coarse frame while dragging orbits its camera and keeps
  // its automatic light, so it costs no framing and no light probe (as animate's frames).
  std::optional<View> last_;
  // By geometry, heading, size and camera keys (the camera only), and with the light keys too.
  std::map<std::string, Framing> framings_;
  uint64_t serials_ = 0;  // geometries built so far
  // The last full preview's camera key and primary hits: a preview that changes only the
  // light, colours, strokes or names traces no primary ray.
  std::string primary_key_;
  std::shared_ptr<PrimaryHits> primary_;
};

}  // namespace panomap
