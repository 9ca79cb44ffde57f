// Validated positions for the open-loop metrics: the planned robot (or predicted entity)
// positions p^1..p^T of every sample, integrated from their velocities as the planner meant them.
#pragma once

#include <vector>

#include "sage_core/data/window.h"
#include "sage_core/plan.h"

namespace sage {

using SamplePositions = std::vector<std::vector<FuturePositions>>;  // [sample][agent]

// Throws std::invalid_argument (naming window.source) unless the ground truth has one future per
// robot and per entity and every recorded position and geometry is finite.
void CheckWindow(const SceneWindow& window);

// Throws std::invalid_argument unless there is at least one sample, each sample has one velocity
// sequence per robot of the window, and every velocity is finite.
SamplePositions PlannedRobotPositions(const SceneWindow& window,
                                      const std::vector<JointSample>& robot_samples);

// As above for entity predictions, integrated from each entity's current position; an empty
// `entity_samples` gives an empty result (nothing was predicted).
SamplePositions PredictedEntityPositions(const SceneWindow& window,
                                         const std::vector<JointSample>& entity_samples);

}  // namespace sage
