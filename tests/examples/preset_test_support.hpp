// tests/examples/preset_test_support.hpp - the check every learning
// program's presets test shares: a run's resolved config.yaml holds every
// key its preset sets, with the preset's value.
#pragma once

#include <catch2/catch.hpp>

#include <cstddef>
#include <filesystem>
#include <string>

#include <yaml-cpp/yaml.h>

namespace aegsbfn::test {

/// Every key of `preset` is in `resolvedConfig` (a run's config.yaml) with
/// its value: numbers as numbers (Approx), lists element by element, other
/// scalars as text.
inline void checkPresetResolved(const std::filesystem::path& preset,
                                const std::filesystem::path& resolvedConfig) {
  const YAML::Node set = YAML::LoadFile(preset.string());
  const YAML::Node resolved = YAML::LoadFile(resolvedConfig.string());
  for (const auto& section : set)
    for (const auto& key : section.second) {
      const std::string s = section.first.as<std::string>(), k = key.first.as<std::string>();
      INFO(s << "." << k);
      REQUIRE(resolved[s][k]);
      if (key.second.IsSequence()) {
        REQUIRE(resolved[s][k].size() == key.second.size());
        for (std::size_t i = 0; i < key.second.size(); ++i)
          CHECK(resolved[s][k][i].as<double>() == Approx(key.second[i].as<double>()));
      } else {
        double v = 0.0;
        if (YAML::convert<double>::decode(key.second, v))
          CHECK(resolved[s][k].as<double>() == Approx(v));
        else
          CHECK(resolved[s][k].as<std::string>() == key.second.as<std::string>());
      }
    }
}

}  // namespace aegsbfn::test
