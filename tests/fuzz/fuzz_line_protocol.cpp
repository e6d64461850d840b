// Fuzz target: the serial line protocols of uuv/vehicle/line_protocol.hpp — the pressure
// sensor's $PRS sentences (depth sensor, serial backend) and the ESC bridge's $PWM sentences
// (thruster driver, serial backend; the decoder is what a bridge or a test harness runs).
// The input is a raw byte stream fed through the LineAssembler as the serial readers do.
// Besides "never crash", each sentence that decodes must survive a round trip: its
// re-encoding decodes again (what we write we can read) and re-encodes to the same text
// (a pressure too wide for the encoder's buffer is the one value not written back).
#include <cmath>

#include "fuzz_util.hpp"
#include "uuv/vehicle/line_protocol.hpp"

namespace proto = uuv::vehicle::proto;

static void one_line(std::string_view line) {
  std::string_view body;
  (void)proto::unframe(line, body);

  proto::PressureReading p;
  if (proto::decode_pressure(line, p) == proto::Status::kOk) {
    const std::string again = proto::encode_pressure(p);
    // A value wider than the encoder's %.1f buffer (e.g. 1e100 Pa) is not written back.
    if (again.empty()) return;
    proto::PressureReading q;
    const proto::Status s = proto::decode_pressure(again, q);
    if (s != proto::Status::kOk)
      uuv::fuzz::finding("$PRS round trip", "re-encoded '" + again + "': " + proto::to_string(s));
    if (q.t_ms != p.t_ms) uuv::fuzz::finding("$PRS round trip", "t_ms changed: " + again);
    if (proto::encode_pressure(q) != again)
      uuv::fuzz::finding("$PRS round trip", "not a fixed point: " + again);
  }

  proto::PwmFrame f;
  if (proto::decode_pwm(line, f) == proto::Status::kOk) {
    if (f.count > proto::kMaxPwmChannels)
      uuv::fuzz::finding("$PWM decode", "count > kMaxPwmChannels");
    const std::string again = proto::encode_pwm(f);
    proto::PwmFrame g;
    const proto::Status s = proto::decode_pwm(again, g);
    if (s != proto::Status::kOk)
      uuv::fuzz::finding("$PWM round trip", "re-encoded '" + again + "': " + proto::to_string(s));
    if (g.seq != f.seq || g.count != f.count || g.pulse_us != f.pulse_us)
      uuv::fuzz::finding("$PWM round trip", "frame changed: " + again);
  }
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  proto::LineAssembler lines;
  lines.feed(reinterpret_cast<const char*>(data), size, one_line);
  // The whole input as one line too (the decoders also take lines longer than a sentence).
  one_line(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
