// aegsbfn/hardware/dynamixel_protocol.hpp - the framing of ROBOTIS Dynamixel
// Protocol 2.0 (public ROBOTIS e-manual, https://emanual.robotis.com/docs/en/dxl/protocol2/):
// packet encoding with byte stuffing and CRC-16, and an incremental decoder.
// No paper equation (docs/hardware.md, "A real bus").
//
// Packet: FF FF FD 00 | ID | LEN_L LEN_H | INST | PARAM... | CRC_L CRC_H.
// LEN counts INST, the (stuffed) parameters and the CRC. Byte stuffing: after
// the header, every FF FF FD gets an extra FD (FF FF FD FD), so the header
// pattern never appears inside a packet; the decoder drops the extra FD. The
// CRC is CRC-16 with polynomial 0x8005 (x^16 + x^15 + x^2 + 1), initial value
// 0, no reflection, computed over every byte before it (stuffed), and sent
// low byte first. Multi-byte fields are little-endian.
//
// Thread safety: plain values and pure functions; a PacketDecoder is used by
// one thread. The decoder reads instruction and status packets alike.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "aegsbfn/core/config.hpp"

namespace aegsbfn::dynamixel {

/// Instruction codes (e-manual, "Instruction").
enum class Instruction : std::uint8_t {
  Ping = 0x01,
  Read = 0x02,
  Write = 0x03,
  Reboot = 0x08,
  Status = 0x55,
  SyncRead = 0x82,
  SyncWrite = 0x83,
};

inline constexpr std::uint8_t broadcastId = 0xFE;

/// Control-table addresses and sizes of the X series (e.g. XM430; e-manual,
/// "Control Table of RAM Area").
namespace xseries {
inline constexpr std::uint16_t torqueEnable = 64;         ///< 1 byte
inline constexpr std::uint16_t hardwareErrorStatus = 70;  ///< 1 byte
inline constexpr std::uint16_t goalPosition = 116;        ///< 4 bytes, signed
inline constexpr std::uint16_t presentVelocity = 128;     ///< 4 bytes, signed, 0.229 rpm
inline constexpr std::uint16_t presentPosition = 132;     ///< 4 bytes, signed, 4096 per turn
}  // namespace xseries

/// The control table of the trunk IMU sub-controller of this project (the
/// device `aegsbfn-servo-sim --imu-id` answers as, and a robot's own board
/// can mimic). It follows ROBOTIS' sub-controllers (the OpenCR of ROBOTIS
/// OP3 sits at ID 200 on the servo bus; its control table starts with the
/// model number, firmware version and ID, and holds the IMU's readings as
/// little-endian IEEE 754 float32 fields read with Read or Sync Read). Here
/// the fields are the fused sagittal trunk state a stand-up controller
/// observes: one Read of `trunkBlockBytes` at `trunkPitchRate` returns rate,
/// pitch and chest height (docs/hardware.md, "The trunk IMU on the bus").
namespace trunk_imu {
inline constexpr int defaultId = 200;
inline constexpr std::uint16_t modelNumberValue = 0xAE01;  ///< this project's IMU model
inline constexpr std::uint16_t modelNumber = 0;            ///< 2 bytes, read only
inline constexpr std::uint16_t firmwareVersion = 6;        ///< 1 byte
inline constexpr std::uint16_t id = 7;                     ///< 1 byte
inline constexpr std::uint16_t millis = 10;                ///< 4 bytes, device time, ms
inline constexpr std::uint16_t trunkPitchRate = 128;       ///< float32, rad/s (forward > 0)
inline constexpr std::uint16_t trunkPitch = 132;           ///< float32, rad (forward lean > 0)
inline constexpr std::uint16_t chestHeight = 136;          ///< float32, m (diagnostics)
inline constexpr std::uint16_t trunkBlockBytes = 12;       ///< rate, pitch, chest height
}  // namespace trunk_imu

/// The "Error" byte of a status packet: bit 7 is the hardware-error alert
/// (details in Hardware Error Status), bits 0-6 a processing error number.
enum class StatusError : std::uint8_t {
  None = 0,
  ResultFail = 1,
  InstructionError = 2,
  CrcError = 3,
  DataRangeError = 4,
  DataLengthError = 5,
  DataLimitError = 6,
  AccessError = 7,
};
inline constexpr std::uint8_t alertBit = 0x80;

[[nodiscard]] constexpr std::string_view toString(StatusError e) noexcept {
  switch (e) {
    case StatusError::None:
      return "none";
    case StatusError::ResultFail:
      return "result fail";
    case StatusError::InstructionError:
      return "instruction error";
    case StatusError::CrcError:
      return "CRC error";
    case StatusError::DataRangeError:
      return "data range error";
    case StatusError::DataLengthError:
      return "data length error";
    case StatusError::DataLimitError:
      return "data limit error";
    case StatusError::AccessError:
      return "access error";
  }
  return "unknown error";
}

/// Bits of Hardware Error Status (address 70) of the X series.
namespace hardware_error {
inline constexpr std::uint8_t inputVoltage = 1u << 0;
inline constexpr std::uint8_t overheating = 1u << 2;
inline constexpr std::uint8_t motorEncoder = 1u << 3;
inline constexpr std::uint8_t electricalShock = 1u << 4;
inline constexpr std::uint8_t overload = 1u << 5;
}  // namespace hardware_error

namespace detail {
constexpr std::array<std::uint16_t, 256> makeCrcTable() noexcept {
  std::array<std::uint16_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i << 8;
    for (int b = 0; b < 8; ++b) c = (c & 0x8000u) ? ((c << 1) ^ 0x8005u) : (c << 1);
    t[i] = static_cast<std::uint16_t>(c & 0xFFFFu);
  }
  return t;
}
inline constexpr std::array<std::uint16_t, 256> crcTable = makeCrcTable();
}  // namespace detail

