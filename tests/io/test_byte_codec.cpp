#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "aegsbfn/io/byte_reader.hpp"
#include "aegsbfn/io/byte_writer.hpp"
#include "aegsbfn/io/crc32.hpp"

using namespace aegsbfn::io;

namespace {
std::vector<std::uint8_t> bytesOf(const std::string& s) {
  return {s.begin(), s.end()};
}
}  // namespace

TEST_CASE("crc32 matches the published check values", "[io][crc]") {
  // The CRC-32 check value (zlib, PNG, IEEE 802.3) and two more reference values.
  CHECK(crc32(bytesOf("123456789")) == 0xCBF43926U);
  CHECK(crc32(bytesOf("")) == 0x00000000U);
  CHECK(crc32(bytesOf("The quick brown fox jumps over the lazy dog")) == 0x414FA339U);
  // Incremental use equals one pass.
  const auto all = bytesOf("123456789");
  const std::span<const std::uint8_t> s(all);
  CHECK(crc32Update(crc32(s.first(4)), s.subspan(4)) == 0xCBF43926U);
}

TEST_CASE("ByteWriter writes little-endian whatever the host", "[io][bytes]") {
  ByteWriter w;
  w.u16(0x0102);
  w.u32(0x03040506U);
  w.u64(0x0708090A0B0C0D0EULL);
  w.i64(-2);
  w.f64(1.0);  // 0x3FF0000000000000
  w.f32(-0.0f);
  w.string("ab");
  const std::vector<std::uint8_t> expected{
      0x02, 0x01, 0x06, 0x05, 0x04, 0x03, 0x0E, 0x0D, 0x0C, 0x0B, 0x0A, 0x09, 0x08, 0x07,
      0xFE, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0,    0,    0,    0,    0,    0,
      0xF0, 0x3F, 0,    0,    0,    0x80, 2,    0,    0,    0,    'a',  'b'};
  CHECK(w.bytes() == expected);
}

TEST_CASE("ByteReader reads back every value bit-exactly", "[io][bytes]") {
  ByteWriter w;
  const double values[] = {0.0,
                           -0.0,
                           1e-310,
                           std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::quiet_NaN(),
                           0.1};
  for (double v : values) w.f64(v);
  w.f32(3.25f);
  w.i64(std::numeric_limits<std::int64_t>::min());
  w.string("hello");
  ByteReader r(w.bytes(), "mem", 100);
  for (double v : values) {
    const double got = r.f64("v");
    std::uint64_t a, b;
    std::memcpy(&a, &v, 8);
    std::memcpy(&b, &got, 8);
    CHECK(a == b);
  }
  CHECK(r.f32("f") == 3.25f);
  CHECK(r.i64("i") == std::numeric_limits<std::int64_t>::min());
  CHECK(r.string("s", 16) == "hello");
  CHECK(r.remaining() == 0);
  CHECK(r.offset() == 100 + std::int64_t(w.size()));
}

TEST_CASE("ByteReader names the field and absolute offset on truncation", "[io][bytes]") {
  ByteWriter w;
  w.u32(7);
  w.u16(1);
  ByteReader r(w.bytes(), "file.aegc", 32);
  (void)r.u32("first");
  try {
    (void)r.u32("second");
    FAIL("no exception");
  } catch (const CheckpointError& e) {
    CHECK(e.field() == "second");
    CHECK(e.offset() == 36);
    CHECK(std::string(e.what()).find("file.aegc: field 'second' at byte 36") == 0);
    CHECK(std::string(e.what()).find("needs 4 bytes but only 2 remain") != std::string::npos);
  }
}

TEST_CASE("ByteReader rejects a string longer than its cap or than what is left", "[io][bytes]") {
  ByteWriter w;
  w.u32(1000000);  // claims a megabyte that is not there
  ByteReader r(w.bytes(), "mem");
  CHECK_THROWS_WITH(r.string("name", 2000000), Catch::Contains("needs 1000000 bytes"));
  ByteReader r2(w.bytes(), "mem");
  CHECK_THROWS_WITH(r2.string("name", 64), Catch::Contains("at most 64 bytes, got 1000000"));
}

TEST_CASE("ByteReader::finite rejects NaN and Inf", "[io][bytes]") {
  ByteWriter w;
  w.f64(std::numeric_limits<double>::infinity());
  ByteReader r(w.bytes(), "mem");
  CHECK_THROWS_WITH(r.finite<double>("w"), Catch::Contains("expected a finite value, got inf"));
}
