// Shared helpers of the uuv::ident tests: the test vehicles, the identify mission as legs,
// and the acceptance bounds of the identification.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "uuv/config/mission_config.hpp"
#include "uuv/config/vehicle_config.hpp"
#include "uuv/ident/estimator.hpp"
#include "uuv/ident/synthetic.hpp"

namespace uuv::ident::testing {

inline std::string source(const std::string& rel) {
  return std::string(UUV_SOURCE_DIR) + "/" + rel;
}

/// Test vehicles with published heave parameters (sources cited in each file's header):
///  seamor         — the seed's Table 6.1 (Chen et al. 2007): a 89, b 52, N 6
///  bluerov2       — Wu 2018 (Flinders): m 11.5, Z_wdot -14.57, Z_w|w| -36.99, B-W 2 N
///  bluerov2_heavy — von Benzon et al. 2022 (JMSE 10:1898): m 13.5, Z_wdot -18.68,
///                   Z_w|w| -190, B-W 2 N
inline const std::vector<std::string>& vehicle_names() {
  static const std::vector<std::string> v{"seamor", "bluerov2", "bluerov2_heavy"};
  return v;
}
inline core::VehicleParams vehicle(const std::string& name) {
  return config::load_vehicle(source("configs/vehicles/" + name + ".yaml"));
}

inline std::vector<Leg> legs_of(const config::MissionSpec& m) {
  std::vector<Leg> out;
  for (const auto& l : m.legs) {
    Leg g;
    g.depth_m = l.depth_m;
    g.kind = l.mode == stack::GoalKind::TimeOptimal    ? LegKind::TimeOptimal
             : l.mode == stack::GoalKind::EnergySaving ? LegKind::EnergySaving
                                                       : LegKind::Timed;
    g.arrival_time_s = l.arrival_time_s;
    g.hold_s = l.hold_s;
    g.tolerance_m = l.tolerance_m;
    g.timeout_s = l.timeout_s;
    g.settle_velocity_mps = l.settle_velocity_mps;
    out.push_back(g);
  }
  return out;
}
inline std::vector<Leg> identify_legs() {
  return legs_of(config::load_mission(source("configs/missions/identify.yaml")));
}

/// The identify mission flown by the vehicle's own file on the true plant, with the sensor.
inline Dive identify_dive(const core::VehicleParams& v, const SensorModel& s) {
  DiveOptions o;
  o.sensor = s;
  return fly_mission(v, Truth{v.model, {}, v.limits}, identify_legs(), o);
}

/// A deliberately wrong starting guess (the fit must not need a good one).
inline core::DepthModel wrong_guess(const core::DepthModel& m) {
  return core::DepthModel{1.6 * m.a_kg, 0.6 * m.b_kg_per_m, m.N_n + 3.0};
}

/// The acceptance: a and b within 5 %, N within 0.3 newton or 10 % of N, whichever is larger,
/// the true values inside the reported 95 % intervals.
inline ::testing::AssertionResult within_acceptance(const Estimate& e,
                                                    const core::DepthModel& truth) {
  if (!e.ok) return ::testing::AssertionFailure() << "refused: " << e.reason;
  const double ea = std::fabs(e.model.a_kg - truth.a_kg) / truth.a_kg;
  const double eb = std::fabs(e.model.b_kg_per_m - truth.b_kg_per_m) / truth.b_kg_per_m;
  const double eN = std::fabs(e.model.N_n - truth.N_n);
  const double tolN = std::max(0.3, 0.1 * std::fabs(truth.N_n));  // [N]
  auto in = [](const Interval& i, double x) { return i.lo <= x && x <= i.hi; };
  if (ea > 0.05 || eb > 0.05 || eN > tolN || !in(e.a_ci, truth.a_kg) ||
      !in(e.b_ci, truth.b_kg_per_m) || !in(e.N_ci, truth.N_n))
    return ::testing::AssertionFailure()
           << "a " << e.model.a_kg << " [" << e.a_ci.lo << ", " << e.a_ci.hi << "] (true "
           << truth.a_kg << "), b " << e.model.b_kg_per_m << " [" << e.b_ci.lo << ", " << e.b_ci.hi
           << "] (true " << truth.b_kg_per_m << "), N " << e.model.N_n << " [" << e.N_ci.lo << ", "
           << e.N_ci.hi << "] (true " << truth.N_n << ")";
  return ::testing::AssertionSuccess();
}

}  // namespace uuv::ident::testing
