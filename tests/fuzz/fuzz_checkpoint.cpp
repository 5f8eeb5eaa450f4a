// libFuzzer harness for the checkpoint loader (io::decodeCheckpoint and the typed network/agent
// decoders). What counts as a finding: fuzz_entry_points.hpp. Seeds: corpus/checkpoint/.
#include <cstddef>
#include <cstdint>
#include <span>

#include "fuzz_entry_points.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  aegsbfn::fuzz::checkpointInput(std::span<const std::uint8_t>(data, size));
  return 0;
}
