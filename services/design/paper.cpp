// `uuv_design paper`: the seed's Chapter 6 next to ours. Seed values are the printed ones
// (Tables 6.6, 6.7 and the text of Sec. 6.5); simulations use a 1 ms step, as in the README.
#include "paper.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "uuv/core/simulation.hpp"

namespace uuv::design {
namespace {

struct Row {
  std::string section, item, unit;
  double seed, paper, smooth;
};

struct SimOut {
  core::SimulationSummary s;
  double steady_depth_err = 0;  // max |z - z_d| after t_e
};

SimOut run(core::VehicleParams v, core::Continuity c, core::Mode mode, double depth, double frac,
           double dt) {
  v.trajectory.continuity = c;
  core::SimulationConfig cfg;
  cfg.mode = mode;
  cfg.target_m = depth;
  cfg.dt_s = dt;
  cfg.variation = core::PlantVariation::seed(v.model, frac, frac > 0 ? v.uncertainty.D_n : 0.0);
  SimOut o;
  std::string why;
  std::vector<core::SimulationSample> trace;
  core::simulate(v, cfg, o.s, why, &trace);
  for (const auto& x : trace)
    if (x.t_s > o.s.te_s)
      o.steady_depth_err = std::fmax(o.steady_depth_err, std::fabs(x.depth_m - x.desired.depth_m));
  return o;
}

core::DepthPlan plan_of(core::VehicleParams v, core::Continuity c, core::Mode mode, double depth) {
  v.trajectory.continuity = c;
  core::DepthPlan p;
  core::DepthPlan::compute(v.model, v.forces(mode), v.trajectory, {}, depth, p);
  return p;
}

}  // namespace

int run_paper(const core::VehicleParams& veh, bool json) {
  using core::Continuity;
  using core::Mode;
  const double dt = 0.001;
  std::vector<Row> rows;
  auto table = [&](const char* name, Mode mode, std::vector<double> seed) {
    const auto mp = plan_of(veh, Continuity::Paper, mode, 8.0).milestones();
    const auto msm = plan_of(veh, Continuity::Smooth, mode, 8.0).milestones();
    const double xi = veh.trajectory.xi;
    rows.push_back({name, "v_m", "m/s", seed[0], mp.vm_mps, msm.vm_mps});
    rows.push_back({name, "t1*", "s", seed[1], mp.t1_s, msm.t1_s});
    rows.push_back({name, "v1*", "m/s", seed[2], xi * mp.vm_mps, xi * msm.vm_mps});
    rows.push_back({name, "z1*", "m", seed[3], mp.z1_star_m, msm.z1_star_m});
    rows.push_back({name, "dz3*", "m", seed[4], mp.dz3_star_m, msm.dz3_star_m});
    rows.push_back({name, "ze*", "m", seed[5], mp.ze_star_m, msm.ze_star_m});
  };
  table("Table 6.6 TOT", Mode::TimeOptimal, {1.0, 5.32, 0.996, 4.13, 0.6, 4.74});
  table("Table 6.7 EST", Mode::EnergySaving, {0.877, 6.06, 0.874, 4.13, 1.74, 5.88});

  auto sim = [&](const char* name, Mode mode, double depth, double frac, double s_te, double s_t1,
                 double s_t2, double s_acc, double s_vel, double s_dep) {
    const SimOut p = run(veh, Continuity::Paper, mode, depth, frac, dt);
    const SimOut s = run(veh, Continuity::Smooth, mode, depth, frac, dt);
    if (!std::isnan(s_te)) rows.push_back({name, "t_e", "s", s_te, p.s.te_s, s.s.te_s});
    if (!std::isnan(s_t1))
      rows.push_back({name, "t1", "s", s_t1, p.s.milestones.t1_s, s.s.milestones.t1_s});
    if (!std::isnan(s_t2))
      rows.push_back({name, "t2", "s", s_t2, p.s.milestones.t2_s, s.s.milestones.t2_s});
    rows.push_back({name, "max |acc err|", "mm/s^2", s_acc, 1e3 * p.s.max_abs_err_acc,
                    1e3 * s.s.max_abs_err_acc});
    rows.push_back({name, "max |vel err|", "mm/s", s_vel, 1e3 * p.s.max_abs_err_vel,
                    1e3 * s.s.max_abs_err_vel});
    rows.push_back({name, "max |depth err|", "mm", s_dep, 1e3 * p.s.max_abs_err_depth,
                    1e3 * s.s.max_abs_err_depth});
    return std::make_pair(p, s);
  };
  const double nan = NAN;
  sim("Sim 1 TOT 8 m", Mode::TimeOptimal, 8.0, 0.0, 9.95, 5.32, 8.58, 26.4, 4.0, 2.5);
  {
    const SimOut p = run(veh, Continuity::Paper, Mode::TimeOptimal, 2.0, 0.0, dt);
    const SimOut s = run(veh, Continuity::Smooth, Mode::TimeOptimal, 2.0, 0.0, dt);
    rows.push_back({"Sim 2 TOT 2 m", "t1", "s", 2.58, p.s.milestones.t1_s, s.s.milestones.t1_s});
    rows.push_back(
        {"Sim 2 TOT 2 m", "v1", "m/s", 0.91, p.s.milestones.v1_mps, s.s.milestones.v1_mps});
    rows.push_back({"Sim 2 TOT 2 m", "t_e", "s", 3.87, p.s.te_s, s.s.te_s});
    const auto pl = plan_of(veh, Continuity::Paper, Mode::TimeOptimal, 2.0);
    const double t1 = pl.milestones().t1_s;
    rows.push_back({"Sim 2 TOT 2 m", "accel at t1-", "m/s^2", 0.105,
                    pl.evaluate(t1 - 1e-9).accel_mps2, pl.evaluate(t1 - 1e-9).accel_mps2});
    rows.push_back({"Sim 2 TOT 2 m", "accel at t1+", "m/s^2", -1.06,
                    pl.evaluate(t1 + 1e-9).accel_mps2, pl.evaluate(t1 + 1e-9).accel_mps2});
  }
  {
    auto [p, s] =
        sim("Sim 3 TOT 8 m 20%", Mode::TimeOptimal, 8.0, 0.2, nan, nan, nan, 444.0, 28.2, 13.7);
    rows.push_back({"Sim 3 TOT 8 m 20%", "u_max", "N", 73.06, p.s.u_max, s.s.u_max});
    rows.push_back({"Sim 3 TOT 8 m 20%", "u_min", "N", -70.4, p.s.u_min, s.s.u_min});
    rows.push_back({"Sim 3 TOT 8 m 20%", "steady depth err", "mm", 5.4, 1e3 * p.steady_depth_err,
                    1e3 * s.steady_depth_err});
  }
  {
    const SimOut p = run(veh, Continuity::Paper, Mode::TimeOptimal, 8.0, 0.5, dt);
    const SimOut s = run(veh, Continuity::Smooth, Mode::TimeOptimal, 8.0, 0.5, dt);
    rows.push_back({"Fig 6.4 TOT 8 m 50%", "max |depth err|", "mm", 24.0,
                    1e3 * p.s.max_abs_err_depth, 1e3 * s.s.max_abs_err_depth});
    rows.push_back({"Fig 6.4 TOT 8 m 50%", "u_max", "N", 83.25, p.s.u_max, s.s.u_max});
    rows.push_back({"Fig 6.4 TOT 8 m 50%", "u_min", "N", -88.25, p.s.u_min, s.s.u_min});
  }
  sim("Sim 4 EST 8 m", Mode::EnergySaving, 8.0, 0.0, 14.54, 6.06, 8.48, 24.4, 3.5, 1.4);
  {
    const SimOut tot = run(veh, Continuity::Smooth, Mode::TimeOptimal, 8.0, 0.0, dt);
    const SimOut est = run(veh, Continuity::Smooth, Mode::EnergySaving, 8.0, 0.0, dt);
    const SimOut totp = run(veh, Continuity::Paper, Mode::TimeOptimal, 8.0, 0.0, dt);
    const SimOut estp = run(veh, Continuity::Paper, Mode::EnergySaving, 8.0, 0.0, dt);
    rows.push_back({"Energy 8 m (ours)", "TOT energy", "J", nan, totp.s.energy_j, tot.s.energy_j});
    rows.push_back({"Energy 8 m (ours)", "EST energy", "J", nan, estp.s.energy_j, est.s.energy_j});
  }

  if (json) {
    std::printf("{\"dt\": %g, \"rows\": [", dt);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto& r = rows[i];
      auto num = [](double v) {
        char b[48];
        if (std::isnan(v)) return std::string("null");
        std::snprintf(b, sizeof b, "%.10g", v);
        return std::string(b);
      };
      const double rel = std::isnan(r.seed) ? NAN : (r.paper - r.seed) / std::fabs(r.seed);
      std::printf(
          "%s{\"section\": \"%s\", \"item\": \"%s\", \"unit\": \"%s\", \"seed\": %s, "
          "\"paper\": %s, \"rel_diff\": %s, \"smooth\": %s}",
          i ? ", " : "", r.section.c_str(), r.item.c_str(), r.unit.c_str(), num(r.seed).c_str(),
          num(r.paper).c_str(), num(rel).c_str(), num(r.smooth).c_str());
    }
    std::printf("]}\n");
    return 0;
  }
  std::printf("Seed (Ch. 6) vs this implementation; simulations with a %g ms RK4/control step.\n",
              dt * 1e3);
  std::printf(
      "'paper' = continuity: paper (Eqs. 52-54 exactly), 'smooth' = continuity: smooth.\n\n");
  std::printf("%-22s %-18s %-7s %10s %12s %9s %12s\n", "section", "item", "unit", "seed", "paper",
              "rel.diff", "smooth");
  std::string last;
  for (const auto& r : rows) {
    if (r.section != last && !last.empty()) std::printf("\n");
    last = r.section;
    char seed[32] = "-", rel[32] = "-";
    if (!std::isnan(r.seed)) {
      std::snprintf(seed, sizeof seed, "%.4g", r.seed);
      std::snprintf(rel, sizeof rel, "%+.1f%%", 100.0 * (r.paper - r.seed) / std::fabs(r.seed));
    }
    std::printf("%-22s %-18s %-7s %10s %12.4f %9s %12.4f\n", r.section.c_str(), r.item.c_str(),
                r.unit.c_str(), seed, r.paper, rel, r.smooth);
  }
  std::printf(
      "\nNotes: the seed prints t1 = 6.02 s for Simulation 4 in the text but 6.06 s in "
      "Table 6.7 (6.06 is what Eq. 49 gives); t_e of Simulation 2 is 3.865 s, printed "
      "as 3.87 in the seed.\n");
  return 0;
}

}  // namespace uuv::design
