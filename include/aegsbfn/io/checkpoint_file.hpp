// aegsbfn/io/checkpoint_file.hpp - the container of every checkpoint: a
// self-describing header, tagged payload sections and a human-readable
// info block, with CRC-32 integrity checks (format 1.0, docs/checkpoints.md).
//
// Byte layout (all integers little-endian):
//   0   8  magic 89 41 45 47 43 0D 0A 1A  ("\x89AEGC\r\n\x1a")
//   8   2  format major          10  2  format minor
//   12  4  endianness marker 0x01020304 (bytes 04 03 02 01)
//   16  4  header length H       20  8  payload length P
//   28  4  number of payload sections
//   32  H  header fields (CheckpointHeader, in declaration order)
//   32+H P payload: sections, each a 4-byte tag, a u64 length L, L bytes
//   +0  4  CRC-32 of bytes [0, 32+H+P)
//   then the info block: u32 length T, T bytes of "key = value\n" text,
//   and a CRC-32 of that length field and text.
// The file ends there; its size must be exactly 32+H+P+4+4+T+4.
//
// Everything up to and including the first CRC is the *core*: it is a pure
// function of the model and the training counters, so two runs that reach
// the same state write the same core bytes. The info block holds what may
// differ between runs of the same computation (wall time, creation time,
// compiler, OS) and is excluded from that comparison (checkpointCore()).
//
// decodeCheckpoint() checks, before it parses any header or payload field:
// the magic, the version, the lengths against the file size and both CRCs.
// Version policy: the same major loads (a newer minor may append header
// fields and add sections, which an older reader skips); a newer major is
// rejected with "file format X.Y, this build reads <= M.*".
//
// Thread safety: pure functions over values.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <sys/utsname.h>

#include <Eigen/Core>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/random.hpp"
#include "aegsbfn/core/version.hpp"
#include "aegsbfn/io/byte_reader.hpp"
#include "aegsbfn/io/byte_writer.hpp"
#include "aegsbfn/io/checkpoint_error.hpp"
#include "aegsbfn/io/crc32.hpp"

namespace aegsbfn::io {

struct FormatVersion {
  std::uint16_t major = 0;
  std::uint16_t minor = 0;
  friend bool operator==(const FormatVersion&, const FormatVersion&) = default;
};

/// The format this build writes; it reads every 1.x.
inline constexpr FormatVersion checkpointFormat{1, 0};

inline constexpr std::array<std::uint8_t, 8> checkpointMagic{0x89, 'A',  'E',  'G',
                                                             'C',  0x0D, 0x0A, 0x1A};
inline constexpr std::uint32_t endiannessMarker = 0x01020304U;
inline constexpr std::size_t preambleSize = 32;

/// Limits enforced on load (a corrupt length must never cause a huge allocation).
struct CheckpointLimits {
  static constexpr std::uint32_t maxHeaderBytes = 1U << 20;
  static constexpr std::uint32_t maxInfoBytes = 1U << 20;
  static constexpr std::uint32_t maxNameBytes = 128;
  static constexpr std::uint32_t maxDimension = 1U << 16;
  static constexpr std::uint32_t maxNetworks = 16;
  static constexpr std::uint32_t maxUnits = 1U << 24;
  static constexpr std::uint32_t maxHyperParameters = 1024;
  static constexpr std::uint32_t maxStreams = 64;
  static constexpr std::uint32_t maxSections = 256;
};

/// Scalar type code stored in the header.
enum class ScalarCode : std::uint8_t { Float32 = 1, Float64 = 2 };

template <class Scalar>
inline constexpr ScalarCode scalarCodeOf =
    std::is_same_v<Scalar, float> ? ScalarCode::Float32 : ScalarCode::Float64;

[[nodiscard]] inline const char* scalarName(ScalarCode c) noexcept {
  return c == ScalarCode::Float32 ? "float" : c == ScalarCode::Float64 ? "double" : "unknown";
}

struct NamedValue {
  std::string name;
  double value = 0.0;
  friend bool operator==(const NamedValue&, const NamedValue&) = default;
};

struct NamedStream {
  std::string name;
  RandomStream::State state;
  friend bool operator==(const NamedStream&, const NamedStream&) = default;
};

/// The self-describing header, written field by field in this order.
struct CheckpointHeader {
  Version library = version;                ///< library that wrote the file
  ScalarCode scalar = ScalarCode::Float64;  ///< network scalar type
  std::uint8_t scalarSize = 8;              ///< sizeof(Scalar)
  std::string algorithm;                    ///< e.g. "gsbfn-network", "actor-critic/ae-gsbfn"
  std::uint32_t stateDim = 0;
  std::uint32_t actionDim = 0;  ///< output dimension for a network checkpoint
  std::vector<std::uint32_t> unitsPerNetwork;
  std::vector<NamedValue> hyperParameters;
  std::uint64_t trials = 0;  ///< training counters
  std::uint64_t steps = 0;
  std::vector<NamedStream> randomStreams;  ///< RNG engine states
};

/// One tagged payload section.
struct CheckpointSection {
  std::array<char, 4> tag{};
  std::vector<std::uint8_t> bytes;
  std::int64_t fileOffset = 0;  ///< offset of bytes[0] in the file (set on decode)

