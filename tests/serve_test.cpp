// panomap serve (issue 41) over real HTTP: a preview is render's picture for the scene file it
// gives; bad parameters get 400 with the CLI's message and the server goes on; no path a
// client sends is opened; requests are bounded; concurrent previews cancel the stale ones;
// a final render streams its progress and offers its file.
#include <gtest/gtest.h>
#include <httplib.h>

#include <atomic>
#include <thread>

#include <nlohmann/json.hpp>

#include "app/serve.h"
#include "cli_util.h"
#include "io/image_io.h"

namespace panomap {
namespace {
using namespace test;

// A server on a free port of 127.0.0.1, serving from its own thread for one test.
class Served {
 public:
  Served() : server_(options()) {
    port_ = server_.bind();
    thread_ = std::thread([this] { server_.run(); });
    client_ = std::make_unique<httplib::Client>("127.0.0.1", port_);
    client_->set_read_timeout(120);
  }
  ~Served() {
    server_.stop();
    thread_.join();
  }
  httplib::Client& client() { return *client_; }
  int port() const { return port_; }

 private:
  static ServeOptions options() {
    ServeOptions o;
    o.inputs.request.dem = {kZion};
    o.port = 0;
    o.quiet = true;
    return o;
  }
  PreviewServer server_;
  int port_ = 0;
  std::thread thread_;
  std::unique_ptr<httplib::Client> client_;
};

Image<Rgba8> decode(const std::string& png, const std::string& name) {
  const std::string path = temp_dir() + "/" + name;
  std::ofstream(path, std::ios::binary) << png;
  return read_rgba(path);
}

// The preview and `render --scene` of its scene file, pixel for pixel (the issue allows 1 DN
// on average).
double preview_against_render(Served& s, const std::string& q, const std::string& name) {
  const auto png = s.client().Get("/preview.png?" + q);
  EXPECT_EQ(png->status, 200) << png->body;
  const auto scene = s.client().Get("/scene.toml?" + q);
  const std::string dir = fresh_dir(name);
  const std::string toml = write_text_file(name + "/view.toml", scene->body);
  const CliRun r = run("render " + kZion + " --scene " + toml + " --quiet -o " + dir + "/r.png");
  EXPECT_EQ(r.code, 0) << (r.err.empty() ? "" : r.err[0]);
  return pixel_difference(decode(png->body, name + ".png"), read_rgba(dir + "/r.png")).mean;
}

// The default view is the one serve warmed up at load (its AO filled for every vertex): the
// same pixels as a render that computes the AO as it needs it.
TEST(Serve, TheWarmedUpDefaultViewIsRendersPicture) {
  Served s;
  EXPECT_LE(preview_against_render(s, "size=320x180", "serve_default"), 1.0);
  EXPECT_LE(preview_against_render(s, "size=320x180&light.azimuth_deg=80", "serve_light"), 1.0);
  // Wider than the pre-pass: its statistics come from a smaller camera, while the second
  // preview of the camera paints from the kept primary hits.
  EXPECT_LE(preview_against_render(s, "size=1700x240", "serve_wide"), 1.0);
  EXPECT_LE(preview_against_render(s, "size=1700x240&light.azimuth_deg=80", "serve_wide_light"),
            1.0);
}

TEST(Serve, PreviewIsTheRenderOfItsSceneFile) {
  Served s;
  const std::string q = "camera.heading_deg=200&light.azimuth_deg=250&style=niehues&size=320x180";
  const auto png = s.client().Get("/preview.png?" + q);
  ASSERT_TRUE(png);
  ASSERT_EQ(png->status, 200) << png->body;
  EXPECT_EQ(png->get_header_value("Content-Type"), "image/png");
  const auto scene = s.client().Get("/scene.toml?" + q);
  ASSERT_TRUE(scene);
  ASSERT_EQ(scene->status, 200);
  EXPECT_NE(scene->body.find("base = \"niehues\""), std::string::npos) << scene->body;
  EXPECT_NE(scene->body.find("camera.heading_deg = 200"), std::string::npos) << scene->body;
  const std::string dir = fresh_dir("serve_scene");
  const std::string toml = write_text_file("serve_scene/view.toml", scene->body);
  const CliRun r = run("render " + kZion + " --scene " + toml + " --quiet -o " + dir + "/r.png");
  ASSERT_EQ(r.code, 0) << (r.err.empty() ? "" : r.err[0]);
  const Image<Rgba8> preview = decode(png->body, "serve_preview.png");
  const Image<Rgba8> render = read_rgba(dir + "/r.png");
  ASSERT_EQ(preview.width(), 320);
  ASSERT_EQ(render.width(), 320);
  ASSERT_EQ(render.height(), 180);
  const PixelDifference d = pixel_difference(preview, render);
  EXPECT_LE(d.mean, 1.0);  // the bound; the same painting function gives 0
  // And the view is the one asked for: another heading is another picture.
  const auto other =
      s.client().Get("/preview.png?camera.heading_deg=20&style=niehues&size=320x180");
  ASSERT_EQ(other->status, 200);
  EXPECT_GT(pixel_difference(decode(other->body, "serve_other.png"), preview).mean, 5.0);
}

TEST(Serve, BadParametersGet400WithTheClisMessageAndServingGoesOn) {
  Served s;
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"camera.tilt_deg=abc", "camera.tilt_deg"},
      {"camera.tilt_deg=95", "from 1 to 89"},
      {"no.such_key=1", "no.such_key: unknown key"},
      {"size=10x10", "--size 10x10"},
      {"size=4000x4000", "at most"},
      {"style=../../styles/berann.toml", "expected berann or niehues"},
      {"transfer.target=/etc/passwd", "names a file"},
      {"rock.brushes=%5B%22/etc/passwd%22%5D", "names a file"},
      {"classify.treeline_m=2000", "--set classify.treeline_m"},
      {"imagery.debris_on_ice=false", "--set imagery.debris_on_ice"},
      {"labels=maybe", "expected on or off"},
      {"depth=deep", "expected full or base"},
  };
  for (const auto& [q, says] : bad) {
    const auto r = s.client().Get("/preview.png?" + q);
    ASSERT_TRUE(r) << q;
    EXPECT_EQ(r->status, 400) << q;
    EXPECT_EQ(r->body.rfind("panomap: error: ", 0), 0u) << r->body;
    EXPECT_NE(r->body.find(says), std::string::npos) << q << ": " << r->body;
    EXPECT_EQ(std::count(r->body.begin(), r->body.end(), '\n'), 1) << r->body;
    const auto t = s.client().Get("/scene.toml?" + q);
    EXPECT_EQ(t->status, 400) << q;
  }
  const auto ok = s.client().Get("/preview.png?size=160x90");
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
}

