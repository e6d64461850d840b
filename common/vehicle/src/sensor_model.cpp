#include "uuv/vehicle/sensor_model.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace uuv::vehicle {

namespace {
bool finite_ge0(double v) { return std::isfinite(v) && v >= 0; }

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

bool parse_double(const std::string& text, double& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (errno != 0 || end != text.c_str() + text.size() || !std::isfinite(v)) return false;
  out = v;
  return true;
}

bool parse_u64(const std::string& text, std::uint64_t& out) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) return false;
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (errno != 0 || end != text.c_str() + text.size()) return false;
  out = v;
  return true;
}
}  // namespace

std::string DepthSensorModel::validate() const {
  if (!finite_ge0(noise_sigma_m)) return "sensor.noise_sigma must be >= 0";
  if (!finite_ge0(quantisation_m)) return "sensor.quantisation must be >= 0";
  if (!(std::isfinite(rate_hz) && rate_hz > 0)) return "sensor.rate must be > 0";
  if (!finite_ge0(latency_s)) return "sensor.latency must be >= 0";
  if (effective_sigma_m() <= 0) return "sensor.noise_sigma or sensor.quantisation must be > 0";
  return {};
}

double DepthSensorModel::effective_sigma_m() const {
  return std::sqrt(noise_sigma_m * noise_sigma_m + quantisation_m * quantisation_m / 12.0);
}

std::string DepthSensorModel::describe() const {
  char line[160];
  std::snprintf(line, sizeof line,
                "noise %.3g mm, quantisation %.3g mm, %.4g Hz, latency %.3g ms, seed %llu",
                1e3 * noise_sigma_m, 1e3 * quantisation_m, rate_hz, 1e3 * latency_s,
                static_cast<unsigned long long>(seed));
  return line;
}

std::string parse_sensor_spec(const std::string& spec, DepthSensorModel& out) {
  DepthSensorModel m;  // bar30 defaults
  if (trim(spec).empty()) return "--sensor: empty (use bar30 or key=value items)";
  std::size_t pos = 0;
  while (pos <= spec.size()) {
    const std::size_t comma = spec.find(',', pos);
    const std::string item =
        trim(spec.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos));
    pos = comma == std::string::npos ? spec.size() + 1 : comma + 1;
    if (item == "bar30") continue;
    const std::size_t eq = item.find('=');
    if (item.empty() || eq == std::string::npos)
      return "--sensor: '" + item +
             "' is neither bar30 nor key=value (keys: noise, quantisation, "
             "rate, latency, seed)";
    const std::string key = trim(item.substr(0, eq)), value = trim(item.substr(eq + 1));
    double* target = key == "noise"          ? &m.noise_sigma_m
                     : key == "quantisation" ? &m.quantisation_m
                     : key == "rate"         ? &m.rate_hz
                     : key == "latency"      ? &m.latency_s
                                             : nullptr;
    if (key == "seed") {
      if (!parse_u64(value, m.seed))
        return "--sensor: seed '" + value + "' is not an unsigned integer";
    } else if (target == nullptr) {
      return "--sensor: unknown key '" + key + "' (keys: noise, quantisation, rate, latency, seed)";
    } else if (!parse_double(value, *target)) {
      return "--sensor: " + key + " '" + value + "' is not a finite number";
    }
  }
  if (std::string e = m.validate(); !e.empty()) return "--sensor: " + e;
  out = m;
  return {};
}

DepthFilterParams filter_params_for(const DepthSensorModel& s) {
  DepthFilterParams p;  // the service's defaults (jerk PSD, initial sigmas)
  const double sigma = s.effective_sigma_m();
  if (sigma > 0) p.measurement_sigma_m = sigma;
  return p;
}

DepthFilterParams filter_params_for(const DepthSensorModel& s, const core::DepthModel& model) {
  DepthFilterParams p = filter_params_for(s);
  p.model.enabled = true;
  p.model.a_kg = model.a_kg;
  p.model.b_kg_per_m = model.b_kg_per_m;
  p.model.N_n = model.N_n;
  return p;
}

double NoisyDepthSensor::measure(double z) {
  double r = z + m_.noise_sigma_m * normal_(rng_);
  if (m_.quantisation_m > 0) r = m_.quantisation_m * std::round(r / m_.quantisation_m);
  return r;
}

void SensedDepthPath::on_truth(double t, double z) {
  const double period = 1.0 / sensor_.model().rate_hz;
  if (!have_truth_) {
    have_truth_ = true;
    first_t_ = t;
    next_sample_t_ = t;
    last_t_ = t;
    last_z_ = z;
  }
  if (t < last_t_) return;  // time must not go back
  while (next_sample_t_ <= t + 1e-12) {
    const double tau = next_sample_t_;
    const double span = t - last_t_;
    const double zi = span > 0 ? last_z_ + (z - last_z_) * (tau - last_t_) / span : z;
    pending_.emplace_back(tau + sensor_.model().latency_s, sensor_.measure(zi));
    ++sample_index_;
    next_sample_t_ = first_t_ + static_cast<double>(sample_index_) * period;
  }
  last_t_ = t;
  last_z_ = z;
}

void SensedDepthPath::on_force(double t, double force_n) {
  apply_readings(t);
  filter_.set_force(t, force_n);
}

DepthEstimate SensedDepthPath::state_at(double t) {
  apply_readings(t);
  DepthEstimate e;
  if (!filter_.initialised()) return e;
  filter_.predict_to(t);
  e.depth_m = filter_.depth_m();
  e.velocity_mps = filter_.velocity_mps();
  e.accel_mps2 = filter_.accel_mps2();
  e.valid = true;
  return e;
}

void SensedDepthPath::apply_readings(double t) {
  while (!pending_.empty() && pending_.front().first <= t + 1e-12) {
    const auto [arrival, z] = pending_.front();
    pending_.pop_front();
    ++readings_;
    if (!filter_.initialised()) {
      filter_.init(arrival, z);
    } else {
      filter_.predict_to(arrival);
      filter_.update(z);
    }
  }
}

}  // namespace uuv::vehicle
