// The side panel of a recorded frame: where the scene and the panel go, the panel's text lines
// wrapped to its width, and the legend of the overlay colours actually drawn in the frame.
#pragma once

#include <mujoco/mujoco.h>

#include <functional>
#include <string>
#include <vector>

#include "harness/recording/overlay_frame.h"

namespace sage {

struct FrameLayout {
  mjrRect scene{0, 0, 0, 0};  // OpenGL rectangles: left, bottom, width, height (pixels)
  mjrRect panel{0, 0, 0, 0};  // width 0: no panel (the text lies over the scene)
};

// With a side panel: a strip at the left of clamp(width - height, width / 5, 3 width / 10)
// pixels (160 of 640 x 480, leaving a square scene for square arenas), the scene the rest.
// Without: the scene fills the frame.
FrameLayout LayoutFrame(int width, int height, bool side_panel);

struct LegendEntry {
  std::vector<Rgba> swatches;  // one per kind the line names, opaque
  std::string label;
};

// A line per group of overlay layers that are switched on and have something in `frame`, most
// important first: robots; goals and routes; executed, guided, unguided and sampled plans;
// trails; the social zones of the roles present; the highlights present.
std::vector<LegendEntry> Legend(const OverlayFrame& frame, const OverlaySwitches& switches,
                                const OverlayStyle& style);

// The panel's text: "time 1.20 s", the planner, "title value" per OverlayFrame::text line, each
// greedily wrapped at spaces to at most max_pixels as measured by `pixels` (a word longer than
// the width gets a line of its own); continuation lines are indented by two spaces.
std::vector<std::string> PanelLines(const OverlayFrame& frame, int max_pixels,
                                    const std::function<int(const std::string&)>& pixels);

}  // namespace sage
