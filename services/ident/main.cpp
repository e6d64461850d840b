// uuv_ident — commissioning: identify a (mass + added mass), b (quadratic heave drag) and N
// (net buoyancy) of a vehicle from a recorded dive, derive the controller's bounds, check the
// thrust design against the new model and write a vehicle file the stack can fly.
//
//   uuv_ident RECORDING.mcap --vehicle-id ID --vehicle GUESS.yaml -o IDENTIFIED.yaml
//             [--json] [--plot DIR] [estimator and measurement-path options]
//
// Method (uuv/ident/estimator.hpp): windowed output-error least squares on the recorded
// depth with the recorded force (zero-order hold), Levenberg-Marquardt, sandwich/Newey-West
// 95 % intervals, a bias correction of the depth filter, and a refusal with the reason when
// the record does not excite the model. Bounds and checks: uuv/ident/commissioning.hpp.
// Exit codes: 0 identified (file written), 1 refused (the reason on stderr and in the JSON),
// 2 bad arguments or unreadable guess file.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "recording.hpp"
#include "uuv/config/vehicle_config.hpp"
#include "uuv/ident/commissioning.hpp"
#include "uuv/ident/estimator.hpp"
#include "vehicle_yaml.hpp"

namespace {

using namespace uuv;
using nlohmann::json;

std::string self_dir() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : p.parent_path().string();
}

json interval(const ident::Interval& i) { return json::array({i.lo, i.hi}); }

