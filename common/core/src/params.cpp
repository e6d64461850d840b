#include "uuv/core/params.hpp"

#include <cmath>
#include <sstream>

namespace uuv::core {
namespace {

bool finite(double v) { return std::isfinite(v); }

std::string fmt(const char* field, const char* rule, double value) {
  std::ostringstream os;
  os << field << " " << rule << " (got " << value << ")";
  return os.str();
}

}  // namespace

std::string validate_forces(const DepthModel& m, const ForcePair& f, const char* what) {
  const std::string w(what);
  if (!finite(f.u1_n)) return fmt((w + ".u1").c_str(), "must be a finite number", f.u1_n);
  if (!finite(f.u2_n)) return fmt((w + ".u2").c_str(), "must be a finite number", f.u2_n);
  // Descent: f1 = u1 - N < 0 brakes, f2 = u2 - N > 0 drives [Eqs. 11, 85-87]; the mirrored
  // ascent needs the same two inequalities, so u1 < N < u2 covers both directions.
  if (!(f.u1_n < m.N_n))
    return fmt((w + ".u1").c_str(), "must be < model.N (the braking net force u1-N must be < 0)",
               f.u1_n);
  if (!(f.u2_n > m.N_n))
    return fmt((w + ".u2").c_str(), "must be > model.N (the driving net force u2-N must be > 0)",
               f.u2_n);
  return {};
}

std::string validate(const VehicleParams& p) {
  const auto& m = p.model;
  if (!(finite(m.a_kg) && m.a_kg > 0)) return fmt("model.a", "must be > 0", m.a_kg);
  if (!(finite(m.b_kg_per_m) && m.b_kg_per_m > 0))
    return fmt("model.b", "must be > 0", m.b_kg_per_m);
  if (!finite(m.N_n)) return fmt("model.N", "must be a finite number", m.N_n);

  const auto& u = p.uncertainty;
  if (!(finite(u.delta_a_kg) && u.delta_a_kg >= 0 && u.delta_a_kg < m.a_kg))
    return fmt("uncertainty.delta_a", "must be in [0, model.a)", u.delta_a_kg);
  if (!(finite(u.delta_b_kg_per_m) && u.delta_b_kg_per_m >= 0 && u.delta_b_kg_per_m < m.b_kg_per_m))
    return fmt("uncertainty.delta_b", "must be in [0, model.b)", u.delta_b_kg_per_m);
  if (!(finite(u.delta_N_n) && u.delta_N_n >= 0))
    return fmt("uncertainty.delta_N", "must be >= 0", u.delta_N_n);
  if (!(finite(u.D_n) && u.D_n >= 0)) return fmt("uncertainty.D", "must be >= 0", u.D_n);

  if (!(p.time_optimal.u1_n < 0))
    return fmt("thrust.time_optimal.u1", "must be < 0 (reverse thrust)", p.time_optimal.u1_n);
  if (!(p.time_optimal.u2_n > 0))
    return fmt("thrust.time_optimal.u2", "must be > 0 (forward thrust)", p.time_optimal.u2_n);
  if (auto e = validate_forces(m, p.time_optimal, "thrust.time_optimal"); !e.empty()) return e;
  if (auto e = validate_forces(m, p.energy_saving, "thrust.energy_saving"); !e.empty()) return e;

  const auto& l = p.limits;
  if (!(finite(l.low_n) && l.low_n < 0)) return fmt("thrust.limits.low", "must be < 0", l.low_n);
  if (!(finite(l.high_n) && l.high_n > 0))
    return fmt("thrust.limits.high", "must be > 0", l.high_n);
  for (const auto* fp : {&p.time_optimal, &p.energy_saving}) {
    const char* name = fp == &p.time_optimal ? "thrust.time_optimal" : "thrust.energy_saving";
    if (fp->u1_n < l.low_n)
      return fmt((std::string(name) + ".u1").c_str(), "must be >= thrust.limits.low", fp->u1_n);
    if (fp->u2_n > l.high_n)
      return fmt((std::string(name) + ".u2").c_str(), "must be <= thrust.limits.high", fp->u2_n);
  }

  const auto& c = p.controller;
  if (!(finite(c.lambda_per_s) && c.lambda_per_s > 0))
    return fmt("controller.lambda", "must be > 0", c.lambda_per_s);
  if (!(finite(c.phi_mps) && c.phi_mps > 0)) return fmt("controller.phi", "must be > 0", c.phi_mps);
  if (!(finite(c.eta_mps2) && c.eta_mps2 > 0))
    return fmt("controller.eta", "must be > 0", c.eta_mps2);

  if (!(finite(p.trajectory.xi) && p.trajectory.xi > 0 && p.trajectory.xi < 1))
    return fmt("trajectory.xi", "must be in (0, 1)", p.trajectory.xi);

  if (!(finite(p.energy.coefficient_w_per_n_pow) && p.energy.coefficient_w_per_n_pow >= 0))
    return fmt("energy.coefficient", "must be >= 0", p.energy.coefficient_w_per_n_pow);
  if (!(finite(p.energy.exponent) && p.energy.exponent >= 1))
    return fmt("energy.exponent", "must be >= 1", p.energy.exponent);
  if (!(finite(p.max_depth_m) && p.max_depth_m > 0))
    return fmt("operation.max_depth", "must be > 0", p.max_depth_m);
  return {};
}

const char* to_string(Mode m) noexcept {
  return m == Mode::TimeOptimal ? "time-optimal" : "energy-saving";
}
const char* to_string(Continuity c) noexcept { return c == Continuity::Paper ? "paper" : "smooth"; }

}  // namespace uuv::core