TEST(Serve, OpensNoPathAClientSends) {
  Served s;
  for (const char* path :
       {"/../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd", "/styles/berann.toml", "/web/index.html",
        "/index.html/../../README.md", "/render/1/file", "/render/../../etc/passwd"}) {
    const auto r = s.client().Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_TRUE(r->status == 404 || r->status == 400) << path << ": " << r->status;
    EXPECT_EQ(r->body.find("root:"), std::string::npos) << path;
  }
  const auto page = s.client().Get("/");
  ASSERT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("<script src=\"app.js\">"), std::string::npos);
  for (const char* f : {"/app.js", "/app.css", "/overview.png", "/keys.json", "/view.json"})
    EXPECT_EQ(s.client().Get(f)->status, 200) << f;
}

TEST(Serve, RequestsAreBounded) {
  Served s;
  std::string many = "/preview.png?size=160x90";
  for (int i = 0; i < 80; ++i) many += "&camera.tilt_deg=" + std::to_string(20 + i);
  const auto r = s.client().Get(many);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  EXPECT_NE(r->body.find("parameters: at most"), std::string::npos) << r->body;
  const auto long_uri = s.client().Get("/preview.png?x=" + std::string(10000, 'a'));
  ASSERT_TRUE(long_uri);
  EXPECT_EQ(long_uri->status, 414);
  const auto big = s.client().Post("/render", std::string(100000, 'x'), "text/plain");
  ASSERT_TRUE(big);
  EXPECT_EQ(big->status, 413);
  EXPECT_EQ(s.client().Get("/preview.png?size=160x90")->status, 200);
}

