// Brush images (paper §4.3, Fig. 10 and 17): alpha shapes shipped in brushes/, with an
// optional grey tone that shades the stroke colour (1 = the colour itself).
#pragma once
#include <string>
#include <vector>

#include "core/image.h"

namespace panomap {

struct Brush {
  Image<float> alpha;  // 0..1
  Image<float> tone;   // multiplies the stroke colour
  std::string path;
  // The tone of its core: the mean over the texels of half its peak alpha or more whose tone
  // is nearer their highest than their lowest (core_tone_of). What a lit rim is lifted to and
  // past (lit_tone).
  float core_tone = 1;
  // Bilinear sample at (u, v) in [0,1]^2 (u across the width, v down the height).
  float alpha_at(float u, float v) const { return sample(alpha, u, v); }
  float tone_at(float u, float v) const { return sample(tone, u, v); }
  // The alpha-weighted mean tone across the width at u (down the image's column): what a
  // stroke too narrow to show its core and rim is painted with.
  float tone_across(float u) const;
  float aspect() const {
    return alpha.width() > 0 ? float(alpha.height()) / float(alpha.width()) : 1;
  }

 private:
  static float sample(const Image<float>& im, float u, float v);
};

// The core tone of a brush's alpha and tone (Brush::core_tone); 1 without tone.
float core_tone_of(const Brush& b);

// Reads an image as a brush: its alpha channel (or its luminance if it has none) as alpha,
// its luminance as tone. Throws InputError naming the file.
Brush load_brush(const std::string& path);
std::vector<Brush> load_brushes(const std::vector<std::string>& paths, const std::string& key);

}  // namespace panomap
