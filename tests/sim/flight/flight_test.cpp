#include "sim/flight/flight.hpp"

#include <gtest/gtest.h>

#include "scenes/generator.hpp"
#include "sim/flight/flight_plan.hpp"

namespace sylva::sim {
namespace {

class FlightTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    WorldConfig c;
    c.build_render_model = false;
    world_ =
        new World(scenes::GenerateForest(scenes::StandPreset("mixed_broadleaf"), 100, 100, 2), c);
  }
  static void TearDownTestSuite() { delete world_; }
  static World* world_;
};
World* FlightTest::world_ = nullptr;

FlightResult FlyPlan(const World& w, FlightPlanConfig plan, double max_s = 0) {
  const ReferenceTrajectory ref = PlanFlight(w, plan);
  FlightConfig fc;
  fc.max_duration_s = max_s;
  return Fly(w, ref, fc);
}

// Tracking targets: the position loop (1.5 rad/s, feed-forward of the reference acceleration)
// keeps a 12.5 kg airframe within 0.15 m RMS and 0.5 m worst case of a reference whose
// accelerations stay under 1 m/s^2; rotor lag and drag mismatch are what remains.
void ExpectTracks(const FlightResult& r) {
  EXPECT_LT(r.stats.tracking_rms_m, 0.15);
  EXPECT_LT(r.stats.tracking_max_m, 0.5);
  EXPECT_EQ(r.stats.proximity_violations, 0) << r.stats.first_violation;
  EXPECT_EQ(r.stats.non_finite_states, 0);
  EXPECT_FALSE(r.stats.diverged) << r.stats.divergence;
}

TEST_F(FlightTest, TracksTheLawnmower) {
  FlightPlanConfig p;
  const FlightResult r = FlyPlan(*world_, p, 80);
  ExpectTracks(r);
  EXPECT_EQ(r.truth.size(), 80001u);  // 1 kHz for 80 s, both ends
}

TEST_F(FlightTest, TracksTheUnderCanopyLoop) {
  FlightPlanConfig p;
  p.plan = "loop";
  ExpectTracks(FlyPlan(*world_, p));
}

TEST_F(FlightTest, TracksWaypoints) {
  FlightPlanConfig p;
  p.plan = "waypoints";
  p.waypoints.points = {{-30, -30, 35}, {30, -30, 35}, {30, 30, 40}};
  p.waypoints.speed_mps = 4;
  ExpectTracks(FlyPlan(*world_, p));
}

TEST_F(FlightTest, GroundTruthIsPhysicallyConsistent) {
  FlightPlanConfig p;
  const FlightResult r = FlyPlan(*world_, p, 30);
  const auto& t = r.airframe;
  double max_tilt = 0;
  for (std::size_t i = 1; i + 1 < t.size(); ++i) {
    ASSERT_EQ(t[i].t_ns - t[i - 1].t_ns, 1'000'000);  // 1 kHz
    // Semi-implicit Euler: v[k+1] = v[k] + dt a[k], p[k+1] = p[k] + dt v[k+1].
    EXPECT_LT((t[i + 1].v_world - t[i].v_world - 1e-3 * t[i].a_world).norm(), 1e-9);
    EXPECT_LT((t[i + 1].p_world_body - t[i].p_world_body - 1e-3 * t[i + 1].v_world).norm(), 1e-9);
    const double tilt =
        std::acos(std::clamp((t[i].q_world_body * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
    max_tilt = std::max(max_tilt, tilt);
  }
  EXPECT_LE(max_tilt,
            world_->config().uav.max_tilt_deg * M_PI / 180 + 0.02);  // attitude loop overshoot
  EXPECT_GT(max_tilt, 0.01);  // it does tilt to accelerate: not teleported
}

TEST_F(FlightTest, TruthIsTheIMUFrameOnThePitchedPayload) {
  FlightPlanConfig p;
  const FlightResult r = FlyPlan(*world_, p, 20);
  ASSERT_EQ(r.truth.size(), r.airframe.size());
  const Eigen::Isometry3d mount = PayloadMount(world_->config().payload_pitch_deg);
  for (std::size_t i = 0; i + 1 < r.truth.size(); i += 7) {
    const BodyState& b = r.truth[i];
    const BodyState& f = r.airframe[i];
    // Pitched 30 deg on the airframe, at the mount's lever arm.
    EXPECT_NEAR(f.q_world_body.angularDistance(b.q_world_body), 30 * M_PI / 180, 1e-9);
    EXPECT_NEAR((b.p_world_body - (f.p_world_body + f.q_world_body * mount.translation())).norm(),
                0, 1e-12);
    // The body's velocity is what its positions do (rigid-body kinematics, to O(dt)).
    const Eigen::Vector3d fd = (r.truth[i + 1].p_world_body - b.p_world_body) / 1e-3;
    EXPECT_LT((fd - r.truth[i + 1].v_world).norm(), 2e-3) << i;
  }
}

TEST(Flight, ALostFlightIsStoppedAndReportedNotFlownOn) {
  // An airframe limited to 5 deg of tilt cannot make the 5 m/s^2 this plan asks for: it falls
  // behind by more than the 10 m limit and the flight stops there.
  WorldConfig c;
  c.build_render_model = false;
  c.uav.max_tilt_deg = 5;
  const World w(scenes::GenerateForest(scenes::StandPreset("sparse_burned"), 100, 100, 2), c);
  FlightPlanConfig p;
  p.plan = "waypoints";
  p.waypoints.points = {{-40, -40, 45}, {40, 40, 45}};
  p.waypoints.speed_mps = 15;
  p.max_accel_mps2 = 5;
  const ReferenceTrajectory ref = PlanFlight(w, p);
  const FlightResult r = Fly(w, ref, FlightConfig{});
  EXPECT_TRUE(r.stats.diverged);
  EXPECT_NE(r.stats.divergence.find("off the reference"), std::string::npos) << r.stats.divergence;
  EXPECT_LT(r.stats.sim_seconds, ref.duration_s() - 1);
  EXPECT_EQ(r.truth.size(), r.airframe.size());
}

TEST_F(FlightTest, SameInputsGiveBitIdenticalTruth) {
  FlightPlanConfig p;
  const FlightResult a = FlyPlan(*world_, p, 10), b = FlyPlan(*world_, p, 10);
  ASSERT_EQ(a.truth.size(), b.truth.size());
  for (std::size_t i = 0; i < a.truth.size(); ++i) {
    ASSERT_EQ(a.truth[i].p_world_body, b.truth[i].p_world_body) << i;
    ASSERT_EQ(a.truth[i].q_world_body.coeffs(), b.truth[i].q_world_body.coeffs()) << i;
  }
}

}  // namespace
}  // namespace sylva::sim
