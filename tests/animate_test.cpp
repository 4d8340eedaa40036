// panomap animate (issue 19): frames along a camera path whose strokes stay on the terrain.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_util.h"

namespace panomap {
namespace {
using namespace panomap::test;

const std::string kRainier = repo_data("mt_rainier_srtm3.tif");

std::string path_file(const std::string& dir, const std::string& text) {
  const std::string p = dir + "/path.toml";
  std::ofstream(p) << text;
  return p;
}

nlohmann::json stats(const std::string& p) {
  return nlohmann::json::parse(slurp(p));
}

TEST(Animate, AStillCameraGivesIdenticalFrames) {
  const std::string dir = fresh_dir("animate_still");
  const std::string path =
      path_file(dir, "fps = 8\n[[keyframe]]\ntime_s = 0\n[[keyframe]]\ntime_s = 0.25\n");
  const CliRun r = run("animate " + kRainier + " --size 320x180 --quiet --path " + path + " -o " +
                       dir + "/f --stats " + dir + "/s.json");
  ASSERT_EQ(r.code, 0) << (r.err.empty() ? "" : r.err[0]);
  const std::string f0 = slurp(dir + "/f/frame_0000.png");
  ASSERT_FALSE(f0.empty());
  EXPECT_EQ(slurp(dir + "/f/frame_0001.png"), f0);
  EXPECT_EQ(slurp(dir + "/f/frame_0002.png"), f0);
  EXPECT_FALSE(fs::exists(dir + "/f/frame_0003.png")) << "0.25 s at 8 fps is 3 frames";
  const nlohmann::json j = stats(dir + "/s.json");
  EXPECT_EQ(j["frame_count"], 3);
  ASSERT_EQ(j["frames"].size(), 3u);
  EXPECT_TRUE(j["frames"][0]["flicker"].is_null());
  EXPECT_NEAR(j["frames"][1]["flicker"].get<double>(), 0.0, 1e-9);
  EXPECT_EQ(j["frames"][1]["difference"].get<double>(), 0.0);
  EXPECT_NEAR(j["flicker_mean"].get<double>(), 0.0, 1e-9);
  EXPECT_EQ(j["mode"], "coherent");
  const std::string cmd = "/usr/bin/python3 -m jsonschema -i " + dir + "/s.json " +
                          std::string(PANOMAP_SOURCE_DIR) + "/docs/animate.schema.json 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

TEST(Animate, FramesAreTheSameForASeedOnAnyThreads) {
  const std::string dir = fresh_dir("animate_seed");
  const std::string path = path_file(dir,
                                     "fps = 8\n[[keyframe]]\ntime_s = 0\ncamera.heading_deg = 268\n"
                                     "[[keyframe]]\ntime_s = 0.25\ncamera.heading_deg = 270\n");
  const std::string in = "animate " + kRainier + " --size 320x180 --quiet --path " + path;
  ASSERT_EQ(run(in + " --seed 4 --threads 1 -o " + dir + "/a").code, 0);
  ASSERT_EQ(run(in + " --seed 4 --threads 2 -o " + dir + "/b").code, 0);
  ASSERT_EQ(run(in + " --seed 5 -o " + dir + "/c").code, 0);
  for (const char* f : {"/frame_0000.png", "/frame_0002.png"}) {
    EXPECT_EQ(slurp(dir + "/a" + f), slurp(dir + "/b" + f)) << f;
    EXPECT_NE(slurp(dir + "/a" + f), slurp(dir + "/c" + f)) << "another seed, other strokes";
  }
  EXPECT_NE(slurp(dir + "/a/frame_0000.png"), slurp(dir + "/a/frame_0002.png")) << "it moves";
}

// The measure: a camera drifting by a pixel or so a frame. Coherent frames change far
// less than frames painted as stills, both plainly and reprojected.
TEST(Animate, CoherentFramesFlickerLessThanImageSpaceOnes) {
  const std::string dir = fresh_dir("animate_flicker");
  const std::string path =
      path_file(dir,
                "fps = 12\n[[keyframe]]\ntime_s = 0\ncamera.heading_deg = "
                "269.9\n[[keyframe]]\ntime_s = 0.25\ncamera.heading_deg = 270\n");
  const std::string in = "animate " + kRainier + " --size 1280x720 --quiet --path " + path;
  ASSERT_EQ(run(in + " -o " + dir + "/c --stats " + dir + "/c.json").code, 0);
  ASSERT_EQ(run(in + " --image-space -o " + dir + "/i --stats " + dir + "/i.json").code, 0);
  const nlohmann::json c = stats(dir + "/c.json"), i = stats(dir + "/i.json");
  EXPECT_EQ(i["mode"], "image-space");
  double dc = 0, di = 0;
  for (size_t k = 1; k < c["frames"].size(); ++k) {
    dc += c["frames"][k]["difference"].get<double>();
    di += i["frames"][k]["difference"].get<double>();
    EXPECT_GT(c["frames"][k]["flicker_pixels"].get<int64_t>(), 500000);
  }
  EXPECT_LT(dc, 0.5 * di) << "consecutive frames";
  const double fc = c["flicker_mean"].get<double>(), fi = i["flicker_mean"].get<double>();
  EXPECT_GT(fc, 0);
  EXPECT_LT(fc, 0.5 * fi) << "reprojected";
  RecordProperty("flicker_coherent", std::to_string(fc));
  RecordProperty("flicker_image_space", std::to_string(fi));
}

TEST(Animate, VideoIsAnMp4AndNothingHalfWrittenIsLeft) {
  const std::string dir = fresh_dir("animate_video");
  const std::string path =
      path_file(dir, "fps = 4\n[[keyframe]]\ntime_s = 0\n[[keyframe]]\ntime_s = 0.5\n");
  const CliRun r = run("animate " + kRainier + " --size 161x91 --quiet --path " + path + " -o " +
                       dir + "/f --video " + dir + "/fly.mp4");
  ASSERT_EQ(r.code, 0) << (r.err.empty() ? "" : r.err[0]);
  // H.264 in an MP4, every frame of the path (0, 0.25 and 0.5 s at 4 fps), the odd size
  // padded to an even one, at 4 frames a second.
  const std::string probe = dir + "/probe.txt";
  ASSERT_EQ(std::system(("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                         "stream=codec_name,width,height,nb_read_frames,avg_frame_rate -of "
                         "default=noprint_wrappers=1 " +
                         dir + "/fly.mp4 > " + probe)
                            .c_str()),
            0);
  const std::string p = slurp(probe);
  for (const char* want :
       {"codec_name=h264", "width=162", "height=92", "nb_read_frames=3", "avg_frame_rate=4/1"})
    EXPECT_NE(p.find(want), std::string::npos) << want << " in " << p;
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_NE(e.path().filename().string()[0], '.') << e.path();
}

TEST(Animate, BadPathFilesGetOneLineAndExit2) {
  const std::string dir = fresh_dir("animate_bad");
  struct Case {
    std::string text, mention;
  };
  const std::vector<Case> cases{
      {"fps = 24\n", "no [[keyframe]]"},
      {"[[keyframe]]\ntime_s = 1\n[[keyframe]]\ntime_s = 0.5\n", "must increase"},
      {"[[keyframe]]\ntime_s = 0\ncamera.zoom = 2\n", "camera.zoom"},
      {"[[keyframe]]\ntime_s = 0\nlight.altitude_deg = \"high\"\n", "light.altitude_deg"},
      {"fps = 24\n[[keyframe\n", "TOML syntax"},
  };
  for (const Case& k : cases) {
    const std::string path = path_file(dir, k.text);
    const CliRun r =
        run("animate " + kRainier + " --size 160x90 --quiet --path " + path + " -o " + dir + "/f");
    EXPECT_EQ(r.code, 2) << k.text;
    ASSERT_EQ(r.err.size(), 1u) << k.text;
    EXPECT_NE(r.err[0].find(k.mention), std::string::npos) << r.err[0];
    EXPECT_NE(r.err[0].find("path.toml"), std::string::npos) << "names the file: " << r.err[0];
  }
  const CliRun missing =
      run("animate " + kRainier + " --path " + dir + "/none.toml -o " + dir + "/f");
  EXPECT_EQ(missing.code, 2);
  const CliRun video =
      run("animate " + kRainier + " --path " + path_file(dir, "[[keyframe]]\ntime_s = 0\n") +
          " -o " + dir + "/f --video " + dir + "/v.avi");
  EXPECT_EQ(video.code, 2);
  ASSERT_EQ(video.err.size(), 1u);
  EXPECT_NE(video.err[0].find(".mp4"), std::string::npos) << video.err[0];
  const std::string dem = dir + "/dem.tif";
  fs::copy_file(kRainier, dem, fs::copy_options::overwrite_existing);
  const std::string before = slurp(dem);
  const CliRun clash =
      run("animate " + dem + " --quiet --path " + path_file(dir, "[[keyframe]]\ntime_s = 0\n") +
          " -o " + dir + "/f --stats " + dem);
  EXPECT_EQ(clash.code, 2);
  ASSERT_EQ(clash.err.size(), 1u);
  EXPECT_NE(clash.err[0].find("never overwritten"), std::string::npos) << clash.err[0];
  EXPECT_EQ(slurp(dem), before) << "the DEM is never overwritten";
}

// render --coherent: a still painted as a fly-through's frame, from seeds on the surface.
TEST(Animate, AStillRenderCanPaintFromSurfaceSeeds) {
  const std::string dir = fresh_dir("animate_coherent_still");
  const std::string in = "render " + kRainier + " --size 640x400 --quiet";
  ASSERT_EQ(run(in + " -o " + dir + "/image.png").code, 0);
  ASSERT_EQ(
      run(in + " --coherent --threads 1 --stats " + dir + "/c.json -o " + dir + "/c1.png").code, 0);
  ASSERT_EQ(run(in + " --coherent --threads 2 -o " + dir + "/c2.png").code, 0);
  EXPECT_EQ(slurp(dir + "/c1.png"), slurp(dir + "/c2.png"));
  EXPECT_NE(slurp(dir + "/c1.png"), slurp(dir + "/image.png"));
  const nlohmann::json j = stats(dir + "/c.json");
  EXPECT_GT(j["trees"]["count"].get<int>(), 1000);
  EXPECT_GT(j["strokes"]["rock"]["count"].get<int>(), 50);
  EXPECT_GT(j["strokes"]["rock"]["coverage"].get<double>(), 0.3);
  EXPECT_GT(j["strokes"]["snow"]["count"].get<int>(), 5);
  const CliRun tiled = run(in + " --coherent --tile-size 256 -o " + dir + "/t.png");
  EXPECT_EQ(tiled.code, 2);
  ASSERT_EQ(tiled.err.size(), 1u);
  EXPECT_NE(tiled.err[0].find("--coherent"), std::string::npos) << tiled.err[0];
}

}  // namespace
}  // namespace panomap
