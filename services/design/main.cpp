// uuv_design — command-line design tool over uuv::core (no DDS).
//   plan | trajectory | simulate | thrust | margins | paper
// Exit codes: 0 ok, 1 infeasible/planning error, 2 bad configuration or arguments.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <string>

#include "paper.hpp"
#include "report.hpp"
#include "uuv/config/default_files.hpp"
#include "uuv/config/vehicle_config.hpp"
#include "uuv/core/margins.hpp"
#include "uuv/core/simulation.hpp"
#include "uuv/core/thrust_design.hpp"
#include "uuv/core/trajectory.hpp"

namespace {

using namespace uuv;

constexpr const char* kDefaultVehicle = "vehicles/seamor.yaml";  // in <exe_dir>/../share/uuv

struct Common {
  std::string vehicle;  // empty: the default of this installation (uuv/config/default_files.hpp)
  bool json = false;
};

const std::map<std::string, core::Mode> kModes{{"time-optimal", core::Mode::TimeOptimal},
                                               {"energy-saving", core::Mode::EnergySaving}};
const std::map<std::string, core::Continuity> kContinuity{{"smooth", core::Continuity::Smooth},
                                                          {"paper", core::Continuity::Paper}};

void add_common(CLI::App* sub, Common& c) {
  sub->add_option("--vehicle", c.vehicle,
                  "vehicle YAML file (default: " + config::default_file_hint(kDefaultVehicle) + ")")
      ->check(CLI::ExistingFile);
  sub->add_flag("--json", c.json, "print one JSON object instead of a table");
}

void milestones(design::Report& r, const core::Milestones& m, core::Mode mode) {
  r.str("plan", m.plan_one ? "I" : "II");
  r.str("mode", core::to_string(mode));
  r.str("direction", m.direction > 0 ? "descent" : "ascent");
  r.num("f1", m.f1_n);
  r.num("f2", m.f2_n);
  r.num("gamma", m.gamma);
  r.num("vm", m.vm_mps);
  r.num("t0", m.t0_s);
  r.num("t1", m.t1_s);
  r.num("v1", m.v1_mps);
  r.num("z1", m.z1_m);
  r.num("t2", m.t2_s);
  r.num("v2", m.v2_mps);
  r.num("z2", m.z2_m);
  r.num("te", m.te_s);
  r.num("z1_star", m.z1_star_m);
  r.num("dz3_star", m.dz3_star_m);
  r.num("ze_star", m.ze_star_m);
}

struct PlanArgs {
  std::string mode = "time-optimal";
  double depth = NAN;
  double from_depth = 0.0;
  double from_velocity = 0.0;
  std::string continuity;  // empty: the vehicle file's
};

void add_plan_args(CLI::App* sub, PlanArgs& p) {
  sub->add_option("--mode", p.mode, "time-optimal | energy-saving")
      ->check(CLI::IsMember({"time-optimal", "energy-saving"}));
  sub->add_option("--depth", p.depth, "target depth [m]")->required();
  sub->add_option("--from-depth", p.from_depth, "start depth [m]");
  sub->add_option("--from-velocity", p.from_velocity, "start velocity [m/s], positive down");
  sub->add_option("--continuity", p.continuity, "smooth | paper (default: vehicle file)")
      ->check(CLI::IsMember({"smooth", "paper"}));
}

core::VehicleParams load(const Common& c, const PlanArgs* p) {
  core::VehicleParams v = config::load_vehicle(c.vehicle);
  if (p && !p->continuity.empty()) v.trajectory.continuity = kContinuity.at(p->continuity);
  return v;
}

int fail(const std::string& msg, int code = 1) {
  std::fprintf(stderr, "uuv_design: %s\n", msg.c_str());
  return code;
}

bool make_plan(const core::VehicleParams& v, const PlanArgs& p, core::DepthPlan& plan,
               std::string& why) {
  if (!std::isfinite(p.depth)) {
    why = "--depth must be a finite number";
    return false;
  }
  const auto e = core::DepthPlan::compute(v.model, v.forces(kModes.at(p.mode)), v.trajectory,
                                          {0.0, p.from_depth, p.from_velocity}, p.depth, plan);
  if (e != core::PlanError::Ok) {
    why = core::describe(e);
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"uuv_design — optimal depth trajectories, sliding-mode control, thrust design"};
  app.require_subcommand(1);
  Common common;

  PlanArgs plan_args;
  auto* plan_cmd = app.add_subcommand("plan", "milestones and landmarks of one plan (Ch. 3)");
  add_common(plan_cmd, common);
  add_plan_args(plan_cmd, plan_args);

  PlanArgs traj_args;
  double traj_dt = 0.01;
  std::string traj_csv;
  auto* traj_cmd = app.add_subcommand("trajectory", "sample a plan to CSV: t,z_d,v_d,a_d,u_d");
  add_common(traj_cmd, common);
  add_plan_args(traj_cmd, traj_args);
  traj_cmd->add_option("--dt", traj_dt, "sample period [s]")->check(CLI::PositiveNumber);
  traj_cmd->add_option("--csv", traj_csv, "output file ('-' = stdout)")->required();

  PlanArgs sim_args;
  double sim_unc = 0.0;
  double sim_dt = 0.001;
  double sim_duration = -1.0;
  double sim_dist = NAN;
  std::string sim_csv;
  auto* sim_cmd = app.add_subcommand("simulate", "closed loop: controller + plant (Ch. 6)");
  add_common(sim_cmd, common);
  add_plan_args(sim_cmd, sim_args);
  sim_cmd
      ->add_option("--uncertainty", sim_unc,
                   "plant variation fraction of a and b (0.2 = Simulation 3)")
      ->check(CLI::Range(0.0, 0.99));
  sim_cmd
      ->add_option("--disturbance", sim_dist,
                   "disturbance amplitude D [N] (default: uncertainty.D when --uncertainty > 0)")
      ->check(CLI::NonNegativeNumber);
  sim_cmd->add_option("--dt", sim_dt, "control period = RK4 step [s]")
      ->check(CLI::Range(1e-6, 0.1));
  sim_cmd->add_option("--duration", sim_duration, "run length [s] (default t_e + 3 s)")
      ->check(CLI::NonNegativeNumber);
  sim_cmd->add_option("--csv", sim_csv, "trace file: t,z_d,v_d,a_d,u_d,z,v,a,u,s");

  double th_depth = NAN, th_time = NAN, th_gamma = NAN;
  std::string th_cont;
  auto* th_cmd =
      app.add_subcommand("thrust", "thrust design: forces for a given travel time (Ch. 5.1)");
  add_common(th_cmd, common);
  th_cmd->add_option("--depth", th_depth, "distance z_e [m]")->required();
  th_cmd->add_option("--time", th_time, "travel time t_e [s]")->required();
  th_cmd->add_option("--gamma", th_gamma, "gamma = f2/(-f1)")->required();
  th_cmd
      ->add_option("--continuity", th_cont,
                   "paper: closed form Eq. 119; smooth: exact for the smooth plan "
                   "(default: vehicle file)")
      ->check(CLI::IsMember({"smooth", "paper"}));

  double mg_mu = 2.0, mg_depth = 8.0;
  std::string mg_mode = "time-optimal", mg_cont;
  auto* mg_cmd =
      app.add_subcommand("margins", "thrust margins and thruster capacity (Ch. 5.2-5.3)");
  add_common(mg_cmd, common);
  mg_cmd->add_option("--mu", mg_mu, "bound of the velocity error / phi (Eq. 182: 2)")
      ->check(CLI::PositiveNumber);
  mg_cmd->add_option("--depth", mg_depth, "descent of the design [m]")->check(CLI::PositiveNumber);
  mg_cmd->add_option("--mode", mg_mode, "time-optimal | energy-saving")
      ->check(CLI::IsMember({"time-optimal", "energy-saving"}));
  mg_cmd->add_option("--continuity", mg_cont, "smooth | paper")
      ->check(CLI::IsMember({"smooth", "paper"}));

  auto* paper_cmd = app.add_subcommand("paper", "reproduce Tables 6.6-6.7 and Simulations 1-4");
  add_common(paper_cmd, common);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  if (common.vehicle.empty()) {
    std::string why;
    common.vehicle = config::default_file(kDefaultVehicle, "--vehicle", why);
    if (common.vehicle.empty()) return fail(why, 2);
  }

  try {
    if (*plan_cmd) {
      const auto v = load(common, &plan_args);
      core::DepthPlan plan;
      std::string why;
      if (!make_plan(v, plan_args, plan, why)) return fail(why);
      design::Report r;
      milestones(r, plan.milestones(), kModes.at(plan_args.mode));
      r.str("continuity", core::to_string(v.trajectory.continuity));
      r.num("segments", plan.segment_count());
      r.print(common.json);
      return 0;
    }
    if (*traj_cmd) {
      const auto v = load(common, &traj_args);
      core::DepthPlan plan;
      std::string why;
      if (!make_plan(v, traj_args, plan, why)) return fail(why);
      std::ofstream file;
      std::ostream* os = &std::cout;
      if (traj_csv != "-") {
        file.open(traj_csv);
        if (!file) return fail("cannot write " + traj_csv);
        os = &file;
      }
      *os << "t,z_d,v_d,a_d,u_d,segment\n";
      const long n = static_cast<long>(std::floor(plan.end_time() / traj_dt + 1e-9)) + 1;
      char line[512];
      for (long k = 0; k <= n; ++k) {
        const double t = static_cast<double>(k) * traj_dt;
        const auto sp = plan.evaluate(t);
        std::snprintf(line, sizeof line, "%.9g,%.17g,%.17g,%.17g,%.17g,%d\n", t, sp.depth_m,
                      sp.velocity_mps, sp.accel_mps2, sp.thrust_n, sp.segment);
        *os << line;
      }
      if (traj_csv != "-" && !common.json)
        std::fprintf(stderr, "wrote %ld samples to %s\n", n + 1, traj_csv.c_str());
      return 0;
    }
    if (*sim_cmd) {
      const auto v = load(common, &sim_args);
      core::SimulationConfig cfg;
      cfg.mode = kModes.at(sim_args.mode);
      cfg.target_m = sim_args.depth;
      cfg.start_depth_m = sim_args.from_depth;
      cfg.start_velocity_mps = sim_args.from_velocity;
      cfg.dt_s = sim_dt;
      cfg.duration_s = sim_duration;
      const double dist =
          std::isfinite(sim_dist) ? sim_dist : (sim_unc > 0 ? v.uncertainty.D_n : 0.0);
      cfg.variation = core::PlantVariation::seed(v.model, sim_unc, dist);
      if (!std::isfinite(cfg.target_m)) return fail("--depth must be a finite number", 2);
      core::SimulationSummary s;
      std::string why;
      std::vector<core::SimulationSample> trace;
      if (!core::simulate(v, cfg, s, why, sim_csv.empty() ? nullptr : &trace)) return fail(why);
      if (!sim_csv.empty()) {
        std::ofstream f(sim_csv);
        if (!f) return fail("cannot write " + sim_csv);
        f << "t,z_d,v_d,a_d,u_d,z,v,a,u,s\n";
        char line[512];
        for (const auto& x : trace) {
          std::snprintf(line, sizeof line,
                        "%.9g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", x.t_s,
                        x.desired.depth_m, x.desired.velocity_mps, x.desired.accel_mps2,
                        x.desired.thrust_n, x.depth_m, x.velocity_mps, x.accel_mps2,
                        x.control.thrust_n, x.control.s_mps);
          f << line;
        }
      }
      design::Report r;
      r.str("mode", sim_args.mode);
      r.str("continuity", core::to_string(v.trajectory.continuity));
      r.str("plan", s.milestones.plan_one ? "I" : "II");
      r.num("dt", sim_dt);
      r.num("uncertainty", sim_unc);
      r.num("disturbance", dist);
      r.num("te", s.te_s);
      r.num("max_abs_err_acc", s.max_abs_err_acc);
      r.num("max_abs_err_vel", s.max_abs_err_vel);
      r.num("max_abs_err_depth", s.max_abs_err_depth);
      r.num("u_max", s.u_max);
      r.num("u_min", s.u_min);
      r.num("final_depth", s.final_depth_m);
      r.num("energy_j", s.energy_j);
      r.num("energy_total_j", s.energy_total_j);
      r.print(common.json);
      return 0;
    }
    if (*th_cmd) {
      core::VehicleParams v = load(common, nullptr);
      if (!th_cont.empty()) v.trajectory.continuity = kContinuity.at(th_cont);
      core::ThrustDesign d;
      std::string why;
      const bool ok = v.trajectory.continuity == core::Continuity::Paper
                          ? core::design_thrust_closed_form(v.model, v.trajectory.xi, th_depth,
                                                            th_time, th_gamma, v.limits, d, why)
                          : core::design_thrust(v.model, v.trajectory, {}, th_depth, th_time,
                                                th_gamma, v.limits, d, why);
      if (!ok) return fail("thrust design: " + why);
      design::Report r;
      r.str("continuity", core::to_string(v.trajectory.continuity));
      r.num("f1", d.f1_n);
      r.num("f2", d.f2_n);
      r.num("u1", d.forces.u1_n);
      r.num("u2", d.forces.u2_n);
      r.num("te", d.te_s);
      r.print(common.json);
      return 0;
    }
    if (*mg_cmd) {
      core::VehicleParams v = load(common, nullptr);
      if (!mg_cont.empty()) v.trajectory.continuity = kContinuity.at(mg_cont);
      const auto mode = kModes.at(mg_mode);
      core::DepthPlan plan;
      if (core::DepthPlan::compute(v.model, v.forces(mode), v.trajectory, {}, mg_depth, plan) !=
          core::PlanError::Ok)
        return fail("cannot plan the design descent");
      core::MarginResult m;
      std::string why;
      if (!core::thrust_margins(v, v.forces(mode), plan, mg_mu, m, why)) return fail(why);
      design::Report r;
      r.str("mode", mg_mode);
      r.num("mu", m.mu);
      r.num("u1", v.forces(mode).u1_n);
      r.num("u2", v.forces(mode).u2_n);
      r.num("ptm", m.ptm_n);
      r.num("ntm", m.ntm_n);
      r.num("u_low", m.u_low_n);
      r.num("u_high", m.u_high_n);
      r.num("t_at_high", m.t_high_s);
      r.num("rho_at_high", m.rho_high);
      r.num("t_at_low", m.t_low_s);
      r.num("rho_at_low", m.rho_low);
      r.print(common.json);
      return 0;
    }
    if (*paper_cmd) {
      return design::run_paper(config::load_vehicle(common.vehicle), common.json);
    }
  } catch (const config::ConfigError& e) {
    return fail(e.what(), 2);
  }
  return 0;
}
