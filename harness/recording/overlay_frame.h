// What the recording draws over the simulated scene in one frame, as plain data in world
// coordinates (metres, the ground plane): plans, goals, social ellipses, trails, highlights, text.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "world/roles.h"

namespace sage {

using Rgba = std::array<float, 4>;

struct Polyline {
  std::vector<Eigen::Vector2d> points;
  std::optional<Rgba> rgba;  // the layer's colour (OverlayStyle) when unset
};

// The forward half of an entity's social ellipse (SPEC section 2): semi-axis sigma_lon along the
// heading, sigma_lat across it, drawn in the role's colour.
struct SocialEllipse {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double heading = 0.0;  // rad, from +x
  double sigma_lon = 0.0;
  double sigma_lat = 0.0;
  Role role = Role::kPha;
};

// A place where something went wrong during the episode.
struct Highlight {
  enum class Kind { kContact, kMarginBreach, kIntrusion };
  Kind kind = Kind::kContact;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double radius = 0.0;  // 0: OverlayStyle's radius for this kind
};

struct OverlayFrame {
  double time = 0.0;                     // shown in the text overlay (s)
  std::string planner;                   // shown in the text overlay
  std::vector<Polyline> sampled_plans;   // candidates of the last replan (thin)
  std::vector<Polyline> executed_plans;  // the plan each robot follows (thick)
  std::vector<Polyline> guided_plans;    // green, as the paper's figures
  std::vector<Polyline> unguided_plans;  // red
  std::vector<Eigen::Vector2d> robots;   // robot i's position: a marker labelled R<i> under it
  std::vector<Eigen::Vector2d> goals;    // goal i, labelled G<i>
  std::vector<Polyline> routes;          // each robot's global route, start to goal
  std::vector<SocialEllipse> ellipses;
  std::vector<Polyline> robot_trails;
  std::vector<Polyline> entity_trails;
  std::vector<Highlight> highlights;
  // Further lines of the text overlay, e.g. {"contacts", "2"}, {"margin breaches", "5"}.
  std::vector<std::pair<std::string, std::string>> text;
};

struct OverlaySwitches {
  bool sampled_plans = true;
  bool executed_plans = true;
  bool guided_plans = true;
  bool unguided_plans = true;
  bool goals = true;
  bool routes = true;
  bool ellipses = true;
  bool robot_trails = true;
  bool entity_trails = true;
  bool highlights = true;
  bool robot_markers = true;
  bool text = true;
  bool legend = true;  // in the side panel (RenderSettings::side_panel) only
};

// Widths are in metres (capsule radii, half widths of flat bars), except for the sampled plans
// and the trails, which are drawn as lines a few pixels wide: there can be thousands of their
// segments, and a software rasteriser spends about ten times more on a capsule than on a flat
// bar, and three times more on a bar than on a line.
struct OverlayStyle {
  double sampled_line_pixels = 1.5;
  double trail_line_pixels = 2.0;
  double executed_width = 0.05;   // capsules
  double compared_width = 0.035;  // guided and unguided plans, capsules
  double min_segment = 0.05;      // shorter steps of a plan are merged into the next one
  // Likewise for the sampled plans and the trails (a point per control step): their lines are
  // most of a frame's geoms, and these lengths halve them without a visible corner.
  double sampled_min_segment = 0.6;
  double trail_min_segment = 0.4;
  Rgba sampled_rgba = {0.35f, 0.55f, 1.0f, 0.45f};
  Rgba executed_rgba = {0.05f, 0.15f, 0.85f, 1.0f};
  Rgba guided_rgba = {0.10f, 0.75f, 0.20f, 0.95f};
  Rgba unguided_rgba = {0.90f, 0.12f, 0.10f, 0.95f};
  Rgba robot_trail_rgba = {0.15f, 0.45f, 0.95f, 0.7f};
  Rgba entity_trail_rgba = {0.45f, 0.45f, 0.45f, 0.6f};
  Rgba goal_rgba = {1.0f, 0.80f, 0.0f, 1.0f};
  // A disc under each robot, larger than its body, so that small robots stand out in overviews.
  Rgba robot_marker_rgba = {0.0f, 0.85f, 1.0f, 0.6f};
  double robot_marker_radius = 0.55;
  bool labels = true;                            // R<i> and G<i> next to robots and goals
  Rgba route_rgba = {1.0f, 0.80f, 0.0f, 0.55f};  // the goals' colour, dimmed
  double route_line_pixels = 2.0;
  double goal_radius = 0.25;
  float ellipse_alpha = 0.3f;
  int ellipse_steps = 3;  // strips per side that fill the half-ellipse
  double ellipse_edge_width = 0.012;
  Rgba contact_rgba = {1.0f, 0.0f, 0.0f, 0.85f};
  Rgba breach_rgba = {1.0f, 0.55f, 0.0f, 0.75f};
  Rgba intrusion_rgba = {1.0f, 0.90f, 0.1f, 0.6f};
  double contact_radius = 0.35;
  double breach_radius = 0.3;
  double intrusion_radius = 0.3;
};

}  // namespace sage
