// Brush images through GDAL (issue 44): the values as stored, straight alpha, a palette
// expanded, grey with alpha, and 16-bit scaled as 8-bit is.
#include "strokes/brush.h"

#include <gdal_priv.h>
#include <gtest/gtest.h>

#include <string>

#include "core/check.h"
#include "gdal_fixtures.h"
#include "terrain/gdal_util.h"

namespace panomap {
namespace {

std::string temp_png(const std::string& name) {
  return test::temp_dir() + "/brush_" + name;
}

// A 2 x 1 image of `bands` bands of `type`, values v[band][x], written as PNG.
std::string write_png(const std::string& name, GDALDataType type,
                      const std::vector<std::vector<double>>& v, GDALColorTable* palette = nullptr,
                      bool alpha_last = false) {
  gdal_init();
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  DatasetPtr ds(mem->Create("", 2, 1, int(v.size()), type, nullptr));
  for (size_t b = 0; b < v.size(); ++b) {
    GDALRasterBand* band = ds->GetRasterBand(int(b) + 1);
    std::vector<double> row = v[b];
    EXPECT_EQ(band->RasterIO(GF_Write, 0, 0, 2, 1, row.data(), 2, 1, GDT_Float64, 0, 0), CE_None);
    if (palette) band->SetColorTable(palette);
    if (alpha_last && b + 1 == v.size()) band->SetColorInterpretation(GCI_AlphaBand);
  }
  const std::string path = temp_png(name);
  GDALDriver* png = GetGDALDriverManager()->GetDriverByName("PNG");
  DatasetPtr out(png->CreateCopy(path.c_str(), ds.get(), false, nullptr, nullptr, nullptr));
  EXPECT_TRUE(out != nullptr);
  return path;
}

TEST(Brush, RgbaIsReadAsStoredWithStraightAlpha) {
  const Brush b = load_brush(
      write_png("rgba.png", GDT_Byte, {{255, 51}, {255, 51}, {255, 51}, {0, 102}}, nullptr, true));
  EXPECT_FLOAT_EQ(b.alpha(0, 0), 0);
  EXPECT_FLOAT_EQ(b.alpha(1, 0), 102 / 255.0f);
  EXPECT_NEAR(b.tone(0, 0), 1, 1e-6);  // not premultiplied: white under no alpha stays white
  EXPECT_NEAR(b.tone(1, 0), 51 / 255.0f, 1e-6);
}

TEST(Brush, PaletteAndGreyAlphaAndSixteenBitAreExpanded) {
  GDALColorTable ct;
  const GDALColorEntry opaque{20, 40, 60, 255}, clear{0, 0, 0, 0};
  ct.SetColorEntry(0, &opaque);
  ct.SetColorEntry(1, &clear);
  const Brush p = load_brush(write_png("palette.png", GDT_Byte, {{0, 1}}, &ct));
  EXPECT_FLOAT_EQ(p.alpha(0, 0), 1);
  EXPECT_FLOAT_EQ(p.alpha(1, 0), 0);
  EXPECT_NEAR(p.tone(0, 0), (0.2126f * 20 + 0.7152f * 40 + 0.0722f * 60) / 255, 1e-5);
  const Brush g = load_brush(write_png("grey_alpha.png", GDT_Byte, {{128, 255}, {255, 64}}));
  EXPECT_NEAR(g.tone(0, 0), 128 / 255.0f, 1e-6);
  EXPECT_NEAR(g.alpha(1, 0), 64 / 255.0f, 1e-6);
  const Brush w = load_brush(write_png("grey16.png", GDT_UInt16, {{65535, 32768}}));
  EXPECT_FLOAT_EQ(w.alpha(0, 0), 1);  // no alpha band: the grey is the alpha
  EXPECT_NEAR(w.alpha(1, 0), 0.5f, 1e-4);
}

TEST(Brush, AFileThatIsNoImageIsBadInput) {
  const std::string path = temp_png("not_an_image.png");
  std::FILE* f = std::fopen(path.c_str(), "w");
  std::fputs("not a png", f);
  std::fclose(f);
  try {
    load_brush(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace panomap
