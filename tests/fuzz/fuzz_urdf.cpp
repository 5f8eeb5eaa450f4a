// libFuzzer harness for the URDF reader (parseUrdf).
// What counts as a finding: fuzz_entry_points.hpp. Seeds: corpus/urdf/.
#include <cstddef>
#include <cstdint>
#include <span>

#include "fuzz_entry_points.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  aegsbfn::fuzz::urdfInput(std::span<const std::uint8_t>(data, size));
  return 0;
}
