#include "sage_core/sim/social_force.h"

#include <algorithm>
#include <cmath>

namespace sage {
namespace {

// Below this speed an agent's heading is taken from its desired direction (m/s).
constexpr double kHeadingSpeed = 0.05;
// Pair forces below exp(-16) A (1e-7 A) are not computed.
constexpr double kNegligibleExponent = -16.0;

// Repulsion on an agent at offset `r` (length d, unit direction n) from an agent of strength A
// and range B moving at `v`, with `radii` the sum of both radii. Circular for anticipation 0;
// otherwise Helbing and Molnar's elliptical specification: b is the semi-minor axis of the
// ellipse through the agent with foci at the other and at its position `anticipation` seconds
// ahead, the force A exp((radii - b) / B) acts along the ellipse normal (the bisector of the
// directions from both foci). Their gradient magnitude diverges on the focal segment, so the
// direction is normalised and every pair force is capped at cap_factor * A.
Eigen::Vector2d Repulsion(const Eigen::Vector2d& r, double d, const Eigen::Vector2d& n,
                          const Eigen::Vector2d& v, double anticipation, double radii,
                          double cap_factor, double strength, double range) {
  double b = d;
  Eigen::Vector2d direction = n;
  if (anticipation > 0.0) {
    const Eigen::Vector2d step = anticipation * v;
    const double s = step.norm();
    // b >= sqrt(d (d - s)): pairs whose force is below e^-16 A even at that bound are skipped,
    // which spares most pairs of a crowd the ellipse (and keeps the call within budget).
    const double lower = d > s ? std::sqrt(d * (d - s)) : 0.0;
    if ((radii - lower) / range < kNegligibleExponent) return Eigen::Vector2d::Zero();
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
  const double magnitude =
      std::min(strength * std::exp((radii - b) / range), cap_factor * strength);
  return magnitude * direction;
}

// Where a felt agent a stands relative to the body of an exerting agent b that has a footprint:
// the offset from b's box to a (length: the signed distance, negative on overlap), the
// direction from b towards a, and the radii the distance is compared with: a's radius for a
// circle, the skin for a footprint of its own.
struct Separation {
  Eigen::Vector2d offset;
  double distance;
  Eigen::Vector2d normal;
  double radii;
};

bool HasFootprint(const SocialForceAgent& b) {
  return b.footprint.x() > 0.0 && b.footprint.y() > 0.0;
}

Obstacle FootprintBox(const SocialForceAgent& a) {
  Obstacle box;
  box.shape = Obstacle::Shape::kBox;
  box.center = a.position;
  box.half_extents = 0.5 * a.footprint;
  box.yaw = a.yaw;
  return box;
}

std::array<Eigen::Vector2d, 4> Corners(const Obstacle& box) {
  const Eigen::Vector2d u(std::cos(box.yaw), std::sin(box.yaw)), v(-u.y(), u.x());
  const Eigen::Vector2d x = box.half_extents.x() * u, y = box.half_extents.y() * v;
  return {box.center + x + y, box.center - x + y, box.center - x - y, box.center + x - y};
}

// Signed distance between two boxes and the unit normal from b towards a. Apart, it is the
// smallest corner-to-box distance (two disjoint convex polygons are closest at a corner of one
// of them); overlapping, minus the smallest penetration over the four separating axes.
double BoxDistance(const Obstacle& a, const Obstacle& b, Eigen::Vector2d& normal) {
  double best = 1e300;
  for (const Eigen::Vector2d& c : Corners(a)) {
    const double d = SignedDistance(b, c);
    if (d < best) {
      best = d;
      normal = ObstacleNormal(b, c);
    }
  }
  for (const Eigen::Vector2d& c : Corners(b)) {
    const double d = SignedDistance(a, c);
    if (d < best) {
      best = d;
      normal = -ObstacleNormal(a, c);
    }
  }
  if (best > 0.0) return best;
  const std::array<Eigen::Vector2d, 4> ca = Corners(a), cb = Corners(b);
  const Eigen::Vector2d ua(std::cos(a.yaw), std::sin(a.yaw)), ub(std::cos(b.yaw), std::sin(b.yaw));
  const std::array<Eigen::Vector2d, 4> axes = {ua, Eigen::Vector2d(-ua.y(), ua.x()), ub,
                                               Eigen::Vector2d(-ub.y(), ub.x())};
  double least = 1e300;
  for (const Eigen::Vector2d& axis : axes) {
    double a_lo = 1e300, a_hi = -1e300, b_lo = 1e300, b_hi = -1e300;
    for (int k = 0; k < 4; ++k) {
      a_lo = std::min(a_lo, ca[k].dot(axis));
      a_hi = std::max(a_hi, ca[k].dot(axis));
      b_lo = std::min(b_lo, cb[k].dot(axis));
      b_hi = std::max(b_hi, cb[k].dot(axis));
    }
    const double depth = std::min(a_hi - b_lo, b_hi - a_lo);
    if (depth < least) {
      least = depth;
      normal = (a.center - b.center).dot(axis) >= 0.0 ? axis : Eigen::Vector2d(-axis);
    }
  }
  return -least;
}

Separation FromFootprint(const SocialForceAgent& a, const SocialForceAgent& b, double skin) {
  // skin: a's role's, used when a has a footprint.
  const Obstacle box = FootprintBox(b);
  Separation s;
  if (HasFootprint(a)) {
    s.distance = BoxDistance(FootprintBox(a), box, s.normal);
    s.radii = skin;
  } else {
    s.distance = SignedDistance(box, a.position);
    s.normal = ObstacleNormal(box, a.position);
    s.radii = a.radius;
  }
  s.offset = s.distance * s.normal;
  return s;
}

// Whether b's footprint shapes the forces b exerts: only for agents moved from outside (the
// robots), so that the forces among reactive agents stay those of their circles.
bool ExertsFootprint(const SocialForceAgent& b) { return !b.reactive && HasFootprint(b); }

// Whether b acts on a at all: an agent that does not see robots passes through them.
bool Acts(const SocialForceAgent& a, const SocialForceAgent& b) {
  return a.reactive && (a.sees_robots || b.role != Role::kRobot);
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
  // Masses for the contact forces: a pedestrian 80 kg (Helbing, Farkas and Vicsek 2000); a rider
  // with a bicycle 95 kg; a small car 1200 kg, which a crowd's contact forces barely move (k / m
  // = 100 s^-2: 1 cm of overlap pushes it at 1 m/s^2); robots are moved from outside in the
  // harness and the generator, 20 kg (mjcf/robot.xml) where they react.
  role[RoleId(Role::kPha)].mass = 80.0;
  role[RoleId(Role::kHnaa)].mass = 95.0;
  role[RoleId(Role::kSsaa)].mass = 1200.0;
  role[RoleId(Role::kRobot)].mass = 20.0;
}

SocialForceParams SocialForceParams::WithBodies() {
  SocialForceParams p;
  // Helbing, Farkas and Vicsek (2000): k = 1.2e5 kg/s^2, kappa = 2.4e5 kg/(m s). With an 80 kg
  // pedestrian a 1 cm overlap pushes at 15 m/s^2, six times the strongest drive (1.3 v0 / tau),
  // so a body pressed by its own drive overlaps by millimetres.
  p.body_stiffness = 1.2e5;
  p.sliding_friction = 2.4e5;
  p.use_footprints = true;
  // Two pedestrians in contact oscillate at sqrt(2 k / m) = 55 rad/s: semi-implicit Euler needs
  // omega dt < 2; 5 ms gives 0.27 (and the harness's 20 ms control tick is four sub-steps).
  p.max_step = 0.005;
  // Riders and vehicles meet robots as their footprints plus a skin (their circumscribed
  // circles fit their corners, where a rider pressed by its drive would touch): a rider keeps
  // the 0.10 m by which a pedestrian's circle (0.35 m) exceeds its 0.25 m cylinder; a driver
  // 0.5 m, the distance within which it stops from walking pace at its 2 m/s^2 of braking.
  p.role[RoleId(Role::kPha)].skin = 0.1;
  p.role[RoleId(Role::kHnaa)].skin = 0.1;
  p.role[RoleId(Role::kSsaa)].skin = 0.5;
  return p;
}

SocialForceModel::SocialForceModel(SocialForceParams params) : params_(std::move(params)) {}

Eigen::Vector2d ObstacleNormal(const Obstacle& obstacle, const Eigen::Vector2d& p) {
  if (obstacle.shape == Obstacle::Shape::kCylinder) {
    const Eigen::Vector2d d = p - obstacle.center;
    const double n = d.norm();
    return n > 1e-12 ? Eigen::Vector2d(d / n) : Eigen::Vector2d(1.0, 0.0);
  }
  const bool aligned = obstacle.yaw == 0.0;  // most walls: no sine and cosine to compute
  const double c = aligned ? 1.0 : std::cos(obstacle.yaw);
  const double s = aligned ? 0.0 : std::sin(obstacle.yaw);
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
  Compute(agents, obstacles, 0.0, out);
  return out;
}

void SocialForceModel::Accelerations(const std::vector<SocialForceAgent>& agents,
                                     const std::vector<Obstacle>& obstacles,
                                     std::vector<Eigen::Vector2d>& out) const {
  Compute(agents, obstacles, 0.0, out);
}

void SocialForceModel::Compute(const std::vector<SocialForceAgent>& agents,
                               const std::vector<Obstacle>& obstacles, double dt,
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
  // The social repulsion felt by a from b (centre offset diff, distance d, direction n, radii
  // r): from b's circle, or from its footprint box, in a's perception (range and anticipation).
  auto Felt = [&](const SocialForceAgent& a, const SocialForceAgent& b, const Eigen::Vector2d& diff,
                  double d, const Eigen::Vector2d& n, double r,
                  const SocialForceRoleParams& pb) -> Eigen::Vector2d {
    const double range = pb.agent_range * a.range_factor;
    const double look_ahead = anticipation * a.anticipation_factor;
    if (!(params_.use_footprints && ExertsFootprint(b))) {
      return Repulsion(diff, d, n, b.velocity, look_ahead, r, cap, pb.agent_strength, range);
    }
    const Separation s = FromFootprint(a, b, params_.role[RoleId(a.role)].skin);
    // A footprint's owner (a robot) is moved from outside and does not yield, so a anticipates
    // its own approach too: the ellipse of Johansson, Helbing and Shukla (2007) with the
    // relative velocity, whose second focus lies (v_b - v_a) dt from b. Inside the box the
    // ellipse through a is undefined: the circular (capped) force.
    return Repulsion(s.offset, s.distance, s.normal, b.velocity - a.velocity,
                     s.distance > 1e-9 ? look_ahead : 0, s.radii, cap, pb.agent_strength, range);
  };
  for (size_t i = 0; i < n; ++i) {
    const SocialForceAgent& a = agents[i];
    for (size_t j = i + 1; j < n; ++j) {
      const SocialForceAgent& b = agents[j];
      const bool on_a = Acts(a, b), on_b = Acts(b, a);
      if (!on_a && !on_b) continue;
      const Eigen::Vector2d diff = a.position - b.position;  // from b to a
      const double d2 = diff.squaredNorm();
      if (d2 > cutoff2) continue;
      const double d = std::sqrt(d2);
      if (d < 1e-12) continue;                // coincident: no defined direction
      const Eigen::Vector2d n_ba = diff / d;  // unit, from b towards a
      const double r = a.radius + b.radius;
      if (on_a) {
        const SocialForceRoleParams& pb = params_.role[RoleId(b.role)];
        const double cos_phi = -heading(i).dot(n_ba);  // direction a -> b against a's heading
        const double w = a.repulsion_gain * (lambda + (1.0 - lambda) * 0.5 * (1.0 + cos_phi));
        out[i] += w * Felt(a, b, diff, d, n_ba, r, pb);
      }
      if (on_b) {
        const SocialForceRoleParams& pa = params_.role[RoleId(a.role)];
        const double cos_phi = heading(j).dot(n_ba);  // direction b -> a is +n_ba
        const double w = b.repulsion_gain * (lambda + (1.0 - lambda) * 0.5 * (1.0 + cos_phi));
        out[j] += w * Felt(b, a, -diff, d, -n_ba, r, pa);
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
    const double wall_range = params_.wall_range * rp.wall_range_factor;
    for (const Obstacle& o : obstacles) {
      const double d = SignedDistance(o, a.position);
      if (d - a.radius > params_.wall_cutoff) continue;
      out[i] += (params_.wall_strength * std::exp((a.radius - d) / wall_range)) *
                ObstacleNormal(o, a.position);
    }
  }

  if (params_.body_stiffness > 0.0 || params_.sliding_friction > 0.0) AddContacts(agents, dt, out);
}

void SocialForceModel::AddContacts(const std::vector<SocialForceAgent>& agents, double dt,
                                   std::vector<Eigen::Vector2d>& out) const {
  // Helbing, Farkas and Vicsek's body force and sliding friction on a from b, for overlapping
  // bodies only. With dt, the friction rate kappa g / m is bounded by 1 / (2 dt): each of the two
  // agents then removes at most half of their relative sliding in one step, so the explicit
  // friction never reverses it (for a standing pedestrian pressed by 1 cm this bound is 30 times
  // the rate at the 5 ms sub-step of WithBodies, so it only binds on deep overlaps).
  const double k = params_.body_stiffness, kappa = params_.sliding_friction;
  auto contact = [&](const SocialForceAgent& a, const SocialForceAgent& b, double d,
                     const Eigen::Vector2d& n_ba, Eigen::Vector2d& acc) {
    double distance = d, radii = a.radius + b.radius;
    Eigen::Vector2d normal = n_ba;
    if (params_.use_footprints && ExertsFootprint(b)) {
      const Separation s = FromFootprint(a, b, params_.role[RoleId(a.role)].skin);
      distance = s.distance;
      radii = s.radii;
      normal = s.normal;
    }
    const double overlap = radii - distance;
    if (overlap <= 0.0) return;
    const double mass = params_.role[RoleId(a.role)].mass;
    const Eigen::Vector2d tangent(-normal.y(), normal.x());
    double rate = kappa * overlap / mass;
    if (dt > 0.0) rate = std::min(rate, 0.5 / dt);
    acc +=
        (k * overlap / mass) * normal + (rate * (b.velocity - a.velocity).dot(tangent)) * tangent;
  };
  const size_t n = agents.size();
  for (size_t i = 0; i < n; ++i) {
    const SocialForceAgent& a = agents[i];
    for (size_t j = i + 1; j < n; ++j) {
      const SocialForceAgent& b = agents[j];
      const bool on_a = Acts(a, b), on_b = Acts(b, a);
      if (!on_a && !on_b) continue;
      const Eigen::Vector2d diff = a.position - b.position;
      // Bodies further apart than both circumscribed circles cannot touch (a box lies inside
      // its agent's circle).
      const double reach = a.radius + b.radius;
      const double d2 = diff.squaredNorm();
      if (d2 >= reach * reach) continue;
      const double d = std::sqrt(d2);
      if (d < 1e-12) continue;
      const Eigen::Vector2d n_ba = diff / d;
      if (on_a) contact(a, b, d, n_ba, out[i]);
      if (on_b) contact(b, a, d, -n_ba, out[j]);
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
  if (params_.max_step > 0.0 && dt > params_.max_step) {
    // Equal sub-steps; the non-reactive agents (moved from outside) stay where they are given.
    const int steps = static_cast<int>(std::ceil(dt / params_.max_step - 1e-9));
    for (int k = 0; k < steps; ++k) Advance(agents, obstacles, dt / steps, scratch);
    return;
  }
  Advance(agents, obstacles, dt, scratch);
}

void SocialForceModel::Advance(std::vector<SocialForceAgent>& agents,
                               const std::vector<Obstacle>& obstacles, double dt,
                               std::vector<Eigen::Vector2d>& scratch) const {
  Compute(agents, obstacles, dt, scratch);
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
