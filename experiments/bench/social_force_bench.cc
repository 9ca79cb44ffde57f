// Speed of the role-aware social force (the harness calls it at 50 Hz for about 50 entities) and
// of the controlled-simulation episode generator.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "sage_core/sim/episode_generator.h"
#include "sage_core/sim/social_force.h"
#include "world/layout.h"

namespace sage {
namespace {

// `robots` non-reactive robots and `entities` entities (70/20/10 role mix) spread over a layout,
// moving towards random goals: the shape of a harness call.
std::vector<SocialForceAgent> Crowd(const Layout& layout, int robots, int entities) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> ux(layout.min_corner.x() + 1, layout.max_corner.x() - 1);
  std::uniform_real_distribution<double> uy(layout.min_corner.y() + 1, layout.max_corner.y() - 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<SocialForceAgent> agents;
  for (int i = 0; i < robots + entities; ++i) {
    SocialForceAgent a;
    a.position = {ux(rng), uy(rng)};
    a.goal = {ux(rng), uy(rng)};
    a.velocity = 0.5 * (a.goal - a.position).normalized();
    if (i < robots) {
      a.role = Role::kRobot;
      a.reactive = false;
    } else {
      const double r = u(rng);
      a.role = r < 0.7 ? Role::kPha : r < 0.9 ? Role::kHnaa : Role::kSsaa;
    }
    const RoleTraits& t = TraitsOf(a.role);
    a.radius = CircumscribedRadius(t.length, t.width);
    a.desired_speed = t.nominal_speed;
    agents.push_back(a);
  }
  return agents;
}

void BM_Accelerations(benchmark::State& state) {
  LayoutSpec spec;
  spec.type = static_cast<LayoutType>(state.range(1));
  const Layout layout = MakeLayout(spec);
  const auto agents = Crowd(layout, 3, static_cast<int>(state.range(0)));
  const SocialForceModel model;
  std::vector<Eigen::Vector2d> out;
  for (auto _ : state) {
    model.Accelerations(agents, layout.obstacles, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetLabel(std::string(LayoutName(spec.type)) + ", " +
                 std::to_string(layout.obstacles.size()) + " obstacles");
}
BENCHMARK(BM_Accelerations)
    ->Args({50, static_cast<int>(LayoutType::kOpen)})
    ->Args({50, static_cast<int>(LayoutType::kIntersection)})
    ->Args({20, static_cast<int>(LayoutType::kIntersection)})
    ->Args({100, static_cast<int>(LayoutType::kIntersection)})
    ->Unit(benchmark::kMicrosecond);

void BM_Step(benchmark::State& state) {
  LayoutSpec spec;
  spec.type = LayoutType::kIntersection;
  const Layout layout = MakeLayout(spec);
  auto agents = Crowd(layout, 3, 50);
  const SocialForceModel model;
  std::vector<Eigen::Vector2d> scratch;
  for (auto _ : state) {
    model.Step(agents, layout.obstacles, 0.02, scratch);
    benchmark::DoNotOptimize(agents.data());
  }
}
BENCHMARK(BM_Step)->Unit(benchmark::kMicrosecond);

// One default episode (3 robots, 50 entities, 20 steps at 0.4 s simulated at 0.1 s).
void BM_GenerateEpisode(benchmark::State& state) {
  EpisodeGeneratorConfig config;
  config.set = state.range(0) == 0 ? EpisodeSet::kControlled : EpisodeSet::kSocialGym;
  const EpisodeGenerator generator(config);
  uint64_t index = 0;
  for (auto _ : state) {
    const Scenario s = generator.Generate(index++);
    benchmark::DoNotOptimize(s.entities.data());
  }
  state.SetLabel(std::string(EpisodeSetName(config.set)));
}
BENCHMARK(BM_GenerateEpisode)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace sage

BENCHMARK_MAIN();
