#include "sage_core/plan.h"

namespace sage {

std::array<Eigen::Vector2d, kPredSteps> IntegratePositions(const Eigen::Vector2d& p0,
                                                           const VelocitySequence& v, double dt) {
  std::array<Eigen::Vector2d, kPredSteps> p;
  Eigen::Vector2d current = p0;
  for (int t = 0; t < kPredSteps; ++t) {
    current += dt * v[t];
    p[t] = current;
  }
  return p;
}

}  // namespace sage
