// The timing of the planning protocol (SPEC section 2): 8 observed and 12 predicted steps of
// 0.4 s. The observation, the model, the routes' lookahead and the harness's replanning share it.
#pragma once

namespace sage {

inline constexpr int kObsSteps = 8;     // T_obs
inline constexpr int kPredSteps = 12;   // T_pred
inline constexpr double kStepDt = 0.4;  // seconds per step
// The plan horizon T_pred * dt = 4.8 s.
inline constexpr double kPlanHorizon = kPredSteps * kStepDt;

}  // namespace sage
