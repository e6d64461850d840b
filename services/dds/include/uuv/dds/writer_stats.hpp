// Who wrote what a reader received: samples per writer (DDS writer GUID), owner switches and
// the longest gap between consecutive samples. The command consumers (driver, simulator)
// report it as "commands_by_writer", so a test can assert that a foreign or weaker writer's
// samples never reached them and a hot-standby handover can be measured.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "uuv/dds/subscriber.hpp"

namespace uuv::dds {

/// The GUID as 32 hex digits (participant prefix 24, entity id 8).
inline std::string to_hex(const WriterGuid& g) {
  std::string out;
  char b[3];
  for (auto byte : g) {
    std::snprintf(b, sizeof b, "%02x", static_cast<unsigned>(byte));
    out += b;
  }
  return out;
}

class WriterStats {
 public:
  /// One received sample of `writer`, received at `t_ns` (any monotonic or wall clock).
  void add(const WriterGuid& writer, int64_t t_ns) {
    ++count_[writer];
    if (!have_last_) first_ns_ = t_ns;
    if (have_last_) {
      max_gap_ns_ = std::max(max_gap_ns_, t_ns - last_ns_);
      if (writer != last_writer_) ++switches_;
    }
    have_last_ = true;
    last_ns_ = t_ns;
    last_writer_ = writer;
  }

  std::size_t writers() const { return count_.size(); }
  uint64_t switches() const { return switches_; }
  int64_t max_gap_ns() const { return max_gap_ns_; }

  /// {"samples": {"<guid hex>": n, ...}, "writers": k, "switches": s, "max_gap_ms": g,
  ///  "first_ns": t of the first sample (the clock add() was given; null: none)}
  nlohmann::json to_json() const {
    nlohmann::json by = nlohmann::json::object();
    for (const auto& [w, n] : count_) by[to_hex(w)] = n;
    return {{"samples", by},
            {"writers", count_.size()},
            {"switches", switches_},
            {"max_gap_ms", static_cast<double>(max_gap_ns_) / 1e6},
            {"first_ns", have_last_ ? nlohmann::json(first_ns_) : nlohmann::json()}};
  }

 private:
  std::map<WriterGuid, uint64_t> count_;
  bool have_last_ = false;
  int64_t first_ns_ = 0, last_ns_ = 0;
  WriterGuid last_writer_{};
  uint64_t switches_ = 0;
  int64_t max_gap_ns_ = 0;
};

}  // namespace uuv::dds
