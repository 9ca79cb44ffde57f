// The side panel's geometry, legend and text wrapping, as plain data (no OpenGL).
#include "harness/recording/frame_panel.h"

#include <gtest/gtest.h>

namespace sage {
namespace {

TEST(FramePanelTest, LayoutLeavesASquareSceneBesideTheStripAndClampsItsWidth) {
  const FrameLayout vga = LayoutFrame(640, 480, true);
  EXPECT_EQ(vga.panel.left, 0);
  EXPECT_EQ(vga.panel.width, 160);
  EXPECT_EQ(vga.panel.height, 480);
  EXPECT_EQ(vga.scene.left, 160);
  EXPECT_EQ(vga.scene.width, 480);
  EXPECT_EQ(vga.scene.height, 480);
  EXPECT_EQ(LayoutFrame(1280, 720, true).panel.width, 384);  // 3/10 of the width, not 560
  EXPECT_EQ(LayoutFrame(480, 640, true).panel.width, 96);    // portrait: a fifth
  const FrameLayout plain = LayoutFrame(640, 480, false);
  EXPECT_EQ(plain.panel.width, 0);
  EXPECT_EQ(plain.scene.left, 0);
  EXPECT_EQ(plain.scene.width, 640);
}

TEST(FramePanelTest, LegendListsOnlyTheLayersDrawn) {
  const OverlayStyle style;
  OverlayFrame frame;
  frame.robots = {{0, 0}};
  frame.goals = {{1, 1}};
  frame.executed_plans.push_back({{{0, 0}, {1, 0}}, std::nullopt});
  frame.ellipses.push_back({{2, 2}, 0.0, 2.0, 1.0, Role::kHnaa});
  frame.highlights.push_back({Highlight::Kind::kMarginBreach, {0, 0}, 0.0});
  std::vector<std::string> labels;
  for (const LegendEntry& e : Legend(frame, OverlaySwitches{}, style)) labels.push_back(e.label);
  EXPECT_EQ(labels, (std::vector<std::string>{"robot Ri", "goal Gi", "executed plan",
                                              "cyclist zone", "margin breach"}));
  EXPECT_EQ(Legend(frame, OverlaySwitches{}, style)[2].swatches,
            std::vector<Rgba>{style.executed_rgba});
  OverlaySwitches no_goals;
  no_goals.goals = no_goals.highlights = false;
  EXPECT_EQ(Legend(frame, no_goals, style).size(), 3u);
  EXPECT_TRUE(Legend(OverlayFrame{}, OverlaySwitches{}, style).empty());
  // Kinds of one group share a line, a swatch each, opaque.
  frame.ellipses.push_back({{3, 3}, 0.0, 2.0, 1.0, Role::kPha});
  frame.routes.push_back({{{0, 0}, {1, 1}}, std::nullopt});
  const std::vector<LegendEntry> grouped = Legend(frame, OverlaySwitches{}, style);
  ASSERT_EQ(grouped.size(), 5u);
  EXPECT_EQ(grouped[1].label, "goal Gi, route");
  EXPECT_EQ(grouped[1].swatches.size(), 2u);
  EXPECT_EQ(grouped[3].label, "social zones");
  ASSERT_EQ(grouped[3].swatches.size(), 2u);
  EXPECT_EQ(grouped[3].swatches[1][3], 1.0f);
}

TEST(FramePanelTest, PanelLinesWrapAtSpacesToTheWidth) {
  OverlayFrame frame;
  frame.time = 24.0;
  frame.planner = "SAGE";
  frame.text = {{"contacts", "3"}, {"plan", "lowest energy J=13.3 of 20 guided samples"}};
  const auto seven_pixels = [](const std::string& s) { return 7 * static_cast<int>(s.size()); };
  // 140 pixels: 20 characters per line.
  EXPECT_EQ(PanelLines(frame, 140, seven_pixels),
            (std::vector<std::string>{"time 24.00 s", "SAGE", "contacts 3", "plan lowest energy",
                                      "  J=13.3 of 20", "  guided samples"}));
  // A word longer than the width keeps a line of its own rather than vanishing.
  frame.text = {{"x", "abcdefghijklmnopqrstuvwxyz"}};
  frame.planner.clear();
  EXPECT_EQ(PanelLines(frame, 70, seven_pixels),
            (std::vector<std::string>{"time 24.00", "  s", "x", "  abcdefghijklmnopqrstuvwxyz"}));
}

}  // namespace
}  // namespace sage
