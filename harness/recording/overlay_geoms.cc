#include "harness/recording/overlay_geoms.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace sage {
namespace {

// Heights above the floor (m): the flat layers lowest, the plans above the trails.
constexpr double kEllipseZ = 0.006;
constexpr double kHighlightZ = 0.012;
constexpr double kGoalZ = 0.010;
constexpr double kRobotMarkerZ = 0.008;
constexpr double kTrailZ = 0.025;
constexpr double kSampledZ = 0.035;
constexpr double kComparedZ = 0.045;
constexpr double kExecutedZ = 0.055;
constexpr double kDiscHalfHeight = 0.004;

bool Finite(const Eigen::Vector2d& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

// Appends decor geoms while scene->maxgeom allows and counts the ones that do not fit.
class GeomSink {
 public:
  explicit GeomSink(mjvScene* scene) : scene_(scene) {}

  // A capsule between a and b: round joints, but costly to rasterise in software.
  void Capsule(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double z, double radius,
               const Rgba& rgba) {
    mjvGeom* geom = Next(mjGEOM_CAPSULE, rgba);
    if (geom == nullptr) return;
    mjv_makeConnector(geom, mjGEOM_CAPSULE, radius, a.x(), a.y(), z, b.x(), b.y(), z);
  }

  // A flat bar of the given half width from a to b: a tenth of a capsule's cost.
  void Bar(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double z, double half_width,
           const Rgba& rgba) {
    const Eigen::Vector2d d = b - a;
    const double half_length = 0.5 * d.norm() + half_width;  // overlap hides the joints
    FlatBox(0.5 * (a + b), z, std::atan2(d.y(), d.x()), half_length, half_width, rgba);
  }

  // An unlit line of the given width in pixels: the cheapest, for the many sampled plans.
  void Line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double z, double pixels,
            const Rgba& rgba) {
    mjvGeom* geom = Next(mjGEOM_LINE, rgba);
    if (geom == nullptr) return;
    mjv_makeConnector(geom, mjGEOM_LINE, pixels, a.x(), a.y(), z, b.x(), b.y(), z);
  }

  // A flattened ellipsoid: the same disc from above as a cylinder, at half the cost.
  // `label` (may be empty) is drawn by mjr_render next to the disc.
  void Disc(const Eigen::Vector2d& center, double z, double radius, const Rgba& rgba,
            const std::string& label = "") {
    mjvGeom* geom = Next(mjGEOM_ELLIPSOID, rgba);
    if (geom == nullptr) return;
    SetPose(geom, center, z, 0.0, {radius, radius, kDiscHalfHeight});
    std::snprintf(geom->label, sizeof(geom->label), "%s", label.c_str());
  }

  // A flat box whose centre is `center` and whose first axis points along `yaw`.
  void FlatBox(const Eigen::Vector2d& center, double z, double yaw, double half_x, double half_y,
               const Rgba& rgba) {
    mjvGeom* geom = Next(mjGEOM_BOX, rgba);
    if (geom == nullptr) return;
    SetPose(geom, center, z, yaw, {half_x, half_y, kDiscHalfHeight});
  }

  OverlayGeomCount count() const { return count_; }

 private:
  mjvGeom* Next(int type, const Rgba& rgba) {
    if (scene_->ngeom >= scene_->maxgeom) {
      ++count_.dropped;
      return nullptr;
    }
    mjvGeom* geom = scene_->geoms + scene_->ngeom++;
    mjv_initGeom(geom, type, nullptr, nullptr, nullptr, rgba.data());
    geom->category = mjCAT_DECOR;
    geom->objtype = mjOBJ_UNKNOWN;
    geom->objid = -1;
    geom->segid = -1;
    geom->emission = 0.35f;  // keeps the colours readable under the headlight
    geom->specular = 0.1f;
    ++count_.added;
    return geom;
  }

  static void SetPose(mjvGeom* geom, const Eigen::Vector2d& center, double z, double yaw,
                      const Eigen::Vector3d& size) {
    const double c = std::cos(yaw), s = std::sin(yaw);
    const float mat[9] = {static_cast<float>(c),
                          static_cast<float>(-s),
                          0.f,
                          static_cast<float>(s),
                          static_cast<float>(c),
                          0.f,
                          0.f,
                          0.f,
                          1.f};
    for (int k = 0; k < 9; ++k) geom->mat[k] = mat[k];
    geom->pos[0] = static_cast<float>(center.x());
    geom->pos[1] = static_cast<float>(center.y());
    geom->pos[2] = static_cast<float>(z);
    for (int k = 0; k < 3; ++k) geom->size[k] = static_cast<float>(size[k]);
  }

  mjvScene* scene_;
  OverlayGeomCount count_;
};

enum class Stroke { kCapsule, kBar, kLine };

// Draws a polyline segment by segment; `width` is the capsule radius, the bar's half width or
// the line's pixels. Steps shorter than min_segment are merged so that dense trails cost geoms
// in proportion to their length, not their sample count.
void AddPolyline(const Polyline& line, Stroke stroke, double z, double width,
                 const Rgba& layer_rgba, double min_segment, GeomSink* sink) {
  const Rgba& rgba = line.rgba ? *line.rgba : layer_rgba;
  const Eigen::Vector2d* from = nullptr;
  for (size_t i = 0; i < line.points.size(); ++i) {
    const Eigen::Vector2d& p = line.points[i];
    if (!Finite(p)) continue;
    if (from == nullptr) {
      from = &p;
      continue;
    }
    const bool last = i + 1 == line.points.size();
    const double length = (p - *from).norm();
    if (length < 1e-9 || (length < min_segment && !last)) continue;
    switch (stroke) {
      case Stroke::kCapsule:
        sink->Capsule(*from, p, z, width, rgba);
        break;
      case Stroke::kBar:
        sink->Bar(*from, p, z, width, rgba);
        break;
      case Stroke::kLine:
        sink->Line(*from, p, z, width, rgba);
        break;
    }
    from = &p;
  }
}

void AddPolylines(const std::vector<Polyline>& lines, Stroke stroke, double z, double width,
                  const Rgba& layer_rgba, double min_segment, GeomSink* sink) {
  for (const Polyline& line : lines) {
    AddPolyline(line, stroke, z, width, layer_rgba, min_segment, sink);
  }
}

// Fills the forward half-ellipse with disjoint strips parallel to the heading, whose lateral
// edges sit at evenly spaced angles of the ellipse (so the steps are even along the curve), and
// outlines the curved edge with thin bars.
void AddSocialEllipse(const SocialEllipse& ellipse, const OverlayStyle& style, GeomSink* sink) {
  if (!Finite(ellipse.center) || !std::isfinite(ellipse.heading) || !(ellipse.sigma_lon > 0.0) ||
      !(ellipse.sigma_lat > 0.0) || !std::isfinite(ellipse.sigma_lon) ||
      !std::isfinite(ellipse.sigma_lat)) {
    return;
  }
  const std::array<float, 4>& role_rgba = TraitsOf(ellipse.role).rgba;
  const Rgba fill = {role_rgba[0], role_rgba[1], role_rgba[2], style.ellipse_alpha};
  const Rgba edge = {role_rgba[0], role_rgba[1], role_rgba[2],
                     std::min(1.0f, 2.5f * style.ellipse_alpha)};
  const double c = std::cos(ellipse.heading), s = std::sin(ellipse.heading);
  const auto to_world = [&](double lon, double lat) {
    return Eigen::Vector2d(ellipse.center.x() + c * lon - s * lat,
                           ellipse.center.y() + s * lon + c * lat);
  };
  const auto strip = [&](double lat_from, double lat_to, double length) {
    sink->FlatBox(to_world(0.5 * length, 0.5 * (lat_from + lat_to)), kEllipseZ, ellipse.heading,
                  0.5 * length, 0.5 * (lat_to - lat_from), fill);
  };
  const int steps = std::max(1, style.ellipse_steps);
  double previous_u = 0.0;
  for (int k = 1; k <= steps; ++k) {
    const double u = std::sin(0.5 * M_PI * k / steps);  // lateral edge / sigma_lat
    const double middle = 0.5 * (previous_u + u);
    const double length = ellipse.sigma_lon * std::sqrt(std::max(0.0, 1.0 - middle * middle));
    const double lat_from = previous_u * ellipse.sigma_lat, lat_to = u * ellipse.sigma_lat;
    if (k == 1) {
      strip(-lat_to, lat_to, length);
    } else {
      strip(lat_from, lat_to, length);
      strip(-lat_to, -lat_from, length);
    }
    previous_u = u;
  }
  Eigen::Vector2d previous = to_world(0.0, -ellipse.sigma_lat);
  for (int k = 1; k <= 2 * steps; ++k) {
    const double angle = -0.5 * M_PI + M_PI * k / (2 * steps);
    const Eigen::Vector2d next =
        to_world(ellipse.sigma_lon * std::cos(angle), ellipse.sigma_lat * std::sin(angle));
    sink->Bar(previous, next, kEllipseZ + 0.002, style.ellipse_edge_width, edge);
    previous = next;
  }
}

}  // namespace

