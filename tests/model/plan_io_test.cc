#include "sage_core/model/plan_io.h"

#include <gtest/gtest.h>

#include "sage_core/model/model_error.h"

namespace sage {
namespace {

const char* kScene = R"({
  "profile": "eth_ucy",
  "robots": [{"id": 4, "position": [1, 2], "velocity": [1, 0], "goal": [6, 2]}],
  "entities": [
    {"id": 7, "role": "HNAA",
     "history": [null, null, [0, 0], [0.4, 0], [0.8, 0], [1.2, 0], [1.6, 0], [2.0, 0]]}
  ]
})";

std::string ErrorOf(const std::string& text) {
  try {
    ObservationFromJson(nlohmann::json::parse(text), "scene.json");
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

TEST(PlanIoTest, ReadsTheDocumentedSceneFormat) {
  const Observation o = ObservationFromJson(nlohmann::json::parse(kScene), "scene.json");
  EXPECT_EQ(o.profile.name, "eth_ucy");
  ASSERT_EQ(o.robots.size(), 1u);
  EXPECT_EQ(o.robots[0].id, 4);
  EXPECT_EQ(o.robots[0].goal, Eigen::Vector2d(6, 2));
  EXPECT_DOUBLE_EQ(o.robots[0].heading, 0.0);
  EXPECT_EQ(o.robots[0].geometry, Eigen::Vector2d(0.6, 0.5));
  EXPECT_TRUE(o.robots[0].current_plan.empty());
  nlohmann::json executing = nlohmann::json::parse(kScene);
  for (int t = 1; t <= kPredSteps; ++t) {
    executing["robots"][0]["current_plan"].push_back({1.0 + 0.4 * t, 2.0});
  }
  const Observation e0 = ObservationFromJson(executing, "scene.json");
  ASSERT_EQ(e0.robots[0].current_plan.size(), static_cast<size_t>(kPredSteps));
  EXPECT_EQ(e0.robots[0].current_plan[11], Eigen::Vector2d(1.0 + 0.4 * 12, 2.0));
  ASSERT_EQ(o.entities.size(), 1u);
  const EntityObservation& e = o.entities[0];
  EXPECT_EQ(e.role, Role::kHnaa);
  EXPECT_EQ(e.geometry, Eigen::Vector2d(1.8, 0.6));  // the role's default footprint
  EXPECT_FALSE(e.valid[0]);
  EXPECT_FALSE(e.valid[1]);
  EXPECT_TRUE(e.valid[2]);
  EXPECT_EQ(e.history[0], Eigen::Vector2d(0, 0));  // holds the earliest observed position
  EXPECT_EQ(e.position(), Eigen::Vector2d(2.0, 0));
}

TEST(PlanIoTest, BadFieldsGiveOneLineErrorsNamingTheField) {
  EXPECT_EQ(ErrorOf(R"({"robots": [{"position": [0, 0]}]})"),
            "scene.json: robots[0].goal: missing required field");
  EXPECT_EQ(ErrorOf(R"({"robots": [{"position": [0, "a"], "goal": [1, 1]}]})"),
            "scene.json: robots[0].position[1]: expected a number, got a string");
  EXPECT_EQ(ErrorOf(R"({"robots": [{"position": [0, 0], "goal": [1, 1]}],
                        "entities": [{"role": "dog", "history": []}]})"),
            "scene.json: entities[0].role: unknown role 'dog' (known: PHA, HNAA, SSAA)");
  EXPECT_EQ(ErrorOf(R"({"robots": [{"position": [0, 0], "goal": [1, 1]}],
                        "entities": [{"history": [[0,0],[0,0],[0,0],[0,0],[0,0],[0,0],[0,0],null]}]})"),
            "scene.json: entities[0].history[7]: must be a position (observed now)");
  EXPECT_EQ(ErrorOf(R"({"robots": [], "profile": "sim"})"),
            "scene.json: robots: must list at least one robot");
  EXPECT_EQ(ErrorOf(R"({"robots": [{"position": [0, 0], "goal": [1, 1], "speed": 2}]})"),
            "scene.json: robots[0].speed: unknown key (allowed: current_plan, geometry, goal, "
            "heading, history, id, local_goal, position, velocity)");
  EXPECT_EQ(ErrorOf(R"({"robots": [{"position": [0, 0], "goal": [1, 1],
                                    "current_plan": [[0, 0], [1, 1]]}]})"),
            "scene.json: robots[0].current_plan: must have 12 positions, has 2");
  EXPECT_EQ(ErrorOf(R"({"robots": [{"position": [0, 0], "goal": [1, 1]}], "profile": "mars"})"),
            "scene.json: profile: unknown profile 'mars' (known: eth_ucy, sim, sdd)");
}

}  // namespace
}  // namespace sage
