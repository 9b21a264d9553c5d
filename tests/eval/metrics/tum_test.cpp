#include "eval/metrics/tum.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "eval/config/config_error.hpp"

namespace sylva::eval {
namespace {

TEST(Tum, WritesTheTumLineFormatAndReadsItBack) {
  const auto path = (std::filesystem::temp_directory_path() / "sylva_tum_test.tum").string();
  TumPose p;
  p.t_s = 1.5;
  p.p = {1, -2, 3.25};
  p.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  WriteTum({p}, path);
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.substr(0, 36), "1.500000 1.000000 -2.000000 3.250000");  // t x y z first
  const auto back = ReadTum(path);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_NEAR(back[0].q.angularDistance(p.q), 0.0, 1e-8);  // then qx qy qz qw
  std::ofstream(path) << "1 2 3\n";
  EXPECT_THROW(ReadTum(path), ConfigError);
  // Non-finite values and timestamps that do not increase are refused, naming the line.
  for (const char* bad :
       {"0 0 0 0 0 0 0 1\n1 nan 0 0 0 0 0 1\n", "0 0 0 0 0 0 0 1\n0 1 0 0 0 0 0 1\n"}) {
    std::ofstream(path) << bad;
    try {
      ReadTum(path);
      ADD_FAILURE() << bad;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("sylva_tum_test.tum:2"), std::string::npos) << e.what();
    }
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace sylva::eval
