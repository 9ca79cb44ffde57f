#include "harness/recording/frame_panel.h"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <utility>

#include "world/roles.h"

namespace sage {
namespace {

void Wrap(const std::string& text, int max_pixels,
          const std::function<int(const std::string&)>& pixels, std::vector<std::string>* out) {
  std::istringstream words(text);
  std::string word, line;
  while (words >> word) {
    const std::string candidate = line.empty() ? word : line + " " + word;
    if (!line.empty() && pixels(candidate) > max_pixels) {
      out->push_back(line);
      line = "  " + word;
    } else {
      line = candidate;
    }
  }
  if (!line.empty()) out->push_back(line);
}

}  // namespace

FrameLayout LayoutFrame(int width, int height, bool side_panel) {
  FrameLayout layout;
  if (!side_panel) {
    layout.scene = {0, 0, width, height};
    return layout;
  }
  const int panel = std::clamp(width - height, width / 5, 3 * width / 10);
  layout.panel = {0, 0, panel, height};
  layout.scene = {panel, 0, width - panel, height};
  return layout;
}

std::vector<LegendEntry> Legend(const OverlayFrame& frame, const OverlaySwitches& switches,
                                const OverlayStyle& style) {
  std::vector<LegendEntry> legend;
  const auto add = [&](bool on, bool present, const Rgba& rgba, const std::string& label) {
    if (on && present) legend.push_back({rgba, label});
  };
  add(switches.robot_markers, !frame.robots.empty(), style.robot_marker_rgba, "robot Ri");
  add(switches.goals, !frame.goals.empty(), style.goal_rgba, "goal Gi");
  add(switches.routes, !frame.routes.empty(), style.route_rgba, "route");
  add(switches.executed_plans, !frame.executed_plans.empty(), style.executed_rgba, "executed plan");
  add(switches.guided_plans, !frame.guided_plans.empty(), style.guided_rgba, "guided plan");
  add(switches.unguided_plans, !frame.unguided_plans.empty(), style.unguided_rgba, "unguided plan");
  add(switches.sampled_plans, !frame.sampled_plans.empty(), style.sampled_rgba, "sampled plans");
  add(switches.robot_trails, !frame.robot_trails.empty(), style.robot_trail_rgba, "robot trail");
  add(switches.entity_trails, !frame.entity_trails.empty(), style.entity_trail_rgba,
      "entity trail");
  if (switches.ellipses) {
    const std::pair<Role, const char*> zones[] = {{Role::kPha, "pedestrian zone"},
                                                  {Role::kHnaa, "cyclist zone"},
                                                  {Role::kSsaa, "vehicle zone"}};
    for (const auto& [role, label] : zones) {
      const bool present = std::any_of(frame.ellipses.begin(), frame.ellipses.end(),
                                       [&](const SocialEllipse& e) { return e.role == role; });
      const std::array<float, 4>& rgba = TraitsOf(role).rgba;
      add(true, present, {rgba[0], rgba[1], rgba[2], 1.0f}, label);
    }
  }
  if (switches.highlights) {
    const auto has = [&](Highlight::Kind kind) {
      return std::any_of(frame.highlights.begin(), frame.highlights.end(),
                         [&](const Highlight& h) { return h.kind == kind; });
    };
    add(true, has(Highlight::Kind::kContact), style.contact_rgba, "contact");
    add(true, has(Highlight::Kind::kMarginBreach), style.breach_rgba, "margin breach");
    add(true, has(Highlight::Kind::kIntrusion), style.intrusion_rgba, "social intrusion");
  }
  return legend;
}

std::vector<std::string> PanelLines(const OverlayFrame& frame, int max_pixels,
                                    const std::function<int(const std::string&)>& pixels) {
  std::vector<std::string> lines;
  char time_text[48];
  std::snprintf(time_text, sizeof(time_text), "time %.2f s", frame.time);
  Wrap(time_text, max_pixels, pixels, &lines);
  if (!frame.planner.empty()) Wrap(frame.planner, max_pixels, pixels, &lines);
  for (const auto& [title, value] : frame.text)
    Wrap(title + " " + value, max_pixels, pixels, &lines);
  return lines;
}

}  // namespace sage
