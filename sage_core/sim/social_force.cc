#include "sage_core/sim/social_force.h"

#include <algorithm>
#include <cmath>

namespace sage {
namespace {

// Below this speed an agent's heading is taken from its desired direction (m/s).
constexpr double kHeadingSpeed = 0.05;
// Pair forces below exp(-16) A (1e-7 A) are not computed.
constexpr double kNegligibleExponent = -16.0;

// Repulsion on an agent at offset `r` (length d, unit direction n) from an agent of parameters
// `p` moving at `v`, with `radii` the sum of both radii. Circular for anticipation 0; otherwise
// Helbing and Molnar's elliptical specification: b is the semi-minor axis of the ellipse through
// the agent with foci at the other and at its position `anticipation` seconds ahead, the force
// A exp((radii - b) / B) acts along the ellipse normal (the bisector of the directions from both
// foci). Their gradient magnitude diverges on the focal segment, so the direction is normalised
// and every pair force is capped at cap_factor * A.
Eigen::Vector2d Repulsion(const Eigen::Vector2d& r, double d, const Eigen::Vector2d& n,
                          const Eigen::Vector2d& v, double anticipation, double radii,
                          double cap_factor, const SocialForceRoleParams& p) {
  double b = d;
  Eigen::Vector2d direction = n;
  if (anticipation > 0.0) {
    const Eigen::Vector2d step = anticipation * v;
    const double s = step.norm();
    // b >= sqrt(d (d - s)): pairs whose force is below e^-16 A even at that bound are skipped,
    // which spares most pairs of a crowd the ellipse (and keeps the call within budget).
    const double lower = d > s ? std::sqrt(d * (d - s)) : 0.0;
    if ((radii - lower) / p.agent_range < kNegligibleExponent) return Eigen::Vector2d::Zero();
    if (s > 1e-9) {
      const Eigen::Vector2d r2 = r - step;
      const double d2 = r2.norm();
      const double sum = d + d2;
      b = 0.5 * std::sqrt(std::max(sum * sum - s * s, 0.0));
      if (d2 > 1e-12) {
        const Eigen::Vector2d bisector = n + r2 / d2;
        const double length = bisector.norm();
        if (length > 1e-9) direction = bisector / length;  // else on the focal segment: n
      }
    }
  }
  const double magnitude = std::min(p.agent_strength * std::exp((radii - b) / p.agent_range),
                                    cap_factor * p.agent_strength);
  return magnitude * direction;
}

}  // namespace

SocialForceParams::SocialForceParams() {
  // Pedestrians: Helbing and Molnar (1995), Phys. Rev. E 51(5) 4282: relaxation time 0.5 s,
  // repulsive potential V0 exp(-b / sigma) with V0 = 2.1 m^2/s^2 and sigma = 0.3 m (used here as
  // A and B of the force A exp((r_ab - d_ab) / B)), maximal speed 1.3 times the desired speed.
  // 2.5 m/s bounds a running pedestrian. The summed agent-agent push is bounded at 8 m/s^2
  // (0.8 g; the anticipating repulsion on the path of a vehicle is otherwise unbounded), a value
  // that leaves the flows of every layout intact (sage_core/sim/README.md).
  role[RoleId(Role::kPha)] = {0.5, 2.1, 0.3, 1.3, 2.5, 8.0};
  // Cyclists and skaters (HNAA): a rider cannot change velocity as fast as a walker (balance and
  // braking take about a second: tau = 1 s); pedestrians keep roughly twice the berth from a
  // fast rider (B = 0.6 m) and react more strongly (A = 4); cruise is nearly constant (1.2);
  // 6 m/s (22 km/h) bounds a fast cyclist.
  role[RoleId(Role::kHnaa)] = {1.0, 4.0, 0.6, 1.2, 6.0, 8.0};
  // Vehicles (SSAA): a car at shared-space speed (4 m/s) brakes comfortably at about 2 m/s^2,
  // so it needs about 2 s to change its velocity (tau = 2 s); everyone keeps well clear of it
  // (A = 12 m/s^2, B = 1 m: at 1 m from its circumscribed circle it still pushes at 4.4 m/s^2).
  // Vehicles hold their cruise speed (1.1), are capped at 8 m/s (about 30 km/h) and are pushed
  // at most at 6 m/s^2 (a hard brake).
  role[RoleId(Role::kSsaa)] = {2.0, 12.0, 1.0, 1.1, 8.0, 6.0};
  // Robots: a responsive differential-drive base (tau = 0.5 s like a pedestrian), exerting the
  // pedestrian repulsion on others; never faster than its desired speed, and never faster than
  // the controlled simulation's v_max = 3 m/s (SPEC section 2). The interaction it feels is
  // bounded at 2.5 m/s^2, which keeps the generator's expert smooth (uncapped, the crowd's forces
  // flip its intent within a decision period and robots crawl in a third of the steps; at
  // 2.5 m/s^2 in 2-12 %); the Social Force planner lifts the bound.
  role[RoleId(Role::kRobot)] = {0.5, 2.1, 0.3, 1.0, 3.0, 2.5};
}

SocialForceModel::SocialForceModel(SocialForceParams params) : params_(std::move(params)) {}

Eigen::Vector2d ObstacleNormal(const Obstacle& obstacle, const Eigen::Vector2d& p) {
  if (obstacle.shape == Obstacle::Shape::kCylinder) {
    const Eigen::Vector2d d = p - obstacle.center;
    const double n = d.norm();
    return n > 1e-12 ? Eigen::Vector2d(d / n) : Eigen::Vector2d(1.0, 0.0);
  }
  const double c = std::cos(obstacle.yaw);
  const double s = std::sin(obstacle.yaw);
  const Eigen::Vector2d d = p - obstacle.center;
  // Box frame: x along the yawed axis.
  const Eigen::Vector2d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  const Eigen::Vector2d q = local.cwiseAbs() - obstacle.half_extents;
  Eigen::Vector2d n_local;
  if (q.x() > 0.0 || q.y() > 0.0) {
    // Outside: from the closest boundary point towards p.
    n_local = Eigen::Vector2d(local.x() > 0 ? std::max(q.x(), 0.0) : -std::max(q.x(), 0.0),
                              local.y() > 0 ? std::max(q.y(), 0.0) : -std::max(q.y(), 0.0));
    n_local.normalize();
  } else if (q.x() > q.y()) {
    n_local = Eigen::Vector2d(local.x() >= 0 ? 1.0 : -1.0, 0.0);
  } else {
    n_local = Eigen::Vector2d(0.0, local.y() >= 0 ? 1.0 : -1.0);
  }
  return Eigen::Vector2d(c * n_local.x() - s * n_local.y(), s * n_local.x() + c * n_local.y());
}

Eigen::Vector2d DesiredVelocity(const SocialForceAgent& agent, const SocialForceParams& params) {
  const Eigen::Vector2d to_goal = agent.goal - agent.position;
  const double dist = to_goal.norm();
  if (dist <= 1e-9) return Eigen::Vector2d::Zero();
  double speed = agent.desired_speed;
  if (agent.stop_at_goal) {
    speed = std::min(speed, dist / (4.0 * params.role[RoleId(agent.role)].relaxation_time));
  }
  return (speed / dist) * to_goal;
}

double SocialForceModel::SpeedCap(const SocialForceAgent& agent) const {
  const SocialForceRoleParams& rp = params_.role[RoleId(agent.role)];
  return std::min(rp.max_speed_factor * agent.desired_speed, rp.max_speed);
}

std::vector<Eigen::Vector2d> SocialForceModel::Accelerations(
    const std::vector<SocialForceAgent>& agents, const std::vector<Obstacle>& obstacles) const {
  std::vector<Eigen::Vector2d> out;
  Accelerations(agents, obstacles, out);
  return out;
}

void SocialForceModel::Accelerations(const std::vector<SocialForceAgent>& agents,
                                     const std::vector<Obstacle>& obstacles,
                                     std::vector<Eigen::Vector2d>& out) const {
  const size_t n = agents.size();
  out.assign(n, Eigen::Vector2d::Zero());
  // Heading of each agent for the anisotropy: where it moves, or where it wants to go when
  // (nearly) standing. Kept on the stack for the common sizes; agents beyond kStack fall back
  // to recomputation, which keeps the call free of allocations.
  constexpr size_t kStack = 128;
  std::array<Eigen::Vector2d, kStack> heading_buffer;
  auto heading_of = [&](const SocialForceAgent& a) -> Eigen::Vector2d {
    const double speed = a.velocity.norm();
    if (speed > kHeadingSpeed) return a.velocity / speed;
    const Eigen::Vector2d to_goal = a.goal - a.position;
    const double d = to_goal.norm();
    return d > 1e-9 ? Eigen::Vector2d(to_goal / d) : Eigen::Vector2d::Zero();
  };
  for (size_t i = 0; i < std::min(n, kStack); ++i) heading_buffer[i] = heading_of(agents[i]);
  auto heading = [&](size_t i) { return i < kStack ? heading_buffer[i] : heading_of(agents[i]); };

  const double lambda = params_.anisotropy;
  const double cutoff2 = params_.interaction_cutoff * params_.interaction_cutoff;

  // Agent-agent repulsion, each pair once: the force on a from b uses b's (exerted) strength and
  // range and a's view of b: full weight ahead (phi = 0), lambda straight behind (phi = pi).
  const double anticipation = params_.anticipation_time;
  const double cap = params_.interaction_cap;
  for (size_t i = 0; i < n; ++i) {
    const SocialForceAgent& a = agents[i];
    for (size_t j = i + 1; j < n; ++j) {
      const SocialForceAgent& b = agents[j];
      if (!a.reactive && !b.reactive) continue;
      const Eigen::Vector2d diff = a.position - b.position;  // from b to a
      const double d2 = diff.squaredNorm();
      if (d2 > cutoff2) continue;
      const double d = std::sqrt(d2);
      if (d < 1e-12) continue;                // coincident: no defined direction
      const Eigen::Vector2d n_ba = diff / d;  // unit, from b towards a
      const double r = a.radius + b.radius;
      if (a.reactive) {
        const SocialForceRoleParams& pb = params_.role[RoleId(b.role)];
        const double cos_phi = -heading(i).dot(n_ba);  // direction a -> b against a's heading
        const double w = lambda + (1.0 - lambda) * 0.5 * (1.0 + cos_phi);
        out[i] += w * Repulsion(diff, d, n_ba, b.velocity, anticipation, r, cap, pb);
      }
      if (b.reactive) {
        const SocialForceRoleParams& pa = params_.role[RoleId(a.role)];
        const double cos_phi = heading(j).dot(n_ba);  // direction b -> a is +n_ba
        const double w = lambda + (1.0 - lambda) * 0.5 * (1.0 + cos_phi);
        out[j] += w * Repulsion(-diff, d, -n_ba, a.velocity, anticipation, r, cap, pa);
      }
    }
  }

  // The agent-agent sum is bounded by the role's max_interaction; then the driving term (relax
  // towards the desired velocity within tau) and the walls (A_w exp((r_a - d) / B_w) along the
  // outward normal, d the signed distance) are added.
  for (size_t i = 0; i < n; ++i) {
    const SocialForceAgent& a = agents[i];
    if (!a.reactive) continue;
    const SocialForceRoleParams& rp = params_.role[RoleId(a.role)];
    const double interaction = out[i].norm();
    if (interaction > rp.max_interaction) out[i] *= rp.max_interaction / interaction;
    out[i] += (DesiredVelocity(a, params_) - a.velocity) / rp.relaxation_time;
    for (const Obstacle& o : obstacles) {
      const double d = SignedDistance(o, a.position);
      if (d - a.radius > params_.wall_cutoff) continue;
      out[i] += (params_.wall_strength * std::exp((a.radius - d) / params_.wall_range)) *
                ObstacleNormal(o, a.position);
    }
  }
}

void SocialForceModel::Step(std::vector<SocialForceAgent>& agents,
                            const std::vector<Obstacle>& obstacles, double dt) const {
  std::vector<Eigen::Vector2d> scratch;
  Step(agents, obstacles, dt, scratch);
}

void SocialForceModel::Step(std::vector<SocialForceAgent>& agents,
                            const std::vector<Obstacle>& obstacles, double dt,
                            std::vector<Eigen::Vector2d>& scratch) const {
  Accelerations(agents, obstacles, scratch);
  for (size_t i = 0; i < agents.size(); ++i) {
    SocialForceAgent& a = agents[i];
    if (!a.reactive) continue;
    a.velocity += dt * scratch[i];
    const double cap = SpeedCap(a);
    const double speed = a.velocity.norm();
    if (speed > cap) a.velocity *= cap / speed;
    a.position += dt * a.velocity;
  }
}

}  // namespace sage
