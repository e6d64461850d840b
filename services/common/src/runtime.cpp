// Clocks, the periodic loop, the stall detector, the endpoint rules and the report.
#include "uuv/service/runtime.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <thread>

#include "uuv/dds/signals.hpp"

namespace uuv::service {

Nanos wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

Nanos mono_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// ---- Rate ---------------------------------------------------------------------------------

Rate::Rate(Nanos period_ns, TimePoint start)
    : last_(start), period_(std::chrono::nanoseconds(period_ns)) {}

void Rate::advance(TimePoint now) {
  last_ += period_;
  ++ticks_;
  if (now > last_ + period_) {
    ++overruns_;
    last_ = now;  // resynchronise instead of bursting to catch up
  }
}

bool Rate::sleep() {
  const TimePoint d = due();
  if (std::chrono::steady_clock::now() < d) std::this_thread::sleep_until(d);
  advance(std::chrono::steady_clock::now());
  return !stop_requested();
}

// ---- StallDetector --------------------------------------------------------------------------

StallDetector::StallDetector(Nanos warn_after_ns, Nanos fail_after_ns, Nanos now_ns)
    : warn_(std::max<Nanos>(1, warn_after_ns)),
      fail_(std::max<Nanos>(0, fail_after_ns)),
      last_(now_ns),
      next_warn_(now_ns + warn_) {}

void StallDetector::progress(Nanos now_ns) {
  last_ = now_ns;
  next_warn_ = now_ns + warn_;
  failed_ = false;
}

StallDetector::Verdict StallDetector::check(Nanos now_ns) {
  if (fail_ > 0 && !failed_ && now_ns - last_ >= fail_) {
    failed_ = true;
    return Verdict::Fail;
  }
  if (now_ns >= next_warn_) {
    ++warnings_;
    next_warn_ = now_ns + warn_;
    return Verdict::Warn;
  }
  return Verdict::Ok;
}

bool StallDetector::check_and_log(Nanos now_ns, spdlog::logger& log, const std::string& what) {
  const Verdict v = check(now_ns);
  const double s = 1e-9 * static_cast<double>(stalled_for(now_ns));
  if (v == Verdict::Warn) log.warn("stalled for {:.1f} s: {}", s, what);
  if (v != Verdict::Fail) return false;
  log.error("stalled for {:.1f} s (the bound is {:g} s): {}; giving up", s,
            1e-9 * static_cast<double>(fail_), what);
  return true;
}

// ---- endpoint rules -------------------------------------------------------------------------

dds::EndpointOptions periodic_endpoint(const Context& ctx, dds::Role role,
                                       bool writes_in_listener) {
  dds::EndpointOptions o;
  const std::chrono::nanoseconds d(ctx.deadline_ns());
  o.deadline = d;
  if (ctx.clock == Clock::Lockstep) {
    o.qos = dds::QosClass::kPeriodicLockstep;
    // Neither side has a deadline: the stall detection is service::StallDetector's, and
    // Fast DDS 2.9 restarts an endpoint's deadline timer on every sample (DataWriterImpl /
    // DataReaderImpl: cancel_timer + restart_timer), which wakes the participant's event
    // thread - two context switches per sample on the lockstep loop's hot path. A reader that
    // requests a deadline (the profile's 1 s) does not match these writers: lockstep readers
    // request none (here, monitor_endpoint, uuv_bag, uuv_goal).
    o.deadline = dds::kNoDeadline;
    if (role == dds::Role::kWriter && writes_in_listener) o.history_depth = 4096;
  }
  if (role == dds::Role::kReader) o.vehicle_id = ctx.vehicle_id;
  return o;
}

dds::EndpointOptions vehicle_reader(const Context& ctx, dds::EndpointOptions o) {
  o.vehicle_id = ctx.vehicle_id;
  return o;
}

dds::EndpointOptions status_endpoint(const Context& ctx) {
  dds::EndpointOptions o;
  if (ctx.clock == Clock::Lockstep) o.deadline = dds::kNoDeadline;
  return o;
}

dds::EndpointOptions monitor_endpoint(const Context& ctx, int samples_per_step) {
  dds::EndpointOptions o;
  o.deadline = dds::kNoDeadline;
  if (ctx.clock == Clock::Lockstep) {
    o.qos = dds::QosClass::kPeriodicLockstep;
    // KEEP_ALL on both sides (profiles.xml): a monitor that lags loses nothing, it
    // back-pressures the loop. Its reader keeps the profile's 32 samples per instance per
    // sample a step brings (the generator writes up to lead + 1 setpoints per state).
    if (samples_per_step > 1) o.history_depth = 32 * samples_per_step;
  }
  o.vehicle_id = ctx.vehicle_id;
  return o;
}

// ---- Report ---------------------------------------------------------------------------------

Report::Report(const Context& ctx) : Report(ctx.name, ctx.clock, ctx.rate_hz) {
  if (ctx.started_mono_ns != 0) started_ns_ = ctx.started_mono_ns;
}

Report::Report(std::string service, Clock clock, double rate_hz)
    : service_(std::move(service)), clock_(clock), rate_hz_(rate_hz), started_ns_(mono_ns()) {}

void Report::input(const std::string& topic) {
  if (!rejected_.contains(topic)) rejected_[topic] = nlohmann::json::object();
}

void Report::rejected(const std::string& topic, const std::string& reason, std::uint64_t n) {
  input(topic);
  if (n > 0) rejected_[topic][reason] = n;
}

void Report::stop_clock() { stopped_ns_ = mono_ns(); }

namespace {

std::uint64_t sum(const std::vector<std::function<std::uint64_t()>>& counters) {
  std::uint64_t total = 0;
  for (const auto& count : counters) total += count();
  return total;
}

}  // namespace

void Report::freeze_deadlines() {
  frozen_offered_ = sum(offered_);
  frozen_requested_ = sum(requested_);
  frozen_ = true;
}

nlohmann::json Report::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  const Nanos end = stopped_ns_ != 0 ? stopped_ns_ : mono_ns();
  j["service"] = service_;
  j["clock"] = to_string(clock_);
  j["rate_hz"] = rate_hz_;
  j["duration_s"] = 1e-9 * static_cast<double>(end - started_ns_);
  j["cpu_s"] = cpu_seconds();
  j["rss_bytes"] = resident_bytes();
  const std::uint64_t offered_now = sum(offered_);
  const std::uint64_t requested_now = sum(requested_);
  const std::uint64_t offered = frozen_ ? frozen_offered_ : offered_now;
  const std::uint64_t requested = frozen_ ? frozen_requested_ : requested_now;
  j["deadline_misses"] = offered + requested;
  j["deadline_missed_offered"] = offered;
  j["deadline_missed_requested"] = requested;
  j["deadline_missed_total_at_exit"] = offered_now + requested_now;
  j["rejected_inputs"] = rejected_;
  for (auto it = fields_.begin(); it != fields_.end(); ++it)
    if (!j.contains(it.key())) j[it.key()] = it.value();
  return j;
}

