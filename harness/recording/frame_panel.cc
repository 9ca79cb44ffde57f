#include "harness/recording/frame_panel.h"

#include <algorithm>
#include <cstdio>
#include <initializer_list>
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
  const auto opaque = [](const Rgba& rgba) { return Rgba{rgba[0], rgba[1], rgba[2], 1.0f}; };
  // A line of the parts that are on and present; its label joins their names.
  struct Part {
    bool shown;
    Rgba rgba;
    const char* name;
  };
  const auto line = [&](const char* heading, std::initializer_list<Part> parts) {
    LegendEntry entry;
    std::string names;
    for (const Part& part : parts) {
      if (!part.shown) continue;
      entry.swatches.push_back(opaque(part.rgba));
      names += (names.empty() ? "" : ", ") + std::string(part.name);
    }
    if (entry.swatches.empty()) return;
    entry.label = heading[0] != '\0' && entry.swatches.size() > 1 ? std::string(heading) : names;
    legend.push_back(entry);
  };
  line("",
       {{switches.robot_markers && !frame.robots.empty(), style.robot_marker_rgba, "robot Ri"}});
  line("goal Gi, route", {{switches.goals && !frame.goals.empty(), style.goal_rgba, "goal Gi"},
                          {switches.routes && !frame.routes.empty(), style.route_rgba, "route"}});
  line("", {{switches.executed_plans && !frame.executed_plans.empty(), style.executed_rgba,
             "executed plan"}});
  line("",
       {{switches.guided_plans && !frame.guided_plans.empty(), style.guided_rgba, "guided plan"}});
  line("", {{switches.unguided_plans && !frame.unguided_plans.empty(), style.unguided_rgba,
             "unguided plan"}});
  line("", {{switches.sampled_plans && !frame.sampled_plans.empty(), style.sampled_rgba,
             "sampled plans"}});
  line("trails", {{switches.robot_trails && !frame.robot_trails.empty(), style.robot_trail_rgba,
                   "robot trail"},
                  {switches.entity_trails && !frame.entity_trails.empty(), style.entity_trail_rgba,
                   "entity trail"}});
  const auto has_role = [&](Role role) {
    return switches.ellipses && std::any_of(frame.ellipses.begin(), frame.ellipses.end(),
                                            [&](const SocialEllipse& e) { return e.role == role; });
  };
  const auto role_rgba = [](Role role) {
    const std::array<float, 4>& c = TraitsOf(role).rgba;
    return Rgba{c[0], c[1], c[2], 1.0f};
  };
  line("social zones", {{has_role(Role::kPha), role_rgba(Role::kPha), "pedestrian zone"},
                        {has_role(Role::kHnaa), role_rgba(Role::kHnaa), "cyclist zone"},
                        {has_role(Role::kSsaa), role_rgba(Role::kSsaa), "vehicle zone"}});
  const auto has = [&](Highlight::Kind kind) {
    return switches.highlights && std::any_of(frame.highlights.begin(), frame.highlights.end(),
                                              [&](const Highlight& h) { return h.kind == kind; });
  };
  line("violations", {{has(Highlight::Kind::kContact), style.contact_rgba, "contact"},
                      {has(Highlight::Kind::kMarginBreach), style.breach_rgba, "margin breach"},
                      {has(Highlight::Kind::kIntrusion), style.intrusion_rgba, "intrusion"}});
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
