// The trust boundary at a service input: uuv::guard checks + the runtime's rules (rejected
// samples dropped, counted by reason into the report's rejected_inputs, logged rate limited).
//
//   service::StateInput in("uuv/vehicle_state", guard::StateGuard(env, service::time_rules(ctx)));
//   for (i ...) switch (in.check(s, meta[i], clock.now(), *ctx.log)) {
//     case Input::kAccepted: clock.on_state(s.stamp_ns); core(s); break;
//     case Input::kRepeat:   ...;  // the same sample again from the same writer (see below)
//     case Input::kRejected: break;  // dropped: refreshes no watchdog
//   }
//   in.report(rep);
// kRepeat: a re-delivery of the LAST ACCEPTED sample (same writer GUID, same seq, stamp and
// values; e.g. the lockstep simulator republishes state 0 until it is answered). The guard
// would reject it as a sequence duplicate; it is not an attack, so it is not counted and the
// caller decides (the controller answers a state once; the generator lets the core see it
// again so that a goal that arrived meanwhile is planned at it).
#pragma once

#include <spdlog/logger.h>

#include <algorithm>
#include <string>
#include <vector>

#include "uuv/dds/convert.hpp"
#include "uuv/dds/subscriber.hpp"
#include "uuv/guard/input_guard.hpp"
#include "uuv/service/clock.hpp"
#include "uuv/service/report.hpp"
#include "uuv/service/service.hpp"

