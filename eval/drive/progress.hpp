#pragma once
// Progress on long work: a redrawn bar on a terminal, a line every 10 % otherwise (logs, CI).

#include <chrono>
#include <cstdio>
#include <string>

namespace sylva::eval {

class Progress {
 public:
  // `out` null: silent.
  Progress(std::string label, std::FILE* out);
  void Update(double fraction, const std::string& detail = "");
  void Done(const std::string& detail = "");

 private:
  std::string label_;
  std::FILE* out_;
  bool tty_;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace sylva::eval
