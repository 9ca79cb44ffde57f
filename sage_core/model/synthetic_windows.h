// Small synthetic SceneWindows for tests, benchmarks and the "synthetic" training source:
// robots heading to their goals and entities walking on gently curving paths around them,
// deterministic in the seed. Not a stand-in for real data in any reported result.
#pragma once

#include <cstdint>
#include <vector>

#include "sage_core/data/window.h"

namespace sage {

struct SyntheticOptions {
  int num_windows = 64;
  int robots = 1;
  int entities = 8;            // all within 3 m of a robot, so all are perceived
  double speed = 1.2;          // m/s, typical walking speed
  double hnaa_fraction = 0.0;  // entities that are cyclists (faster, larger)
  uint64_t seed = 1;
};

std::vector<SceneWindow> MakeSyntheticWindows(const SyntheticOptions& options);

// The observation of a synthetic scene with the given numbers of robots and entities, entities
// spread within `spread` metres of the robots (all perceived when spread <= 3.6).
Observation MakeSyntheticObservation(int robots, int entities, uint64_t seed, double spread = 3.0);

}  // namespace sage