/// CRC-16 (polynomial 0x8005, initial value `crc`) of `data`.
[[nodiscard]] constexpr std::uint16_t crc16(std::span<const std::uint8_t> data,
                                            std::uint16_t crc = 0) noexcept {
  for (const std::uint8_t byte : data) {
    const auto i = static_cast<std::uint8_t>((crc >> 8) ^ byte);
    crc = static_cast<std::uint16_t>((crc << 8) ^ detail::crcTable[i]);
  }
  return crc;
}

/// Largest packet handled (Sync Write of 252 servos x 8 bytes fits).
inline constexpr std::size_t maxPacketBytes = 4096;

/// A fixed-capacity byte buffer: building and decoding packets never allocates.
struct PacketBuffer {
  std::array<std::uint8_t, maxPacketBytes> bytes{};
  std::size_t size = 0;

  [[nodiscard]] std::span<const std::uint8_t> view() const noexcept { return {bytes.data(), size}; }
  void clear() noexcept { size = 0; }
  /// Appends one byte; false (and nothing changes) when full.
  bool push(std::uint8_t b) noexcept {
    if (size >= bytes.size()) return false;
    bytes[size++] = b;
    return true;
  }
};

/// Builds packets: begin(), parameters with add*(), then finish(). Stuffing
/// happens as parameters are added; finish() writes LEN and the CRC.
class PacketBuilder {
 public:
  explicit PacketBuilder(PacketBuffer& out) noexcept : out_(out) {}

  void begin(std::uint8_t id, std::uint8_t instructionOrStatus) noexcept {
    out_.clear();
    ok_ = true;
    for (const std::uint8_t b : {std::uint8_t(0xFF), std::uint8_t(0xFF), std::uint8_t(0xFD),
                                 std::uint8_t(0x00), id, std::uint8_t(0), std::uint8_t(0)})
      ok_ = out_.push(b) && ok_;
    ok_ = out_.push(instructionOrStatus) && ok_;
  }
  void begin(std::uint8_t id, Instruction instruction) noexcept {
    begin(id, static_cast<std::uint8_t>(instruction));
  }
  void addByte(std::uint8_t b) noexcept {
    ok_ = out_.push(b) && ok_;
    // FF FF FD inside the packet body gets an extra FD.
    const std::size_t n = out_.size;
    if (n >= 10 && out_.bytes[n - 1] == 0xFD && out_.bytes[n - 2] == 0xFF &&
        out_.bytes[n - 3] == 0xFF)
      ok_ = out_.push(0xFD) && ok_;
  }
  void addU16(std::uint16_t v) noexcept {
    addByte(static_cast<std::uint8_t>(v & 0xFF));
    addByte(static_cast<std::uint8_t>(v >> 8));
  }
  void addU32(std::uint32_t v) noexcept {
    for (int s = 0; s < 32; s += 8) addByte(static_cast<std::uint8_t>((v >> s) & 0xFF));
  }
  void addI32(std::int32_t v) noexcept { addU32(static_cast<std::uint32_t>(v)); }

  /// Writes LEN and the CRC; false if the packet did not fit the buffer.
  bool finish() noexcept {
    const std::size_t length = out_.size - 7 + 2;  // INST .. last parameter, plus CRC
    out_.bytes[5] = static_cast<std::uint8_t>(length & 0xFF);
    out_.bytes[6] = static_cast<std::uint8_t>((length >> 8) & 0xFF);
    const std::uint16_t crc = crc16(out_.view());
    ok_ = out_.push(static_cast<std::uint8_t>(crc & 0xFF)) && ok_;
    ok_ = out_.push(static_cast<std::uint8_t>(crc >> 8)) && ok_;
    return ok_ && length <= 0xFFFF;
  }

 private:
  PacketBuffer& out_;
  bool ok_ = true;
};

