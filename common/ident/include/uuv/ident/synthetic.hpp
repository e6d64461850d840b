// Synthetic dives for tests, the benchmark and the CLI tests: the true plant
// (uuv::core::DepthPlant, RK4) seen through the sensor model and the depth filter (or
// perfectly), driven either by an open-loop force profile or by a mission flown with the
// stack's arithmetic (closed-form plans from the current estimated state, timed legs by the
// Ch. 5.1 thrust design with the time-optimal pair's gamma, the sliding-mode controller of
// Eq. 101 on the estimated state) — what uuv::core::simulate does for one leg, leg after
// leg like the mission sequencer (a leg is done after its plan ended and the vehicle stayed
// at rest within the tolerance for `hold` seconds).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "uuv/core/params.hpp"
#include "uuv/core/plant.hpp"
#include "uuv/ident/estimator.hpp"
#include "uuv/ident/sensor.hpp"

namespace uuv::ident {

struct DiveSample {
  double t_s = 0;
  double true_depth_m = 0, true_velocity_mps = 0;
  double depth_m = 0, velocity_mps = 0, accel_mps2 = 0;  ///< the published (estimated) state
  double force_n = 0;  ///< applied on [t, t + period) (after the thruster limits)
  int leg = -1;
};

struct Dive {
  bool ok = true;
  std::string error;
  std::vector<DiveSample> samples;
  int legs_done = 0;
};

struct Truth {
  core::DepthModel model;
  core::PlantVariation variation{};
  core::ThrustLimits limits;
};

struct DiveOptions {
  double rate_hz = 100.0;  ///< control / state rate
  int substeps = 10;       ///< plant RK4 steps per control period (the sensor sees them)
  double start_depth_m = 0.0;
  double start_velocity_mps = 0.0;
  std::optional<SensorModel> sensor;  ///< with filter: filter_params_for(*sensor) unless `filter`
  std::optional<vehicle::DepthFilterParams> filter;  ///< empty: the perfect state (true z, z', z'')
};

/// Open loop: force(t) for `duration_s`.
Dive fly_profile(const Truth& truth, const std::function<double(double)>& force, double duration_s,
                 const DiveOptions& o = {});

enum class LegKind { TimeOptimal, EnergySaving, Timed };
struct Leg {
  double depth_m = 0;
  LegKind kind = LegKind::TimeOptimal;
  double arrival_time_s = 0;  ///< Timed only
  double hold_s = 2.0;
  double tolerance_m = 0.05;
  double timeout_s = 30.0;
  double settle_velocity_mps = 0.01;
};

/// Closed loop: `legs` flown by a controller/generator that believe `flown_with` while the
/// plant is `truth`. Fails (ok = false, error) on a plan rejection or a leg timeout.
Dive fly_mission(const core::VehicleParams& flown_with, const Truth& truth,
                 const std::vector<Leg>& legs, const DiveOptions& o = {});

/// The record uuv_ident would read from this dive (states + applied force).
DiveRecord to_record(const Dive& d);

}  // namespace uuv::ident
