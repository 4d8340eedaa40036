#include "app/serve.h"

#include <httplib.h>
#include <spdlog/spdlog.h>

#include <pthread.h>
#include <atomic>
#include <chrono>
#include <condition_variable>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "app/flags.h"
#include "core/fs.h"
#include "core/image.h"
#include "io/image_io.h"

namespace panomap {
namespace {

namespace fs = std::filesystem;

// What one request may cost: its size, its parameters, the threads that serve it.
constexpr size_t kMaxPayload = 16 * 1024;
constexpr size_t kMaxParameters = 64;
constexpr int kServerThreads = 4;
constexpr size_t kKeptRenders = 8;

// A preview that a newer one replaced while it was being painted.
struct Superseded {};

// The page: static files installed with the program, read once, served by name.
struct Page {
  std::string name, type, body;
};
std::vector<Page> read_page() {
  const fs::path dir = fs::path(data_dir()) / "web";
  std::vector<Page> pages;
  for (const auto& [name, type] : std::vector<std::pair<std::string, std::string>>{
           {"index.html", "text/html; charset=utf-8"},
           {"app.js", "text/javascript; charset=utf-8"},
           {"app.css", "text/css; charset=utf-8"}}) {
    std::ifstream in(dir / name, std::ios::binary);
    if (!in)
      throw InternalError((dir / name).string() + ": the page is missing; reinstall panomap");
    std::ostringstream s;
    s << in.rdbuf();
    pages.push_back({name, type, s.str()});
  }
  return pages;
}

std::vector<std::pair<std::string, std::string>> params_of(const httplib::Request& req) {
  if (req.params.size() > kMaxParameters)
    throw InputError(fmt::format("{} parameters: at most {}", req.params.size(), kMaxParameters));
  return {req.params.begin(), req.params.end()};
}

void bad_request(httplib::Response& res, const std::string& message) {
  res.status = 400;
  res.set_content("panomap: error: " + message + "\n", "text/plain; charset=utf-8");
}

// A final render in the background: its progress, and its file when done.
struct RenderJob {
  int id = 0;
  std::string path, format;
  std::mutex m;
  std::condition_variable changed;
  std::string state = "running", stage, error;
  double done = 0;
  double seconds = 0;
  Json json() {
    std::lock_guard lock(m);
    Json j = {{"id", id},         {"state", state},     {"stage", stage},
              {"progress", done}, {"seconds", seconds}, {"format", format}};
    if (!error.empty()) j["error"] = error;
    return j;
  }
};

}  // namespace

struct PreviewServer::State {
  ServeOptions options;
  std::vector<Page> page;
  ViewSession session;
  httplib::Server http;
  fs::path work;  // the renders' files: a folder of our own, removed at the end
  std::mutex paint_mutex;
  std::atomic<uint64_t> latest{0};
  std::mutex jobs_mutex;
  std::map<int, std::shared_ptr<RenderJob>> jobs;
  std::thread worker;
  std::atomic<bool> stopping{false};
  int next_job = 1;

