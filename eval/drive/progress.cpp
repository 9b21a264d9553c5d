#include "eval/drive/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace sylva::eval {

Progress::Progress(std::string label, std::FILE* out)
    : label_(std::move(label)),
      out_(out),
      tty_(out && isatty(fileno(out))),
      start_(std::chrono::steady_clock::now()) {}

void Progress::Update(double fraction, const std::string& detail) {
  if (!out_) return;
  fraction = std::clamp(fraction, 0.0, 1.0);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double eta = fraction > 0.01 ? elapsed * (1 - fraction) / fraction : 0.0;
  if (tty_) {
    const int width = 30, filled = static_cast<int>(std::lround(fraction * width));
    std::fprintf(out_, "\r%-8s [%s%s] %3.0f%%  %s  ETA %.0f s   ", label_.c_str(),
                 std::string(filled, '#').c_str(), std::string(width - filled, ' ').c_str(),
                 100 * fraction, detail.c_str(), eta);
    std::fflush(out_);
  } else {
    const int decile = static_cast<int>(fraction * 10);
    if (decile == last_decile_) return;
    last_decile_ = decile;
    std::fprintf(out_, "%s %3d%%  %s  ETA %.0f s\n", label_.c_str(), decile * 10, detail.c_str(),
                 eta);
  }
}

void Progress::Done(const std::string& detail) {
  if (!out_) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (tty_) std::fprintf(out_, "\r\033[K");
  std::fprintf(out_, "%s done in %.1f s  %s\n", label_.c_str(), elapsed, detail.c_str());
}

}  // namespace sylva::eval
