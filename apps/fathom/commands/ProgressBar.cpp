#include "commands/ProgressBar.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace fathom::app {

ProgressBar::ProgressBar(std::string label) : label_(std::move(label)), terminal_(isatty(STDERR_FILENO) == 1) {}

ProgressBar::~ProgressBar() {
  if (shown_) std::fprintf(stderr, "\n");
}

void ProgressBar::update(double fraction) {
  if (!terminal_) return;
  if (!shown_ && std::chrono::steady_clock::now() - start_ < std::chrono::seconds(1)) return;
  fraction = std::clamp(fraction, 0.0, 1.0);
  const int width = 30;
  const int filled = int(fraction * width + 0.5);
  std::fprintf(stderr, "\r%s [%s%s] %3d%%", label_.c_str(), std::string(size_t(filled), '#').c_str(),
               std::string(size_t(width - filled), '.').c_str(), int(fraction * 100 + 0.5));
  std::fflush(stderr);
  shown_ = true;
}

}  // namespace fathom::app
