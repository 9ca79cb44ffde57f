// What a dataset is made of: the source (eth_ucy/<scene>/<split> or
// sdd/<protocol>/<split>) and the windowing choices (pseudo-roles, neighbours,
// stride, N_r). Also the key text of its cache.
#pragma once

#include <string>
#include <string_view>

#include "sage_core/data/pseudo_roles.h"
#include "sage_core/data/scene_windows.h"
#include "sage_core/data/sdd_reader.h"

namespace sage {

enum class DatasetFamily { kEthUcy, kSdd };

struct DatasetSpec {
  DatasetFamily family = DatasetFamily::kEthUcy;
  std::string scene;                         // ETH/UCY scene folder: eth, hotel, univ, zara1, zara2
  SddProtocol protocol = SddProtocol::kRaw;  // SDD only
  std::string split = "train";               // train, val, test
  PseudoRoleStrategy roles = PseudoRoleStrategy::kSpeedThreshold;  // ETH/UCY only (SDD: labels)
  int num_robots = 1;         // N_r (multi-robot proxy windows when > 1)
  int max_entities = -1;      // -1: the dataset's default, 8 ETH/UCY and 12 SDD (SPEC section 2)
  double entity_range = 0.0;  // > 0: entities only within this distance of a robot
  int stride = 1;             // t0 stride in steps
};

// "eth_ucy/<scene>/<split>" or "sdd/<raw|multiclass>/<split>"; the other fields
// keep their defaults. Throws DataError with a one-line reason.
DatasetSpec ParseDatasetSource(std::string_view source);
std::string SourceName(const DatasetSpec& spec);  // the inverse of ParseDatasetSource

// Throws DataError for an invalid field (split, N_r < 1, stride < 1,
// max_entities < -1, ...).
void ValidateSpec(const DatasetSpec& spec);

// Every field that changes the windows, as one canonical line (part of the
// cache key).
std::string CanonicalSpec(const DatasetSpec& spec);

// Profile, neighbour count and the rest of the window options the spec implies.
WindowOptions WindowOptionsFor(const DatasetSpec& spec);

}  // namespace sage
