// Records an episode through the EpisodeHook interface: turns each control tick's plans,
// entities, trails and active violations into the recorder's overlays and captures due frames.
#pragma once

#include <memory>
#include <vector>

#include "harness/episode.h"
#include "harness/recording/episode_recorder.h"

namespace sage {

class RecordingHook : public EpisodeHook {
 public:
  // Creates the EGL context at once, so a missing EGL device fails before the episode runs.
  explicit RecordingHook(const RecorderOptions& options);

  void OnStart(const mjModel& model, const Scenario& scenario, const Layout& layout) override;
  void OnTick(const mjModel& model, const mjData& data, const EpisodeFrame& frame) override;
  void OnFinish(const EpisodeResult& result) override;

  const RecordingStats& stats() const { return stats_; }

 private:
  OverlayFrame BuildOverlay(const EpisodeFrame& frame);

  RecorderOptions options_;
  std::unique_ptr<EpisodeRecorder> recorder_;
  std::vector<Eigen::Vector2d> goals_;
  std::vector<Polyline> robot_trails_;
  std::vector<Polyline> entity_trails_;
  double next_trail_time_ = 0.0;
  RecordingStats stats_;
};

}  // namespace sage