bool write_plot(const std::string& dir, const ident::Estimate& e, json& j, std::string& msg) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const std::string csv = dir + "/ident_fit.csv";
  std::FILE* f = std::fopen(csv.c_str(), "w");
  if (f == nullptr) {
    msg = "cannot write " + csv;
    return false;
  }
  std::fprintf(f,
               "t_s,window,depth_meas_m,depth_sim_m,residual_m,velocity_meas_mps,velocity_sim_mps,"
               "force_n\n");
  const auto& t = e.trace;
  for (std::size_t k = 0; k < t.t_s.size(); ++k)
    std::fprintf(f, "%.9g,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", t.t_s[k], t.window[k],
                 t.depth_meas_m[k], t.depth_sim_m[k], t.depth_meas_m[k] - t.depth_sim_m[k],
                 t.velocity_meas_mps[k], t.velocity_sim_mps[k], t.force_n[k]);
  std::fclose(f);
  j["plot_csv"] = csv;
  const std::string script = self_dir() + "/uuv_ident_plot";
  const std::string png = dir + "/ident_fit.png";
  // The Debian interpreter (python3-matplotlib) when present, else the first python3 on PATH.
  const std::string py = access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3" : "python3";
  const std::string cmd = py + " '" + script + "' '" + csv + "' -o '" + png + "'";
  if (access(script.c_str(), R_OK) != 0) {
    msg = "figure not drawn: " + script + " not found (the CSV is written)";
    return true;
  }
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    msg = "figure not drawn (python3-matplotlib missing? " + cmd + " exited " + std::to_string(rc) +
          "); the CSV is written";
    return true;
  }
  j["plot_png"] = png;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "uuv_ident: identify a, b, N of a vehicle from a uuv_bag recording and write a vehicle file"};
  std::string recording;
  std::string vehicle_id;
  std::string guess_file;
  std::string output;
  std::string plot_dir;
  std::string force_src = "auto";
  bool json_out = false, no_path = false;
  ident::EstimatorOptions eo;
  ident::EstimatorOptions::MeasurementPath path;
  double design_depth = 8.0, mu = 2.0;
  app.add_option("recording", recording, "MCAP file written by uuv_bag record")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--vehicle-id", vehicle_id, "vehicle id to identify (others are ignored)")
      ->required();
  app.add_option("--vehicle", guess_file,
                 "vehicle file with the current guess (its other sections are carried over)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("-o,--output", output, "identified vehicle file to write")->required();
  app.add_flag("--json", json_out, "print the summary as one JSON object");
  app.add_option("--plot", plot_dir, "write ident_fit.csv (+ ident_fit.png) into DIR");
  app.add_option(
         "--force", force_src,
         "force source: auto (thruster status at the command rate; a sparser status: the commands "
         "clamped to the limits, 0 N while neutral; no status: the commands) | status | command")
      ->check(CLI::IsMember({"auto", "status", "command"}));
  app.add_option("--window", eo.window_s, "shooting window [s]")->check(CLI::Range(1.0, 600.0));
  app.add_option("--input-delay", eo.input_delay_s, "known delay of the depth behind the force [s]")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--min-speed", eo.min_speed_mps, "speed the record must reach for b [m/s]")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-condition", eo.max_condition, "refuse a worse (a, b, N) conditioning")
      ->check(CLI::PositiveNumber);
  app.add_option("--sensor-rate", path.rate_hz, "depth sensor reading rate of the recording [Hz]")
      ->check(CLI::PositiveNumber);
  app.add_option("--sensor-latency", path.latency_s, "depth sensor latency [s]")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--filter-sigma", path.filter.measurement_sigma_m,
                 "depth filter measurement sigma [m]")
      ->check(CLI::PositiveNumber);
  app.add_option("--filter-jerk-psd", path.filter.jerk_psd, "depth filter jerk PSD [m^2/s^5]")
      ->check(CLI::PositiveNumber);
  app.add_flag("--no-path-correction", no_path,
               "the depth is the truth (no filter bias to correct)");
  app.add_option("--design-depth", design_depth, "descent the Ch. 5.2 margins are checked for [m]")
      ->check(CLI::PositiveNumber);
  app.add_option("--mu", mu, "bound of the velocity error / phi for the margins (Eq. 182)")
      ->check(CLI::PositiveNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  eo.path = no_path ? std::nullopt : std::optional<ident::EstimatorOptions::MeasurementPath>(path);

  core::VehicleParams guess;
  bool had_rigid_body = false;
  try {
    const auto vf = config::load_vehicle_file(guess_file);
    guess = vf.params;
    had_rigid_body = vf.rigid_body.has_value();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "uuv_ident: %s\n", e.what());
    return 2;
  }

  json j;
  j["recording"] = recording;
  j["vehicle_id"] = vehicle_id;
  j["guess"] = guess_file;
  auto refuse = [&](const std::string& why) {
    j["ok"] = false;
    j["reason"] = why;
    if (json_out) std::cout << j.dump(2) << "\n";
    std::fprintf(stderr, "uuv_ident: refused: %s\n", why.c_str());
    return 1;
  };

  ident::DiveRecord rec;
  ident_cli::RecordingInfo info;
  std::string err;
  const auto src = force_src == "status"    ? ident_cli::ForceSource::Status
                   : force_src == "command" ? ident_cli::ForceSource::Command
                                            : ident_cli::ForceSource::Auto;
  if (!ident_cli::read_recording(recording, vehicle_id, src, rec, info, err,
                                 {guess.limits.low_n, guess.limits.high_n}))
    return refuse(err);
  j["index"] = info.index;
  j["force_topic"] = info.force_topic;
  j["states"] = info.states;
  j["force_samples"] = rec.force_n.size();

  const ident::Estimate e = ident::estimate(rec, guess.model, eo);
  const auto& ex = e.excitation;
  j["samples"] = e.samples;
  j["windows"] = e.windows;
  j["condition_number"] = ex.condition_number;
  j["weakest"] = ex.weakest;
  j["excitation"] = {{"max_speed_mps", ex.max_speed_mps},
                     {"speed_fraction", ex.speed_fraction},
                     {"max_accel_mps2", ex.max_accel_mps2},
                     {"force_std_n", ex.force_std_n}};
  std::vector<std::string> warnings = info.warnings;
  warnings.insert(warnings.end(), e.warnings.begin(), e.warnings.end());
  j["warnings"] = warnings;
  if (!e.ok) return refuse(e.reason);

  const core::UncertaintyBounds bounds = ident::derive_bounds(e);
  core::VehicleParams out = guess;
  out.model = e.model;
  out.uncertainty = bounds;
  const ident::CheckResult chk = ident::check_vehicle(out, design_depth, mu);
  j["a"] = e.model.a_kg;
  j["b"] = e.model.b_kg_per_m;
  j["N"] = e.model.N_n;
  j["a_ci"] = interval(e.a_ci);
  j["b_ci"] = interval(e.b_ci);
  j["N_ci"] = interval(e.N_ci);
  j["fit_rmse_m"] = e.fit_rmse_m;
  j["residual_corr_s"] = e.residual_corr_s;
  j["iterations"] = e.iterations;
  j["path_bias"] = {{"a", e.path_bias.a_kg}, {"b", e.path_bias.b_kg_per_m}, {"N", e.path_bias.N_n}};
  j["delta_a"] = bounds.delta_a_kg;
  j["delta_b"] = bounds.delta_b_kg_per_m;
  j["delta_N"] = bounds.delta_N_n;
  j["D"] = bounds.D_n;
  j["guess_model"] = {
      {"a", guess.model.a_kg}, {"b", guess.model.b_kg_per_m}, {"N", guess.model.N_n}};
  j["checks"] = {{"flyable", chk.flyable}, {"errors", chk.errors}, {"warnings", chk.warnings}};
  for (const auto& w : chk.warnings) warnings.push_back(w);
  if (had_rigid_body)
    warnings.push_back(
        "the guess's rigid_body section was not carried over (it must reduce to the old model)");
  j["warnings"] = warnings;
  if (!chk.flyable) {
    std::string why = "the identified model does not fit the vehicle file's thrust design: ";
    for (std::size_t i = 0; i < chk.errors.size(); ++i) why += (i ? "; " : "") + chk.errors[i];
    return refuse(why);
  }

  char line[512];
  std::vector<std::string> header;
  header.push_back(" Identified by uuv_ident from " + recording + " (vehicle '" + vehicle_id +
                   "'), guess " + guess_file);
  std::snprintf(
      line, sizeof line,
      " a = %.4g kg [%.4g, %.4g], b = %.4g kg/m [%.4g, %.4g], N = %.4g N [%.4g, %.4g] (95 %%)",
      e.model.a_kg, e.a_ci.lo, e.a_ci.hi, e.model.b_kg_per_m, e.b_ci.lo, e.b_ci.hi, e.model.N_n,
      e.N_ci.lo, e.N_ci.hi);
  header.push_back(line);
  std::snprintf(line, sizeof line,
                " fit rmse %.3g mm over %zu samples, condition number %.3g; bounds: 2 x "
                "half-width, D from the per-window missed force",
                1e3 * e.fit_rmse_m, e.samples, ex.condition_number);
  header.push_back(line);
  for (const auto& w : chk.warnings) header.push_back(" warning: " + w);
  if (!ident_cli::write_vehicle_yaml(output, out, header, err)) {
    std::fprintf(stderr, "uuv_ident: %s\n", err.c_str());
    return 2;
  }
  // The file must read back as a valid vehicle (never a silently bad file).
  try {
    (void)config::load_vehicle(output);
  } catch (const std::exception& ex2) {
    return refuse(std::string("the written file does not load: ") + ex2.what());
  }
  j["output"] = output;
  if (!plot_dir.empty()) {
    std::string msg;
    if (!write_plot(plot_dir, e, j, msg)) {
      std::fprintf(stderr, "uuv_ident: %s\n", msg.c_str());
      return 2;
    }
    if (!msg.empty()) {
      warnings.push_back(msg);
      j["warnings"] = warnings;
    }
  }
  j["ok"] = true;
  if (json_out) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("identified vehicle '%s' from %s (%s, force from %s)\n", vehicle_id.c_str(),
                recording.c_str(), info.index.c_str(), info.force_topic.c_str());
    std::printf("  a = %10.4f kg    95 %% [%.4f, %.4f]   (guess %.4g)\n", e.model.a_kg, e.a_ci.lo,
                e.a_ci.hi, guess.model.a_kg);
    std::printf("  b = %10.4f kg/m  95 %% [%.4f, %.4f]   (guess %.4g)\n", e.model.b_kg_per_m,
                e.b_ci.lo, e.b_ci.hi, guess.model.b_kg_per_m);
    std::printf("  N = %10.4f N     95 %% [%.4f, %.4f]   (guess %.4g)\n", e.model.N_n, e.N_ci.lo,
                e.N_ci.hi, guess.model.N_n);
    std::printf("  fit rmse %.3f mm, %zu samples in %zu windows, condition number %.3g\n",
                1e3 * e.fit_rmse_m, e.samples, e.windows, ex.condition_number);
    std::printf("  bounds: delta_a %.4g kg, delta_b %.4g kg/m, delta_N %.4g N, D %.4g N\n",
                bounds.delta_a_kg, bounds.delta_b_kg_per_m, bounds.delta_N_n, bounds.D_n);
    for (const auto& w : warnings) std::printf("  warning: %s\n", w.c_str());
    std::printf("wrote %s\n", output.c_str());
  }
  return 0;
}
