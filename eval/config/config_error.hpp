#pragma once
// Bad user input (a scenario file, a --set override, a flag): one message naming the file, line
// and key, and what was expected. The CLI prints it on one line and exits with code 2.

#include <stdexcept>

namespace sylva::eval {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sylva::eval
