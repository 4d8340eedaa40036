// Terrain: the output of the input stage. Heights in metres on a north-up grid with square
// (or at least metric) cells; everything downstream sees metres only (style.md).
#pragma once
#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/color.h"
#include "core/image.h"
#include "core/keys.h"
#include "terrain/classes.h"

namespace panomap {

// Per-cell provenance of a height.
enum class CellState : uint8_t {
  outside = 0,  // nodata connected to the raster edge: left out of the picture
  valid = 1,    // measured
  filled = 2,   // an interior void, filled smoothly
  sea = 3,      // nodata bordered by a coast: water at sea level
};

// The sea, as the DEM reader and the classifier decide it (issues "Coasts and islands" and
// "What real rasters carry"): a nodata region is sea when at least `rim_share` of the valid
// cells around it lie within `rim_tolerance_m` of `level_m`; cells at or below sea level are
// sea when they reach the edge or a coast and mostly lie within `flat_tolerance_m` below it.
struct SeaRule {
  double level_m = 0;
  double rim_tolerance_m = 25;
  double rim_share = 0.5;
  double flat_tolerance_m = 2;
};

struct Georef {
  std::string crs_wkt;   // metric CRS of the grid ("" for a plain heightmap)
  std::string crs_name;  // human-readable
  std::array<double, 6> geotransform{0, 1, 0, 0, 0, -1};  // GDAL convention, in crs units
  double center_lat = 45;  // degrees, for the hemisphere-aware classifier (45 if unknown)
  double center_lon = 0;
  bool has_crs = false;
};

// The classifier's lines (issue 40): from the climate at the DEM's latitude ("climate"), or,
// for a raster with no georeference, from its relief ("relief").
struct ClassLines {
  double treeline_m = 0, snowline_m = 0;
  std::string rule = "none";  // none: not classified yet
};

// One land-cover source as it was used (issue 40): later sources override earlier ones where
// they say something, and `share` is of the terrain's cells whose class it set.
struct LandcoverSource {
  std::string path;
  std::string kind;    // raster or vector
  std::string legend;  // nlcd, worldcover, corine, none; osm, glaciers, or field:NAME
  double share = 0;
};

// The colours of the place (issue 45, design notes §8): a satellite image's colour near each
// cell, of the cell's own class, for the palettes to lean towards. Not a drape: one colour per
// class over about a kilometre, from that class's cells only.
struct LocalColours {
  // rgb: the local colour (sRGB) of the cell's class; a: how much of the image lies near the
  // cell, 0-255 (0 off the image: the style's palette). Empty: no imagery.
  Image<Rgba8> cells;
  std::array<Rgb, kClassCount> regional{};     // each class's colour over the whole image
  std::array<int64_t, kClassCount> samples{};  // the cells that gave it (0: not taken)
  std::string path;
  std::string stretch;      // "8-bit" or "2-98 %" (reflectance)
  double coverage = 0;      // share of the terrain's cells that the image covers
  std::string shade_rule;   // how the image's shade was left out (--stats)
  double debris_share = 0;  // share of the terrain's cells it showed as debris on ice (rock)
  bool empty() const { return cells.empty(); }
};

struct Terrain {
  Image<float> height;  // metres above sea level
  Image<CellState> state;
  Image<Class> classes;   // filled by landcover and/or classify()
  double dx = 1, dy = 1;  // cell size in metres (x east, y south-to-north along rows)
  Georef georef;
  // Facts about the source, for `info` and --stats.
  int source_width = 0, source_height = 0;
  double nodata_fraction = 0;  // share of source cells that were nodata
  // Shares of the prepared grid (before the crop to the data) that are sea, voids (filled) and
  // the frame (left out).
  double sea_fraction = 0, void_fraction = 0, frame_fraction = 0;
  std::string nodata_value = "none";  // and where it came from: declared, --nodata, sentinel
  std::string source_crs_name;
  std::string source_crs_wkt;             // the DEM file's own CRS (the grid may be warped from it)
  std::string height_units = "m";         // what the band's unit, scale and offset said (info)
  double min_height = 0, max_height = 0;  // over cells that are not outside
  ClassLines lines;                       // what classify() used
  std::vector<LandcoverSource> sources;   // --landcover, in order
  double classifier_share = 1;            // of the cells the classifier decided
  Image<uint8_t> glaciers_known;          // empty, or where a glacier inventory was given
  // Canopy cover per cell, 0-100 % (--tree-cover, or a legend's sparse codes); empty: full.
  // On forest it thins the trees; on shrub, where it is under 100, it grows scattered trees.
  Image<uint8_t> tree_cover;
  std::string tree_cover_path;  // --tree-cover, if given
  LocalColours imagery;         // --imagery; empty without it
};

struct DemOptions {
  std::optional<double> pixel_size_m;         // --pixel-size, for rasters with no georeference
  std::optional<double> nodata;               // --nodata: overrides what the raster declares
  std::optional<std::array<double, 4>> crop;  // minx, miny, maxx, maxy
  bool crop_lonlat = true;                    // crop in lon/lat (else in the DEM's CRS)
  int dem_max = 0;                 // downsample so the longer side is at most this (0: off)
  int64_t max_cells = 64'000'000;  // refuse larger grids before allocating
  // Fewest cells on a side, of the raster and of its valid data: a strip of a few cells
  // paints no visible terrain (the CLI asks for 16; 3 is what the surface needs).
  int min_side = 3;
  SeaRule sea;  // which nodata regions are the sea (the classifier's, classify.sea_*)
};

// Reads any raster GDAL can read, makes it metric, north-up and void-free.
Terrain load_dem(const std::string& path, const DemOptions& options);
// The same for DEM tiles mosaicked into one (see mosaic() in gdal_util.h).
Terrain load_dem(const std::vector<std::string>& paths, const DemOptions& options);

// The land-cover products whose legends panomap knows: the USGS NLCD (the paper's, §4.1), ESA
// WorldCover (global, 10 m) and Copernicus CORINE Land Cover (Europe; its raster grid codes
// 1-44 and its level-3 codes 111-523 alike); none: only the codes the scene gives.
enum class Legend { nlcd, worldcover, corine, none };

struct LandcoverTable {
  Legend legend = Legend::nlcd;        // the product the codes below start from
  std::map<int, Class> codes;          // land-cover code -> class
  std::map<std::string, Class> names;  // a vector class field's text values -> class
  std::map<int, int> cover;            // sparse codes -> canopy cover, % (open woodland)
  std::optional<Class> default_class;  // unknown codes; nullopt = automatic classifier
  std::string field;                   // a vector file's class field ("": OSM tags, glaciers)
};
LandcoverTable legend_table(Legend legend);
LandcoverTable nlcd_table();
// The one known legend, other than `current`, that has every code of `codes` (a land cover's
// codes and cells), when `current` does not: the product the user most likely has.
std::optional<Legend> matching_legend(const std::map<int, int64_t>& codes, Legend current);
// How a scene names it: "nlcd", "worldcover", "corine", "none".
const char* legend_name(Legend legend);

struct LandcoverResult {
  Image<Class> classes;            // Class::none where the land cover has no data
  std::map<int, int64_t> unknown;  // unknown code -> cells, for the warning
  std::map<int, int64_t> codes;    // every code it has -> cells
  double coverage = 0;             // share of terrain cells the land cover covers
  std::string legend;              // how a vector file was read: osm, glaciers, field:NAME
  // The canopy cover its sparse codes give (WorldCover's shrubland, CORINE's transitional
  // woodland-shrub; issue 40), 0-100 %, 255 elsewhere; empty when it has none.
  Image<uint8_t> tree_cover;
  // A glacier inventory's extent on the grid (1 inside): there, ice is where its outlines say,
  // and the classifier adds no tongues of its own (only snow above the snowline).
  Image<uint8_t> glaciers_known;
};
// Warps a categorical raster nearest-neighbour onto the terrain grid and maps its codes.
LandcoverResult load_landcover(const std::string& path, const Terrain& terrain,
                               const LandcoverTable& table);

// Whether GDAL opens `path` as vector data only (OGR layers and no raster band).
bool is_vector_source(const std::string& path);
// Burns a vector file's polygons onto the terrain grid (issue 40), in any CRS, a cell taking a
// polygon's class where its centre lies inside (larger polygons first, so smaller ones nested
// in them win): OpenStreetMap areas by their tags, a glacier inventory (RGI or GLIMS outlines)
// as ice, or any polygons by `table.field`, its values through `table.codes` and
// `table.names` or a class name itself. InputError for a file with no polygons, a field that
// is not there, a value with no class, or polygons that miss the DEM.
LandcoverResult load_vector_landcover(const std::string& path, const Terrain& terrain,
                                      const LandcoverTable& table);

// A canopy-cover raster in percent (NLCD Tree Canopy Cover, Hansen et al.'s global tree cover;
// issue 40), any grid and CRS, averaged onto the terrain grid: 0-100 per cell, 100 where it
// has no data (values above 100 are its nodata). InputError for a raster that does not overlap
// the DEM or holds no percentages.
Image<uint8_t> load_tree_cover(const std::string& path, const Terrain& terrain);

// --imagery (issue 45): which bands are red, green and blue, and the regional scale.
struct ImageryOptions {
  std::string bands = "auto";  // "auto" or three 1-based band numbers, "4,3,2"
  double scale_m = 1000;       // the window a local colour is the mean over
  bool debris_on_ice = true;   // snow the image shows bare becomes rock (debris_on_ice())
};
// A satellite or aerial image's red, green and blue on the terrain's grid, 0-1 sRGB (NaN where
// it has no data): 8-bit bands as they are, less the image's haze; others (16-bit reflectance)
// stretched 2-98 % per band. InputError for no georeference, bands that are not there, or no
// overlap with the DEM.
struct ImageOnGrid {
  std::array<std::vector<float>, 3> band;
  std::string path;
  std::string stretch;  // "8-bit", "8-bit, haze subtracted" or "2-98 %"
};
ImageOnGrid image_on_grid(const std::string& path, const Terrain& terrain,
                          const ImageryOptions& options);
// Debris-covered ice (issue 40): the snow cells that the image shows as bare ground, lit or in
// shade (darker than snow in light, and not blue as snow in shade is), such as a Himalayan
// glacier's tongue under its rubble: 1 there. A painter paints that ground as rock.
Image<uint8_t> debris_on_ice(const ImageOnGrid& image, const Terrain& terrain);
// Each class's colour near each cell from cells of that class alone, leaving out what is not
// the ground's own colour (cells the image's sun leaves in shade, snow on other classes,
// water). InputError when the image has no data over the DEM.
LocalColours local_colours(const ImageOnGrid& image, const Terrain& terrain,
                           const ImageryOptions& options);
// image_on_grid, then local_colours.
LocalColours load_imagery(const std::string& path, const Terrain& terrain,
                          const ImageryOptions& options);
void declare_keys(Keys& keys, ImageryOptions& options);

// Grows the land cover's classes over uncovered cells up to `max_cells` away (nearest covered
// cell, 4-connected rings): a sliver the land cover misses along the DEM's edge (grids and
// CRSs never line up exactly) takes its neighbours' classes; larger gaps stay for classify().
void extend_landcover(Image<Class>& classes, const Image<CellState>& state, int max_cells);

struct ClassifyOptions {
  std::optional<double> snowline_m;      // auto: the climate's (docs/classes.md), or the relief's
  std::optional<double> treeline_m;      // auto: the climate's, or treeline_below_snow_m under it
  double snowline_fraction = 0.5;        // no georeference: snowline = min + fraction * relief
  double snow_aspect_shift_m = 250;      // snowline lowered this much on shaded (poleward) slopes
  double snow_max_slope_deg = 42;        // steeper than this: no snow holds, it is rock
  double ablation_ratio = 2;             // melt below the snowline against gain above it
  double treeline_below_snow_m = 550;    // no georeference: treeline under the snowline
  double treeline_aspect_shift_m = 100;  // treeline lowered this much on poleward slopes
  double scree_slope_deg = 25;           // above the treeline: scree (rock) from here
  double rock_slope_deg = 38;
  double cliff_slope_deg =
      38;  // land-cover cells this steep are rock (as rock_slope_deg); 90 = off
  double grass_slope_deg = 5;
  double deciduous_fraction = 0.35;  // lowest share of the forest belt is deciduous
  double lake_min_area_m2 = 200'000;
  double lake_flat_tolerance_m = 0.5;
  SeaRule sea;
};
// The climate's lines against latitude (issue 40, docs/classes.md): the treeline after Körner
// and Paulsen (2004), and the glacier equilibrium line, the permanent snowline.
double climatic_treeline(double lat_deg);
double climatic_snowline(double lat_deg);
// The cells of `z` not outside the data with heights in [lo, hi), highest first, ties in raster
// order (so the same on every machine and thread count): the order glacier_ice routes ice in.
std::vector<uint32_t> highest_first(const Image<float>& z, const Image<CellState>& state,
                                    float lo = -std::numeric_limits<float>::infinity(),
                                    float hi = std::numeric_limits<float>::infinity());
// Where glaciers reach (issue 40): ice gained above the local snowline (per cell) and lost
// `ablation_ratio` times as fast below it, routed down the fall lines of the heights `z`; 1
// where the flux stays positive.
Image<uint8_t> glacier_ice(const Terrain& terrain, const Image<float>& z,
                           const Image<float>& snowline, double ablation_ratio);
// The lines classify() uses for a terrain: the climate's for a georeferenced DEM, else the
// relief's; set keys override either.
ClassLines class_lines(const Terrain& terrain, const ClassifyOptions& options);

// Automatic classification from the DEM alone, for the cells that are Class::none; cells a
// land cover classed keep their class, except cliffs (slope >= cliff_slope_deg), which are
// rock: a painter shows a cliff as rock, and a 30 m land-cover grid misses most of them.
void classify(Terrain& terrain, const ClassifyOptions& options);

// Slope in degrees from central differences on metric heights.
Image<float> slope_degrees(const Image<float>& height, double dx, double dy);

// Scene keys of the automatic classifier (classify.*).
void declare_keys(Keys& keys, ClassifyOptions& o);

// Scene keys of the land-cover table (landcover.default; codes go through the registry).
void declare_keys(Keys& keys, LandcoverTable& o);

}  // namespace panomap