  [[nodiscard]] std::string_view tagName() const noexcept { return {tag.data(), tag.size()}; }
  /// A reader over the section whose errors carry file offsets.
  [[nodiscard]] ByteReader reader(const std::string& source) const {
    return ByteReader(bytes, source, fileOffset);
  }
};

[[nodiscard]] inline std::array<char, 4> sectionTag(std::string_view s) {
  if (s.size() != 4) throwInvalidArgument("sectionTag", "expected 4 characters, got '", s, "'");
  return {s[0], s[1], s[2], s[3]};
}

/// A whole checkpoint in memory.
struct Checkpoint {
  FormatVersion format = checkpointFormat;  ///< of the file read (writing uses checkpointFormat)
  CheckpointHeader header;
  std::vector<CheckpointSection> sections;
  /// Human-readable "key = value" entries (info block; not part of the core).
  std::vector<std::pair<std::string, std::string>> info;
  std::string source;  ///< file name, for messages

  /// The section with this tag; a CheckpointError naming it if missing.
  [[nodiscard]] const CheckpointSection& section(std::string_view tag) const {
    for (const auto& s : sections)
      if (s.tagName() == tag) return s;
    throw CheckpointError(source, concat("section ", tag), CheckpointError::noOffset,
                          "required section is missing");
  }
  [[nodiscard]] bool hasSection(std::string_view tag) const noexcept {
    for (const auto& s : sections)
      if (s.tagName() == tag) return true;
    return false;
  }
  /// Value of an info key, or "" if absent.
  [[nodiscard]] std::string infoValue(std::string_view key) const {
    for (const auto& [k, v] : info)
      if (k == key) return v;
    return {};
  }
};

/// Build and host facts for the info block: library version, compiler,
/// language standard, optimisation flags as far as the preprocessor tells,
/// Eigen version, operating system, creation time.
[[nodiscard]] inline std::vector<std::pair<std::string, std::string>> systemInfo() {
  std::vector<std::pair<std::string, std::string>> info;
  info.emplace_back("library_version", AEGSBFN_VERSION_STRING);
#if defined(__clang__)
  {
    std::string v = concat("clang ", __clang_version__);
    while (!v.empty() && v.back() == ' ') v.pop_back();
    info.emplace_back("compiler", v);
  }
#elif defined(__GNUC__)
  info.emplace_back("compiler", concat("g++ ", __VERSION__));
#else
  info.emplace_back("compiler", "unknown");
#endif
  info.emplace_back("cxx_standard", concat(__cplusplus));
  std::string flags;
#if defined(__OPTIMIZE__)
  flags += "optimized";
#else
  flags += "unoptimized";
#endif
#if defined(NDEBUG)
  flags += " NDEBUG";
#endif
#if defined(__FMA__)
  flags += " FMA";
#endif
#if defined(__AVX2__)
  flags += " AVX2";
#elif defined(__AVX__)
  flags += " AVX";
#endif
  info.emplace_back("build_flags", flags);
  info.emplace_back("eigen_version", concat(EIGEN_WORLD_VERSION, ".", EIGEN_MAJOR_VERSION, ".",
                                            EIGEN_MINOR_VERSION));
  utsname u{};
  if (uname(&u) == 0) info.emplace_back("os", concat(u.sysname, " ", u.release, " ", u.machine));
  info.emplace_back("created_unix_time", concat(static_cast<long long>(std::time(nullptr))));
  return info;
}

namespace detail {

inline void writeHeader(ByteWriter& w, const CheckpointHeader& h) {
  w.u16(std::uint16_t(h.library.major));
  w.u16(std::uint16_t(h.library.minor));
  w.u16(std::uint16_t(h.library.patch));
  w.u8(std::uint8_t(h.scalar));
  w.u8(h.scalarSize);
  w.string(h.algorithm);
  w.u32(h.stateDim);
  w.u32(h.actionDim);
  w.u32(std::uint32_t(h.unitsPerNetwork.size()));
  for (const auto n : h.unitsPerNetwork) w.u32(n);
  w.u32(std::uint32_t(h.hyperParameters.size()));
  for (const auto& p : h.hyperParameters) {
    w.string(p.name);
    w.f64(p.value);
  }
  w.u64(h.trials);
  w.u64(h.steps);
  w.u32(std::uint32_t(h.randomStreams.size()));
  for (const auto& s : h.randomStreams) {
    w.string(s.name);
    for (const auto word : s.state.words) w.u64(word);
  }
}

inline void checkName(ByteReader& r, const std::string& name, std::string_view field,
                      std::int64_t at) {
  if (name.empty()) r.fail(field, at, "expected a non-empty name");
  for (const char c : name)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7E)
      r.fail(field, at, "expected printable ASCII");
}

inline CheckpointHeader readHeader(ByteReader& r, bool exactLength) {
  using L = CheckpointLimits;
  CheckpointHeader h;
  h.library.major = r.u16("header.library_version.major");
  h.library.minor = r.u16("header.library_version.minor");
  h.library.patch = r.u16("header.library_version.patch");
  std::int64_t at = r.offset();
  const std::uint8_t code = r.u8("header.scalar_type");
  if (code != std::uint8_t(ScalarCode::Float32) && code != std::uint8_t(ScalarCode::Float64))
    r.fail("header.scalar_type", at, concat("expected 1 (float) or 2 (double), got ", int(code)));
  h.scalar = ScalarCode(code);
  at = r.offset();
  h.scalarSize = r.u8("header.scalar_size");
  const int expectedSize = h.scalar == ScalarCode::Float32 ? 4 : 8;
  if (h.scalarSize != expectedSize)
    r.fail("header.scalar_size", at,
           concat("expected ", expectedSize, " for ", scalarName(h.scalar), ", got ",
                  int(h.scalarSize)));
  at = r.offset();
  h.algorithm = r.string("header.algorithm", L::maxNameBytes);
  checkName(r, h.algorithm, "header.algorithm", at);
  at = r.offset();
  h.stateDim = r.u32("header.state_dim");
  if (h.stateDim == 0 || h.stateDim > L::maxDimension)
    r.fail("header.state_dim", at, concat("expected 1..", L::maxDimension, ", got ", h.stateDim));
  at = r.offset();
  h.actionDim = r.u32("header.action_dim");
  if (h.actionDim == 0 || h.actionDim > L::maxDimension)
    r.fail("header.action_dim", at, concat("expected 1..", L::maxDimension, ", got ", h.actionDim));
  at = r.offset();
  const std::uint32_t networks = r.u32("header.network_count");
  if (networks > L::maxNetworks)
    r.fail("header.network_count", at, concat("expected <= ", L::maxNetworks, ", got ", networks));
  for (std::uint32_t k = 0; k < networks; ++k) {
    at = r.offset();
    const std::uint32_t n = r.u32("header.units");
    if (n > L::maxUnits)
      r.fail(concat("header.units[", k, "]"), at, concat("expected <= ", L::maxUnits, ", got ", n));
    h.unitsPerNetwork.push_back(n);
  }
  at = r.offset();
  const std::uint32_t params = r.u32("header.hyper_parameter_count");
  if (params > L::maxHyperParameters)
    r.fail("header.hyper_parameter_count", at,
           concat("expected <= ", L::maxHyperParameters, ", got ", params));
  r.require("header.hyper_parameters", std::size_t(params) * 12);
  for (std::uint32_t k = 0; k < params; ++k) {
    NamedValue p;
    at = r.offset();
    p.name = r.string("header.hyper_parameter.name", L::maxNameBytes);
    checkName(r, p.name, "header.hyper_parameter.name", at);
    at = r.offset();
    p.value = r.f64("header.hyper_parameter.value");
    if (!std::isfinite(p.value))
      r.fail(concat("header.hyper_parameter '", p.name, "'"), at,
             concat("expected a finite value, got ", p.value));
    h.hyperParameters.push_back(std::move(p));
  }
  h.trials = r.u64("header.trials");
  h.steps = r.u64("header.steps");
  at = r.offset();
  const std::uint32_t streams = r.u32("header.random_stream_count");
  if (streams > L::maxStreams)
    r.fail("header.random_stream_count", at,
           concat("expected <= ", L::maxStreams, ", got ", streams));
  r.require("header.random_streams", std::size_t(streams) * 36);
  for (std::uint32_t k = 0; k < streams; ++k) {
    NamedStream s;
    at = r.offset();
    s.name = r.string("header.random_stream.name", L::maxNameBytes);
    checkName(r, s.name, "header.random_stream.name", at);
    at = r.offset();
    for (auto& word : s.state.words) word = r.u64("header.random_stream.state");
    if ((s.state.words[0] | s.state.words[1] | s.state.words[2] | s.state.words[3]) == 0)
      r.fail(concat("header.random_stream '", s.name, "'"), at,
             "the all-zero xoshiro state is invalid");
    h.randomStreams.push_back(std::move(s));
  }
  // A newer minor version may append header fields; this build skips them.
  if (exactLength) r.expectEnd("header");
  return h;
}

inline std::vector<std::pair<std::string, std::string>> parseInfo(std::string_view text,
                                                                  const std::string& source,
                                                                  std::int64_t base) {
  std::vector<std::pair<std::string, std::string>> info;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos)
      throw CheckpointError(source, "info", base + std::int64_t(pos), "line without a newline");
    const std::string_view line = text.substr(pos, end - pos);
    const std::size_t eq = line.find(" = ");
    if (eq == std::string_view::npos || eq == 0)
      throw CheckpointError(source, "info", base + std::int64_t(pos),
                            "expected a 'key = value' line");
    info.emplace_back(std::string(line.substr(0, eq)), std::string(line.substr(eq + 3)));
    pos = end + 1;
  }
  return info;
}

}  // namespace detail

