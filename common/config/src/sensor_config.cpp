#include "uuv/config/sensor_config.hpp"

#include <sstream>

#include "uuv/config/yaml_util.hpp"

namespace uuv::config {
namespace {

using config::Node;

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

double positive(const Node& map, const char* key, double fallback) {
  const auto n = map.find(key);
  if (!n) return fallback;
  const double v = n->as_double();
  if (!(v > 0)) n->fail("must be > 0 (got " + num(v) + ")");
  return v;
}

SensorConfig read(const Node& root) {
  SensorConfig c;
  if (root.yaml().IsNull()) return c;  // an empty file: all defaults
  root.require_keys({"fluid", "sensor", "kalman"});
  if (auto f = root.find("fluid")) {
    f->require_keys({"density", "gravity", "surface_pressure"});
    c.pressure.density_kg_m3 = positive(*f, "density", c.pressure.density_kg_m3);
    c.pressure.gravity_mps2 = positive(*f, "gravity", c.pressure.gravity_mps2);
    c.pressure.surface_pressure_pa =
        positive(*f, "surface_pressure", c.pressure.surface_pressure_pa);
  }
  if (auto s = root.find("sensor")) {
    s->require_keys({"min_pressure", "max_pressure", "dropout_timeout", "recover_readings"});
    if (auto n = s->find("min_pressure")) {
      c.pressure.min_pa = n->as_double();
      if (!(c.pressure.min_pa >= 0)) n->fail("must be >= 0");
    }
    c.pressure.max_pa = positive(*s, "max_pressure", c.pressure.max_pa);
    if (!(c.pressure.max_pa > c.pressure.min_pa)) {
      root.source()->fail("sensor.max_pressure",
                          "must be > sensor.min_pressure (" + num(c.pressure.min_pa) + ")");
    }
    if (!(c.pressure.surface_pressure_pa >= c.pressure.min_pa &&
          c.pressure.surface_pressure_pa <= c.pressure.max_pa)) {
      root.source()->fail("fluid.surface_pressure", "must lie inside the sensor range");
    }
    c.dropout_timeout_s = positive(*s, "dropout_timeout", c.dropout_timeout_s);
    if (auto n = s->find("recover_readings")) {
      const long long v = n->as_int();
      if (v < 1 || v > 1000) n->fail("must be in [1, 1000]");
      c.recover_readings = static_cast<int>(v);
    }
  }
  if (auto k = root.find("kalman")) {
    k->require_keys({"measurement_sigma", "jerk_psd", "initial_velocity_sigma",
                     "initial_accel_sigma", "prediction", "accel_psd", "bias_psd", "force_timeout",
                     "status_timeout"});
    c.kalman.measurement_sigma_m = positive(*k, "measurement_sigma", c.kalman.measurement_sigma_m);
    c.kalman.jerk_psd = positive(*k, "jerk_psd", c.kalman.jerk_psd);
    c.kalman.init_velocity_sigma_mps =
        positive(*k, "initial_velocity_sigma", c.kalman.init_velocity_sigma_mps);
    c.kalman.init_accel_sigma_mps2 =
        positive(*k, "initial_accel_sigma", c.kalman.init_accel_sigma_mps2);
    if (auto n = k->find("prediction")) {
      const std::string v = n->as_string();
      if (v != "model" && v != "constant-acceleration")
        n->fail("must be model or constant-acceleration (got '" + v + "')");
      c.kalman.model.enabled = v == "model";
    }
    auto& m = c.kalman.model;
    m.accel_psd = positive(*k, "accel_psd", m.accel_psd);
    m.bias_psd = positive(*k, "bias_psd", m.bias_psd);
    m.force_timeout_s = positive(*k, "force_timeout", m.force_timeout_s);
    c.force.status_timeout_s = positive(*k, "status_timeout", c.force.status_timeout_s);
  }
  return c;
}

}  // namespace

SensorConfig parse_sensor_config(const std::string& text, const std::string& name) {
  return read(config::parse_text(text, name));
}

SensorConfig load_sensor_config(const std::string& path) { return read(config::parse_file(path)); }

}  // namespace uuv::config
