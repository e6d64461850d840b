#include "uuv/vehicle/thruster_contract.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "uuv/stack/types.hpp"

namespace uuv::vehicle {

const char* to_string(Lifecycle m) noexcept {
  switch (m) {
    case Lifecycle::kDisarmed:
      return "disarmed";
    case Lifecycle::kArming:
      return "arming";
    case Lifecycle::kNeutral:
      return "neutral";
    case Lifecycle::kActive:
      return "active";
  }
  return "?";
}

std::string ContractParams::validate() const {
  if (!(std::isfinite(limit_low_n) && std::isfinite(limit_high_n) && limit_low_n < 0 &&
        limit_high_n > 0)) {
    return "limits: need finite low < 0 < high";
  }
  if (arm_delay_ns < 0) return "arm_delay: must be >= 0";
  if (watchdog_ns <= 0) return "watchdog: must be > 0";
  if (thrusters.size() > kMaxThrusters) return "thrusters: too many";
  return {};
}

Nanos handover_watchdog_ns(Nanos deadline_ns, Nanos period_ns) noexcept {
  if (deadline_ns <= 0 || period_ns <= 0) return 0;
  return deadline_ns + 2 * period_ns;
}

Nanos command_watchdog_ns(const ArmingOptions& arming, const ContractTiming& timing) noexcept {
  if (arming.command_watchdog_ms > 0) {
    return static_cast<Nanos>(arming.command_watchdog_ms * 1e6);
  }
  if (!timing.lockstep) return handover_watchdog_ns(timing.deadline_ns, timing.period_ns);
  if (timing.clock == ContractClock::kSimulated) return timing.deadline_ns;
  return std::max(timing.deadline_ns, kLockstepWallWatchdogNs);
}

ContractParams contract_params(double limit_low_n, double limit_high_n, const ArmingOptions& arming,
                               const ContractTiming& timing, std::vector<ThrusterSpec> thrusters) {
  ContractParams p;
  p.limit_low_n = limit_low_n;
  p.limit_high_n = limit_high_n;
  p.arm = arming.arm;
  // A non-finite delay becomes negative so that ContractParams::validate names it.
  p.arm_delay_ns = std::isfinite(arming.arm_delay_s) ? stack::from_s(arming.arm_delay_s) : -1;
  p.watchdog_ns = command_watchdog_ns(arming, timing);
  p.thrusters = std::move(thrusters);
  return p;
}

ThrusterContract::ThrusterContract(ContractParams p, ThrusterBackend& backend)
    : p_(std::move(p)), backend_(backend) {
  if (const std::string e = p_.validate(); !e.empty()) {
    throw std::invalid_argument("thruster contract: " + e);
  }
  mode_ = p_.arm ? Lifecycle::kArming : Lifecycle::kDisarmed;
  out_.mode = mode_;
}

void ThrusterContract::start(Nanos now_ns) noexcept {
  start_ns_ = now_ns;
  armed_ = false;
  mode_ = p_.arm ? Lifecycle::kArming : Lifecycle::kDisarmed;
}

void ThrusterContract::on_command(double heave_force_n, std::uint64_t seq, Nanos now_ns) noexcept {
  ++n_.commands;
  commanded_ = heave_force_n;
  last_seq_ = seq;
  last_cmd_ns_ = now_ns;
  have_cmd_ = true;
  if (!std::isfinite(heave_force_n)) ++n_.nonfinite_commands;
}

const ThrusterOutput& ThrusterContract::update(Nanos now_ns) noexcept {
  event_ = Event::kNone;
  ++n_.ticks;
  if (p_.arm && !armed_ && now_ns - start_ns_ >= p_.arm_delay_ns) {
    armed_ = true;
    event_ = Event::kArmed;
  }
  const bool fresh = have_cmd_ && now_ns - last_cmd_ns_ <= p_.watchdog_ns;
  const bool finite = std::isfinite(commanded_);
  Lifecycle next = !p_.arm              ? Lifecycle::kDisarmed
                   : !armed_            ? Lifecycle::kArming
                   : !(fresh && finite) ? Lifecycle::kNeutral
                                        : Lifecycle::kActive;
  if (armed_ && fresh && !finite) {
    if (!nonfinite_reported_) event_ = Event::kNonFinite;
    nonfinite_reported_ = true;
  } else if (finite) {
    nonfinite_reported_ = false;
  }

  ThrusterOutput o;
  o.t_ns = now_ns;
  o.commanded_heave_force_n = commanded_;
  o.armed = armed_;
  o.mode = next;
  o.neutral = next != Lifecycle::kActive;
  if (!o.neutral) {
    // The one clamp: vehicle limits, then the allocation's saturation.
    o.applied_heave_force_n = std::clamp(commanded_, p_.limit_low_n, p_.limit_high_n);
    o.saturated = o.applied_heave_force_n != commanded_;
    applied_seq_ = last_seq_;
  }
  if (!p_.thrusters.empty()) {
    const Allocation a = allocate(p_.thrusters, o.neutral ? 0.0 : o.applied_heave_force_n);
    if (!o.neutral) {
      o.applied_heave_force_n = a.heave_n;
      o.saturated = o.saturated || a.saturated;
    }
    o.thrusters = a.count;
    o.thrust_n = a.force_n;
  }
  o.command_seq = applied_seq_;

  if (next != mode_ && event_ == Event::kNone) {
    if (next == Lifecycle::kActive) {
      event_ = ever_active_ ? Event::kResumed : Event::kFirstActive;
    } else if (next == Lifecycle::kNeutral && mode_ == Lifecycle::kActive && !fresh) {
      event_ = Event::kLost;
    }
  }
  if (next == Lifecycle::kActive) ever_active_ = true;
  if (next == Lifecycle::kNeutral && mode_ == Lifecycle::kActive && !fresh) ++n_.neutral_events;
  mode_ = next;
  if (o.neutral) ++n_.neutral_ticks;
  if (o.saturated) ++n_.saturated_ticks;
  out_ = o;
  backend_.write(out_);
  return out_;
}

ThrusterStatus ThrusterContract::status() const noexcept {
  ThrusterStatus s;
  s.armed = out_.armed;
  s.neutral = out_.neutral;
  s.saturated = out_.saturated;
  s.commanded_heave_force_n = out_.commanded_heave_force_n;
  s.applied_heave_force_n = out_.applied_heave_force_n;
  s.command_seq = out_.command_seq;
  s.mode = out_.mode;
  return s;
}

std::array<std::uint16_t, kMaxThrusters> pulse_widths_us(const ThrusterOutput& out,
                                                         const ThrustCurve& curve) {
  std::array<std::uint16_t, kMaxThrusters> p{};
  const auto neutral = static_cast<std::uint16_t>(std::lround(curve.neutral_us()));
  for (std::size_t i = 0; i < out.thrusters && i < kMaxThrusters; ++i) {
    p[i] = out.neutral ? neutral : curve.pulse_us_rounded(out.thrust_n[i]);
  }
  return p;
}

PwmSentenceEncoder::PwmSentenceEncoder(const ThrustCurveParams& curve, std::size_t channels)
    : curve_(curve), channels_(channels) {}

std::size_t PwmSentenceEncoder::encode(const ThrusterOutput& out, char* buf, std::size_t cap) {
  proto::PwmFrame frame;
  frame.seq = seq_;
  ++seq_;
  frame.count = channels_;
  const std::array<std::uint16_t, kMaxThrusters> pulse = pulse_widths_us(out, curve_);
  for (std::size_t i = 0; i < channels_ && i < kMaxThrusters; ++i) frame.pulse_us[i] = pulse[i];
  return proto::encode_pwm(frame, buf, cap);
}

bool StatusSchedule::due(const ThrusterStatus& s, Nanos now_ns) noexcept {
  const bool periodic = !sent_ || now_ns >= next_;
  const bool changed = s.armed != armed_ || s.neutral != neutral_ || s.saturated != saturated_;
  if (!periodic && !changed) return false;
  if (periodic) {
    next_ = sent_ ? next_ + period_ : now_ns + period_;
    if (next_ <= now_ns) next_ = now_ns + period_;  // after a stall
  }
  sent_ = true;
  armed_ = s.armed;
  neutral_ = s.neutral;
  saturated_ = s.saturated;
  return true;
}

}  // namespace uuv::vehicle