/// A decoded packet: the parameters are unstuffed. For a status packet the
/// first parameter byte is the Error byte (see error()).
struct Packet {
  std::uint8_t id = 0;
  std::uint8_t instruction = 0;
  std::array<std::uint8_t, maxPacketBytes> params{};
  std::size_t paramCount = 0;

  [[nodiscard]] std::uint8_t errorByte() const noexcept { return paramCount ? params[0] : 0; }
  [[nodiscard]] StatusError error() const noexcept {
    return static_cast<StatusError>(errorByte() & 0x7F);
  }
  [[nodiscard]] bool alert() const noexcept { return (errorByte() & alertBit) != 0; }
  [[nodiscard]] std::uint16_t u16(std::size_t at) const noexcept {
    return static_cast<std::uint16_t>(params[at] | (params[at + 1] << 8));
  }
  [[nodiscard]] std::uint32_t u32(std::size_t at) const noexcept {
    return static_cast<std::uint32_t>(params[at]) |
           (static_cast<std::uint32_t>(params[at + 1]) << 8) |
           (static_cast<std::uint32_t>(params[at + 2]) << 16) |
           (static_cast<std::uint32_t>(params[at + 3]) << 24);
  }
  [[nodiscard]] std::int32_t i32(std::size_t at) const noexcept {
    return static_cast<std::int32_t>(u32(at));
  }
};

/// What PacketDecoder::feed() found.
enum class DecodeResult : std::uint8_t {
  NeedMore,   ///< no complete packet yet
  Packet,     ///< a packet with a valid CRC is in packet()
  CrcError,   ///< a complete packet whose CRC did not match (dropped)
  Malformed,  ///< a length that cannot be a packet (dropped)
};

/// Incremental decoder: feed it bytes as they arrive; it resynchronises on
/// the next header after noise or a bad packet.
class PacketDecoder {
 public:
  /// Feeds one byte.
  DecodeResult feed(std::uint8_t b) noexcept {
    if (buffer_.size == 0 && b != 0xFF) return DecodeResult::NeedMore;  // hunting for a header
    if (!buffer_.push(b)) {
      buffer_.clear();
      return DecodeResult::Malformed;
    }
    const std::size_t n = buffer_.size;
    static constexpr std::uint8_t header[4] = {0xFF, 0xFF, 0xFD, 0x00};
    if (n <= 4) {
      if (buffer_.bytes[n - 1] != header[n - 1]) resync();
      return DecodeResult::NeedMore;
    }
    if (n < 7) return DecodeResult::NeedMore;
    const std::size_t length = buffer_.bytes[5] | (std::size_t(buffer_.bytes[6]) << 8);
    if (length < 3 || length + 7 > maxPacketBytes) {
      buffer_.clear();
      return DecodeResult::Malformed;
    }
    if (n < 7 + length) return DecodeResult::NeedMore;
    const std::uint16_t got =
        static_cast<std::uint16_t>(buffer_.bytes[n - 2] | (buffer_.bytes[n - 1] << 8));
    const std::uint16_t want = crc16({buffer_.bytes.data(), n - 2});
    if (got != want) {
      buffer_.clear();
      return DecodeResult::CrcError;
    }
    packet_.id = buffer_.bytes[4];
    packet_.instruction = buffer_.bytes[7];
    packet_.paramCount = 0;
    for (std::size_t i = 8; i < n - 2; ++i) {
      const std::uint8_t* r = buffer_.bytes.data();
      // Drop the FD that stuffing added after FF FF FD.
      if (i >= 10 && r[i] == 0xFD && r[i - 1] == 0xFD && r[i - 2] == 0xFF && r[i - 3] == 0xFF)
        continue;
      packet_.params[packet_.paramCount++] = r[i];
    }
    buffer_.clear();
    return DecodeResult::Packet;
  }

  [[nodiscard]] const Packet& packet() const noexcept { return packet_; }
  void reset() noexcept { buffer_.clear(); }

 private:
  // Keeps the longest suffix that can still start a header.
  void resync() noexcept {
    const std::size_t n = buffer_.size;
    std::size_t keep = 0;
    for (std::size_t k = 1; k < n; ++k) {
      bool match = true;
      static constexpr std::uint8_t header[4] = {0xFF, 0xFF, 0xFD, 0x00};
      for (std::size_t j = 0; j < n - k && match; ++j) match = buffer_.bytes[k + j] == header[j];
      if (match) {
        keep = n - k;
        break;
      }
    }
    for (std::size_t j = 0; j < keep; ++j) buffer_.bytes[j] = buffer_.bytes[n - keep + j];
    buffer_.size = keep;
  }

  PacketBuffer buffer_;
  Packet packet_;
};

/// Flips bits of a finished packet's CRC (device simulators that corrupt on purpose).
inline void corruptCrc(PacketBuffer& p) noexcept {
  if (p.size >= 2) p.bytes[p.size - 1] ^= 0x5A;
}

}  // namespace aegsbfn::dynamixel