/// Serializes a checkpoint in the current format. Info values must not
/// contain a newline (std::invalid_argument otherwise).
[[nodiscard]] inline std::vector<std::uint8_t> encodeCheckpoint(const Checkpoint& c) {
  ByteWriter header;
  detail::writeHeader(header, c.header);
  ByteWriter w;
  w.raw(checkpointMagic);
  w.u16(checkpointFormat.major);
  w.u16(checkpointFormat.minor);
  w.u32(endiannessMarker);
  w.u32(std::uint32_t(header.size()));
  const std::size_t payloadLengthAt = w.size();
  w.u64(0);
  w.u32(std::uint32_t(c.sections.size()));
  w.raw(header.bytes());
  const std::size_t payloadStart = w.size();
  for (const auto& s : c.sections) {
    w.raw(std::span(reinterpret_cast<const std::uint8_t*>(s.tag.data()), 4));
    w.u64(s.bytes.size());
    w.raw(s.bytes);
  }
  w.patchU64(payloadLengthAt, w.size() - payloadStart);
  w.u32(crc32(w.bytes()));

  std::string text;
  for (const auto& [k, v] : c.info) {
    if (k.empty() || k.find_first_of("\n=") != std::string::npos ||
        v.find('\n') != std::string::npos)
      throwInvalidArgument("encodeCheckpoint", "info entry '", k, "' has a newline or '='");
    text += k + " = " + v + "\n";
  }
  const std::size_t infoStart = w.size();
  w.u32(std::uint32_t(text.size()));
  w.raw(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
  w.u32(crc32(std::span(w.bytes()).subspan(infoStart)));
  return w.take();
}

/// The number of core bytes (everything up to and including the first CRC);
/// the bytes must already have passed decodeCheckpoint().
[[nodiscard]] inline std::size_t checkpointCoreSize(std::span<const std::uint8_t> bytes) {
  ByteReader r(bytes, "checkpoint");
  r.raw("preamble", 16);
  const std::uint32_t h = r.u32("header_length");
  const std::uint64_t p = r.u64("payload_length");
  return preambleSize + h + std::size_t(p) + 4;
}

/// The deterministic part of a checkpoint file (see the comment at the top).
[[nodiscard]] inline std::vector<std::uint8_t> checkpointCore(std::span<const std::uint8_t> bytes) {
  const std::size_t n = checkpointCoreSize(bytes);
  if (n > bytes.size())
    throw CheckpointError("checkpoint", "core", 0, "shorter than its stated core length");
  return {bytes.begin(), bytes.begin() + std::ptrdiff_t(n)};
}

/// Checks and parses a checkpoint: magic, version, lengths, both CRCs, then
/// the header fields and the section table. Throws CheckpointError naming
/// the field and byte offset of the first problem.
/// @param source the file name, used in messages.
[[nodiscard]] inline Checkpoint decodeCheckpoint(std::span<const std::uint8_t> bytes,
                                                 std::string source) {
  using L = CheckpointLimits;
  ByteReader r(bytes, source);
  if (bytes.size() < preambleSize)
    r.fail("preamble", 0,
           concat("file is ", bytes.size(), " bytes, shorter than the ", preambleSize,
                  "-byte preamble (truncated, or not a checkpoint)"));
  const auto magic = r.raw("magic", 8);
  if (!std::equal(magic.begin(), magic.end(), checkpointMagic.begin()))
    r.fail("magic", 0, "not an aegsbfn checkpoint (expected bytes 89 41 45 47 43 0D 0A 1A)");
  FormatVersion format;
  format.major = r.u16("format_version.major");
  format.minor = r.u16("format_version.minor");
  if (format.major > checkpointFormat.major || format.major == 0)
    r.fail("format_version", 8,
           concat("file format ", format.major, ".", format.minor,
                  ", this build reads <= ", checkpointFormat.major, ".*"));
  const std::uint32_t marker = r.u32("endianness_marker");
  if (marker != endiannessMarker)
    r.fail("endianness_marker", 12,
           concat("expected 0x01020304 (little-endian), got 0x", std::hex, marker));
  const std::uint32_t headerLength = r.u32("header_length");
  if (headerLength > L::maxHeaderBytes)
    r.fail("header_length", 16, concat("expected <= ", L::maxHeaderBytes, ", got ", headerLength));
  const std::uint64_t payloadLength = r.u64("payload_length");
  const std::uint64_t available = bytes.size() - preambleSize - headerLength;  // may wrap: checked
  if (bytes.size() < preambleSize + headerLength + 12 || payloadLength > available - 12)
    r.fail("payload_length", 20,
           concat("header length ", headerLength, " and payload length ", payloadLength,
                  " exceed the file size ", bytes.size(), " (truncated or corrupt)"));
  const std::uint32_t sectionCount = r.u32("section_count");
  if (sectionCount > L::maxSections)
    r.fail("section_count", 28, concat("expected <= ", L::maxSections, ", got ", sectionCount));

  const std::size_t coreEnd = preambleSize + headerLength + std::size_t(payloadLength);
  ByteReader tail(bytes.subspan(coreEnd), source, std::int64_t(coreEnd));
  const std::uint32_t storedCrc = tail.u32("crc32");
  const std::uint32_t infoLength = tail.u32("info_length");
  if (infoLength > L::maxInfoBytes || std::size_t(infoLength) + 4 != tail.remaining())
    tail.fail("info_length", std::int64_t(coreEnd) + 4,
              concat("info length ", infoLength, " does not match the ", tail.remaining(),
                     " bytes left in the file (truncated or corrupt)"));
  const std::uint32_t actualCrc = crc32(bytes.first(coreEnd));
  if (storedCrc != actualCrc)
    tail.fail("crc32", std::int64_t(coreEnd),
              concat("CRC-32 mismatch over bytes [0, ", coreEnd, "): stored 0x", std::hex,
                     storedCrc, ", computed 0x", actualCrc, " (the file is corrupt)"));
  const auto infoText = tail.raw("info", infoLength);
  const std::int64_t infoCrcAt = tail.offset();
  const std::uint32_t storedInfoCrc = tail.u32("info_crc32");
  if (storedInfoCrc != crc32(bytes.subspan(coreEnd + 4, std::size_t(infoLength) + 4)))
    tail.fail("info_crc32", infoCrcAt, "CRC-32 mismatch over the info block (the file is corrupt)");

  Checkpoint c;
  c.format = format;
  c.source = source;
  const bool sameMinor = format.minor <= checkpointFormat.minor;
  ByteReader hr(bytes.subspan(preambleSize, headerLength), source, std::int64_t(preambleSize));
  c.header = detail::readHeader(hr, sameMinor);

  ByteReader pr(bytes.subspan(preambleSize + headerLength, std::size_t(payloadLength)), source,
                std::int64_t(preambleSize + headerLength));
  for (std::uint32_t k = 0; k < sectionCount; ++k) {
    CheckpointSection s;
    const std::int64_t at = pr.offset();
    const auto tag = pr.raw("section.tag", 4);
    for (int i = 0; i < 4; ++i) {
      const auto ch = tag[std::size_t(i)];
      if (ch < 0x20 || ch > 0x7E) pr.fail("section.tag", at, "expected 4 printable characters");
      s.tag[std::size_t(i)] = char(ch);
    }
    const std::string field = concat("section ", s.tagName(), ".length");
    const std::uint64_t length = pr.u64(field);
    if (length > pr.remaining())
      pr.fail(field, concat("section of ", length, " bytes exceeds the ", pr.remaining(),
                            " payload bytes left"));
    for (const auto& other : c.sections)
      if (other.tag == s.tag) pr.fail("section.tag", at, concat("duplicate section ", s.tagName()));
    s.fileOffset = pr.offset();
    const auto body = pr.raw(field, std::size_t(length));
    s.bytes.assign(body.begin(), body.end());
    c.sections.push_back(std::move(s));
  }
  pr.expectEnd("payload");
  c.info = detail::parseInfo(
      std::string_view(reinterpret_cast<const char*>(infoText.data()), infoText.size()), source,
      std::int64_t(coreEnd) + 8);
  return c;
}

}  // namespace aegsbfn::io
