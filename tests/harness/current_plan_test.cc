// What the harness tells a planner about the plan each robot is executing: at every replanning
// the positions that plan reaches over the next horizon, exactly the tracker's reference.
#include <gtest/gtest.h>

#include "harness/episode.h"
#include "harness_test_util.h"
#include "sage_core/planners/constant_velocity.h"

namespace sage {
namespace {

// Plans as Constant Velocity toward the goal and keeps what it was shown.
class RecordingPlanner : public Planner {
 public:
  std::string Name() const override { return "recording"; }
  PlanSet Plan(const Observation& observation, uint64_t seed) override {
    observations.push_back(observation);
    PlanSet plan = inner_.Plan(observation, seed);
    plans.push_back(plan);
    return plan;
  }
  std::vector<Observation> observations;
  std::vector<PlanSet> plans;

 private:
  ConstantVelocityPlanner inner_{[] {
    ConstantVelocityOptions options;
    options.mode = ConstantVelocityOptions::Mode::kTowardGoal;
    return options;
  }()};
};

TEST(CurrentPlanTest, EachReplanningSeesThePlanBeingExecuted) {
  Scenario scenario = testing::OpenScenario();
  scenario.duration = 2.0;
  RecordingPlanner planner;
  const EpisodeResult r = RunEpisode(scenario, planner, {}, testing::TempDir("current_plan"));
  ASSERT_FALSE(r.failed) << r.failure;
  ASSERT_GE(planner.observations.size(), 3u);
  EXPECT_TRUE(planner.observations[0].robots[0].current_plan.empty());  // nothing executing yet
  for (size_t k = 1; k < planner.observations.size(); ++k) {
    // Plan k-1 was issued 0.4 s earlier from p0: its knots p^m = p0 + dt sum v^1..v^m at 0.4 m s
    // after it; now (one step later) the next horizon reaches knots 2..12, then holds the last.
    const Observation& before = planner.observations[k - 1];
    const std::vector<Eigen::Vector2d>& seen = planner.observations[k].robots[0].current_plan;
    ASSERT_EQ(seen.size(), static_cast<size_t>(kPredSteps));
    const auto knots =
        IntegratePositions(before.robots[0].position, planner.plans[k - 1].chosen[0]);
    for (int t = 0; t < kPredSteps; ++t) {
      const Eigen::Vector2d& expected = knots[std::min(t + 1, kPredSteps - 1)];
      EXPECT_LT((seen[t] - expected).norm(), 1e-9) << "plan " << k << " step " << t;
    }
  }
}

}  // namespace
}  // namespace sage