  State(const ServeOptions& o, Progress& progress)
      : options(o), page(read_page()), session(o.inputs, progress) {
    std::string tmpl = (fs::temp_directory_path() / "panomap-serve-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw InternalError("cannot create a folder for the renders");
    work = tmpl;
  }
  ~State() {
    std::error_code ec;
    fs::remove_all(work, ec);
  }

  void routes();
  void preview(const httplib::Request& req, httplib::Response& res);
  void start_render(const httplib::Request& req, httplib::Response& res);
  void render_events(const std::shared_ptr<RenderJob>& job, httplib::Response& res);
  std::shared_ptr<RenderJob> job_of(const httplib::Request& req);
};

// Runs `fn`, answering bad input with 400 and the CLI's message, anything else with 500.
template <typename F>
void guarded(httplib::Response& res, F&& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    bad_request(res, e.what());
  } catch (const Superseded&) {
    res.status = 409;
    res.set_content("superseded by a newer preview\n", "text/plain");
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    res.status = 500;
    res.set_content(std::string("panomap: ") + e.what() + "\n", "text/plain; charset=utf-8");
  }
}

void PreviewServer::State::preview(const httplib::Request& req, httplib::Response& res) {
  const ViewQuery q = parse_view_query(params_of(req), kMaxPreviewPixels);
  const uint64_t me = ++latest;  // a newer preview cancels this one between stages
  std::lock_guard lock(paint_mutex);
  if (latest != me) throw Superseded{};
  Progress progress(true);
  progress.observe([&](const std::string&, double) {
    if (latest != me || stopping) throw Superseded{};
  });
  const auto t0 = std::chrono::steady_clock::now();
  const Image<Rgba8> img = session.paint(q, progress);
  const std::string png = encode_png(img);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.set_header("Cache-Control", "no-store");
  res.set_header("X-Panomap-Seconds", fmt::format("{:.3f}", s));
  res.set_content(png, "image/png");
}

std::shared_ptr<RenderJob> PreviewServer::State::job_of(const httplib::Request& req) {
  const auto id = whole<int>(req.matches[1].str(), 1, 1 << 30);
  std::lock_guard lock(jobs_mutex);
  auto it = id ? jobs.find(*id) : jobs.end();
  if (it == jobs.end()) throw InputError("render " + req.matches[1].str() + ": no such render");
  return it->second;
}

void PreviewServer::State::start_render(const httplib::Request& req, httplib::Response& res) {
  std::vector<std::pair<std::string, std::string>> view;
  std::string format = "png", print, dpi, size;
  for (const auto& [k, v] : params_of(req)) {
    if (k == "format") {
      if (v != "png" && v != "tif" && v != "svg" && v != "pdf")
        throw InputError("format " + v + ": expected png, tif, svg or pdf");
      format = v;
    } else if (k == "print") {
      print = v;
    } else if (k == "dpi") {
      dpi = v;
    } else if (k == "size") {
      size = v;  // any size render takes, not the preview's bound
    } else {
      view.emplace_back(k, v);
    }
  }
  ViewQuery q = parse_view_query(view, kMaxPreviewPixels);
  RenderRequest rq = session.render_request(q);
  if (!size.empty() && !print.empty())
    throw InputError("print " + print + ": give print or size, not both");
  if (!size.empty()) parse_size(size, rq.config);
  const double d = dpi.empty() ? 0 : positive_flag("dpi", dpi, 10000, "dots per inch");
  if (!print.empty()) parse_print(print, d > 0 ? d : 300, rq.config);
  rq.dpi = !print.empty() && d == 0 ? 300 : d;
  auto job = std::make_shared<RenderJob>();
  {
    std::lock_guard lock(jobs_mutex);
    for (const auto& [id, j] : jobs)
      if (j->json()["state"] == "running")
        throw InputError(fmt::format("render {} is still being painted; one at a time", id));
    job->id = next_job++;
    job->format = format;
    job->path = (work / fmt::format("panorama_{}.{}", job->id, format)).string();
    jobs[job->id] = job;
    while (jobs.size() > kKeptRenders) {
      std::error_code ec;
      fs::remove(jobs.begin()->second->path, ec);
      jobs.erase(jobs.begin());
    }
  }
  rq.output = job->path;
  if (worker.joinable()) worker.join();  // the last one has finished
  worker = std::thread([this, job, rq]() mutable {
    rq.observer = [this, job](const std::string& stage, double done) {
      if (stopping) throw Superseded{};
      std::lock_guard lock(job->m);
      job->stage = stage;
      job->done = done;
      job->changed.notify_all();
    };
    const auto t0 = std::chrono::steady_clock::now();
    std::string state = "done", error;
    try {
      render_painting(rq);
    } catch (const InputError& e) {
      state = "failed";
      error = e.what();
    } catch (const Superseded&) {
      state = "failed";
      error = "the server stopped";
    } catch (const std::exception& e) {
      state = "failed";
      error = e.what();
    }
    release_kept_blocks();  // the painting's channels go back to the system (core/image.h)
    std::lock_guard lock(job->m);
    job->state = state;
    job->error = error;
    job->done = state == "done" ? 1 : job->done;
    job->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    job->changed.notify_all();
  });
  res.status = 202;
  res.set_content(job->json().dump(), "application/json");
}

// Server-sent events: the job's state each time it changes, until it is done or failed.
void PreviewServer::State::render_events(const std::shared_ptr<RenderJob>& job,
                                         httplib::Response& res) {
  res.set_header("Cache-Control", "no-store");
  res.set_chunked_content_provider(
      "text/event-stream", [this, job](size_t, httplib::DataSink& sink) {
        // The state sent is the state tested: testing a second reading could end the stream
        // on "done" without ever sending it.
        const Json now = job->json();
        const std::string msg = "data: " + now.dump() + "\n\n";
        if (!sink.write(msg.data(), msg.size())) return false;
        if (now["state"] != "running" || stopping) {
          sink.done();
          return true;
        }
        std::unique_lock lock(job->m);
        job->changed.wait_for(lock, std::chrono::seconds(1), [&] {
          return job->state != now["state"] || job->stage != now["stage"] ||
                 job->done != now["progress"].get<double>();
        });
        return true;
      });
}

void PreviewServer::State::routes() {
  for (const Page& p : page) {
    const std::string route = p.name == "index.html" ? "/" : "/" + p.name;
    http.Get(route, [&p](const httplib::Request&, httplib::Response& res) {
      res.set_content(p.body, p.type);
    });
  }
  http.Get("/preview.png", [this](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] { preview(req, res); });
  });
  http.Get("/scene.toml", [this](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] {
      const ViewQuery q = parse_view_query(params_of(req), kMaxPreviewPixels);
      res.set_header("Content-Disposition", "attachment; filename=\"view.toml\"");
      res.set_content(session.scene_toml(q), "application/toml");
    });
  });
  http.Get("/view.json", [this](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] {
      const ViewQuery q = parse_view_query(params_of(req), kMaxPreviewPixels);
      res.set_header("Cache-Control", "no-store");
      res.set_content(session.facts_json(q).dump(), "application/json");
    });
  });
  http.Get("/overview.png", [this](const httplib::Request&, httplib::Response& res) {
    guarded(res, [&] { res.set_content(encode_png(session.overview()), "image/png"); });
  });
  http.Get("/keys.json", [](const httplib::Request&, httplib::Response& res) {
    guarded(res, [&] { res.set_content(keys_json(), "application/json"); });
  });
  http.Post("/render", [this](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] { start_render(req, res); });
  });
  http.Get(R"(/render/(\d+))", [this](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] { res.set_content(job_of(req)->json().dump(), "application/json"); });
  });
  http.Get(R"(/render/(\d+)/events)", [this](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] { render_events(job_of(req), res); });
  });
  http.Get(R"(/render/(\d+)/file)", [this](const httplib::Request& req, httplib::Response& res) {
    guarded(res, [&] {
      const auto job = job_of(req);
      if (job->json()["state"] != "done")
        throw InputError(fmt::format("render {}: not painted (yet)", job->id));
      std::ifstream in(job->path, std::ios::binary);
      std::ostringstream s;
      s << in.rdbuf();
      static const std::map<std::string, std::string> types = {{"png", "image/png"},
                                                               {"tif", "image/tiff"},
                                                               {"svg", "image/svg+xml"},
                                                               {"pdf", "application/pdf"}};
      res.set_header("Content-Disposition",
                     fmt::format("attachment; filename=\"panorama.{}\"", job->format));
      res.set_content(s.str(), types.at(job->format));
    });
  });
  http.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (res.body.empty()) res.set_content(fmt::format("{}\n", res.status), "text/plain");
  });
}