namespace uuv::service {

enum class Input { kAccepted, kRepeat, kRejected };

inline guard::WriterId writer_id(const dds::SampleMeta& m) {
  guard::WriterId w;
  w.bytes = m.writer;
  return w;
}

/// The receiver time a realtime sample is judged at: its DDS reception time (wall clock),
/// not the time it was taken. A consumer that falls behind (a loaded planner taking a queue
/// of states late) must not reject good samples as stale; a sample that was already old
/// or from the future when it ARRIVED still is. Falls back to `taken_ns` without one.
inline Nanos realtime_guard_now(const dds::SampleMeta& m, Nanos taken_ns) {
  return m.reception_timestamp_ns > 0 ? m.reception_timestamp_ns : taken_ns;
}

/// Guarded's lockstep step (0 in realtime).
inline Nanos lockstep_step(const Context& ctx) { return ctx.lockstep() ? ctx.period_ns : 0; }

/// The guard's stamp rules for a service: stale after max(500 ms, 2 deadlines), future
/// beyond max(100 ms, 2 periods), on the stack clock (realtime wall, lockstep state time).
inline guard::TimeRules time_rules(const Context& ctx) {
  guard::TimeRules t;
  t.max_age_ns = std::max<Nanos>(500'000'000, 2 * ctx.deadline_ns());
  t.max_future_ns = std::max<Nanos>(100'000'000, 2 * ctx.period_ns);
  return t;
}

/// Field-by-field equality of the samples a repeat is recognised by.
inline bool same_sample(const stack::StateSample& a, const stack::StateSample& b) {
  return a.stamp_ns == b.stamp_ns && a.seq == b.seq && a.step_k == b.step_k &&
         a.depth_m == b.depth_m && a.velocity_mps == b.velocity_mps && a.accel_mps2 == b.accel_mps2;
}
inline bool same_sample(const stack::SetpointSample& a, const stack::SetpointSample& b) {
  return a.stamp_ns == b.stamp_ns && a.seq == b.seq && a.goal_id == b.goal_id &&
         a.sp.depth_m == b.sp.depth_m && a.sp.velocity_mps == b.sp.velocity_mps;
}
inline bool same_sample(const stack::ThrustSample& a, const stack::ThrustSample& b) {
  return a.stamp_ns == b.stamp_ns && a.seq == b.seq && a.state_seq == b.state_seq &&
         a.heave_force_n == b.heave_force_n;
}

template <class Guard, class Sample>
class Guarded {
 public:
  /// lockstep_period_ns > 0 (lockstep): see check().
  /// `realtime`: the service runs on the wall clock, so samples are judged at their DDS
  /// reception time (realtime_guard_now); false in lockstep (stack time).
  Guarded(std::string topic, Guard g, Nanos lockstep_period_ns = 0, bool realtime = true,
          Nanos log_period_ns = 1'000'000'000)
      : topic_(std::move(topic)),
        guard_(std::move(g)),
        step_(lockstep_period_ns),
        realtime_(realtime),
        log_(log_period_ns) {}

  /// Checks one sample of `meta.writer` at stack time `now_ns` (realtime: its reception time,
  /// see realtime_guard_now); logs a rejection at most once per second per reason (with the
  /// count of the suppressed ones).
  /// Lockstep: the stack clock only moves with accepted samples, so after samples this reader
  /// LOST (a monitor that lagged behind its keep-last history) every later sample would look
  /// "future" and the stream would never be accepted again. For the writer of the last
  /// accepted sample, `now` therefore advances by one period per sample that writer sent
  /// since (counted by DDS: meta.writer_seq), i.e. to the time the stream has reached.
  Input check(const Sample& s, const dds::SampleMeta& meta, Nanos now_ns, spdlog::logger& log) {
    if (have_last_ && meta.writer == last_writer_ && same_sample(s, last_)) {
      // A re-sent sample (lockstep state 0 until answered) is one the writer sent, not a lost
      // one: the next new sample must not look a period later per repeat (stale after 50).
      last_writer_seq_ = std::max(last_writer_seq_, meta.writer_seq);
      return Input::kRepeat;
    }
    if (step_ > 0 && have_last_ && meta.writer == last_writer_ &&
        meta.writer_seq > last_writer_seq_)
      now_ns = std::max(now_ns, last_.stamp_ns + (meta.writer_seq - last_writer_seq_) * step_);
    if (realtime_) now_ns = realtime_guard_now(meta, now_ns);
    const guard::Verdict v = guard_.check(s, writer_id(meta), now_ns);
    if (v.ok) {
      last_writer_ = meta.writer;
      last_writer_seq_ = meta.writer_seq;
      last_ = s;
      have_last_ = true;
      return Input::kAccepted;
    }
    if (log_.should_log(v.reason, mono_ns())) {
      // Realtime stale/future: how far the stamp is from this host's reception time. A whole
      // stream off by about the same amount is a skew of the two hosts' clocks, not a delay.
      const bool timing =
          realtime_ && (v.reason == guard::Reason::kStale || v.reason == guard::Reason::kFuture);
      log.warn(
          "{}: rejected a sample (seq {}, t = {:.3f} s): {}: {} ({} more since the last message){}",
          topic_, s.seq, stack::to_s(s.stamp_ns), guard::to_string(v.reason), v.detail,
          log_.suppressed(v.reason),
          timing ? fmt::format(
                       "; stamp - reception = {:+.3f} s: if every sample is off by about as much, "
                       "the writer's clock and this host's differ (clock skew): synchronise them "
                       "(NTP/PTP, README: Clocks across hosts)",
                       stack::to_s(s.stamp_ns - now_ns))
                 : std::string());
    }
    return Input::kRejected;
  }

  /// Adds this input's rejections by reason to the report (rejected_inputs.<topic>).
  void report(Report& rep) const {
    rep.input(topic_);
    for (std::size_t r = 0; r < guard::kReasonCount; ++r) {
      const auto reason = static_cast<guard::Reason>(r);
      rep.rejected(topic_, guard::to_string(reason), guard_.counters().count(reason));
    }
  }
  std::uint64_t rejected() const { return guard_.counters().total(); }
  const Guard& guard() const { return guard_; }

 private:
  std::string topic_;
  Guard guard_;
  Nanos step_;
  bool realtime_;
  guard::RejectLog log_;
  std::int64_t last_writer_seq_ = 0;
  bool have_last_ = false;
  dds::WriterGuid last_writer_{};
  Sample last_{};
};

using StateInput = Guarded<guard::StateGuard, stack::StateSample>;           ///< vehicle_state
using SetpointInput = Guarded<guard::SetpointGuard, stack::SetpointSample>;  ///< depth_setpoint
using CommandInput = Guarded<guard::CommandGuard, stack::ThrustSample>;      ///< thrust_command

/// A service's input guards: the envelope of its vehicle file, the stamp rules of its clock,
/// realtime judged at reception (one place decides this from ctx, not every call site).
/// `advance_lost`: in lockstep, advance the stack time over samples this reader lost (see
/// Guarded::check); a reader whose stream is stamped ahead (the controller's setpoints)
/// passes false.
inline StateInput state_input(const Context& ctx) {
  return StateInput("uuv/vehicle_state",
                    guard::StateGuard(guard::Envelope::from_vehicle(ctx.vehicle), time_rules(ctx)),
                    lockstep_step(ctx), !ctx.lockstep());
}
/// The controller's uuv/depth_setpoint observations are stamped with the state they answer:
/// no future window.
inline SetpointInput setpoint_input(const Context& ctx, bool advance_lost) {
  return SetpointInput(
      "uuv/depth_setpoint",
      guard::SetpointGuard(guard::Envelope::from_vehicle(ctx.vehicle), time_rules(ctx)),
      advance_lost ? lockstep_step(ctx) : 0, !ctx.lockstep());
}
inline CommandInput command_input(const Context& ctx) {
  return CommandInput(
      "uuv/thrust_command",
      guard::CommandGuard(guard::Envelope::from_vehicle(ctx.vehicle), time_rules(ctx)),
      lockstep_step(ctx), !ctx.lockstep());
}

/// Takes every sample of `sub` (a reader with the service's vehicle filter,
/// service::vehicle_reader), keeps those `in` accepts at `now_ns` and calls fn(stack sample)
/// for each (rejections are counted and logged by `in`).
template <class Sub, class Msg, class In, class F>
void take_guarded(Sub& sub, std::vector<Msg>& buf, std::vector<dds::SampleMeta>& meta, In& in,
                  Nanos now_ns, spdlog::logger& log, F&& fn) {
  buf.clear();
  meta.clear();
  sub.take_all(buf, meta);
  for (std::size_t i = 0; i < buf.size(); ++i) {
    const auto x = dds::from_msg(buf[i]);
    if (in.check(x, meta[i], now_ns, log) == Input::kAccepted) fn(x);
  }
}

/// Takes every sample of `sub` (a reader with the service's vehicle filter) and calls
/// fn(stack sample) for each (command_state topics: goals and statuses are checked by the
/// stack itself).
template <class Sub, class Msg, class F>
void take_each(Sub& sub, std::vector<Msg>& buf, F&& fn) {
  buf.clear();
  sub.take_all(buf);
  for (const auto& m : buf) fn(dds::from_msg(m));
}

}  // namespace uuv::service
