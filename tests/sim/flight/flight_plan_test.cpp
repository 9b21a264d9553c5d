#include "sim/flight/flight_plan.hpp"

#include <gtest/gtest.h>

#include "scenes/generator.hpp"
#include "tests/sim/test_forests.hpp"

namespace sylva::sim {
namespace {

TEST(FlightPlan, LawnmowerCoversTheAreaInLinesAtAltitude) {
  const World w(testing::FlatForest(100), testing::NoRender());
  LawnmowerConfig c;  // 30 m, 20 m spacing, 10 m margin: lines at y = -40, -20, 0, 20, 40
  const Path p = LawnmowerPath(w, c);
  double y_min = 1e9, y_max = -1e9, x_min = 1e9, x_max = -1e9;
  for (const auto& q : p.points) {
    EXPECT_NEAR(q.z(), 30.0, 1e-9);  // flat terrain at 0
    y_min = std::min(y_min, q.y()), y_max = std::max(y_max, q.y());
    x_min = std::min(x_min, q.x()), x_max = std::max(x_max, q.x());
  }
  EXPECT_NEAR(y_min, -40, 1e-9);
  EXPECT_NEAR(y_max, 40, 1e-9);
  EXPECT_NEAR(x_min, -40, 1e-9);
  EXPECT_NEAR(x_max, 40, 1e-9);
  EXPECT_FALSE(p.closed);
}

TEST(FlightPlan, WaypointsFollowTheTerrainWhenAskedTo) {
  scenes::Forest f = testing::FlatForest(40);
  for (double& h : f.terrain.heights) h = 2.0;
  const World w(f, testing::NoRender());
  WaypointsConfig c;
  c.points = {{0, 0, 5}, {10, 0, 5}};
  EXPECT_NEAR(WaypointPath(w, c).points[1].z(), 7.0, 1e-9);
  c.z_above_ground = false;
  EXPECT_NEAR(WaypointPath(w, c).points[1].z(), 5.0, 1e-9);
}

TEST(FlightPlan, ACollidingPlanIsRefusedNamingWhere) {
  scenes::Forest f = testing::FlatForest(40);
  const std::uint32_t trunk = testing::AddTrunk(&f, 5, 0, 0.3, 12);
  const World w(f, testing::NoRender());
  FlightPlanConfig c;
  c.plan = "waypoints";
  c.waypoints.points = {{-10, 0, 4}, {15, 0, 4}};  // straight through the trunk at x = 5
  try {
    PlanFlight(w, c);
    FAIL() << "a plan through a trunk was accepted";
  } catch (const PlanError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("object " + std::to_string(trunk) + " (trunk"), std::string::npos) << msg;
    EXPECT_NE(msg.find("m, t ="), std::string::npos) << msg;  // names the place and time
  }
  // The same plan 5 m to the side passes.
  c.waypoints.points = {{-10, 5, 4}, {15, 5, 4}};
  EXPECT_NO_THROW(PlanFlight(w, c));
}

TEST(FlightPlan, APlanBelowTheClearanceOverGroundIsRefused) {
  const World w(testing::FlatForest(40), testing::NoRender());
  FlightPlanConfig c;
  c.plan = "waypoints";
  c.waypoints.points = {{-10, 0, 1.0}, {10, 0, 1.0}};  // radius 0.9 + clearance 0.5 > 1 m
  try {
    PlanFlight(w, c);
    FAIL();
  } catch (const PlanError& e) {
    EXPECT_NE(std::string(e.what()).find("the terrain"), std::string::npos) << e.what();
  }
}

TEST(FlightPlan, APlanUnderTheTerrainIsRefused) {
  const World w(testing::FlatForest(40), testing::NoRender());
  FlightPlanConfig c;
  c.plan = "waypoints";
  c.waypoints.points = {{-10, 0, -10}, {10, 0, -10}};  // nothing within reach down there either
  try {
    PlanFlight(w, c);
    FAIL();
  } catch (const PlanError& e) {
    EXPECT_NE(std::string(e.what()).find("below the terrain"), std::string::npos) << e.what();
  }
}

TEST(FlightPlan, APlanLeavingTheForestIsRefused) {
  const World w(testing::FlatForest(40), testing::NoRender());
  FlightPlanConfig c;
  c.plan = "waypoints";
  c.waypoints.points = {{0, 0, 5}, {30, 0, 5}};
  EXPECT_THROW(PlanFlight(w, c), PlanError);
}

TEST(FlightPlan, ValidationNamesTheField) {
  FlightPlanConfig c;
  c.lawnmower.altitude_m = -1;
  EXPECT_EQ(ValidatePlan(c).rfind("lawnmower.altitude_m:", 0), 0u) << ValidatePlan(c);
  c = FlightPlanConfig{};
  c.plan = "spiral";
  EXPECT_EQ(ValidatePlan(c).rfind("plan:", 0), 0u);
}

TEST(FlightPlan, TheDefaultLoopIsRoutedClearOfEverything) {
  const World w(scenes::GenerateForest(scenes::StandPreset("mixed_broadleaf"), 60, 60, 5),
                testing::NoRender());
  FlightPlanConfig c;
  c.plan = "loop";
  const ReferenceTrajectory r = PlanFlight(w, c);
  const double required = w.config().uav.radius_m + c.clearance_m;
  EXPECT_FALSE(CheckPlan(w, r, required).found);
  EXPECT_LT((r.Sample(0).p - r.Sample(r.duration_s()).p).norm(), 1e-6);  // closed
  EXPECT_GT(r.length_m(), 0.8 * c.loop.length_m);  // about the asked length, or longer around stems
  for (const auto& s : r.samples()) {
    EXPECT_NEAR(s.p.z() - w.GroundHeight(s.p.x(), s.p.y()), c.loop.height_m,
                0.5);  // terrain following
  }
}

}  // namespace
}  // namespace sylva::sim