OverlayGeomCount AppendOverlayGeoms(const OverlayFrame& frame, const OverlaySwitches& switches,
                                    const OverlayStyle& style, mjvScene* scene) {
  GeomSink sink(scene);
  if (switches.highlights) {
    for (const Highlight& highlight : frame.highlights) {
      if (!Finite(highlight.position)) continue;
      const Rgba* rgba = &style.contact_rgba;
      double radius = style.contact_radius;
      if (highlight.kind == Highlight::Kind::kMarginBreach) {
        rgba = &style.breach_rgba, radius = style.breach_radius;
      } else if (highlight.kind == Highlight::Kind::kIntrusion) {
        rgba = &style.intrusion_rgba, radius = style.intrusion_radius;
      }
      if (highlight.radius > 0.0 && std::isfinite(highlight.radius)) radius = highlight.radius;
      sink.Disc(highlight.position, kHighlightZ, radius, *rgba);
    }
  }
  const auto label = [&](char prefix, size_t i) {
    return style.labels ? std::string(1, prefix) + std::to_string(i) : std::string();
  };
  if (switches.robot_markers) {
    for (size_t i = 0; i < frame.robots.size(); ++i) {
      if (!Finite(frame.robots[i])) continue;
      sink.Disc(frame.robots[i], kRobotMarkerZ, style.robot_marker_radius, style.robot_marker_rgba,
                label('R', i));
    }
  }
  if (switches.goals) {
    for (size_t i = 0; i < frame.goals.size(); ++i) {
      const Eigen::Vector2d& goal = frame.goals[i];
      if (!Finite(goal)) continue;
      sink.Disc(goal, kGoalZ, style.goal_radius, style.goal_rgba, label('G', i));
      // A cross on the disc marks the exact point.
      const Rgba dark = {0.2f, 0.15f, 0.0f, 1.0f};
      const double arm = 0.8 * style.goal_radius;
      sink.Bar(goal - Eigen::Vector2d(arm, 0), goal + Eigen::Vector2d(arm, 0), kGoalZ + 0.006,
               0.025, dark);
      sink.Bar(goal - Eigen::Vector2d(0, arm), goal + Eigen::Vector2d(0, arm), kGoalZ + 0.006,
               0.025, dark);
    }
  }
  if (switches.executed_plans) {
    AddPolylines(frame.executed_plans, Stroke::kCapsule, kExecutedZ, style.executed_width,
                 style.executed_rgba, style.min_segment, &sink);
  }
  if (switches.guided_plans) {
    AddPolylines(frame.guided_plans, Stroke::kCapsule, kComparedZ, style.compared_width,
                 style.guided_rgba, style.min_segment, &sink);
  }
  if (switches.unguided_plans) {
    AddPolylines(frame.unguided_plans, Stroke::kCapsule, kComparedZ, style.compared_width,
                 style.unguided_rgba, style.min_segment, &sink);
  }
  if (switches.ellipses) {
    for (const SocialEllipse& ellipse : frame.ellipses) AddSocialEllipse(ellipse, style, &sink);
  }
  if (switches.routes) {
    AddPolylines(frame.routes, Stroke::kLine, kTrailZ, style.route_line_pixels, style.route_rgba,
                 style.trail_min_segment, &sink);
  }
  if (switches.robot_trails) {
    AddPolylines(frame.robot_trails, Stroke::kLine, kTrailZ, style.trail_line_pixels,
                 style.robot_trail_rgba, style.trail_min_segment, &sink);
  }
  if (switches.entity_trails) {
    AddPolylines(frame.entity_trails, Stroke::kLine, kTrailZ, style.trail_line_pixels,
                 style.entity_trail_rgba, style.trail_min_segment, &sink);
  }
  if (switches.sampled_plans) {
    AddPolylines(frame.sampled_plans, Stroke::kLine, kSampledZ, style.sampled_line_pixels,
                 style.sampled_rgba, style.sampled_min_segment, &sink);
  }
  return sink.count();
}

}  // namespace sage