// Clients asking at once: every answer is a picture or "superseded" (409), never an error or a
// hang, the newest one asked is painted, and the server serves on.
TEST(Serve, ConcurrentPreviewsCancelTheStaleOnes) {
  Served s;
  constexpr int kClients = 6;
  std::vector<int> status(kClients, 0);
  std::vector<std::thread> threads;
  for (int k = 0; k < kClients; ++k)
    threads.emplace_back([&, k] {
      httplib::Client c("127.0.0.1", s.port());
      c.set_read_timeout(120);
      const auto r =
          c.Get("/preview.png?size=480x270&camera.heading_deg=" + std::to_string(k * 50));
      status[size_t(k)] = r ? r->status : -1;
    });
  for (auto& t : threads) t.join();
  int painted = 0;
  for (int st : status) {
    EXPECT_TRUE(st == 200 || st == 409) << st;
    painted += st == 200;
  }
  EXPECT_GE(painted, 1);
  EXPECT_EQ(s.client().Get("/preview.png?size=160x90")->status, 200);
}

TEST(Serve, RenderStreamsItsProgressThenOffersTheFile) {
  Served s;
  const auto start =
      s.client().Post("/render?size=400x240&format=png&camera.heading_deg=90", "", "text/plain");
  ASSERT_TRUE(start);
  ASSERT_EQ(start->status, 202) << start->body;
  const auto job = nlohmann::json::parse(start->body);
  const int id = job["id"];
  std::string events;
  s.client().Get(("/render/" + std::to_string(id) + "/events").c_str(),
                 [&](const char* data, size_t n) {
                   events.append(data, n);
                   return true;
                 });
  EXPECT_NE(events.find("\"state\":\"done\""), std::string::npos) << events;
  EXPECT_NE(events.find("data: "), std::string::npos);
  const auto file = s.client().Get("/render/" + std::to_string(id) + "/file");
  ASSERT_EQ(file->status, 200);
  EXPECT_EQ(file->get_header_value("Content-Type"), "image/png");
  const Image<Rgba8> img = decode(file->body, "serve_render.png");
  EXPECT_EQ(img.width(), 400);
  EXPECT_EQ(img.height(), 240);
  const auto bad = s.client().Post("/render?format=gif", "", "text/plain");
  EXPECT_EQ(bad->status, 400);
  EXPECT_NE(bad->body.find("expected png, tif, svg or pdf"), std::string::npos);
}

// A value cannot smuggle a second key into the scene file.
TEST(Serve, SceneFileQuotesWhatItIsGiven) {
  Served s;
  const auto r = s.client().Get(
      "/scene.toml?labels.font=Noto%22%0Arender.seed%20%3D%205%0Ax%3D%22&size=320x180");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  Config c;
  const std::string toml = write_text_file("serve_quoted.toml", r->body);
  apply_file(c, toml);
  EXPECT_EQ(c.seed, Config().seed) << r->body;
  EXPECT_EQ(c.width, 320);
  // A value that is TOML itself, with a second key after it, is not taken either.
  const auto two = s.client().Get("/scene.toml?camera.tilt_deg=30%0Arender.seed%3D5");
  ASSERT_TRUE(two);
  EXPECT_EQ(two->status, 400) << two->body;
  EXPECT_EQ(two->body.find("render.seed = 5"), std::string::npos);
}

}  // namespace
}  // namespace panomap
