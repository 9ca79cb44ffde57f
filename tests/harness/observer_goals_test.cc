// The goals a model is trained on are the goals the harness gives it: a generated episode's
// training windows and the closed loop's observer, at the same robot positions, agree exactly.
#include <gtest/gtest.h>

#include "harness/observer.h"
#include "sage_core/sim/episode_generator.h"
#include "sage_core/sim/scenario_windows.h"
#include "world/scenario_routes.h"

namespace sage {
namespace {

TEST(ObserverGoalsTest, TrainingWindowsAndTheObserverGiveTheSameLocalGoals) {
  int compared = 0, away_from_final = 0;
  for (const EpisodeSet set : {EpisodeSet::kControlled, EpisodeSet::kSocialGym}) {
    EpisodeGeneratorConfig config;
    config.set = set;
    config.seed = 4;
    config.steps = 40;  // 21 windows per episode, robots all along their routes
    const EpisodeGenerator generator(config);
    for (uint64_t i = 0; i < 5; ++i) {  // every layout of the set
      const Scenario scenario = generator.Generate(i);
      const Layout layout = MakeLayout(scenario.layout);
      const Observer observer(scenario, layout, ScenarioRoutes(scenario, layout));
      for (const SceneWindow& w : ScenarioWindows(scenario)) {
        std::vector<Pose2> poses;
        for (const RobotObservation& r : w.observation.robots) {
          poses.push_back({r.position, r.heading});
        }
        const Observation seen = observer.Build(w.observation.time, poses);
        ASSERT_EQ(seen.robots.size(), w.observation.robots.size());
        for (size_t j = 0; j < seen.robots.size(); ++j) {
          const RobotObservation& trained = w.observation.robots[j];
          const RobotObservation& given = seen.robots[j];
          SCOPED_TRACE(scenario.name + " t " + std::to_string(w.observation.time) + " robot " +
                       std::to_string(j));
          ASSERT_TRUE(trained.local_goal && given.local_goal);
          EXPECT_EQ(*trained.local_goal, *given.local_goal);
          EXPECT_EQ(trained.goal, given.goal);
          ++compared;
          if ((*trained.local_goal - trained.goal).norm() > 0.5) ++away_from_final;
        }
      }
    }
  }
  EXPECT_EQ(compared, 2 * 5 * 21 * 3);
  // Not a vacuous comparison: most local goals are route points short of the final goal.
  EXPECT_GT(away_from_final, compared / 2);
}

}  // namespace
}  // namespace sage
