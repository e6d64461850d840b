// State-to-command latency statistics of the simulator: a fixed 1 us histogram (0..100 ms,
// allocated once, so recording never allocates) plus the exact maximum. Percentiles are the
// centre of the bin holding the p-th sample (1 us resolution); a percentile that falls beyond
// 100 ms reports the exact maximum.
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

namespace uuv::sim {

class LatencyStats {
 public:
  static constexpr std::size_t kBins = 100'000;  ///< 1 us bins up to 100 ms

  LatencyStats() : bins_(kBins, 0) {}

  void add(double us) noexcept {
    if (!std::isfinite(us) || us < 0) us = 0;
    ++count_;
    max_us_ = std::max(max_us_, us);
    const auto i = static_cast<std::size_t>(us);
    if (i < kBins) {
      ++bins_[i];
    } else {
      ++overflow_;
    }
  }

  std::uint64_t count() const noexcept { return count_; }
  double max_us() const noexcept { return count_ ? max_us_ : NAN; }

  /// p in [0, 1]; NaN without samples.
  double percentile(double p) const noexcept {
    if (count_ == 0) return NAN;
    const auto rank = std::max<std::uint64_t>(
        1, static_cast<std::uint64_t>(std::ceil(p * static_cast<double>(count_))));
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < kBins; ++i) {
      seen += bins_[i];
      if (seen >= rank) return std::min(static_cast<double>(i) + 0.5, max_us_);
    }
    return max_us_;
  }

 private:
  std::vector<std::uint32_t> bins_;
  std::uint64_t count_ = 0, overflow_ = 0;
  double max_us_ = 0;
};

/// Wall time from writing state seq to taking the first command that answers it
/// (state_seq), for states k >= kSkipSteps; a ring of the last 1024 states sent.
class AnswerLatency : public LatencyStats {
 public:
  static constexpr std::uint64_t kSkipSteps = 10;  ///< first states excluded
  void sent(std::uint64_t seq) noexcept { ring_[seq % ring_.size()] = {seq, Clock::now(), false}; }
  void answered(std::uint64_t seq) noexcept {
    Sent& s = ring_[seq % ring_.size()];
    if (seq == 0 || s.seq != seq || s.answered) return;
    s.answered = true;
    if (seq > kSkipSteps)
      add(std::chrono::duration<double, std::micro>(Clock::now() - s.at).count());
  }
  /// {p50, p99, max, count} [us] (report key latency_us; null without samples).
  nlohmann::json to_json() const {
    return {{"p50", percentile(0.50)},
            {"p99", percentile(0.99)},
            {"max", max_us()},
            {"count", count()}};
  }

 private:
  using Clock = std::chrono::steady_clock;
  struct Sent {
    std::uint64_t seq = 0;
    Clock::time_point at{};
    bool answered = true;
  };
  std::array<Sent, 1024> ring_{};
};

/// Where a lockstep step's wall time goes, seen from the state writer: step_us = from one
/// state write to the next (the whole step: round trip + simulator), write_us = inside the
/// write (> a few us: KEEP_ALL back-pressure from a lagging reader), both after kSkipSteps.
class StepTimes {
 public:
  using Clock = std::chrono::steady_clock;
  void wrote(Clock::time_point begin, Clock::time_point end) noexcept {
    if (++n_ > AnswerLatency::kSkipSteps) {
      step_.add(std::chrono::duration<double, std::micro>(begin - last_).count());
      write_.add(std::chrono::duration<double, std::micro>(end - begin).count());
    }
    last_ = begin;
  }
  /// {p50, p99, max, count} [us] of one series (report keys step_us, state_write_us).
  static nlohmann::json to_json(const LatencyStats& x) {
    return {{"p50", x.percentile(0.50)},
            {"p99", x.percentile(0.99)},
            {"max", x.max_us()},
            {"count", x.count()}};
  }
  nlohmann::json step_json() const { return to_json(step_); }
  nlohmann::json write_json() const { return to_json(write_); }

 private:
  LatencyStats step_, write_;
  std::uint64_t n_ = 0;
  Clock::time_point last_{};
};

}  // namespace uuv::sim
