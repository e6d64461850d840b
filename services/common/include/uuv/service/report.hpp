// The one JSON report of every service (nlohmann-json; strings are escaped, non-finite
// numbers become null). Shared schema, then the service's own fields:
//
//   { "service": "controller", "clock": "lockstep", "rate_hz": 100,
//     "duration_s": 12.3, "cpu_s": 0.8, "rss_bytes": 12345678,
//     "deadline_misses": 0,                       // offered + requested (below)
//     "deadline_missed_offered": 0,               // the counted writers' misses
//     "deadline_missed_requested": 0,             // the counted readers' misses
//     "deadline_missed_total_at_exit": 0,         // both, read when the report is built
//     "rejected_inputs": {"uuv/vehicle_state": {"non_finite": 3, "stale": 1}},
//     ... service fields (states, commands, modes, legs, ...) }
//
//   Report rep(ctx);                       // the duration runs from here
//   rep["states"] = n;                     // service fields (nlohmann::json values)
//   rep.input("uuv/vehicle_state");        // a guarded input: listed even with no rejection
//   rep.rejected("uuv/vehicle_state", "stale", 4);
//   rep.count_offered(writer);             // deadline counters, read at freeze or build
//   rep.count_requested(reader);
//   rep.freeze_deadlines();                // e.g. after each answered state: the shutdown's
//                                          // misses then show only in ..._total_at_exit
//   rep.write(path, *ctx.log);             // "" = no report; errors are logged, not thrown
#pragma once

#include <spdlog/logger.h>

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "uuv/service/clock.hpp"

namespace uuv::service {

struct Context;

class Report {
 public:
  explicit Report(const Context& ctx);
  Report(std::string service, Clock clock, double rate_hz);

  /// A service field (created as null on first use).
  nlohmann::json& operator[](const std::string& key) { return fields_[key]; }
  nlohmann::json& fields() { return fields_; }

  /// Declares a guarded input topic (it appears in rejected_inputs with {} when clean).
  void input(const std::string& topic);
  /// Sets the count of rejections of `topic` for `reason` (0 keeps the topic listed only).
  void rejected(const std::string& topic, const std::string& reason, std::uint64_t n);
  /// Counts the offered deadline misses of `writer` (anything with offered_deadline_missed());
  /// it must outlive the report's last to_json().
  template <class Writer>
  void count_offered(const Writer& writer) {
    offered_.push_back([&writer] { return writer.offered_deadline_missed(); });
  }
  /// Counts the requested deadline misses of `reader` (requested_deadline_missed()).
  template <class Reader>
  void count_requested(const Reader& reader) {
    requested_.push_back([&reader] { return reader.requested_deadline_missed(); });
  }
  /// Takes the counted endpoints' misses now for deadline_missed_offered / _requested and
  /// deadline_misses; later misses (a shutdown's) show only in deadline_missed_total_at_exit.
  void freeze_deadlines();
  /// Fixes the duration now (else it is taken when the report is built).
  void stop_clock();

  /// The whole report: shared fields first, then the service fields (a service field may
  /// not override a shared one).
  nlohmann::json to_json() const;
  /// Writes to_json() (indented) to `path`; "" writes nothing. Returns false (and logs) on
  /// an I/O error.
  bool write(const std::string& path, spdlog::logger& log) const;

 private:
  std::string service_;
  Clock clock_;
  double rate_hz_;
  Nanos started_ns_, stopped_ns_ = 0;
  std::vector<std::function<std::uint64_t()>> offered_;
  std::vector<std::function<std::uint64_t()>> requested_;
  bool frozen_ = false;
  std::uint64_t frozen_offered_ = 0;
  std::uint64_t frozen_requested_ = 0;
  nlohmann::json rejected_ = nlohmann::json::object();
  nlohmann::json fields_ = nlohmann::json::object();
};

/// Process CPU time [s] and resident set size [bytes] of this process.
double cpu_seconds();
long resident_bytes();

}  // namespace uuv::service
