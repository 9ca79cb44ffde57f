#include "sage_core/data/agent_track.h"

#include <algorithm>
#include <stdexcept>

namespace sage {

bool AgentTrack::Has(int step) const {
  const int k = step - first_step;
  return k >= 0 && k < static_cast<int>(present.size()) && present[k];
}

const Eigen::Vector2d& AgentTrack::At(int step) const {
  if (!Has(step)) throw std::out_of_range("AgentTrack::At: step not recorded");
  return positions[step - first_step];
}

int AgentTrack::RunEndingAt(int step) const {
  const int k = step - first_step;
  if (k < 0 || k >= static_cast<int>(run_length.size())) return 0;
  return run_length[k];
}

std::size_t AgentTrack::NumSamples() const {
  return static_cast<std::size_t>(std::count(present.begin(), present.end(), true));
}

AgentTrack MakeAgentTrack(int id, const std::vector<int>& steps,
                          const std::vector<Eigen::Vector2d>& positions) {
  if (steps.size() != positions.size()) {
    throw std::invalid_argument("MakeAgentTrack: steps and positions differ in length");
  }
  AgentTrack track;
  track.id = id;
  if (steps.empty()) return track;
  track.first_step = steps.front();
  const int span = steps.back() - steps.front() + 1;
  track.positions.assign(span, Eigen::Vector2d::Zero());
  track.present.assign(span, false);
  track.run_length.assign(span, 0);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    if (i > 0 && steps[i] <= steps[i - 1]) {
      throw std::invalid_argument("MakeAgentTrack: steps must increase strictly");
    }
    const int k = steps[i] - track.first_step;
    track.positions[k] = positions[i];
    track.present[k] = true;
  }
  for (int k = 0; k < span; ++k) {
    track.run_length[k] = track.present[k] ? (k > 0 ? track.run_length[k - 1] : 0) + 1 : 0;
  }
  return track;
}

int Recording::FirstStep() const {
  int first = 0;
  bool any = false;
  for (const AgentTrack& t : tracks) {
    if (t.positions.empty()) continue;
    first = any ? std::min(first, t.first_step) : t.first_step;
    any = true;
  }
  return first;
}

int Recording::LastStep() const {
  int last = 0;
  bool any = false;
  for (const AgentTrack& t : tracks) {
    if (t.positions.empty()) continue;
    last = any ? std::max(last, t.last_step()) : t.last_step();
    any = true;
  }
  return last;
}

std::size_t Recording::NumSamples() const {
  std::size_t n = 0;
  for (const AgentTrack& t : tracks) n += t.NumSamples();
  return n;
}

}  // namespace sage
