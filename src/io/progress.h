// Progress of a render: on a terminal one bar over the stages with an ETA from each stage's
// typical share of a poster render; otherwise a plain log line per stage; nothing when quiet.
// It also keeps each stage's time for the --stats report.
#pragma once
#include <chrono>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace panomap {

class Progress {
 public:
  explicit Progress(bool quiet);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  // Marks the end of stage `name`: its time is the time since the previous mark.
  void stage(const std::string& name);
  // Records stage `name`, which took `seconds` beside the others (on another core): its time
  // is not counted in the next stage's, and it does not notify the observer.
  void beside(const std::string& name, double seconds);
  double total() const;
  // Called at the end of each stage with its name and the share of a poster render done so
  // far (0-1, by the stages' typical weights): `panomap serve` streams it to the page, and
  // cancels a stale preview by throwing from it (between stages, on the painting's thread).
  using Observer = std::function<void(const std::string& stage, double done)>;
  void observe(Observer observer) { observer_ = std::move(observer); }
  const std::vector<std::pair<std::string, double>>& stages() const { return stages_; }

 private:
  using Clock = std::chrono::steady_clock;
  bool quiet_, tty_;
  bool drawn_ = false;
  double done_ = 0;
  Clock::time_point start_, last_;
  std::vector<std::pair<std::string, double>> stages_;
  Observer observer_;
};

// Peak resident memory of this process so far, MB.
double peak_rss_mb();

}  // namespace panomap
