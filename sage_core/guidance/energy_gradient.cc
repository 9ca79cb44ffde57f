#include "sage_core/guidance/energy_gradient.h"

#include <ATen/Parallel.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace sage {
namespace {

// A contiguous CPU copy of t as T (double or bool), read through a flat index.
template <typename T>
struct CpuArray {
  explicit CpuArray(const torch::Tensor& t)
      : tensor(t.detach().to(torch::kCPU, torch::CppTypeToScalarType<T>::value).contiguous()),
        data(tensor.data_ptr<T>()) {}
  torch::Tensor tensor;
  const T* data;
  T operator[](int64_t i) const { return data[i]; }
};
using Array = CpuArray<double>;
using BoolArray = CpuArray<bool>;

double Relu(double x) { return x > 0.0 ? x : 0.0; }
// d|x|/dx as autograd takes it: sign(x), 0 at 0.
double Sign(double x) { return static_cast<double>((x > 0.0) - (x < 0.0)); }

// phi(d; m) = exp(-d^2 / (2 sigma^2)) + relu(m - d)^2 of a centre distance, from d^2 (the floor
// under the square root as in energy.cc); returns phi and writes d phi / d(d^2).
double CollisionPotential(double d2, double margin, double sigma, double& dphi_dd2) {
  const double d = std::sqrt(d2 + kNormFloorSquared);
  const double gauss = std::exp(-d2 / (2.0 * sigma * sigma));
  const double hinge = Relu(margin - d);
  dphi_dd2 = -gauss / (2.0 * sigma * sigma) - hinge / d;
  return gauss + hinge * hinge;
}

// The same of a signed distance d; writes d phi / dd.
double SignedCollisionPotential(double d, double margin, double sigma, double& dphi_dd) {
  const double gauss = std::exp(-d * d / (2.0 * sigma * sigma));
  const double hinge = Relu(margin - d);
  dphi_dd = -d / (sigma * sigma) * gauss - 2.0 * hinge;
  return gauss + hinge * hinge;
}

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("ComputeEnergyGradient: " + what);
}

}  // namespace

