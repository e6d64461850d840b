// Core benchmarks: planning a goal and evaluating a setpoint, against the numerical baseline
// (RK4 of the same phases + bisection on the switching time to 1e-9 s) in the same run.
// Reports median and p99 over repetitions (each repetition = the mean of many calls), the
// ratio baseline/closed-form, and the memory of one plan vs a 1 kHz sampled table.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "numerical_plan.hpp"
#include "uuv/core/trajectory.hpp"

using namespace uuv::core;

namespace {

double p99(const std::vector<double>& v) {
  std::vector<double> s(v);
  std::sort(s.begin(), s.end());
  const auto i = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(s.size()))) - 1;
  return s[std::min(i, s.size() - 1)];
}

void BM_Plan(benchmark::State& st) {
  const DepthModel m;
  TrajectoryOptions o;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<PlanStart> starts(1024);
  std::vector<double> targets(1024);
  for (std::size_t i = 0; i < starts.size(); ++i) {
    starts[i] = {0, 30 * U(rng), 2 * U(rng) - 1};
    targets[i] = 30 * U(rng);
  }
  std::size_t i = 0;
  DepthPlan p;
  for (auto _ : st) {
    const auto e = DepthPlan::compute(m, ForcePair{-45, 58}, o, starts[i], targets[i], p);
    benchmark::DoNotOptimize(e);
    benchmark::DoNotOptimize(p);
    i = (i + 1) & 1023;
  }
}

void BM_Evaluate(benchmark::State& st) {
  DepthPlan p;
  DepthPlan::compute(DepthModel{}, ForcePair{-45, 58}, TrajectoryOptions{}, {}, 8.0, p);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> U(0, 11);
  std::vector<double> ts(4096);
  for (auto& t : ts) t = U(rng);
  std::size_t i = 0;
  for (auto _ : st) {
    const Setpoint s = p.evaluate(ts[i]);
    benchmark::DoNotOptimize(s);
    i = (i + 1) & 4095;
  }
}

void BM_NumericalBaseline(benchmark::State& st) {
  for (auto _ : st) {
    const auto n = uuv::testing::numerical_descent(89, 52, 6, -45, 58, 8.0, 1e-3, 1e-9);
    benchmark::DoNotOptimize(n);
  }
}

// Collects the per-repetition times and prints the summary table at the end.
class Collector : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    std::vector<Run> aggregates;
    for (const auto& r : runs) {
      if (r.run_type == Run::RT_Iteration)
        times_[r.benchmark_name().substr(0, r.benchmark_name().find('/'))].push_back(
            r.GetAdjustedRealTime());
      else
        aggregates.push_back(r);
    }
    if (!aggregates.empty()) ConsoleReporter::ReportRuns(aggregates);
  }
  std::map<std::string, std::vector<double>> times_;
};

}  // namespace

BENCHMARK(BM_Plan)->Repetitions(30)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Evaluate)->Repetitions(30)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_NumericalBaseline)->Repetitions(10)->Iterations(3)->Unit(benchmark::kNanosecond);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  Collector rep;
  benchmark::RunSpecifiedBenchmarks(&rep);
  auto med = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? NAN : v[v.size() / 2];
  };
  std::printf("\n%-22s %14s %14s\n", "benchmark", "median [ns]", "p99 [ns]");
  for (const auto& [name, v] : rep.times_)
    std::printf("%-22s %14.1f %14.1f\n", name.c_str(), med(v), p99(v));
  const double plan = med(rep.times_["BM_Plan"]);
  const double base = med(rep.times_["BM_NumericalBaseline"]);
  // Accuracy of the two: end time difference.
  DepthPlan p;
  DepthPlan::compute(DepthModel{}, ForcePair{-45, 58}, TrajectoryOptions{}, {}, 8.0, p);
  const auto n = uuv::testing::numerical_descent(89, 52, 6, -45, 58, 8.0, 1e-3, 1e-9);
  std::printf(
      "\nbaseline / closed-form plan (median): %.0fx   |t_e closed - t_e numerical| = %.2e s\n",
      base / plan, std::fabs(p.end_time() - n.te));
  const double table_bytes = std::ceil(p.end_time() * 1000.0) * 4 * sizeof(double);
  std::printf("memory: one plan %zu B; 1 kHz table (z,v,a,u) of the 8 m descent %.0f B (%.0fx)\n",
              sizeof(DepthPlan), table_bytes, table_bytes / sizeof(DepthPlan));
  std::printf("targets: plan < 1000 ns: %s; evaluate < 100 ns: %s; ratio >= 1000: %s\n",
              plan < 1000 ? "met" : "MISSED",
              med(rep.times_["BM_Evaluate"]) < 100 ? "met" : "MISSED",
              base / plan >= 1000 ? "met" : "MISSED");
  benchmark::Shutdown();
  return 0;
}
