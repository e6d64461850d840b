#include "uuv/guard/input_guard.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uuv::guard {
namespace {

Verdict reject(Reason r, const char* detail) noexcept { return Verdict{false, r, detail}; }

bool finite(double x) noexcept { return std::isfinite(x); }

/// Stale / future rule of TimeRules; `extra_future_ns` widens the future window.
Verdict check_time(const TimeRules& t, Nanos stamp_ns, Nanos now_ns, Nanos extra_future_ns,
                   const char* stale_detail, const char* future_detail) noexcept {
  // Integer nanoseconds; garbage stamps (INT64_MIN / INT64_MAX) must not overflow.
  using L = std::numeric_limits<Nanos>;
  if (now_ns > L::min() + t.max_age_ns && stamp_ns < now_ns - t.max_age_ns)
    return reject(Reason::kStale, stale_detail);
  const Nanos window = t.max_future_ns + extra_future_ns;
  if (now_ns < L::max() - window && stamp_ns > now_ns + window)
    return reject(Reason::kFuture, future_detail);
  return {};
}

Verdict finish(Counters& c, const Verdict& v) noexcept {
  if (v.ok) {
    c.add_accepted();
  } else {
    c.add(v.reason);
  }
  return v;
}

}  // namespace

const char* to_string(Reason r) noexcept {
  switch (r) {
    case Reason::kNonFinite:
      return "non_finite";
    case Reason::kEnvelope:
      return "envelope";
    case Reason::kSequence:
      return "sequence";
    case Reason::kStale:
      return "stale";
    case Reason::kFuture:
      return "future";
    case Reason::kInnovation:
      return "innovation";
    case Reason::kCount:
      break;
  }
  return "unknown";
}

std::uint64_t Counters::total() const noexcept {
  std::uint64_t t = 0;
  for (auto n : n_) t += n;
  return t;
}

Envelope Envelope::from_vehicle(const core::VehicleParams& v) noexcept {
  // Model a z'' + b z'|z'| + N = u + d [Eq. 9/88], parameters within the intervals of
  // Eqs. 89-92: a in [a - da, a + da], b in [b - db, b + db], |N - N^| <= dN, |d| <= D.
  const auto& m = v.model;
  const auto& q = v.uncertainty;
  const double u_max = std::max(std::fabs(v.limits.low_n), std::fabs(v.limits.high_n));
  const double f_max = u_max + std::fabs(m.N_n) + std::fabs(q.delta_N_n) + std::fabs(q.D_n);
  const double b_lo = std::max(m.b_kg_per_m - q.delta_b_kg_per_m, 1e-3 * m.b_kg_per_m);
  const double b_hi = m.b_kg_per_m + q.delta_b_kg_per_m;
  const double a_lo = std::max(m.a_kg - q.delta_a_kg, 1e-3 * m.a_kg);
  Envelope e;
  e.min_depth_m = -kSurfaceMargin;
  e.max_depth_m = v.max_depth_m + std::max(1.0, 0.05 * v.max_depth_m);
  const double v_terminal = std::sqrt(f_max / b_lo);  // b v^2 = f at rest of z''
  e.max_speed_mps = kSpeedFactor * v_terminal;
  e.max_accel_mps2 = kAccelFactor * (f_max + b_hi * e.max_speed_mps * e.max_speed_mps) / a_lo;
  const double tol_lo = kForceTolerance * std::max(1.0, std::fabs(v.limits.low_n));
  const double tol_hi = kForceTolerance * std::max(1.0, std::fabs(v.limits.high_n));
  e.force_low_n = v.limits.low_n - tol_lo;
  e.force_high_n = v.limits.high_n + tol_hi;
  return e;
}

// ---- WriterTable -------------------------------------------------------------------------

WriterTable::Record* WriterTable::find(const WriterId& w) noexcept {
  for (auto& r : rec_)
    if (r.used && r.id == w) return &r;
  return nullptr;
}