bool Report::write(const std::string& path, spdlog::logger& log) const {
  if (path.empty()) return true;
  std::ofstream f(path);
  if (f) f << to_json().dump(2) << '\n';
  if (!f) {
    log.error("cannot write the report {}", path);
    return false;
  }
  return true;
}

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

long resident_bytes() {
  std::ifstream f("/proc/self/statm");
  long pages = 0, rss = 0;
  f >> pages >> rss;
  return rss * sysconf(_SC_PAGESIZE);
}

}  // namespace uuv::service

namespace uuv::service {

void SpeedMeter::on_state(Nanos stamp_ns, Nanos mono_now_ns) {
  if (n_++ == 0) {
    first_stamp_ = stamp_ns;
    first_mono_ = mono_now_ns;
  }
  last_stamp_ = std::max(last_stamp_, stamp_ns);
  last_mono_ = mono_now_ns;
}

std::string SpeedMeter::text() const {
  char b[160];
  std::snprintf(b, sizeof b, "%.2f s simulated in %.2f s wall time = %.1fx real time", sim_s(),
                wall_s(), speed());
  return b;
}

void SpeedMeter::report(Report& rep) const {
  rep["sim_time_s"] = sim_s();
  rep["sim_wall_s"] = wall_s();
  rep["speed_x"] = speed();
}

}  // namespace uuv::service
