// The PNG encoder (issue 44): any PNG reader gets back the very pixels, with the resolution.
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <vector>

#include "io/png.h"

namespace panomap {
namespace {

Image<Rgba8> noisy(int w, int h) {
  Image<Rgba8> img(w, h);
  uint32_t r = 7;
  for (size_t i = 0; i < img.size(); ++i) {
    r = r * 1664525u + 1013904223u;
    // Smooth rows with noise: what a painting's rows look like to the Up filter.
    const int x = int(i % size_t(w));
    img[i] = {uint8_t(x + (r >> 29)), uint8_t(r >> 24), uint8_t(i / size_t(w)), uint8_t(r >> 16)};
  }
  return img;
}

struct Decoded {
  int w = 0, h = 0, channels = 0;
  float dpi = 0;
  std::vector<uint8_t> px;
};

Decoded decode(const std::string& png) {
  std::vector<unsigned char> buf(png.begin(), png.end());
  OIIO::Filesystem::IOMemReader mem(buf.data(), buf.size());
  auto in = OIIO::ImageInput::create("png");
  EXPECT_TRUE(in != nullptr);
  OIIO::ImageSpec config, spec;
  config.attribute("oiio:UnassociatedAlpha", 1);  // straight alpha, as written
  in->set_ioproxy(&mem);
  EXPECT_TRUE(in->open("mem.png", spec, config)) << in->geterror();
  Decoded d{spec.width, spec.height, spec.nchannels, spec.get_float_attribute("XResolution", 0)};
  if (spec.get_string_attribute("ResolutionUnit") == "cm") d.dpi *= 2.54f;
  d.px.resize(size_t(d.w) * size_t(d.h) * size_t(d.channels));
  EXPECT_TRUE(in->read_image(0, 0, 0, d.channels, OIIO::TypeDesc::UINT8, d.px.data()));
  return d;
}

void expect_pixels(const Image<Rgba8>& img, const Decoded& d) {
  ASSERT_EQ(d.w, img.width());
  ASSERT_EQ(d.h, img.height());
  size_t wrong = 0;
  for (size_t i = 0; i < img.size(); ++i) {
    const uint8_t want[4] = {img[i].r, img[i].g, img[i].b, img[i].a};
    for (int c = 0; c < d.channels; ++c)
      wrong += d.px[i * size_t(d.channels) + size_t(c)] != want[c];
  }
  EXPECT_EQ(wrong, 0u);
}

TEST(Png, AnyReaderGetsTheVeryPixelsBack) {
  for (const auto& [w, h] : {std::pair{1, 1}, {3, 2}, {517, 301}}) {
    const Image<Rgba8> img = noisy(w, h);
    const Decoded rgb = decode(encode_png(img));
    EXPECT_EQ(rgb.channels, 3);
    expect_pixels(img, rgb);
    const Decoded rgba = decode(encode_png(img, {.alpha = true}));
    EXPECT_EQ(rgba.channels, 4);
    expect_pixels(img, rgba);
  }
}

TEST(Png, ALevelTradesSizeForTimeNotPixels) {
  const Image<Rgba8> img = noisy(640, 480);
  const std::string fast = encode_png(img, {.level = 1}), small = encode_png(img, {.level = 12});
  EXPECT_LT(small.size(), fast.size());
  expect_pixels(img, decode(small));
  expect_pixels(img, decode(fast));
}

TEST(Png, TheResolutionIsWritten) {
  const Image<Rgba8> img = noisy(20, 10);
  EXPECT_NEAR(decode(encode_png(img, {.dpi = 300})).dpi, 300, 0.5);
  EXPECT_EQ(decode(encode_png(img)).dpi, 0);
}

}  // namespace
}  // namespace panomap
