// GoogleTest main for every Sylva test binary. Any MuJoCo warning during a test fails it
// (MuJoCo warnings mean a model or simulation is wrong), as MuJoCo's own test fixture does.

#include <gtest/gtest.h>

#include "sim/world/mujoco_support.hpp"

namespace {

class MujocoWarningListener : public testing::EmptyTestEventListener {
  void OnTestStart(const testing::TestInfo&) override {
    before_ = sylva::sim::MujocoWarningCount();
  }
  void OnTestEnd(const testing::TestInfo& info) override {
    const long after = sylva::sim::MujocoWarningCount();
    if (after != before_ && std::string(info.name()).find("Warning") == std::string::npos) {
      ADD_FAILURE() << "MuJoCo warned during this test: " << sylva::sim::LastMujocoWarning();
    }
  }
  long before_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  sylva::sim::InstallMujocoHandlers();
  testing::UnitTest::GetInstance()->listeners().Append(new MujocoWarningListener);
  return RUN_ALL_TESTS();
}
