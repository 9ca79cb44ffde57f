// The files of an episode's output folder: log.jsonl (one record per control tick), plans.jsonl
// (one per plan), events.jsonl (one per violation), robots.csv (one row per robot and tick, for
// spreadsheets and pandas), all flushed per record, and summary.json.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "controllers/collision_monitor.h"
#include "harness/episode.h"
#include "harness/jsonl_writer.h"
#include "harness/mujoco_messages.h"

namespace sage {

// The collision monitor's settings as the log header records them (the suite's cells, too).
nlohmann::json CollisionMonitorJson(const CollisionMonitorConfig& monitor);

class EpisodeLog {
 public:
  EpisodeLog(const std::string& out_dir, bool log_entities);

  // The first log.jsonl record: column names, rates, seed, planner (no wall-clock values, so that
  // the same seed gives the same log byte for byte).
  // routes[j]: robot j's route, written as "routes": [[[x, y], ...], ...].
  void WriteHeader(const Scenario& scenario, const EpisodeConfig& config, uint64_t seed,
                   const std::string& planner, const std::vector<Route>& routes);
  void WriteTick(const TickSnapshot& tick);
  void WritePlan(double t, const PlanSet& plan, const std::string& planner);
  void WriteEvent(const ViolationEvent& event);
  // kind "physics_warning": MuJoCo's warning counter rose (robot -1, start = end = t).
  void WritePhysicsWarning(double t, const PhysicsWarning& warning);
  // summary.json, atomically: per-robot and per-episode metrics, scenario, config, seed, revision.
  void WriteSummary(const Scenario& scenario, const EpisodeConfig& config, uint64_t seed,
                    const std::string& planner, const EpisodeResult& result);

 private:
  std::string out_dir_;
  bool log_entities_;
  JsonlWriter log_;
  JsonlWriter plans_;
  JsonlWriter events_;
  JsonlWriter robots_csv_;
  std::string line_;  // reused buffers
  std::string csv_line_;
};

}  // namespace sage
