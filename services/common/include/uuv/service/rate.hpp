// The one periodic loop of the services, and the lockstep stall detector.
#pragma once

#include <spdlog/logger.h>

#include <chrono>
#include <cstdint>
#include <string>

#include "uuv/service/clock.hpp"

namespace uuv::service {

/// Absolute-time periodic ticks on the monotonic clock: tick n is due at start + n*period,
/// so no drift accumulates. A tick reached more than one full period after its due time is
/// an OVERRUN: it is counted and the schedule restarts from that moment (no burst of
/// catch-up ticks).
///
///   Rate rate(ctx.period_ns);
///   while (rate.sleep()) { ... one period of work ... }          // plain loop
///   // or wait for data until the tick is due, then account for it:
///   while (!stop_requested()) { reader.wait(rate.due() - now); ...; if (now >= rate.due())
///   rate.advance(now); }
class Rate {
 public:
  using TimePoint = std::chrono::steady_clock::time_point;
  explicit Rate(Nanos period_ns, TimePoint start = std::chrono::steady_clock::now());

  /// Due time of the next tick.
  TimePoint due() const { return last_ + period_; }
  /// Marks the tick due() as reached at `now`: counts it, and when `now` is more than one
  /// period past due(), counts an overrun and resynchronises (the next tick is now + period).
  void advance(TimePoint now);
  /// Sleeps until due() (returns at once when late), then advance(). Returns false when a
  /// shutdown was requested (SIGINT/SIGTERM or request_stop()).
  bool sleep();

  std::chrono::nanoseconds period() const { return period_; }
  std::uint64_t overruns() const { return overruns_; }
  std::uint64_t ticks() const { return ticks_; }

 private:
  TimePoint last_;  ///< due time of the last tick (start for none)
  std::chrono::nanoseconds period_;
  std::uint64_t overruns_ = 0, ticks_ = 0;
};

/// Lockstep stall DETECTOR: the only thing in a lockstep run that looks at the wall clock,
/// and it decides nothing about data. It logs (the caller does, when check() says Warn) and,
/// after a long bound, tells the service to exit non-zero (Fail). Times are mono_ns().
///
///   StallDetector stall(1 s, 120 s);  ... stall.progress(mono_ns()) on every step ...
///   switch (stall.check(mono_ns())) { case Warn: log; case Fail: log, exit 1; }
class StallDetector {
 public:
  enum class Verdict { Ok, Warn, Fail };
  /// warn_after_ns > 0; fail_after_ns = 0: never fail.
  StallDetector(Nanos warn_after_ns, Nanos fail_after_ns, Nanos now_ns = mono_ns());
  /// Progress was made (a step completed): the stall clock restarts.
  void progress(Nanos now_ns);
  /// Warn once per warn_after while no progress; Fail (once) when no progress for fail_after.
  Verdict check(Nanos now_ns);
  /// check() with the logging every user does: Warn -> "stalled for X s: <what>", Fail ->
  /// an error naming the bound. Returns true on Fail (the caller exits 1).
  bool check_and_log(Nanos now_ns, spdlog::logger& log, const std::string& what);
  /// Time since the last progress.
  Nanos stalled_for(Nanos now_ns) const { return now_ns - last_; }
  std::uint64_t warnings() const { return warnings_; }
  Nanos warn_after() const { return warn_; }
  Nanos fail_after() const { return fail_; }

 private:
  Nanos warn_, fail_, last_, next_warn_;
  std::uint64_t warnings_ = 0;
  bool failed_ = false;
};

}  // namespace uuv::service
