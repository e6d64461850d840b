// uuv::vehicle::proto: $PRS / $PWM sentences, checksum, line assembly; PCA9685 registers.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "uuv/vehicle/line_protocol.hpp"
#include "uuv/vehicle/pca9685.hpp"

namespace uuv::vehicle {
namespace {

using proto::Status;

TEST(LineProtocol, ChecksumIsXorOfTheBody) {
  // Classic NMEA example: $GPGLL,5300.97914,N,00259.98174,E,125926,A*28
  EXPECT_EQ(proto::checksum("GPGLL,5300.97914,N,00259.98174,E,125926,A"), 0x28);
  EXPECT_EQ(proto::frame("PWM,0,1500"), "$PWM,0,1500*7E\n");
}

TEST(LineProtocol, PressureRoundTrip) {
  proto::PressureReading r{123456u, 140523.4, 12.31};
  const std::string s = proto::encode_pressure(r);
  EXPECT_EQ(s.substr(0, 26), "$PRS,123456,140523.4,12.31");
  proto::PressureReading out;
  ASSERT_EQ(proto::decode_pressure(s, out), Status::kOk);
  EXPECT_EQ(out.t_ms, 123456u);
  EXPECT_DOUBLE_EQ(out.pressure_pa, 140523.4);
  EXPECT_DOUBLE_EQ(out.temp_c, 12.31);
  // CRLF and lower-case hex accepted.
  std::string crlf = s.substr(0, s.size() - 1) + "\r\n";
  EXPECT_EQ(proto::decode_pressure(crlf, out), Status::kOk);
  EXPECT_EQ(s, "$PRS,123456,140523.4,12.31*4E\n");
  EXPECT_EQ(proto::decode_pressure("$PRS,123456,140523.4,12.31*4e", out), Status::kOk);
}

TEST(LineProtocol, RejectsCorruptSentences) {
  const std::string good = proto::encode_pressure({1000u, 101325.0, 20.0});
  proto::PressureReading out{7u, 1.0, 2.0};
  std::string flipped = good;
  flipped[7] = flipped[7] == '0' ? '1' : '0';  // one digit changed: checksum no longer matches
  EXPECT_EQ(proto::decode_pressure(flipped, out), Status::kBadChecksum);
  EXPECT_EQ(proto::decode_pressure(good.substr(1), out), Status::kNoStart);
  EXPECT_EQ(proto::decode_pressure("$PRS,1,2,3", out), Status::kNoChecksum);
  EXPECT_EQ(proto::decode_pressure("$PRS,1,2,3*G1", out), Status::kNoChecksum);
  EXPECT_EQ(proto::decode_pressure(proto::frame("PRS,1,abc,3"), out), Status::kBadField);
  EXPECT_EQ(proto::decode_pressure(proto::frame("PRS,1,2"), out), Status::kBadField);
  EXPECT_EQ(proto::decode_pressure(proto::frame("PRS,1,2,3,4"), out), Status::kBadField);
  EXPECT_EQ(proto::decode_pressure(proto::frame("PRS,-1,2,3"), out), Status::kBadField);
  EXPECT_EQ(proto::decode_pressure(proto::frame("PRS,1,nan,3"), out), Status::kBadField);
  EXPECT_EQ(proto::decode_pressure(proto::frame("XYZ,1,2,3"), out), Status::kWrongType);
  EXPECT_EQ(proto::decode_pressure("$" + std::string(200, 'A') + "*00", out), Status::kTooLong);
  EXPECT_EQ(proto::decode_pressure("", out), Status::kNoStart);
  EXPECT_EQ(out.t_ms, 7u);  // untouched on failure
}

TEST(LineProtocol, PwmRoundTrip) {
  proto::PwmFrame f;
  f.seq = 42;
  f.count = 3;
  f.pulse_us = {1500, 1100, 1900};
  const std::string s = proto::encode_pwm(f);
  EXPECT_EQ(s.substr(0, 23), "$PWM,42,1500,1100,1900*");
  EXPECT_EQ(s.back(), '\n');
  proto::PwmFrame g;
  ASSERT_EQ(proto::decode_pwm(s, g), Status::kOk);
  EXPECT_EQ(g.seq, 42u);
  ASSERT_EQ(g.count, 3u);
  EXPECT_EQ(g.pulse_us[1], 1100);
  std::string bad = s;
  bad[9] = '6';
  EXPECT_EQ(proto::decode_pwm(bad, g), Status::kBadChecksum);
  f.count = 0;
  EXPECT_EQ(proto::encode_pwm(f), "");
  char tiny[8];
  f.count = 1;
  EXPECT_EQ(proto::encode_pwm(f, tiny, sizeof tiny), 0u);
}

TEST(LineProtocol, LineAssemblerSplitsAndDropsOverlong) {
  proto::LineAssembler a;
  std::vector<std::string> lines;
  auto sink = [&](std::string_view l) { lines.emplace_back(l); };
  const std::string data = "$A*41\n$B*4";
  a.feed(data.data(), data.size(), sink);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "$A*41");
  const std::string rest = "2\n" + std::string(300, 'x') + "\n$C*43\n";
  a.feed(rest.data(), rest.size(), sink);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[1], "$B*42");
  EXPECT_EQ(lines[2], "$C*43");
  EXPECT_EQ(a.overlong(), 1u);
}

