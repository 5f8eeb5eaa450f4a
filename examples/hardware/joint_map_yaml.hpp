// examples/hardware/joint_map_yaml.hpp - the joint map of a Dynamixel chain
// from YAML, for aegsbfn-run and aegsbfn-servo-sim --plant standup (both
// sides of the bus read the same file; docs/hardware.md):
//
//   joints:
//     - {name: hip_pitch, id: 1, direction: 1, offset: 0.0}
//
// in the order of `names`; direction +-1 (default 1), offset rad (default 0).
// Without a file the map is IDs 1..N, direction 1, offset 0.
//
// Thread safety: a pure function.
#pragma once

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "aegsbfn/hardware/dynamixel_bus.hpp"
#include "common/learning_program.hpp"

namespace aegsbfn::examples {

/// Reads the joint map YAML: joints: [{name, id, direction, offset}, ...].
inline std::vector<JointMapEntry> readJointMap(const std::string& path,
                                               const std::vector<std::string>& names) {
  std::vector<JointMapEntry> map;
  if (path.empty()) {
    for (std::size_t k = 0; k < names.size(); ++k) map.push_back({names[k], int(k) + 1, 1, 0.0});
    return map;
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw UsageError("--joint-map " + path + ": " + e.what());
  }
  if (!root["joints"] || !root["joints"].IsSequence())
    throw UsageError("--joint-map " + path +
                     ": expected a list 'joints' of {name, id, "
                     "direction, offset}");
  for (const YAML::Node& j : root["joints"]) {
    JointMapEntry e;
    try {
      e.name = j["name"].as<std::string>();
      e.id = j["id"].as<int>();
      e.direction = j["direction"] ? j["direction"].as<int>() : 1;
      e.offset = j["offset"] ? j["offset"].as<double>() : 0.0;
    } catch (const YAML::Exception& err) {
      throw UsageError("--joint-map " + path +
                       ": each joint needs a name and an id: " + err.what());
    }
    map.push_back(e);
  }
  if (map.size() != names.size())
    throw UsageError("--joint-map " + path + ": expected " + std::to_string(names.size()) +
                     " joints, got " + std::to_string(map.size()));
  for (std::size_t k = 0; k < names.size(); ++k)
    if (map[k].name != names[k])
      throw UsageError("--joint-map " + path + ": joint " + std::to_string(k) + " must be '" +
                       names[k] + "' (the agent's state order), got '" + map[k].name + "'");
  return map;
}

}  // namespace aegsbfn::examples
