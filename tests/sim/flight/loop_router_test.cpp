#include "sim/flight/loop_router.hpp"

#include <gtest/gtest.h>

#include "sim/flight/flight_plan.hpp"
#include "tests/sim/test_forests.hpp"

namespace sylva::sim {
namespace {

TEST(LoopRouter, GoesAroundStemsStandingOnTheCircle) {
  scenes::Forest f = testing::FlatForest(60);
  LoopConfig c;
  c.length_m = 2 * M_PI * 10;  // a 10 m circle
  // Stems right on the circle at 0, 90, 180 and 270 degrees.
  for (int k = 0; k < 4; ++k)
    testing::AddTrunk(&f, 10 * std::cos(k * M_PI / 2), 10 * std::sin(k * M_PI / 2), 0.4, 15);
  const World w(f, testing::NoRender());
  const double required = 1.4;
  const auto loop = RouteLoop(w, c, required);
  ASSERT_GE(loop.size(), 4u) << "route: " << ::testing::PrintToString(loop.size()) << " first "
                             << loop.front().transpose() << " last " << loop.back().transpose();
  // Every vertex and every edge keeps the clearance from the stems (radius 0.4).
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Eigen::Vector2d a = loop[i], b = loop[(i + 1) % loop.size()];
    for (double t = 0; t <= 1.0; t += 0.05) {
      const Eigen::Vector2d p = a + t * (b - a);
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector2d stem(10 * std::cos(k * M_PI / 2), 10 * std::sin(k * M_PI / 2));
        EXPECT_GE((p - stem).norm() - 0.4, required - 1e-6);
      }
    }
  }
  // It still circles the centre: the winding number around (0, 0) is one.
  double winding = 0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Eigen::Vector2d a = loop[i], b = loop[(i + 1) % loop.size()];
    winding += std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
  }
  EXPECT_NEAR(std::abs(winding), 2 * M_PI, 1e-6);
}

TEST(LoopRouter, FailsClearlyWhenTheLoopIsWalledIn) {
  scenes::Forest f = testing::FlatForest(40);
  testing::AddEllipsoid(&f, {0, 0, 4}, {18, 18, 1.0});  // a ceiling at loop height
  const World w(f, testing::NoRender());
  try {
    RouteLoop(w, LoopConfig{}, 1.4);
    FAIL();
  } catch (const PlanError& e) {
    EXPECT_NE(std::string(e.what()).find("loop: no free space"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sylva::sim
