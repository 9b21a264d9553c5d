#pragma once
// A fresh folder with a tiny scenario (a 3 s flight over a 40 m forest: a run takes a second or
// two) and the sweeps over it, for the tests that start real `sylva run` processes.

#include <filesystem>
#include <fstream>
#include <string>

#include "eval/study/sweep.hpp"
#include "eval/study/sweep_runner.hpp"
#include "tests/file_helpers.hpp"

namespace sylva::eval::testing {

struct Folder {
  std::filesystem::path dir;
  Folder() {
    dir = sylva::testing::FreshTestFolder("sylva_runner");
    // A 3 s flight over a small forest: a run takes a second or two.
    std::ofstream(dir / "tiny.yaml") << "name: tiny\nscene: {size_m: [40, 40]}\nduration_s: 3\n";
  }
  ~Folder() { std::filesystem::remove_all(dir); }
  Sweep Load(const std::string& body) const {
    std::ofstream(dir / "sweep.yaml") << "name: t\nbase: tiny.yaml\n" << body;
    return LoadSweep((dir / "sweep.yaml").string());
  }
  SweepOptions Options(int jobs) const {
    SweepOptions o;
    o.out = (dir / "out").string();
    o.jobs = jobs;
    o.sylva = SYLVA_CLI;
    o.log = nullptr;
    return o;
  }
};

}  // namespace sylva::eval::testing
