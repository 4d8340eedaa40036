// Cliff and snow textures (paper §4.3 "Cliff and snow textures"): skeletal strokes (Hsu et
// al. 1993) along the pruned fall lines of a class, with occupancy footprints.
#pragma once
#include <vector>

#include "core/keys.h"
#include "shade/palette.h"
#include "strokes/fall_lines.h"
#include "strokes/records.h"

namespace panomap {

struct StrokeOptions {
  std::vector<double> widths_px{3, 4, 5, 6};  // picked at random per stroke (paper §5: 3-6)
  double overlap_px = 1;                      // drawn strokes may overlap by this much
  double min_run_px = 10;                     // visible runs shorter than this are dropped (specks)
  double darken_max = 0.5;  // random blend towards the next darker colour, 0..this
  double opacity = 0.9;
  // Share of strokes painted a tone lighter or darker than their origin's (half each), so
  // neighbouring strokes contrast and the lit side gets highlights (issue "Brushwork that reads").
  double tone_jitter = 0.5;
  // A pruned path ends where it meets one claimed earlier; its stroke may go on down the
  // same fall line to this length (0 = the pruned length), still subject to occupancy, so
  // strokes read as long brushwork instead of stopping at every merge.
  int extend_to_px = 0;
  // The narrowest a stroke is drawn, in output pixels, however small the picture: below it
  // the widths and the overlap grow together (at_least_wide). A stroke under a pixel and a
  // half wide is a blur of its core and rim with the base, not a brushstroke.
  double min_width_px = 0;
  // Narrower strokes, in output pixels, are painted without their brush's core and rim
  // (Stroke::rimless): the rim, a fifth of the width, would be under half a pixel.
  double rim_min_width_px = 2.5;
  // A lit stroke's rim on the side towards the light in the picture is a highlight, not a dark
  // edge: lifted to the brush's core and this share of the rim's depth below the core above it
  // (Stroke::lit_side). The paper's cliff strokes are "warm brown strokes with peach and
  // yellow highlights" (§3.2): each reads as a rib lit from one side. 0: both rims dark.
  // Strokes in shade keep both rims dark.
  double lit_rim = 0;
  // Berann's snow (§3.2) "is pure white only in light and for higher mountain ranges. In lower
  // areas, it often has a yellow or a pink cast": a lit stroke's colour is multiplied by
  // mix(white, low_cast, low_cast_strength x lowness), lowness falling from 1 at the class's
  // lowest point to 0 at low_cast_span of its elevation range (the picture's, so tiles and
  // frames agree). Shade keeps its own colours.
  Rgb low_cast{1, 1, 1};
  double low_cast_strength = 0;
  double low_cast_span = 0.5;
};

// Options at the reference width, to be drawn `scale` times as wide, whose narrowest stroke is
// then at least `min_width_px` wide: widths and overlap grown by one factor before the scaling,
// so small pictures keep the brushwork's proportions with fewer, wider strokes.
StrokeOptions at_least_wide(StrokeOptions o, double scale);

// Paths are processed longest first. At each path point the occupancy footprint, a disc of
// diameter max(1, width - overlap), is tested: where it is free it is marked and that part of
// the brush is drawn; where it is occupied the stroke skips the point and keeps testing to
// the path's end (notes §1.7 reading (b)). The brush is resampled to the whole path's length
// and the stroke's width and bent along the path (paint_strokes). Colour from the path
// origin's tone, light or shade (g) and distance; brush, width and darkening keyed to the id.
// No strokes without brushes (brush_count 0).
// The mean length, in pixels along the path, of what each stroke shows: the sum of its visible
// runs' lengths over the strokes with any (issue "Brushwork that reads": long strokes read as
// strokes, specks do not). 0 without strokes.
double mean_visible_length_px(const std::vector<Stroke>& strokes);
// The length of one stroke's visible runs, pixels along its path.
double visible_length_px(const Stroke& stroke);

// `height` (may be null: no low cast) is the class's class_height; `toward_light` is
// light_in_picture, which sets each lit stroke's lit_side (with options.lit_rim).
StrokeSet skeletal_strokes(Class cls, const FallLines& lines, const FallField& field,
                           const GBuffer& g, const Image<uint8_t>& tone,
                           const Image<float>& depth01, size_t brush_count, const Palette& colors,
                           const StrokeOptions& options, const Haze& haze, uint64_t seed,
                           const Image<uint8_t>* height = nullptr, Vec2 toward_light = {});

// Where the field holds `cls`, the pixel's place in the class's elevation range `range` (0 at
// its lowest, 255 at its highest); 255 elsewhere, so a stroke from another class's pixel takes
// no cast. What the low cast reads, computed while the G-buffer's elevation is still there.
Image<uint8_t> class_height(const FallField& field, const Image<float>& elevation, Class cls,
                            std::pair<float, float> range);

// What one stroke's choices read (skeletal_strokes and, issue 19, seeded_strokes).
struct StrokeContext {
  Class cls;
  const FallField& field;
  const GBuffer& g;
  const Image<uint8_t>& tone;
  const Image<float>& depth01;
  size_t brush_count;  // > 0
  const Palette& colors;
  const StrokeOptions& options;
  const Haze& haze;
  uint64_t seed;
  const Image<uint8_t>* height = nullptr;  // class_height, for the low cast; null: none
  Vec2 toward_light{};                     // light_in_picture, for the lit rims; {0, 0}: none
};
// One stroke along the positions `pos` from the G-buffer pixel `origin`: its footprints tested
// and marked in `occupancy` (and recorded as `owner`'s), the extension, the specks dropped, and (if
// any of it shows) the stroke appended to `out`, its random choices keyed to `key`. `drawn` is
// scratch. The colour's tone is the origin pixel's, or `origin_tone` when given (a seed's own).
void add_stroke(const StrokeContext& c, std::vector<Vec2> pos, uint32_t origin, uint64_t key,
                uint32_t owner, Image<uint8_t>& occupancy, std::vector<uint8_t>& drawn,
                StrokeSet& out, uint8_t origin_tone = kNoTone);
// add_stroke's last step: the stroke along `pos`, drawn where `drawn` is set (nothing when
// none is), appended to `out` with its width, brush and colour keyed to `key`. Light or shade
// is the origin's, or `origin_shade` (0 light, 1 shade) when given.
void append_stroke(const StrokeContext& c, std::vector<Vec2> pos, const std::vector<uint8_t>& drawn,
                   uint32_t origin, uint64_t key, StrokeSet& out, uint8_t origin_tone = kNoTone,
                   int origin_shade = -1);
// A stroke's width, pixels: one of the options' widths, keyed to `key`.
double stroke_width(const StrokeOptions& o, uint64_t seed, uint64_t key);
// Visible runs shorter than min_run are specks: dropped, so their footprints stay free.
void drop_specks(std::vector<uint8_t>& drawn, double min_run);

struct WaterOptions {
  double row_spacing_px = 10;  // at the reference width
  double min_length_px = 24;
  double max_length_px = 160;
  double width_px = 4;
  double opacity = 0.7;
};

// Water (§4.3 "Water"): horizontal strokes of varying length over the water pixels (painted
// clipped to the water by paint_water); colour between the sky's darkest and lightest colours
// by the water's normalised base luminance.
StrokeSet water_strokes(const GBuffer& g, const Image<Class>& classes, const Image<Rgba8>& sky,
                        const WaterOptions& options, uint64_t seed);
// The water strokes' colours: between the sky's darkest and lightest (2nd and 98th
// percentiles), by the water's luminance within its own 2-98 % range.
struct WaterTones {
  Rgb dark{}, light{};
  float lo = 0, hi = 1;
  int64_t pixels = 0;  // water pixels; 0 = no water
  Rgb at(float luminance) const;
};
WaterTones water_tones(const GBuffer& g, const Image<Class>& classes, const Image<Rgba8>& sky);

// Scene keys of the rock or snow strokes (<class>.*, strokes.<class>).
void declare_keys(Keys& keys, Class cls, StrokeOptions& o, std::vector<std::string>& brushes,
                  Palette& colors);

// Scene keys of the water strokes (water.*).
void declare_keys(Keys& keys, WaterOptions& o);

}  // namespace panomap
