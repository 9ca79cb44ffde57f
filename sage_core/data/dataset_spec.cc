#include "sage_core/data/dataset_spec.h"

#include <cctype>
#include <cmath>
#include <sstream>
#include <vector>

#include "sage_core/data/data_error.h"

namespace sage {
namespace {

std::vector<std::string> SplitPath(std::string_view text) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t slash = text.find('/', start);
    parts.emplace_back(text.substr(start, slash == std::string_view::npos ? slash : slash - start));
    if (slash == std::string_view::npos) break;
    start = slash + 1;
  }
  return parts;
}

bool IsSplit(const std::string& split) {
  return split == "train" || split == "val" || split == "test";
}

bool IsPlainName(const std::string& name) {
  if (name.empty()) return false;
  for (char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  }
  return true;
}

}  // namespace

DatasetSpec ParseDatasetSource(std::string_view source) {
  const std::vector<std::string> parts = SplitPath(source);
  const std::string quoted = "'" + std::string(source) + "'";
  if (parts.size() != 3) {
    throw DataError("dataset source " + quoted +
                    " is not eth_ucy/<scene>/<split> or sdd/<raw|multiclass>/<split>");
  }
  DatasetSpec spec;
  if (parts[0] == "eth_ucy") {
    spec.family = DatasetFamily::kEthUcy;
    if (!IsPlainName(parts[1])) throw DataError("dataset source " + quoted + ": bad scene name");
    spec.scene = parts[1];
  } else if (parts[0] == "sdd") {
    spec.family = DatasetFamily::kSdd;
    const auto protocol = ParseSddProtocol(parts[1]);
    if (!protocol) {
      throw DataError("dataset source " + quoted + ": SDD protocol must be raw or multiclass");
    }
    spec.protocol = *protocol;
  } else {
    throw DataError("dataset source " + quoted + ": family must be eth_ucy or sdd");
  }
  spec.split = parts[2];
  if (!IsSplit(spec.split)) {
    throw DataError("dataset source " + quoted + ": split must be train, val or test");
  }
  return spec;
}

std::string SourceName(const DatasetSpec& spec) {
  if (spec.family == DatasetFamily::kEthUcy) return "eth_ucy/" + spec.scene + "/" + spec.split;
  return "sdd/" + std::string(SddProtocolName(spec.protocol)) + "/" + spec.split;
}

void ValidateSpec(const DatasetSpec& spec) {
  const std::string name = SourceName(spec);
  if (!IsSplit(spec.split)) throw DataError(name + ": split must be train, val or test");
  if (spec.family == DatasetFamily::kEthUcy && !IsPlainName(spec.scene)) {
    throw DataError(name + ": bad ETH/UCY scene name");
  }
  if (spec.num_robots < 1) throw DataError(name + ": num_robots must be at least 1");
  if (spec.max_entities < -1) throw DataError(name + ": max_entities must be -1 (default) or >= 0");
  if (!std::isfinite(spec.entity_range) || spec.entity_range < 0.0) {
    throw DataError(name + ": entity_range must be finite and >= 0 (0 = no limit)");
  }
  if (spec.stride < 1) throw DataError(name + ": stride must be at least 1");
}

std::string CanonicalSpec(const DatasetSpec& spec) {
  std::ostringstream out;
  out.precision(17);
  out << "source=" << SourceName(spec) << " roles="
      << (spec.family == DatasetFamily::kSdd ? std::string("labels")
                                             : std::string(PseudoRoleStrategyName(spec.roles)))
      << " num_robots=" << spec.num_robots
      << " max_entities=" << WindowOptionsFor(spec).max_entities
      << " entity_range=" << spec.entity_range << " stride=" << spec.stride;
  return out.str();
}

WindowOptions WindowOptionsFor(const DatasetSpec& spec) {
  WindowOptions options;
  const bool sdd = spec.family == DatasetFamily::kSdd;
  options.profile = *ProfileByName(sdd ? "sdd" : "eth_ucy");
  options.num_robots = spec.num_robots;
  options.max_entities = spec.max_entities >= 0 ? spec.max_entities : (sdd ? 12 : 8);
  options.entity_range = spec.entity_range;
  options.stride = spec.stride;
  return options;
}

}  // namespace sage
