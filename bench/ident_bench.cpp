// uuv_ident's estimation on a 120 s recording at 100 Hz (target < 1 s; median and
// p99 over repetitions). The record: the identify mission (configs/missions/identify.yaml)
// flown by the Seamor with the Bar30-class sensor model and the depth filter, cut to 120 s.
// BM_IdentEstimate = everything uuv_ident computes after reading the file (fit, intervals,
// the measurement-path bias correction, bounds, thrust checks); BM_IdentFitOnly without the
// bias correction. BM_IdentCli (built when uuv_ident is): the whole command
// `uuv_ident REC.mcap --vehicle-id auv1 --vehicle GUESS.yaml -o OUT.yaml --json` as a process
// (start, reading the MCAP with uuv::mcap, the YAML files, estimation, bounds, checks, writing
// the file and the JSON), on a 120 s / 100 Hz recording written once by the project's MCAP
// writer (bench_ident_writer = tests/ident/ident_recording_writer --duration 120). Its time is
// wall time (real time); counter uuv_ident_cpu_ms = the child's own CPU time (user + sys).
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "uuv/config/mission_config.hpp"
#include "uuv/config/vehicle_config.hpp"
#include "uuv/ident/commissioning.hpp"
#include "uuv/ident/estimator.hpp"
#include "uuv/ident/synthetic.hpp"

namespace {

using namespace uuv;

struct Fixture {
  core::VehicleParams v;
  ident::DiveRecord rec;
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x;
    x.v = config::load_vehicle(std::string(UUV_SOURCE_DIR) + "/configs/vehicles/seamor.yaml");
    const auto m =
        config::load_mission(std::string(UUV_SOURCE_DIR) + "/configs/missions/identify.yaml");
    std::vector<ident::Leg> legs;
    for (const auto& l : m.legs) {
      ident::Leg g;
      g.depth_m = l.depth_m;
      g.kind = l.mode == stack::GoalKind::TimeOptimal    ? ident::LegKind::TimeOptimal
               : l.mode == stack::GoalKind::EnergySaving ? ident::LegKind::EnergySaving
                                                         : ident::LegKind::Timed;
      g.arrival_time_s = l.arrival_time_s;
      g.hold_s = l.hold_s;
      g.tolerance_m = l.tolerance_m;
      g.timeout_s = l.timeout_s;
      legs.push_back(g);
    }
    ident::DiveOptions o;
    o.sensor = ident::SensorModel{};
    const ident::Dive d = ident::fly_mission(x.v, ident::Truth{x.v.model, {}, x.v.limits}, legs, o);
    x.rec = ident::to_record(d);
    const std::size_t n = 12001;  // 120 s at 100 Hz
    if (x.rec.t_s.size() > n) {
      for (auto* c :
           {&x.rec.t_s, &x.rec.depth_m, &x.rec.velocity_mps, &x.rec.force_t_s, &x.rec.force_n})
        c->resize(n);
    }
    return x;
  }();
  return f;
}

double p99(const std::vector<double>& v) {
  std::vector<double> s(v);
  std::sort(s.begin(), s.end());
  return s[std::min(s.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(s.size())))];
}

void BM_IdentEstimate(benchmark::State& st) {
  const Fixture& f = fixture();
  const core::DepthModel guess{1.6 * f.v.model.a_kg, 0.6 * f.v.model.b_kg_per_m, f.v.model.N_n + 3};
  for (auto _ : st) {
    const ident::Estimate e = ident::estimate(f.rec, guess);
    const auto b = ident::derive_bounds(e);
    core::VehicleParams out = f.v;
    out.model = e.model;
    out.uncertainty = b;
    const auto c = ident::check_vehicle(out);
    benchmark::DoNotOptimize(c);
    if (!e.ok) st.SkipWithError(e.reason.c_str());
  }
  st.counters["samples"] = static_cast<double>(f.rec.t_s.size());
}

void BM_IdentFitOnly(benchmark::State& st) {
  const Fixture& f = fixture();
  ident::EstimatorOptions o;
  o.path.reset();
  const core::DepthModel guess{1.6 * f.v.model.a_kg, 0.6 * f.v.model.b_kg_per_m, f.v.model.N_n + 3};
  for (auto _ : st) {
    const ident::Estimate e = ident::estimate(f.rec, guess, o);
    benchmark::DoNotOptimize(e);
  }
}

#if defined(UUV_IDENT_EXE) && defined(UUV_IDENT_WRITER_EXE)
/// The recording of BM_IdentCli, written once (a temporary directory, removed at exit).
char g_cli_dir[] = "/tmp/bench_ident_XXXXXX";  // trivially destructible: still there at exit

const std::string& cli_dir() {
  static const std::string made = [] {
    if (mkdtemp(g_cli_dir) == nullptr) return std::string();
    const std::string dir(g_cli_dir);
    const std::string cmd = std::string(UUV_IDENT_WRITER_EXE) + " " + dir + "/rec.mcap --vehicle " +
                            UUV_SOURCE_DIR + "/configs/vehicles/seamor.yaml --mission " +
                            UUV_SOURCE_DIR +
                            "/configs/missions/identify.yaml --duration 120 > /dev/null";
    if (std::system(cmd.c_str()) != 0) return std::string();
    std::atexit([] {
      if (std::system((std::string("rm -rf ") + g_cli_dir).c_str()) != 0)
        std::fprintf(stderr, "could not remove %s\n", g_cli_dir);
    });
    return dir;
  }();
  return made;
}

void BM_IdentCli(benchmark::State& st) {
  const std::string& dir = cli_dir();
  if (dir.empty()) {
    st.SkipWithError("bench_ident_writer failed");
    return;
  }
  const std::string cmd = std::string(UUV_IDENT_EXE) + " " + dir +
                          "/rec.mcap --vehicle-id auv1 --vehicle " + UUV_SOURCE_DIR +
                          "/configs/vehicles/bluerov2.yaml -o " + dir + "/out.yaml --json > " +
                          dir + "/out.json";
  rusage r0{}, r1{};
  getrusage(RUSAGE_CHILDREN, &r0);
  for (auto _ : st) {
    if (std::system(cmd.c_str()) != 0) st.SkipWithError("uuv_ident did not identify the recording");
  }
  getrusage(RUSAGE_CHILDREN, &r1);
  const auto sec = [](const timeval& a, const timeval& b) {
    return static_cast<double>(b.tv_sec - a.tv_sec) +
           1e-6 * static_cast<double>(b.tv_usec - a.tv_usec);
  };
  // the process's own CPU time (user + sys): wall time on a loaded machine is mostly waiting
  st.counters["uuv_ident_cpu_ms"] =
      1e3 * (sec(r0.ru_utime, r1.ru_utime) + sec(r0.ru_stime, r1.ru_stime)) /
      static_cast<double>(st.iterations());
}
BENCHMARK(BM_IdentCli)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(30)
    ->UseRealTime()
    ->ComputeStatistics("p99", p99)
    ->ReportAggregatesOnly(true);
#endif

}  // namespace

BENCHMARK(BM_IdentEstimate)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(30)
    ->ComputeStatistics("p99", p99)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_IdentFitOnly)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(30)
    ->ComputeStatistics("p99", p99)
    ->ReportAggregatesOnly(true);
BENCHMARK_MAIN();
