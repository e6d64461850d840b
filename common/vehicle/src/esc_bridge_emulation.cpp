#include "uuv/vehicle/esc_bridge_emulation.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

namespace uuv::vehicle {
namespace {

// The parameters themselves once they are valid: p_ is built from valid ones only.
EscBridgeParams validated(EscBridgeParams p) {
  if (std::string why = p.validate(); !why.empty()) throw std::invalid_argument(why);
  return p;
}

}  // namespace

std::string EscBridgeParams::validate() const {
  if (std::string why = curve.validate(); !why.empty()) return "thrust_curve: " + why;
  if (std::string why = validate_thrusters(thrusters, static_cast<int>(kMaxThrusters) - 1);
      !why.empty())
    return "thrusters: " + why;
  if (!(timeout_s > 0) || !std::isfinite(timeout_s))
    return "timeout: must be a positive number of seconds";
  return {};
}

EscBridgeEmulation::EscBridgeEmulation(EscBridgeParams p)
    : p_(validated(std::move(p))), curve_(p_.curve), last_frame_s_(NAN) {
  set_neutral();
}

void EscBridgeEmulation::set_neutral() {
  current_.count = p_.thrusters.size();
  current_.neutral = true;
  current_.heave_n = 0;
  const auto neutral = static_cast<std::uint16_t>(std::lround(curve_.neutral_us()));
  for (std::size_t i = 0; i < kMaxThrusters; ++i) {
    current_.pulse_us[i] = i < current_.count ? neutral : 0;
    current_.force_n[i] = 0;
  }
}

double EscBridgeEmulation::heave_of(const std::uint16_t* pulse_us, std::size_t count,
                                    std::array<double, kMaxThrusters>* force_n) const {
  double heave = 0;
  for (std::size_t i = 0; i < count && i < p_.thrusters.size(); ++i) {
    // Inverse of the thrust curve and of f_i = direction_i * c_i (thrusters.hpp).
    const double f = curve_.force_n(pulse_us[i]);
    if (force_n) (*force_n)[i] = f;
    heave += p_.thrusters[i].direction * f;
  }
  return heave;
}

bool EscBridgeEmulation::accept(std::string_view line, double t_s) {
  proto::PwmFrame f;
  proto::Status st = proto::decode_pwm(line, f);
  if (st == proto::Status::kOk && f.count != p_.thrusters.size()) st = proto::Status::kBadField;
  if (st == proto::Status::kOk) {
    for (std::size_t i = 0; i < f.count; ++i) {
      if (f.pulse_us[i] < curve_.min_pulse_us() || f.pulse_us[i] > curve_.max_pulse_us())
        st = proto::Status::kBadField;
    }
  }
  if (st != proto::Status::kOk) {
    ++counters_.rejected;
    last_error_ = st;
    return false;
  }
  ++counters_.frames;
  if (have_seq_ && f.seq != last_frame_.seq + 1u) ++counters_.seq_gaps;
  have_seq_ = true;
  last_frame_ = f;
  last_frame_s_ = t_s;
  current_.count = f.count;
  current_.pulse_us = f.pulse_us;
  current_.heave_n = heave_of(f.pulse_us.data(), f.count, &current_.force_n);
  const auto neutral = static_cast<std::uint16_t>(std::lround(curve_.neutral_us()));
  current_.neutral = true;
  for (std::size_t i = 0; i < f.count; ++i) current_.neutral &= f.pulse_us[i] == neutral;
  current_.timed_out = false;
  return true;
}

const EscBridgeEmulation::Output& EscBridgeEmulation::output(double t_s) {
  if (std::isfinite(last_frame_s_) && !current_.timed_out && t_s - last_frame_s_ > p_.timeout_s) {
    set_neutral();
    current_.timed_out = true;
    ++counters_.timeouts;
  }
  return current_;
}

std::string PressureEmulationParams::validate() const {
  if (std::string why = fluid.validate(); !why.empty()) return why;
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) return "rate: must be a positive number of Hz";
  if (!(latency_s >= 0) || !std::isfinite(latency_s))
    return "latency: must be a non-negative number of seconds";
  if (!std::isfinite(temperature_c)) return "temperature: must be a finite number";
  return {};
}

PressureEmulation::PressureEmulation(PressureEmulationParams p, Measure measure)
    : p_(std::move(p)), measure_(std::move(measure)) {
  if (std::string why = p_.validate(); !why.empty()) throw std::invalid_argument(why);
}

void PressureEmulation::on_truth(double t_s, double depth_m) {
  if (!have_truth_) {
    have_truth_ = true;
    last_t_ = t_s;
    last_z_ = depth_m;
    next_i_ = static_cast<std::uint64_t>(std::ceil(t_s * p_.rate_hz - 1e-9));
  }
  for (;;) {
    const double tau = static_cast<double>(next_i_) / p_.rate_hz;
    if (tau > t_s + 1e-12) break;
    // Truth at tau: linear between the previous truth point and this one.
    const double span = t_s - last_t_;
    const double z = span > 0 ? last_z_ + (depth_m - last_z_) * (tau - last_t_) / span : depth_m;
    const double measured = measure_ ? measure_(z) : z;
    proto::PressureReading r;
    r.t_ms = static_cast<std::uint32_t>(static_cast<std::uint64_t>(std::llround(tau * 1e3)));
    r.pressure_pa = pressure_from_depth(p_.fluid, measured);
    r.temp_c = p_.temperature_c;
    pending_.emplace_back(tau + p_.latency_s, r);
    ++samples_;
    ++next_i_;
  }
  last_t_ = t_s;
  last_z_ = depth_m;
}

}  // namespace uuv::vehicle
