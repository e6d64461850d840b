#include "vehicle_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>

namespace uuv::ident_cli {

std::string vehicle_yaml(const core::VehicleParams& v, const std::vector<std::string>& header) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  for (const auto& h : header) e << YAML::Comment(h) << YAML::Newline;
  e << YAML::BeginMap;
  e << YAML::Key << "model" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "a" << YAML::Value << v.model.a_kg;
  e << YAML::Key << "b" << YAML::Value << v.model.b_kg_per_m;
  e << YAML::Key << "N" << YAML::Value << v.model.N_n << YAML::EndMap;
  e << YAML::Key << "uncertainty" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "delta_a" << YAML::Value << v.uncertainty.delta_a_kg;
  e << YAML::Key << "delta_b" << YAML::Value << v.uncertainty.delta_b_kg_per_m;
  e << YAML::Key << "delta_N" << YAML::Value << v.uncertainty.delta_N_n;
  e << YAML::Key << "D" << YAML::Value << v.uncertainty.D_n << YAML::EndMap;
  e << YAML::Key << "thrust" << YAML::Value << YAML::BeginMap;
  for (const auto mode : {core::Mode::TimeOptimal, core::Mode::EnergySaving}) {
    e << YAML::Key << (mode == core::Mode::TimeOptimal ? "time_optimal" : "energy_saving")
      << YAML::Value << YAML::BeginMap << YAML::Key << "u1" << YAML::Value << v.forces(mode).u1_n
      << YAML::Key << "u2" << YAML::Value << v.forces(mode).u2_n << YAML::EndMap;
  }
  e << YAML::Key << "limits" << YAML::Value << YAML::BeginMap << YAML::Key << "low" << YAML::Value
    << v.limits.low_n << YAML::Key << "high" << YAML::Value << v.limits.high_n << YAML::EndMap;
  e << YAML::EndMap;
  e << YAML::Key << "controller" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "lambda" << YAML::Value << v.controller.lambda_per_s;
  e << YAML::Key << "phi" << YAML::Value << v.controller.phi_mps;
  e << YAML::Key << "eta" << YAML::Value << v.controller.eta_mps2 << YAML::EndMap;
  e << YAML::Key << "trajectory" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "xi" << YAML::Value << v.trajectory.xi;
  e << YAML::Key << "continuity" << YAML::Value << core::to_string(v.trajectory.continuity)
    << YAML::EndMap;
  e << YAML::Key << "energy" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "coefficient" << YAML::Value << v.energy.coefficient_w_per_n_pow;
  e << YAML::Key << "exponent" << YAML::Value << v.energy.exponent << YAML::EndMap;
  e << YAML::Key << "operation" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "max_depth" << YAML::Value << v.max_depth_m << YAML::EndMap;
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

bool write_vehicle_yaml(const std::string& path, const core::VehicleParams& v,
                        const std::vector<std::string>& header, std::string& error) {
  std::ofstream f(path);
  if (!f) {
    error = "cannot write " + path;
    return false;
  }
  f << vehicle_yaml(v, header);
  if (!f) {
    error = "error writing " + path;
    return false;
  }
  return true;
}

}  // namespace uuv::ident_cli
