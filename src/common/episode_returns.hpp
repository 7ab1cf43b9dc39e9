// Undiscounted returns of training episodes: the `reward` column is the mean return of the
// last 20 completed episodes (paper/settings.md, section 4), over all environment copies of the run.
#pragma once
#include <deque>
#include <limits>
#include <numeric>
#include <vector>

namespace micarl {

class EpisodeReturns {
 public:
  explicit EpisodeReturns(int copies = 1, int window = 20) : running_(copies, 0.0), window_(window) {}

  // Copy k received `reward`; `done` ends its episode.
  void add(int k, double reward, bool done) {
    running_[k] += reward;
    if (!done) return;
    completed_.push_back(running_[k]);
    if (static_cast<int>(completed_.size()) > window_) completed_.pop_front();
    running_[k] = 0;
    ++episodes_;
  }

  // Mean of the last `window` completed returns; NaN before any episode has completed.
  double mean() const {
    if (completed_.empty()) return std::numeric_limits<double>::quiet_NaN();
    return std::accumulate(completed_.begin(), completed_.end(), 0.0) / completed_.size();
  }
  long episodes() const { return episodes_; }

  // The whole state, for checkpoints: running returns per copy, the window, episodes so far.
  const std::vector<double>& running() const { return running_; }
  std::vector<double> window() const { return {completed_.begin(), completed_.end()}; }
  void restore(const std::vector<double>& running, const std::vector<double>& window, long episodes) {
    running_ = running;
    completed_.assign(window.begin(), window.end());
    episodes_ = episodes;
  }

 private:
  std::vector<double> running_;
  std::deque<double> completed_;
  int window_;
  long episodes_ = 0;
};

}  // namespace micarl
