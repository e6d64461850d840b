// The vehicle's devices as a hardware-in-the-loop emulator sees them (pure: no I/O, no clock
// of its own; SI units, times in seconds on the caller's clock):
//
//  - EscBridgeEmulation: the serial ESC bridge at the other end of the thruster driver's
//    `serial` backend. It reads the `$PWM,<seq>,<us_1>..<us_n>*HH` sentences
//    (uuv/vehicle/line_protocol.hpp), maps every pulse width back to the thruster's own force
//    through the configured thrust curve (ThrustCurve::force_n, 0 N inside the deadband) and
//    sums the vertical contributions of the thruster table:
//        f_i = force_n(us_i),   heave = sum_i direction_i * f_i      (direction = +-1)
//    i.e. the inverse of vehicle::allocate + the curve, up to the 1 us rounding of the pulse.
//    Like a real ESC it goes neutral on silence: no valid sentence for `timeout_s` -> every
//    channel at the neutral pulse, 0 N, until the next valid sentence. Before the first
//    sentence it is neutral too. Sentences with the wrong channel count, a bad checksum or
//    pulses outside [min_pulse_us, max_pulse_us] of the curve are rejected (counted) and do
//    not refresh the timeout.
//  - PressureEmulation: the pressure sensor's microcontroller. Sampling instants
//    tau_i = i / rate_hz on the caller's clock; the reading is the plant's depth at tau_i
//    (linear interpolation between the truth points given to on_truth) passed through the
//    caller's sensor model (noise + quantisation, e.g. uuv::ident::DepthSensor), converted
//    to absolute pressure p = p_surface + rho g z (pressure.hpp) and released latency_s
//    later as a `$PRS,<t_ms>,<pressure_pa>,<temp_c>*HH` sentence (t_ms = tau_i in ms).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <vector>

#include "uuv/vehicle/line_protocol.hpp"
#include "uuv/vehicle/pressure.hpp"
#include "uuv/vehicle/thrusters.hpp"

namespace uuv::vehicle {

struct EscBridgeParams {
  ThrustCurveParams curve;
  std::vector<ThrusterSpec> thrusters;  ///< table order = position in the $PWM sentence
  double timeout_s = 0.1;               ///< silence -> neutral

  /// Empty when valid, else the reason naming the field.
  std::string validate() const;
};

class EscBridgeEmulation {
 public:
  /// Throws std::invalid_argument with validate()'s message.
  explicit EscBridgeEmulation(EscBridgeParams p);

  /// What the ESCs output at a time.
  struct Output {
    double heave_n = 0;      ///< sum of the vertical contributions [N], + down
    bool neutral = true;     ///< every channel at the neutral pulse (silence or no frame yet)
    bool timed_out = false;  ///< neutral because of silence after a frame
    std::size_t count = 0;
    std::array<std::uint16_t, kMaxThrusters> pulse_us{};
    std::array<double, kMaxThrusters> force_n{};  ///< own force of thruster i [N]
  };

  struct Counters {
    std::uint64_t frames = 0;    ///< valid $PWM sentences
    std::uint64_t rejected = 0;  ///< lines that were not a valid $PWM sentence for this table
    std::uint64_t seq_gaps = 0;  ///< frames whose seq was not previous + 1
    std::uint64_t timeouts = 0;  ///< transitions to neutral on silence
  };

  /// Bytes from the serial line received at t_s. on_frame(const proto::PwmFrame&, double
  /// heave_n) is called for every valid sentence. Returns the number of valid sentences.
  template <class F>
  std::size_t feed(const char* data, std::size_t n, double t_s, F&& on_frame) {
    std::size_t frames = 0;
    lines_.feed(data, n, [&](std::string_view line) {
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      if (line.empty()) return;
      if (accept(line, t_s)) {
        ++frames;
        on_frame(last_frame_, current_.heave_n);
      }
    });
    return frames;
  }
  std::size_t feed(const char* data, std::size_t n, double t_s) {
    return feed(data, n, t_s, [](const proto::PwmFrame&, double) {});
  }

  /// The output at t_s (t_s not before the last feed): neutral when silent for > timeout.
  const Output& output(double t_s);
  const Counters& counters() const { return counters_; }
  proto::Status last_error() const { return last_error_; }
  /// Time of the last valid sentence (NaN before the first).
  double last_frame_s() const { return last_frame_s_; }
  const EscBridgeParams& params() const { return p_; }
  /// Heave force [N] the table gives for a set of pulse widths (table order).
  double heave_of(const std::uint16_t* pulse_us, std::size_t count,
                  std::array<double, kMaxThrusters>* force_n = nullptr) const;

 private:
  bool accept(std::string_view line, double t_s);
  void set_neutral();

  EscBridgeParams p_;
  ThrustCurve curve_;
  proto::LineAssembler lines_;
  proto::PwmFrame last_frame_{};
  Output current_{};
  Counters counters_{};
  proto::Status last_error_ = proto::Status::kOk;
  double last_frame_s_;
  bool have_seq_ = false;
};

struct PressureEmulationParams {
  PressureParams fluid;    ///< rho, g, p_surface (as the depth-sensor config)
  double rate_hz = 80.0;   ///< readings per second
  double latency_s = 0.0;  ///< sampling instant -> sentence on the line [s]
  double temperature_c = 12.0;

  std::string validate() const;
};

class PressureEmulation {
 public:
  /// depth -> measured depth (noise, quantisation); identity when empty.
  using Measure = std::function<double(double)>;
  /// Throws std::invalid_argument with validate()'s message.
  PressureEmulation(PressureEmulationParams p, Measure measure);

  /// The plant's true depth at t_s (t_s increasing). Samples every instant tau_i <= t_s.
  void on_truth(double t_s, double depth_m);
  /// Readings whose release time (tau_i + latency) is <= t_s, oldest first; each is passed
  /// to emit(const proto::PressureReading&). Returns how many.
  template <class F>
  std::size_t release(double t_s, F&& emit) {
    std::size_t n = 0;
    while (!pending_.empty() && pending_.front().first <= t_s + 1e-9) {  // ns rounding
      emit(pending_.front().second);
      pending_.pop_front();
      ++n;
    }
    return n;
  }
  std::uint64_t samples() const { return samples_; }
  const PressureEmulationParams& params() const { return p_; }

 private:
  PressureEmulationParams p_;
  Measure measure_;
  bool have_truth_ = false;
  double last_t_ = 0, last_z_ = 0;
  std::uint64_t next_i_ = 0, samples_ = 0;
  std::deque<std::pair<double, proto::PressureReading>> pending_;  ///< (release time, reading)
};

}  // namespace uuv::vehicle