WriterTable::Record& WriterTable::find_or_add(const WriterId& w, Nanos now_ns) noexcept {
  if (Record* r = find(w)) return *r;
  Record* slot = &rec_[0];
  for (auto& r : rec_) {
    if (!r.used) {
      slot = &r;
      break;
    }
    if (r.last_heard_ns < slot->last_heard_ns) slot = &r;  // least recently heard from
  }
  *slot = Record{};
  slot->used = true;
  slot->id = w;
  slot->last_heard_ns = now_ns;
  return *slot;
}

std::size_t WriterTable::size() const noexcept {
  return static_cast<std::size_t>(
      std::count_if(rec_.begin(), rec_.end(), [](const Record& r) { return r.used; }));
}

Verdict WriterTable::check(const WriterId& w, std::uint64_t seq, Nanos stamp_ns,
                           Nanos back_window_ns, Nanos restart_after_ns, Nanos now_ns) noexcept {
  Record& r = find_or_add(w, now_ns);
  const Nanos silent = now_ns - r.last_heard_ns;
  r.last_heard_ns = std::max(r.last_heard_ns, now_ns);
  if (!r.has_accepted) return {};
  const bool out_of_order = seq <= r.last_seq || stamp_ns < r.last_stamp_ns - back_window_ns;
  if (!out_of_order) return {};
  if (silent >= restart_after_ns) {
    // Restarted writer (same GUID, seq from 1 again, or its clock reset): forget its history.
    r.has_accepted = false;
    r.last_seq = 0;
    r.last_stamp_ns = 0;
    ++restarts_;
    return {};
  }
  if (seq == r.last_seq)
    return reject(Reason::kSequence, "seq repeats this writer's last accepted seq (duplicate)");
  if (seq < r.last_seq)
    return reject(Reason::kSequence, "seq went back for this writer (replayed or reordered)");
  return reject(Reason::kSequence, "stamp_ns went back for this writer (time travel)");
}

void WriterTable::heard(const WriterId& w, Nanos now_ns) noexcept {
  Record& r = find_or_add(w, now_ns);
  r.last_heard_ns = std::max(r.last_heard_ns, now_ns);
}

void WriterTable::accept(const WriterId& w, std::uint64_t seq, Nanos stamp_ns) noexcept {
  Record* r = find(w);
  if (r == nullptr) return;
  if (!r->has_accepted || stamp_ns > r->last_stamp_ns) r->last_stamp_ns = stamp_ns;
  r->has_accepted = true;
  r->last_seq = seq;
}

// ---- StateGuard --------------------------------------------------------------------------

Verdict StateGuard::check(const stack::StateSample& s, const WriterId& w, Nanos now_ns) noexcept {
  const Verdict v = check_values(s);
  if (!v.ok) {
    writers_.heard(w, now_ns);  // alive: a restart is detected on silence, not on bad values
    return finish(counters_, v);
  }
  return check_order(s, w, now_ns);
}

Verdict StateGuard::check_values(const stack::StateSample& s) noexcept {
  // 1. finite: every double of the sample.
  if (!finite(s.depth_m)) return reject(Reason::kNonFinite, "depth_m is not finite");
  if (!finite(s.velocity_mps)) return reject(Reason::kNonFinite, "velocity_mps is not finite");
  if (!finite(s.accel_mps2)) return reject(Reason::kNonFinite, "accel_mps2 is not finite");
  for (double x : s.pose_m_rad)
    if (!finite(x)) return reject(Reason::kNonFinite, "pose_m_rad is not finite");
  for (double x : s.twist_mps_rps)
    if (!finite(x)) return reject(Reason::kNonFinite, "twist_mps_rps is not finite");
  // 2. physical envelope.
  if (s.depth_m < env_.min_depth_m)
    return reject(Reason::kEnvelope, "depth_m above the surface margin");
  if (s.depth_m > env_.max_depth_m)
    return reject(Reason::kEnvelope, "depth_m below operation.max_depth + margin");
  if (std::fabs(s.velocity_mps) > env_.max_speed_mps)
    return reject(Reason::kEnvelope, "|velocity_mps| above the envelope's max speed");
  if (std::fabs(s.accel_mps2) > env_.max_accel_mps2)
    return reject(Reason::kEnvelope, "|accel_mps2| above the envelope's max acceleration");
  return {};
}

