#include "app/config.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <tuple>

#include "gdal_fixtures.h"

namespace panomap {

namespace {
std::string write_file(const std::string& name, const std::string& text) {
  std::string p = test::temp_dir() + "/" + name;
  std::ofstream(p) << text;
  return p;
}
std::string error_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Config, DefaultsAndOverrides) {
  Config c = default_config();
  EXPECT_EQ(c.render.ao_samples, 16);
  EXPECT_FALSE(c.camera.fov_deg.has_value());
  apply_set(c, "camera.tilt_deg=40");
  apply_set(c, "camera.fov_deg=20");
  apply_set(c, "silhouette.mode=line");
  apply_set(c, "landcover.codes.99=rock");
  EXPECT_EQ(c.camera.tilt_deg, 40);
  EXPECT_EQ(*c.camera.fov_deg, 20);
  EXPECT_EQ(c.base.silhouette.mode, SilhouetteMode::line);
  EXPECT_EQ(c.landcover.codes.at(99), Class::rock);
  EXPECT_EQ(c.landcover.codes.at(42), Class::evergreen);
  apply_set(c, "camera.fov_deg=\"auto\"");
  EXPECT_FALSE(c.camera.fov_deg.has_value());
}

TEST(Config, ErrorsNameFileLineAndKey) {
  Config c = default_config();
  std::string e =
      error_of([&] { apply_file(c, write_file("u.toml", "[camera]\ntilt_deg = 30\nzoom = 2\n")); });
  EXPECT_NE(e.find("u.toml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("camera.zoom"), std::string::npos) << e;
  e = error_of([&] { apply_file(c, write_file("t.toml", "[render]\nao_samples = \"many\"\n")); });
  EXPECT_NE(e.find("t.toml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("render.ao_samples"), std::string::npos) << e;
  e = error_of([&] { apply_file(c, write_file("r.toml", "[fall_lines]\ncliff_length_px = 0\n")); });
  EXPECT_NE(e.find("r.toml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("from 1 to 1000"), std::string::npos) << e;
  e = error_of([&] { apply_file(c, write_file("s.toml", "[camera\ntilt_deg = 3\n")); });
  EXPECT_NE(e.find("s.toml:1"), std::string::npos) << e;
  EXPECT_NE(e.find("syntax"), std::string::npos) << e;
  e = error_of([&] { apply_set(c, "render.width=-5"); });
  EXPECT_NE(e.find("render.width"), std::string::npos) << e;
  e = error_of([&] { apply_set(c, "nosuch.key=1"); });
  EXPECT_NE(e.find("nosuch.key"), std::string::npos) << e;
  e = error_of([&] {
    apply_file(c, write_file("b.toml", "[trees]\nevergreen_brushes = [\"missing.png\"]\n"));
  });
  EXPECT_NE(e.find("missing.png"), std::string::npos) << e;
}

TEST(Config, StyleStartsFromAnother) {
  Config c;
  const std::string p =
      write_file("mine.toml", "base = \"niehues\"\n[sky]\nzenith = \"#102030\"\n");
  apply_file(c, p);
  EXPECT_EQ(to_hex(c.base.sky.zenith), "#102030");
  // From niehues: its evergreen brushes, and from berann through niehues: snow brushes.
  EXPECT_NE(c.brushes[size_t(Class::evergreen)][0].find("niehues"), std::string::npos);
  EXPECT_FALSE(c.brushes[size_t(Class::snow)].empty());
  EXPECT_EQ(c.base.silhouette.mode, SilhouetteMode::line);
}

// Desert scrub is dry ground (NLCD 52 is its own class, not grass): in both shipped styles,
// its colours are warm (red over green; far in shade every class goes to the haze's blue), and
// its lit tones are warmer than grass's, so a shrubland never paints as a meadow.
TEST(Config, ShippedStylesPaintShrubAsDryGround) {
  for (const char* style : {"berann", "niehues"}) {
    Config c;
    apply_file(c, resolve_style(style));
    const Palette& shrub = c.base.colors[size_t(Class::shrub)];
    const Palette& grass = c.base.colors[size_t(Class::grass)];
    for (int shade = 0; shade < 2; ++shade)
      for (int tone = 0; tone < 3; ++tone)
        for (int far = 0; far < 2; ++far) {
          const Rgb s = shrub.c[size_t(shade)][size_t(tone)][size_t(far)];
          const Rgb g = grass.c[size_t(shade)][size_t(tone)][size_t(far)];
          if (!(shade && far)) {
            EXPECT_GE(s.r, s.g) << style << " shrub " << to_hex(s);
          }
          if (!shade) {
            EXPECT_GT(s.r / s.g, g.r / g.g) << style << " " << to_hex(s) << " vs grass";
          }
        }
  }
  EXPECT_EQ(nlcd_table().codes.at(52), Class::shrub);
  EXPECT_EQ(nlcd_table().codes.at(71), Class::grass);
}

// The land-cover products panomap knows, and how a scene's codes combine with them.
TEST(Config, LandcoverLegends) {
  Config c = default_config();
  EXPECT_EQ(c.landcover.legend, Legend::nlcd);
  apply_set(c, "landcover.legend=worldcover");
  EXPECT_EQ(c.landcover.codes.at(10), Class::evergreen);
  EXPECT_EQ(c.landcover.codes.at(20), Class::shrub);
  EXPECT_EQ(c.landcover.codes.at(60), Class::rock);
  EXPECT_EQ(c.landcover.codes.at(70), Class::snow);
  EXPECT_EQ(c.landcover.codes.at(80), Class::water);
  EXPECT_FALSE(c.landcover.codes.count(42));  // NLCD's codes are gone
  apply_set(c, "landcover.legend=corine");
  // The raster's grid codes and the level-3 codes name the same classes.
  for (auto [grid, level3, cls] : {std::tuple{1, 111, Class::grass},
                                   {24, 312, Class::evergreen},
                                   {29, 324, Class::shrub},
                                   {31, 332, Class::rock},
                                   {34, 335, Class::snow},
                                   {44, 523, Class::water}}) {
    EXPECT_EQ(c.landcover.codes.at(grid), cls) << grid;
    EXPECT_EQ(c.landcover.codes.at(level3), cls) << level3;
  }
  EXPECT_EQ(c.landcover.codes.size(), 88u);

  // Beside a legend, a scene's codes amend it, whatever the keys' order in the file.
  Config a = default_config();
  apply_file(a, write_file("wc.toml",
                           "[landcover.codes]\n30 = \"shrub\"\n[landcover]\nlegend = "
                           "\"worldcover\"\n"));
  EXPECT_EQ(a.landcover.codes.at(30), Class::shrub);
  EXPECT_EQ(a.landcover.codes.at(10), Class::evergreen);
  // Alone, they are the whole table, as for a product panomap does not know.
  Config b = default_config();
  apply_file(b, write_file("own.toml", "[landcover.codes]\n7 = \"rock\"\n"));
  EXPECT_EQ(b.landcover.codes.size(), 1u);
  EXPECT_EQ(b.landcover.legend, Legend::none);
  // --set amends whatever table there is.
  apply_set(b, "landcover.codes.8=snow");
  EXPECT_EQ(b.landcover.codes.size(), 2u);
  const std::string e = error_of([&] { apply_set(b, "landcover.legend=modis"); });
  EXPECT_NE(e.find("landcover.legend"), std::string::npos) << e;
  EXPECT_NE(e.find("worldcover"), std::string::npos) << e;
}

TEST(Config, SceneDocIsUpToDate) {
  std::ifstream f(std::string(PANOMAP_SOURCE_DIR) + "/docs/scene.md");
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, scene_markdown()) << "regenerate with: panomap keys --markdown > docs/scene.md";
}

}  // namespace panomap

namespace panomap {
namespace {

// Records the names a stage declares.
struct KeyNames : Keys {
  std::vector<std::string> names;
  void pixels(const std::string& k, double&, double, double, PixelScale, std::string,
              std::string) override {
    names.push_back(k);
  }
  void pixel_length(const std::string& k, int&, int64_t, int64_t, std::string,
                    std::string) override {
    names.push_back(k);
  }
  void real(const std::string& k, double&, double, double, std::string, std::string,
            std::string) override {
    names.push_back(k);
  }
  void real_auto(const std::string& k, std::optional<double>&, double, double, std::string,
                 std::string, std::string) override {
    names.push_back(k);
  }
  void integer(const std::string& k, int&, int64_t, int64_t, std::string, std::string, std::string,
               bool) override {
    names.push_back(k);
  }
  void integer(const std::string& k, uint64_t&, int64_t, int64_t, std::string, std::string,
               std::string) override {
    names.push_back(k);
  }
  void color(const std::string& k, Rgb&, std::string, std::string) override { names.push_back(k); }
  void palette(const std::string& k, Palette&, const std::string&) override {
    for (const char* part : {".lit_near", ".lit_far", ".shade_near", ".shade_far"})
      names.push_back(k + part);
  }
  void paths(const std::string& k, std::vector<std::string>&, std::string, std::string) override {
    names.push_back(k);
  }
  void image_path(const std::string& k, std::string&, std::string, std::string) override {
    names.push_back(k);
  }
  void widths(const std::string& k, std::vector<double>&, std::string, std::string) override {
    names.push_back(k);
  }
  void choice_of(const std::string& k, std::vector<std::string>, std::function<void(size_t)>,
                 std::function<size_t()>, std::string, std::string) override {
    names.push_back(k);
  }
  void text(const std::string& k, std::string&, std::string, std::string) override {
    names.push_back(k);
  }
  void boolean(const std::string& k, bool&, std::string, std::string) override {
    names.push_back(k);
  }
};

}  // namespace

// Each stage declares its keys beside itself, under its own section; the registry holds
// exactly those, once each, and a key a stage declares is one a scene file can set.
TEST(Keys, StagesDeclareTheirOwnKeysAndTheRegistryCollectsThem) {
  Config c = default_config();
  KeyNames surface, light, water;
  declare_keys(surface, c.surface);
  declare_keys(light, c.light);
  declare_keys(water, c.water);
  for (auto [names, prefix] : {std::pair{&surface, "terrain."}, std::pair{&light, "light."},
                               std::pair{&water, "water."}}) {
    ASSERT_FALSE(names->names.empty()) << prefix;
    for (const std::string& k : names->names) EXPECT_EQ(k.rfind(prefix, 0), 0u) << k;
  }
  std::set<std::string> documented;
  for (const KeyDoc& d : documented_keys())
    EXPECT_TRUE(documented.insert(d.key).second) << d.key << " declared twice";
  for (const auto* names : {&surface, &light, &water})
    for (const std::string& k : names->names) EXPECT_TRUE(documented.count(k)) << k;
  apply_set(c, "water.opacity=0.25");
  EXPECT_EQ(c.water.opacity, 0.25);
}

// Pixel keys are converted once, by the rule their stage declares: a size at least 1 px, an
// offset in proportion, a length in whole pixels; other keys are left alone.
TEST(Keys, PixelKeysFollowTheOutputWidth) {
  Config c = default_config();
  c.width = int(kReferenceWidth / 4);
  c.trees.spacing_px = 8;
  c.trees.pad_px = 2;
  c.base.silhouette.width_px = 2;  // a quarter would be 0.5 px: kept at 1
  c.cliff_length_px = 70;
  c.smoothing_radius_px = 3;  // px but not a size at the reference width
  c.rock.min_width_px = 0;    // the scaling alone (the minimum: the next test)
  const Config o = at_output_size(c);
  EXPECT_DOUBLE_EQ(o.trees.spacing_px, 2);
  EXPECT_DOUBLE_EQ(o.trees.pad_px, 0.5);
  EXPECT_DOUBLE_EQ(o.base.silhouette.width_px, 1);
  EXPECT_EQ(o.cliff_length_px, 18);
  EXPECT_EQ(o.rock.extend_to_px, 18);
  EXPECT_EQ(o.smoothing_radius_px, 3);
  ASSERT_EQ(o.rock.widths_px.size(), c.rock.widths_px.size());
  for (size_t i = 0; i < c.rock.widths_px.size(); ++i)
    EXPECT_DOUBLE_EQ(o.rock.widths_px[i], std::max(1.0, c.rock.widths_px[i] / 4));
}

// Below the stroke's min_width_px, the widths and the overlap grow by one factor from the
// scaled ones, so the narrowest stroke is min_width_px wide; above it nothing changes.
TEST(Keys, StrokesStopNarrowingAtTheirMinimumWidth) {
  Config c = default_config();
  c.rock.widths_px = {3, 4, 6};
  c.rock.overlap_px = 1;
  c.rock.min_width_px = 1.5;
  c.width = int(kReferenceWidth / 4);  // narrowest 0.75 px as scaled: doubled to 1.5
  Config o = at_output_size(c);
  ASSERT_EQ(o.rock.widths_px.size(), 3u);
  EXPECT_NEAR(o.rock.widths_px[0], 1.5, 1e-9);
  EXPECT_NEAR(o.rock.widths_px[1], 2.0, 1e-9);
  EXPECT_NEAR(o.rock.widths_px[2], 3.0, 1e-9);
  EXPECT_NEAR(o.rock.overlap_px, 0.5, 1e-9);
  c.width = int(kReferenceWidth);  // narrowest 3 px: as declared
  o = at_output_size(c);
  EXPECT_DOUBLE_EQ(o.rock.widths_px[0], 3);
  EXPECT_DOUBLE_EQ(o.rock.overlap_px, 1);
}

}  // namespace panomap