EnergyGradient ComputeEnergyGradient(const EnergyContext& context, const torch::Tensor& robot_vel,
                                     const torch::Tensor& entity_vel,
                                     const EnergyWeights& weights) {
  Require(robot_vel.defined() && robot_vel.dim() == 4 && robot_vel.size(3) == 2,
          "robot_vel must be [N, R, T, 2]");
  Require(robot_vel.device().is_cpu(), "robot_vel must be on the CPU");
  const int64_t n = robot_vel.size(0), r = robot_vel.size(1), t_len = robot_vel.size(2);
  Require(t_len >= 1, "robot_vel has no time steps");
  Require(entity_vel.defined() && entity_vel.dim() == 4 && entity_vel.size(0) == n &&
              entity_vel.size(2) == t_len && entity_vel.size(3) == 2,
          "entity_vel must be [N, E, T, 2]");
  const int64_t e = entity_vel.size(1);
  const auto shaped = [](const torch::Tensor& t, std::vector<int64_t> shape) {
    return t.defined() && t.sizes() == torch::IntArrayRef(shape);
  };
  Require(shaped(context.robot_p0, {n, r, 2}) && shaped(context.robot_theta0, {n, r}) &&
              shaped(context.robot_goal, {n, r, 2}) && shaped(context.robot_radius, {n, r}) &&
              shaped(context.robot_mask, {n, r}),
          "the context's robot tensors do not match robot_vel");
  Require(shaped(context.entity_p0, {n, e, 2}) && shaped(context.entity_radius, {n, e}) &&
              shaped(context.entity_sigma, {n, e, 2}) && shaped(context.entity_mask, {n, e}),
          "the context's entity tensors do not match entity_vel");
  const bool step_masked = context.entity_step_mask.defined();
  Require(!step_masked || shaped(context.entity_step_mask, {n, e, t_len}),
          "context.entity_step_mask must be [N, E, T]");
  const bool has_obstacles = weights.use_obs && context.obstacle_geometry.defined() &&
                             context.obstacle_geometry.dim() == 3 &&
                             context.obstacle_geometry.size(1) > 0;
  const int64_t o = has_obstacles ? context.obstacle_geometry.size(1) : 0;
  Require(!has_obstacles || (shaped(context.obstacle_geometry, {n, o, kObstacleColumns}) &&
                             shaped(context.obstacle_mask, {n, o})),
          "context.obstacle_geometry must be [N, O, kObstacleColumns] with its mask [N, O]");
  Require(context.dt > 0.0, "context.dt must be > 0");

  const Array rv(robot_vel), ev(entity_vel), rp0(context.robot_p0), rtheta0(context.robot_theta0),
      rgoal(context.robot_goal), rrad(context.robot_radius), ep0(context.entity_p0),
      erad(context.entity_radius), esigma(context.entity_sigma);
  const BoolArray rmask(context.robot_mask), emask(context.entity_mask);
  const BoolArray step_mask(step_masked ? context.entity_step_mask
                                        : torch::ones({1}, torch::kBool));
  const Array geometry(has_obstacles ? context.obstacle_geometry : torch::zeros({1}));
  const BoolArray omask(has_obstacles ? context.obstacle_mask : torch::zeros({1}, torch::kBool));
  const double dt = context.dt;
  const SafetyProfile& profile = context.profile;
  const double sigma = weights.sigma_col;

  torch::Tensor total = torch::zeros({n}, torch::kDouble);
  torch::Tensor grad = torch::zeros({n, r, t_len, 2}, torch::kDouble);
  double* total_out = total.data_ptr<double>();
  double* grad_out = grad.data_ptr<double>();

  // Per row: positions, headings, and the gradient with respect to positions (gp), headings
  // (gtheta) and, directly, velocities (written into grad_out).
  at::parallel_for(0, n, 1, [&](int64_t begin, int64_t end) {
    std::vector<double> rp(r * t_len * 2), ep(e * t_len * 2), theta(r * t_len);
    std::vector<double> gp(r * t_len * 2), gtheta(r * t_len);
    for (int64_t row = begin; row < end; ++row) {
      const auto RV = [&](int64_t j, int64_t t, int k) {
        return rv[((row * r + j) * t_len + t) * 2 + k];
      };
      const auto RP = [&](int64_t j, int64_t t, int k) -> double& {
        return rp[(j * t_len + t) * 2 + k];
      };
      const auto EP = [&](int64_t i, int64_t t, int k) -> double& {
        return ep[(i * t_len + t) * 2 + k];
      };
      const auto GP = [&](int64_t j, int64_t t, int k) -> double& {
        return gp[(j * t_len + t) * 2 + k];
      };
      const auto GV = [&](int64_t j, int64_t t, int k) -> double& {
        return grad_out[((row * r + j) * t_len + t) * 2 + k];
      };
      const auto robot = [&](int64_t j) { return rmask[row * r + j]; };
      const auto entity = [&](int64_t i) { return emask[row * e + i]; };
      std::fill(gp.begin(), gp.end(), 0.0);
      std::fill(gtheta.begin(), gtheta.end(), 0.0);
      // p^t = p^0 + dt sum_{tau <= t} v^tau, rounded as energy.cc's cumsum is (the forward
      // half plane of J_soc is a discontinuity that a different rounding of p can cross);
      // theta^t = atan2(v_y, v_x + eps).
      for (int64_t j = 0; j < r; ++j) {
        if (!robot(j)) continue;
        for (int k = 0; k < 2; ++k) {
          const double p0 = rp0[(row * r + j) * 2 + k];
          double sum = 0.0;
          for (int64_t t = 0; t < t_len; ++t) RP(j, t, k) = p0 + dt * (sum += RV(j, t, k));
        }
        for (int64_t t = 0; t < t_len; ++t) {
          theta[j * t_len + t] = std::atan2(RV(j, t, 1), RV(j, t, 0) + kHeadingEpsilon);
        }
      }
      for (int64_t i = 0; i < e; ++i) {
        if (!entity(i)) continue;
        for (int k = 0; k < 2; ++k) {
          const double p0 = ep0[(row * e + i) * 2 + k];
          double sum = 0.0;
          for (int64_t t = 0; t < t_len; ++t) {
            EP(i, t, k) = p0 + dt * (sum += ev[((row * e + i) * t_len + t) * 2 + k]);
          }
        }
      }
      const auto pair_counts = [&](int64_t i, int64_t t) {
        return !step_masked || step_mask[(row * e + i) * t_len + t];
      };
      double j_col = 0.0, j_soc = 0.0, j_kin = 0.0, j_goal = 0.0, j_obs = 0.0;

      if (weights.use_col) {
        for (int64_t j = 0; j < r; ++j) {
          if (!robot(j)) continue;
          for (int64_t i = 0; i < e; ++i) {
            if (!entity(i)) continue;
            const double margin = profile.d_safe + rrad[row * r + j] + erad[row * e + i];
            for (int64_t t = 0; t < t_len; ++t) {
              if (!pair_counts(i, t)) continue;
              const double dx = EP(i, t, 0) - RP(j, t, 0), dy = EP(i, t, 1) - RP(j, t, 1);
              double dphi_dd2 = 0.0;
              j_col += CollisionPotential(dx * dx + dy * dy, margin, sigma, dphi_dd2);
              GP(j, t, 0) += weights.w_col * dphi_dd2 * -2.0 * dx;
              GP(j, t, 1) += weights.w_col * dphi_dd2 * -2.0 * dy;
            }
          }
        }
        if (weights.use_r2r && r > 1) {
          for (int64_t a = 0; a < r; ++a) {
            if (!robot(a)) continue;
            for (int64_t b = a + 1; b < r; ++b) {
              if (!robot(b)) continue;
              const double margin = profile.d_safe + rrad[row * r + a] + rrad[row * r + b];
              for (int64_t t = 0; t < t_len; ++t) {
                const double dx = RP(b, t, 0) - RP(a, t, 0), dy = RP(b, t, 1) - RP(a, t, 1);
                double dphi_dd2 = 0.0;
                j_col +=
                    weights.w_r2r * CollisionPotential(dx * dx + dy * dy, margin, sigma, dphi_dd2);
                const double g = weights.w_col * weights.w_r2r * dphi_dd2 * 2.0;
                GP(b, t, 0) += g * dx;
                GP(b, t, 1) += g * dy;
                GP(a, t, 0) -= g * dx;
                GP(a, t, 1) -= g * dy;
              }
            }
          }
        }
      }

      if (weights.use_soc) {
        for (int64_t j = 0; j < r; ++j) {
          if (!robot(j)) continue;
          for (int64_t t = 0; t < t_len; ++t) {
            const double c = std::cos(theta[j * t_len + t]), s = std::sin(theta[j * t_len + t]);
            for (int64_t i = 0; i < e; ++i) {
              if (!entity(i) || !pair_counts(i, t)) continue;
              const double dx = EP(i, t, 0) - RP(j, t, 0), dy = EP(i, t, 1) - RP(j, t, 1);
              const double lon = c * dx + s * dy, lat = -s * dx + c * dy;
              if (!(lon >= 0.0)) continue;  // the forward half plane, without gradient
              const double inv_lon2 = 1.0 / std::pow(esigma[(row * e + i) * 2 + 0], 2);
              const double inv_lat2 = 1.0 / std::pow(esigma[(row * e + i) * 2 + 1], 2);
              const double g = std::exp(-(lon * lon * inv_lon2 + lat * lat * inv_lat2));
              j_soc += g;
              // d g / d(dx, dy); the robot's position enters as -(dx, dy).
              const double a = -2.0 * g * lon * inv_lon2, b = -2.0 * g * lat * inv_lat2;
              GP(j, t, 0) -= weights.w_soc * (a * c - b * s);
              GP(j, t, 1) -= weights.w_soc * (a * s + b * c);
              // d lon / d theta = lat, d lat / d theta = -lon.
              gtheta[j * t_len + t] += weights.w_soc * (a * lat - b * lon);
            }
          }
        }
      }

      if (weights.use_kin) {
        for (int64_t j = 0; j < r; ++j) {
          if (!robot(j)) continue;
          for (int64_t t = 0; t < t_len; ++t) {
            const double vx = RV(j, t, 0), vy = RV(j, t, 1);
            const double speed = std::sqrt(vx * vx + vy * vy + kNormFloorSquared);
            const double over = Relu(speed - profile.v_max);
            j_kin += over * over;
            GV(j, t, 0) += weights.w_kin * 2.0 * over * vx / speed;
            GV(j, t, 1) += weights.w_kin * 2.0 * over * vy / speed;
            // v_lat against the previous heading (theta^0 the observed one).
            const double prev = t == 0 ? rtheta0[row * r + j] : theta[j * t_len + t - 1];
            const double cp = std::cos(prev), sp = std::sin(prev);
            const double v_lat = -vx * sp + vy * cp;
            const double lat_over = Relu(std::abs(v_lat) - profile.v_lat_max);
            j_kin += lat_over * lat_over;
            const double d_lat = weights.w_kin * 2.0 * lat_over * Sign(v_lat);
            GV(j, t, 0) += d_lat * -sp;
            GV(j, t, 1) += d_lat * cp;
            if (t > 0) gtheta[j * t_len + t - 1] += d_lat * (-vx * cp - vy * sp);
            if (t > 0) {
              // omega^t = wrap(theta^t - theta^{t-1}) / dt, whose derivative in dtheta is 1.
              const double dtheta = theta[j * t_len + t] - theta[j * t_len + t - 1];
              const double omega = std::atan2(std::sin(dtheta), std::cos(dtheta)) / dt;
              const double w_over = Relu(std::abs(omega) - profile.omega_max);
              j_kin += w_over * w_over;
              const double d_omega = weights.w_kin * 2.0 * w_over * Sign(omega) / dt;
              gtheta[j * t_len + t] += d_omega;
              gtheta[j * t_len + t - 1] -= d_omega;
            }
          }
        }
      }

      if (weights.use_goal) {
        for (int64_t j = 0; j < r; ++j) {
          if (!robot(j)) continue;
          for (int k = 0; k < 2; ++k) {
            const double diff = RP(j, t_len - 1, k) - rgoal[(row * r + j) * 2 + k];
            j_goal += diff * diff;
            GP(j, t_len - 1, k) += weights.w_goal * 2.0 * diff;
          }
        }
      }

      if (has_obstacles) {
        for (int64_t q = 0; q < o; ++q) {
          if (!omask[row * o + q]) continue;
          const double* g = geometry.data + (row * o + q) * kObstacleColumns;
          const double c = g[kObstacleCos], s = g[kObstacleSin];
          for (int64_t j = 0; j < r; ++j) {
            if (!robot(j)) continue;
            const double margin = profile.d_safe + rrad[row * r + j];
            for (int64_t t = 0; t < t_len; ++t) {
              const double dx = RP(j, t, 0) - g[kObstacleCx], dy = RP(j, t, 1) - g[kObstacleCy];
              const double u = c * dx + s * dy, w = -s * dx + c * dy;
              const double ex = std::abs(u) - g[kObstacleHalfX];
              const double ey = std::abs(w) - g[kObstacleHalfY];
              const double rx = Relu(ex), ry = Relu(ey);
              const double outside = std::sqrt(rx * rx + ry * ry + kNormFloorSquared);
              const double inner = std::max(ex, ey);
              const double d = outside + std::min(inner, 0.0) - g[kObstacleRounding];
              double dphi_dd = 0.0;
              j_obs += SignedCollisionPotential(d, margin, sigma, dphi_dd);
              // d d / d ex and d ey: the outside part, and inside the box the larger excess (a tie
              // shares it, as autograd's maximum does; clamp_max passes it at 0 as at below).
              double dd_ex = rx / outside, dd_ey = ry / outside;
              if (inner <= 0.0) {
                if (ex > ey) {
                  dd_ex += 1.0;
                } else if (ey > ex) {
                  dd_ey += 1.0;
                } else {
                  dd_ex += 0.5;
                  dd_ey += 0.5;
                }
              }
              const double su = Sign(u), sw = Sign(w);
              const double gx = dd_ex * su * c + dd_ey * sw * -s;
              const double gy = dd_ex * su * s + dd_ey * sw * c;
              GP(j, t, 0) += weights.w_obs * dphi_dd * gx;
              GP(j, t, 1) += weights.w_obs * dphi_dd * gy;
            }
          }
        }
      }

      // Back through the positions (a reverse cumulative sum) and the headings.
      for (int64_t j = 0; j < r; ++j) {
        if (!robot(j)) continue;
        for (int k = 0; k < 2; ++k) {
          double tail = 0.0;
          for (int64_t t = t_len - 1; t >= 0; --t) {
            tail += GP(j, t, k);
            GV(j, t, k) += dt * tail;
          }
        }
        for (int64_t t = 0; t < t_len; ++t) {
          const double x = RV(j, t, 0) + kHeadingEpsilon, y = RV(j, t, 1);
          const double norm2 = x * x + y * y;
          const double gth = gtheta[j * t_len + t];
          if (gth == 0.0) continue;
          GV(j, t, 0) += gth * -y / norm2;
          GV(j, t, 1) += gth * x / norm2;
        }
      }
      double j_total = 0.0;
      if (weights.use_col) j_total += weights.w_col * j_col;
      if (weights.use_soc) j_total += weights.w_soc * j_soc;
      if (weights.use_kin) j_total += weights.w_kin * j_kin;
      if (weights.use_goal) j_total += weights.w_goal * j_goal;
      if (has_obstacles) j_total += weights.w_obs * j_obs;
      total_out[row] = j_total;
    }
  });
  return {total.to(robot_vel.dtype()), grad.to(robot_vel.dtype())};
}

}  // namespace sage
