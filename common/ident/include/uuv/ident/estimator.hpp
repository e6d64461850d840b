// Identification of the depth-plane model a z'' + b z'|z'| + N = u + d [Eqs. 9, 88] from a
// recorded dive: time-stamped depth states and the force actually applied (zero-order hold).
//
// Method: windowed output error (multiple shooting), fitted by Gauss-Newton/Levenberg-
// Marquardt — Ridao et al. 2004 integrate the model so that only depth and force enter; we
// integrate it numerically (RK4 between the samples, force held) instead of in closed form:
//   * the record is cut into windows of `window_s` (and at gaps); window j has its own start
//     state (z0_j, v0_j) as nuisance parameters, so drift from an unmodelled force cannot
//     accumulate over the whole dive and the fit never needs a measured velocity;
//   * parameters p = (a, b, N, z0_1, v0_1, ..., z0_W, v0_W) minimise
//     sum_k (z_meas(t_k) - z_sim(t_k; p))^2, z_sim from the recorded force only;
//   * no differentiation of the depth at all (a naive z'' from noisy depth amplifies the 2 mm
//     of sensor noise by 1/dt^2 = 10^4 at 100 Hz; a |v|v regressor built from a noisy
//     velocity is biased), and the error the estimator sees is the sensor noise itself.
// Why not the alternatives: the integral (equation-error) form still needs z' inside
// integral(z'|z'|) — i.e. the filter's velocity, whose lag biases b; instrumental variables
// need a second, independent signal we do not record; the steady-state + transient split
// (Caccia et al. 2000) needs dedicated constant-thrust legs, which the stack's missions do
// not fly (it uses them where present: steady descents/ascents and holds are just windows).
//
// Confidence intervals: the recorded depth is the depth filter's output, so residuals are
// correlated (colored filter noise, slow model errors). The covariance is the sandwich
// H^-1 S H^-1 with H = J^T J and S the Newey-West (Bartlett) long-run covariance of the
// score J_k r_k, bandwidth from the residual's correlation length, or — per parameter,
// whichever is larger — the cluster-robust one with one cluster per window (any correlation
// inside a window, e.g. an unmodelled disturbance the closed loop fights, which biases an
// output-error fit through the feedback); 95 % = 1.96 sigma.
// No residual statistic sees a bias that every window shares: the depth filter's lag biases
// a and b by ~0.1 % on the tested dives (a perfect depth gives them exactly). The reported
// half-width therefore adds, in quadrature, a systematic floor (systematic_rel of the value,
// systematic_N_n + systematic_rel |N| for N).
// Bias correction of the measurement path (on by default): the lag of the depth filter
// biases every window the same way (a by -0.1 % for the Seamor, up to -1 % for the light,
// draggy BlueROV2 Heavy). With `path` (the sensor rate/latency and the depth filter of the
// recording; defaults: Bar30-class at 80 Hz and the depth-sensor service's filter) the
// estimator replays the recorded force on the identified model, passes the depth through
// the same filter noise-free, re-identifies, and subtracts the difference (one
// parametric-bootstrap step: theta_c = 2 theta - theta_boot); half of the correction is
// added to the interval. A perfect depth record (simulation truth) needs path = nullopt.
//
// Identifiability: before and after the fit the 3x3 information of (a, b, N) with the window
// states profiled out (Schur complement), scaled to relative parameters, gives the condition
// number and the weakest direction; a record that does not excite a parameter (no speed:
// b; no acceleration: a; ...) is refused with that reason instead of returning numbers.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "uuv/core/params.hpp"
#include "uuv/ident/sensor.hpp"
#include "uuv/vehicle/depth_filter.hpp"