Verdict StateGuard::check_order(const stack::StateSample& s, const WriterId& w,
                                Nanos now_ns) noexcept {
  // 3. per-writer order.
  Verdict v = writers_.check(w, s.seq, s.stamp_ns, 0, time_.restart_after(), now_ns);
  if (!v.ok) return finish(counters_, v);
  // 4./5. stamp against the receiver's clock.
  v = check_time(time_, s.stamp_ns, now_ns, 0, "stamp_ns older than max_age (stale state)",
                 "stamp_ns later than now + max_future (state from the future)");
  if (!v.ok) return finish(counters_, v);
  // 6. innovation against the last accepted state; a track without an accepted state for
  // max_age is stale and re-acquired by this sample.
  const bool track_fresh =
      track_ && now_ns - t0_ <= time_.max_age_ns && s.stamp_ns - t0_ <= time_.max_age_ns;
  if (gate_.enabled && track_fresh) {
    const double dt = stack::to_s(s.stamp_ns - t0_);
    const double adt = std::fabs(dt);
    const double A = env_.max_accel_mps2;
    const double z_pred = z0_ + v0_ * dt;  // kinematic prediction, |z''| <= A (Eq. 9/88)
    const double z_win =
        gate_.position_tolerance_m + gate_.velocity_tolerance_mps * adt + 0.5 * A * adt * adt;
    if (std::fabs(s.depth_m - z_pred) > z_win)
      return finish(counters_,
                    reject(Reason::kInnovation,
                           "depth_m disagrees with the prediction from the last accepted state"));
    if (std::fabs(s.velocity_mps - v0_) > gate_.velocity_tolerance_mps + A * adt)
      return finish(
          counters_,
          reject(Reason::kInnovation,
                 "velocity_mps disagrees with the prediction from the last accepted state"));
  }
  if (!track_fresh) ++acquisitions_;
  writers_.accept(w, s.seq, s.stamp_ns);
  // The track follows the newest accepted state (a late sample of another writer does not
  // move it back in time).
  if (!track_fresh || s.stamp_ns >= t0_) {
    track_ = true;
    z0_ = s.depth_m;
    v0_ = s.velocity_mps;
    t0_ = s.stamp_ns;
  }
  return finish(counters_, {});
}

// ---- SetpointGuard -----------------------------------------------------------------------

Verdict SetpointGuard::check(const stack::SetpointSample& s, const WriterId& w,
                             Nanos now_ns) noexcept {
  const Verdict v = check_values(s);
  if (!v.ok) {
    writers_.heard(w, now_ns);
    return finish(counters_, v);
  }
  return check_order(s, w, now_ns);
}

Verdict SetpointGuard::check_values(const stack::SetpointSample& s) noexcept {
  const auto& p = s.sp;
  if (!finite(p.depth_m)) return reject(Reason::kNonFinite, "sp.depth_m is not finite");
  if (!finite(p.velocity_mps)) return reject(Reason::kNonFinite, "sp.velocity_mps is not finite");
  if (!finite(p.accel_mps2)) return reject(Reason::kNonFinite, "sp.accel_mps2 is not finite");
  if (!finite(p.thrust_n)) return reject(Reason::kNonFinite, "sp.thrust_n is not finite");
  if (p.depth_m < env_.min_depth_m)
    return reject(Reason::kEnvelope, "sp.depth_m above the surface margin");
  if (p.depth_m > env_.max_depth_m)
    return reject(Reason::kEnvelope, "sp.depth_m below operation.max_depth + margin");
  if (std::fabs(p.velocity_mps) > env_.max_speed_mps)
    return reject(Reason::kEnvelope, "|sp.velocity_mps| above the envelope's max speed");
  if (std::fabs(p.accel_mps2) > env_.max_accel_mps2)
    return reject(Reason::kEnvelope, "|sp.accel_mps2| above the envelope's max acceleration");
  if (p.thrust_n < env_.force_low_n || p.thrust_n > env_.force_high_n)
    return reject(Reason::kEnvelope, "sp.thrust_n outside thrust.limits");
  if (s.valid_until_ns < s.stamp_ns)
    return reject(Reason::kEnvelope, "valid_until_ns before stamp_ns");
  return {};
}

