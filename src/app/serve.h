// `panomap serve` (issue 41): a view picker in the browser. The terrain is loaded once
// (app/session.h); the page asks for painted previews, the view's scene file and final
// renders over a small HTTP interface (README, "Choosing the view"), and nothing else.
#pragma once
#include <memory>
#include <string>

#include "app/session.h"

namespace panomap {

struct ServeOptions {
  ServeInputs inputs;
  std::string host = "127.0.0.1";  // --host: wider only when asked, with a warning
  int port = 8080;                 // 0: any free port
  bool quiet = false;
};

// The server: built (the terrain loaded, the page read), bound, then run until stop().
class PreviewServer {
 public:
  explicit PreviewServer(const ServeOptions& options);
  ~PreviewServer();
  PreviewServer(const PreviewServer&) = delete;
  PreviewServer& operator=(const PreviewServer&) = delete;
  // Binds options.host:port (any free port for 0); the port, or an InputError naming it.
  int bind();
  // Serves until stop() (from another thread or a signal).
  void run();
  void stop();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// `panomap serve`: prints the address on stdout and serves until interrupted.
void serve(const ServeOptions& options);

}  // namespace panomap