namespace uuv::ident {

/// A recorded dive. `t_s` increasing; `force_t_s` increasing; the force force_n[i] applies
/// from force_t_s[i] until the next one (zero-order hold). velocity_mps is optional (the
/// filter's velocity, used only for the excitation report), empty or the size of t_s.
struct DiveRecord {
  std::vector<double> t_s, depth_m, velocity_mps;
  std::vector<double> force_t_s, force_n;
};

struct EstimatorOptions {
  double window_s = 6.0;       ///< length of one shooting window [s]
  double min_window_s = 1.0;   ///< shorter tails are merged / dropped [s]
  double max_gap_s = 0.25;     ///< a gap in the depth samples longer than this splits windows
  double input_delay_s = 0.0;  ///< known lag of the depth path (force applied at t acts on
                               ///< the depth recorded at t + delay) [s]
  int max_iterations = 40;
  double min_speed_mps = 0.2;        ///< b needs |z'| above this somewhere
  double min_speed_fraction = 0.05;  ///< ... for at least this fraction of the samples
  double min_accel_mps2 = 0.05;      ///< a needs |z''| above this somewhere
  double max_condition = 1e5;        ///< refuse a scaled (a, b, N) information worse than this
  double max_rel_halfwidth = 0.25;   ///< refuse when a or b's 95 % half-width exceeds this x value
  struct MeasurementPath {
    double rate_hz = 80.0;
    double latency_s = 0.0;
    vehicle::DepthFilterParams filter = filter_params_for(SensorModel{});
  };
  std::optional<MeasurementPath> path = MeasurementPath{};
  double systematic_rel = 0.005;  ///< systematic floor of the 95 % half-widths (a, b, N)
  double systematic_N_n = 0.02;   ///< ... plus this for N [N]
  std::size_t min_samples = 200;
  double min_duration_s = 10.0;
};

struct Interval {
  double lo = 0, hi = 0;
  double half() const { return 0.5 * (hi - lo); }
};

struct Excitation {
  double max_speed_mps = 0;     ///< max |z'| (recorded velocity, else the re-simulation)
  double speed_fraction = 0;    ///< fraction of samples with |z'| >= min_speed
  double max_accel_mps2 = 0;    ///< max |z''| of the re-simulation
  double force_std_n = 0;       ///< standard deviation of the applied force
  double condition_number = 0;  ///< of the scaled (a, b, N) information
  std::string weakest;          ///< parameter that dominates the weakest direction
};

/// Re-simulation for plots and the residual.
struct FitTrace {
  std::vector<double> t_s, depth_meas_m, depth_sim_m, velocity_sim_mps, velocity_meas_mps, force_n;
  std::vector<int> window;
};

struct Estimate {
  bool ok = false;
  std::string reason;  ///< why refused (empty when ok)
  std::vector<std::string> warnings;
  core::DepthModel model;                        ///< a, b, N (when ok)
  Interval a_ci, b_ci, N_ci;                     ///< 95 % intervals
  double sigma_a = 0, sigma_b = 0, sigma_N = 0;  ///< statistical (sandwich) standard deviations
  double fit_rmse_m = 0;                         ///< RMS of z_meas - z_sim [m]
  double residual_corr_s = 0;                    ///< correlation length of the residual [s]
  std::size_t samples = 0, windows = 0;
  int iterations = 0;
  Excitation excitation;
  core::DepthModel path_bias;          ///< bias of the measurement path that was removed
  std::vector<double> window_force_n;  ///< per window: constant force the model misses [N]
  double local_force_max_n = 0;  ///< 80th percentile of |force the model misses| over ~1 s pieces
                                 ///< [N]  ///< per-window constant force the model misses [N]
  FitTrace trace;
};

/// Identifies a, b, N starting from `guess` (any positive a, b: the fit converges from a
/// factor of ~3 away). Never throws on data; refusals come back in Estimate::reason.
Estimate estimate(const DiveRecord& record, const core::DepthModel& guess,
                  const EstimatorOptions& options = {});

/// Checks the record's shape (sizes, finite, increasing times); empty if fine.
std::string check_record(const DiveRecord& r);

}  // namespace uuv::ident
