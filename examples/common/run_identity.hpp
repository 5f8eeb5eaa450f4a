// examples/common/run_identity.hpp - what makes a learning run the run it
// is, so that --resume continues only the same run: the program, the task,
// the library version, every resolved parameter (the config.yaml keys, in
// registration order, each as its YAML flow text with 17 digits) and the
// content of every model file the task reads (size and FNV-1a 64-bit hash).
//
// Where it is kept (docs/checkpoints.md, "Run identity"):
//   * the run folder: run-identity.txt, "key = value" lines, written with
//     config.yaml when the run starts;
//   * every checkpoint a learning program writes: the same entries as
//     "identity.<key> = value" lines of the checkpoint's info block, plus the
//     run's summary counters at that trial as "counter.<name> = value".
// The info block is outside the checkpoint's core and has its own CRC, so the
// model's core bytes (and the golden files) are unchanged and the identity is
// still protected against damage.
//
// Thread safety: pure functions and plain data.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "aegsbfn/core/version.hpp"
#include "aegsbfn/io/checkpoint_file.hpp"
#include "common/parameter_table.hpp"

namespace aegsbfn::examples {

/// The run folder's copy of the identity.
inline constexpr const char* kRunIdentityFile = "run-identity.txt";

/// The key of run.trials, which identityDifferences() leaves out: a resume
/// compares it by its own rule (at least the checkpoint's trial; the folder's
/// value unless --extend-trials).
inline constexpr const char* kTrialsKey = "run.trials";

/// "size N bytes, fnv1a64 <16 hex digits>" of a file's content.
[[nodiscard]] inline std::string fileContentHash(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read the model file " + file.string());
  std::uint64_t h = 0xcbf29ce484222325ULL;
  std::uint64_t size = 0;
  char buffer[65536];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    for (std::streamsize k = 0; k < in.gcount(); ++k) {
      h ^= static_cast<unsigned char>(buffer[k]);
      h *= 0x100000001b3ULL;
    }
    size += std::uint64_t(in.gcount());
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return "size " + std::to_string(size) + " bytes, fnv1a64 " + hex;
}

/// An ordered list of (key, value); values hold no newline.
struct RunIdentity {
  std::vector<std::pair<std::string, std::string>> entries;

  [[nodiscard]] std::optional<std::string> value(const std::string& key) const {
    for (const auto& [k, v] : entries)
      if (k == key) return v;
    return std::nullopt;
  }
  void set(const std::string& key, std::string v) {
    for (auto& [k, old] : entries)
      if (k == key) {
        old = std::move(v);
        return;
      }
    entries.emplace_back(key, std::move(v));
  }
  /// "key = value" lines (run-identity.txt).
  [[nodiscard]] std::string text() const {
    std::string out;
    for (const auto& [k, v] : entries) out += k + " = " + v + "\n";
    return out;
  }
};

/// One line of text without newlines (a newline becomes "\n").
[[nodiscard]] inline std::string oneLine(const std::string& s) {
  std::string out;
  for (const char c : s) out += c == '\n' ? std::string("\\n") : std::string(1, c);
  return out;
}

/// The identity of a run of `program` on `task` with the table's current values.
[[nodiscard]] inline RunIdentity makeRunIdentity(const std::string& program,
                                                 const std::string& task,
                                                 const ParameterTable& table,
                                                 const std::vector<std::string>& modelFiles) {
  RunIdentity id;
  id.entries.emplace_back("program", program);
  id.entries.emplace_back("task", oneLine(task));
  id.entries.emplace_back("library_version", AEGSBFN_VERSION_STRING);
  for (const auto& e : table.entries())
    id.entries.emplace_back(e.name, oneLine(table.valueText(e)));
  for (std::size_t k = 0; k < modelFiles.size(); ++k)
    id.entries.emplace_back("model_file[" + std::to_string(k) + "]",
                            oneLine(modelFiles[k]) + ", " + fileContentHash(modelFiles[k]));
  return id;
}

/// Parses run-identity.txt. Throws std::runtime_error naming FILE:LINE.
[[nodiscard]] inline RunIdentity readRunIdentity(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  RunIdentity id;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const auto eq = line.find(" = ");
    if (eq == std::string::npos || eq == 0)
      throw std::runtime_error(file.string() + ":" + std::to_string(n) +
                               ": expected 'key = value', got '" + line + "'");
    id.entries.emplace_back(line.substr(0, eq), line.substr(eq + 3));
  }
  if (!in.eof()) throw std::runtime_error("cannot read " + file.string());
  return id;
}

/// One line per key whose value differs between a and b (run.trials aside),
/// "  key: <aName> has A, <bName> has B" ("nothing" when a key is missing).
[[nodiscard]] inline std::vector<std::string> identityDifferences(const RunIdentity& a,
                                                                  const std::string& aName,
                                                                  const RunIdentity& b,
                                                                  const std::string& bName) {
  std::vector<std::string> out;
  auto describe = [](const std::optional<std::string>& v) {
    return v ? *v : std::string("nothing");
  };
  std::vector<std::string> keys;
  for (const auto& [k, v] : a.entries) keys.push_back(k);
  for (const auto& [k, v] : b.entries)
    if (!a.value(k)) keys.push_back(k);
  for (const std::string& k : keys) {
    if (k == kTrialsKey) continue;
    const auto va = a.value(k), vb = b.value(k);
    if (va != vb)
      out.push_back("  " + k + ": " + aName + " has " + describe(va) + ", " + bName + " has " +
                    describe(vb));
  }
  return out;
}

/// The info-block prefixes of a checkpoint's identity and counters.
inline constexpr const char* kIdentityPrefix = "identity.";
inline constexpr const char* kCounterPrefix = "counter.";

/// The checkpoint bytes with the identity and the run counters added to the
/// info block (the core bytes are not touched).
[[nodiscard]] inline std::vector<std::uint8_t> withRunIdentity(
    std::span<const std::uint8_t> bytes, const RunIdentity& id,
    const std::vector<std::pair<std::string, std::uint64_t>>& counters) {
  io::Checkpoint c = io::decodeCheckpoint(bytes, "checkpoint");
  for (const auto& [k, v] : id.entries) c.info.emplace_back(kIdentityPrefix + k, v);
  for (const auto& [k, v] : counters) c.info.emplace_back(kCounterPrefix + k, std::to_string(v));
  return io::encodeCheckpoint(c);
}

/// The identity and the counters a checkpoint holds (empty identity: none).
struct CheckpointRunInfo {
  RunIdentity identity;
  std::map<std::string, std::uint64_t> counters;
};

/// Reads the run identity and counters of a checkpoint file (already validated).
[[nodiscard]] inline CheckpointRunInfo readCheckpointRunInfo(std::span<const std::uint8_t> bytes,
                                                             const std::string& source) {
  const io::Checkpoint c = io::decodeCheckpoint(bytes, source);
  CheckpointRunInfo out;
  const std::string ip = kIdentityPrefix, cp = kCounterPrefix;
  for (const auto& [k, v] : c.info) {
    if (k.rfind(ip, 0) == 0) out.identity.entries.emplace_back(k.substr(ip.size()), v);
    if (k.rfind(cp, 0) == 0) {
      std::string why;
      const auto n = parseWholeNumber<std::uint64_t>(v, 0, UINT64_MAX, why);
      if (!n) throw std::runtime_error(source + ": info " + k + ": " + why);
      out.counters[k.substr(cp.size())] = *n;
    }
  }
  return out;
}

}  // namespace aegsbfn::examples
