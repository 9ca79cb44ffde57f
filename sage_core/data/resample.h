// Linear resampling of a trajectory series onto a coarser frame grid (SDD 3 fps
// -> 2.5 fps): interpolation only within a run of samples, never across a gap
// in the recording.
#pragma once

#include "sage_core/data/track_series.h"

namespace sage {

// Returns the series at every multiple of `target_step` frames that lies inside
// a run, i.e. between two consecutive samples at most `max_gap` frames apart
// (or on a sample). A value on a sample is copied; one between samples a and b
// is p_a + (f - f_a) / (f_b - f_a) (p_b - p_a). Lines of the result are 0 (they
// are not rows of the file).
TrackSeries ResampleSeries(const TrackSeries& series, double target_step, double max_gap);

}  // namespace sage
