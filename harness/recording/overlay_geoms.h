// Turns an OverlayFrame into MuJoCo decor geoms appended to an mjvScene after mjv_updateScene,
// most important layers first so that a full scene drops only the least important ones.
#pragma once

#include <mujoco/mujoco.h>

#include "harness/recording/overlay_frame.h"

namespace sage {

struct OverlayGeomCount {
  int added = 0;
  int dropped = 0;  // geoms that did not fit in scene->maxgeom
};

// Order: highlights, robot markers, goals, executed, guided, unguided plans, social ellipses, robot
// trails, entity trails, sampled plans.
OverlayGeomCount AppendOverlayGeoms(const OverlayFrame& frame, const OverlaySwitches& switches,
                                    const OverlayStyle& style, mjvScene* scene);

}  // namespace sage