PreviewServer::PreviewServer(const ServeOptions& options) {
  Progress progress(options.quiet);
  state_ = std::make_unique<State>(options, progress);
  state_->session.warm_up(progress);
  State& s = *state_;
  s.http.new_task_queue = [] { return new httplib::ThreadPool(kServerThreads); };
  s.http.set_payload_max_length(kMaxPayload);
  s.http.set_read_timeout(10);
  s.http.set_keep_alive_max_count(100);
  s.routes();
}

PreviewServer::~PreviewServer() {
  stop();
  if (state_->worker.joinable()) state_->worker.join();
}

int PreviewServer::bind() {
  const ServeOptions& o = state_->options;
  if (o.port == 0) {
    const int port = state_->http.bind_to_any_port(o.host);
    if (port < 0) throw InputError("--host " + o.host + ": cannot listen there");
    return port;
  }
  if (!state_->http.bind_to_port(o.host, o.port))
    throw InputError(fmt::format("--port {}: cannot listen on {}:{} (in use, or not allowed)",
                                 o.port, o.host, o.port));
  return o.port;
}

void PreviewServer::run() {
  state_->http.listen_after_bind();
}

void PreviewServer::stop() {
  state_->stopping = true;
  state_->http.stop();
}

void serve(const ServeOptions& options) {
  if (options.host != "127.0.0.1" && options.host != "localhost" && options.host != "::1")
    spdlog::warn("--host {}: the view picker is open to every machine that can reach this one",
                 options.host);
  // Ctrl-C and SIGTERM stop the server from a thread of its own (sigwait): the threads made
  // after this block them, so none is interrupted mid-painting and no handler touches state.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  PreviewServer server(options);
  const int port = server.bind();
  const std::string shown =
      options.host.find(':') != std::string::npos ? "[" + options.host + "]" : options.host;
  std::printf("http://%s:%d/\n", shown.c_str(), port);
  std::fflush(stdout);
  std::thread waiter([&] {
    int sig = 0;
    sigwait(&stop_signals, &sig);
    server.stop();
  });
  server.run();
  pthread_kill(waiter.native_handle(), SIGTERM);  // the server stopped on its own: end the wait
  waiter.join();
}

}  // namespace panomap