TEST(Pca9685, PrescaleAndCounts) {
  namespace pca = pca9685;
  // 25 MHz / (4096 * 50 Hz) = 122.07 -> round 122 - 1 = 121 (0x79); real 50.028 Hz.
  EXPECT_EQ(pca::prescale_for(50.0), 121);
  EXPECT_NEAR(pca::frequency_for(121), 25e6 / (4096.0 * 122.0), 1e-12);
  EXPECT_EQ(pca::prescale_for(1526.0), 3);  // datasheet maximum frequency
  EXPECT_EQ(pca::prescale_for(24.0), 253);  // 25e6 / 98304 = 254.3 -> 254 - 1
  EXPECT_EQ(pca::prescale_for(1.0), 255);   // clamped
  const double f = pca::frequency_for(121);
  // 1500 us at 50.028 Hz: 1500e-6 * 50.028 * 4096 = 307.38 -> 307
  EXPECT_EQ(pca::off_count(1500.0, f), 307);
  EXPECT_EQ(pca::off_count(1100.0, f), 225);  // 225.41
  EXPECT_EQ(pca::off_count(1900.0, f), 389);  // 389.34
  EXPECT_EQ(pca::off_count(1e6, f), 4095);
  // Channel 1 (LED1_ON_L = 0x0A): ON = 0, OFF = 307 = 0x133.
  const auto w = pca::led_write(1, 0, 307);
  EXPECT_EQ(w[0], 0x0A);
  EXPECT_EQ(w[1], 0x00);
  EXPECT_EQ(w[2], 0x00);
  EXPECT_EQ(w[3], 0x33);
  EXPECT_EQ(w[4], 0x01);
  EXPECT_EQ(pca::led_register(15), 0x42);
  const auto seq = pca::init_sequence(121);
  ASSERT_EQ(seq.size(), 4u);
  EXPECT_EQ(seq[0], std::make_pair(std::uint8_t{0x00}, std::uint8_t{0x11}));  // SLEEP | ALLCALL
  EXPECT_EQ(seq[1], std::make_pair(std::uint8_t{0xFE}, std::uint8_t{121}));   // PRESCALE
  EXPECT_EQ(seq[2], std::make_pair(std::uint8_t{0x01}, std::uint8_t{0x04}));  // OUTDRV
  EXPECT_EQ(seq[3], std::make_pair(std::uint8_t{0x00}, std::uint8_t{0x21}));  // AI | ALLCALL
}

}  // namespace
}  // namespace uuv::vehicle
