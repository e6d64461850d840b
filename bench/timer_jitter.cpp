// The machine's own floor for deadline misses: one thread wakes on an absolute 1/rate grid
// (clock_nanosleep, CLOCK_MONOTONIC) for --duration seconds, optionally under SCHED_FIFO,
// and reports how late it woke (p50, p99, p99.9, max) and how many ticks were later than
// --late-us. A periodic DDS stream with deadline D and period T can only be on time if its
// publisher wakes within D - T of its tick, so with --late-us = D - T this counts the
// deadline misses that no software above the kernel can avoid on this machine (a
// non-preemptible kernel - PREEMPT_NONE - or a virtual machine whose vCPU is descheduled).
//
//   bench_timer_jitter --rate 1000 --duration 60 --late-us 1500 --rt-priority 80 --report j.json
#include <time.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "uuv/service/realtime.hpp"

int main(int argc, char** argv) {
  CLI::App app{"timer wake-up lateness on this machine (the floor of deadline misses)"};
  double rate = 1000, duration = 10, late_us = 1500;
  int rt_priority = 0;
  std::string report;
  app.add_option("--rate", rate, "ticks per second")->check(CLI::Range(1.0, 10000.0));
  app.add_option("--duration", duration, "seconds")->check(CLI::Range(0.1, 3600.0));
  app.add_option("--late-us", late_us, "count ticks woken later than this [us]")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--rt-priority", rt_priority, "SCHED_FIFO priority (0 = normal)")
      ->check(CLI::Range(0, 99));
  app.add_option("--report", report, "JSON result");
  CLI11_PARSE(app, argc, argv);
  if (rt_priority > 0) {
    if (const std::string why = uuv::service::apply_realtime(rt_priority); !why.empty()) {
      std::fprintf(stderr, "bench_timer_jitter: --rt-priority %d: %s\n", rt_priority, why.c_str());
      return 1;
    }
  }
  const long period_ns = static_cast<long>(1e9 / rate);
  const auto n = static_cast<std::size_t>(duration * rate);
  std::vector<double> late(n);
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  std::size_t over = 0;
  for (std::size_t i = 0; i < n; ++i) {
    next.tv_nsec += period_ns;
    while (next.tv_nsec >= 1'000'000'000L) {
      next.tv_nsec -= 1'000'000'000L;
      ++next.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    late[i] = 1e6 * static_cast<double>(now.tv_sec - next.tv_sec) +
              1e-3 * static_cast<double>(now.tv_nsec - next.tv_nsec);
    if (late[i] > late_us) ++over;
  }
  std::vector<double> s = late;
  std::sort(s.begin(), s.end());
  auto pct = [&](double p) {
    return s[std::min(n - 1, static_cast<std::size_t>(p * static_cast<double>(n - 1) + 0.5))];
  };
  std::printf(
      "timer %g Hz %g s: wake-up late p50 %.1f us  p99 %.1f us  p99.9 %.1f us  max %.1f us; "
      "%zu ticks later than %g us\n",
      rate, duration, pct(0.5), pct(0.99), pct(0.999), s.back(), over, late_us);
  if (!report.empty()) {
    std::ofstream f(report);
    f << "{\"rate_hz\": " << rate << ", \"late_us\": {\"p50\": " << pct(0.5)
      << ", \"p99\": " << pct(0.99) << ", \"p999\": " << pct(0.999) << ", \"max\": " << s.back()
      << "}, \"late_limit_us\": " << late_us << ", \"ticks\": " << n << ", \"ticks_late\": " << over
      << "}\n";
  }
  return 0;
}
