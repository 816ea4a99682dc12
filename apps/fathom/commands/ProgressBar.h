#pragma once
// One line on a terminal for work that takes longer than a second; nothing otherwise (a pipe, a
// log, or work that finishes before anyone would look).
#include <chrono>
#include <string>

namespace fathom::app {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void update(double fraction);

 private:
  std::string label_;
  bool terminal_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace fathom::app