Verdict SetpointGuard::check_order(const stack::SetpointSample& s, const WriterId& w,
                                   Nanos now_ns) noexcept {
  Verdict v = writers_.check(w, s.seq, s.stamp_ns, 0, time_.restart_after(), now_ns);
  if (!v.ok) return finish(counters_, v);
  v = check_time(time_, s.stamp_ns, now_ns, 0, "stamp_ns older than max_age (stale setpoint)",
                 "stamp_ns later than now + max_future (setpoint from the future)");
  if (!v.ok) return finish(counters_, v);
  writers_.accept(w, s.seq, s.stamp_ns);
  return finish(counters_, {});
}

// ---- CommandGuard ------------------------------------------------------------------------

Verdict CommandGuard::check(const stack::ThrustSample& c, const WriterId& w,
                            Nanos now_ns) noexcept {
  const Verdict v = check_values(c);
  if (!v.ok) {
    writers_.heard(w, now_ns);
    return finish(counters_, v);
  }
  return check_order(c, w, now_ns);
}

Verdict CommandGuard::check_values(const stack::ThrustSample& c) noexcept {
  if (!finite(c.heave_force_n)) return reject(Reason::kNonFinite, "heave_force_n is not finite");
  if (!finite(c.s_mps)) return reject(Reason::kNonFinite, "s_mps is not finite");
  if (c.heave_force_n < env_.force_low_n)
    return reject(Reason::kEnvelope, "heave_force_n below thrust.limits.low");
  if (c.heave_force_n > env_.force_high_n)
    return reject(Reason::kEnvelope, "heave_force_n above thrust.limits.high");
  return {};
}

Verdict CommandGuard::check_order(const stack::ThrustSample& c, const WriterId& w,
                                  Nanos now_ns) noexcept {
  Verdict v = writers_.check(w, c.seq, c.stamp_ns, 0, time_.restart_after(), now_ns);
  if (!v.ok) return finish(counters_, v);
  v = check_time(time_, c.stamp_ns, now_ns, 0, "stamp_ns older than max_age (stale command)",
                 "stamp_ns later than now + max_future (command from the future)");
  if (!v.ok) return finish(counters_, v);
  writers_.accept(w, c.seq, c.stamp_ns);
  return finish(counters_, {});
}

// ---- RejectLog ---------------------------------------------------------------------------

bool RejectLog::should_log(Reason r, Nanos now_ns) noexcept {
  const auto i = static_cast<std::size_t>(r);
  if (i >= kReasonCount) return false;
  if (!ever_[i] || now_ns - last_[i] >= period_ || now_ns < last_[i]) {
    ever_[i] = true;
    last_[i] = now_ns;
    shown_[i] = pending_[i];
    pending_[i] = 0;
    return true;
  }
  ++pending_[i];
  return false;
}

std::uint64_t RejectLog::suppressed(Reason r) const noexcept {
  const auto i = static_cast<std::size_t>(r);
  return i < kReasonCount ? shown_[i] : 0;
}

const char* check_plan(const Envelope& env, const stack::PlanMessage& p) noexcept {
  for (int i = 0; i < p.piece_count; ++i) {
    const core::DepthPlan& plan = p.pieces[static_cast<std::size_t>(i)].plan;
    const double target = plan.target();
    if (target < env.min_depth_m || target > env.max_depth_m)
      return "pieces[].target_depth_m outside the depth envelope";
    for (int j = 0; j < plan.segment_count(); ++j) {
      const core::Arc& a = plan.segment(j);
      if (a.z_start_m < env.min_depth_m || a.z_start_m > env.max_depth_m)
        return "pieces[].arcs[].z_start_m outside the depth envelope";
      const double low =
          env.force_low_n - Envelope::kForceTolerance * std::max(1.0, std::fabs(env.force_low_n));
      const double high =
          env.force_high_n + Envelope::kForceTolerance * std::max(1.0, std::fabs(env.force_high_n));
      if (a.thrust_n < low || a.thrust_n > high)
        return "pieces[].arcs[].thrust_n outside thrust.limits";
    }
  }
  return nullptr;
}

}  // namespace uuv::guard
