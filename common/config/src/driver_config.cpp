#include "uuv/config/driver_config.hpp"

#include <sstream>

#include "uuv/config/yaml_util.hpp"
#include "uuv/vehicle/pca9685.hpp"

namespace uuv::config {
namespace {

using config::Node;

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

DriverConfig read(const Node& root) {
  root.require_map();
  root.require_keys({"thrust_curve", "thrusters", "pwm", "serial", "pca9685"});
  DriverConfig c;

  const Node tc = root.at("thrust_curve");
  tc.require_keys({"neutral", "deadband", "points"});
  c.curve.neutral_us = tc.get_double("neutral", c.curve.neutral_us);
  if (auto db = tc.find("deadband")) {
    const auto v = db->as_doubles(2);
    c.curve.deadband_low_us = v[0];
    c.curve.deadband_high_us = v[1];
  }
  const Node pts = tc.at("points");
  const std::size_t n = pts.require_sequence();
  for (std::size_t i = 0; i < n; ++i) {
    const auto v = pts.element(i).as_doubles(2);
    c.curve.points.push_back({v[0], v[1]});
  }
  if (const std::string e = c.curve.validate(); !e.empty()) tc.fail(e);
  const vehicle::ThrustCurve curve(c.curve);

  const Node th = root.at("thrusters");
  const std::size_t m = th.require_sequence();
  for (std::size_t i = 0; i < m; ++i) {
    const Node t = th.element(i);
    t.require_keys({"name", "channel", "direction", "weight", "min_force", "max_force"});
    vehicle::ThrusterSpec s;
    s.name = t.at("name").as_string();
    const long long ch = t.at("channel").as_int();
    if (ch < 0 || ch >= vehicle::pca9685::kChannels) {
      t.at("channel").fail("must be in [0, " + std::to_string(vehicle::pca9685::kChannels - 1) +
                           "]");
    }
    s.channel = static_cast<int>(ch);
    const long long dir = t.at("direction").as_int();
    if (dir != 1 && dir != -1) t.at("direction").fail("must be 1 or -1");
    s.direction = static_cast<double>(dir);
    s.weight = t.get_double("weight", 1.0);
    if (!(s.weight >= 0)) t.at("weight").fail("must be >= 0");
    s.min_n = t.get_double("min_force", curve.max_reverse_n());
    s.max_n = t.get_double("max_force", curve.max_forward_n());
    if (auto f = t.find("min_force"); f && !(s.min_n < 0 && s.min_n >= curve.max_reverse_n())) {
      f->fail("must be in [" + num(curve.max_reverse_n()) + ", 0) (the curve's reverse range)");
    }
    if (auto f = t.find("max_force"); f && !(s.max_n > 0 && s.max_n <= curve.max_forward_n())) {
      f->fail("must be in (0, " + num(curve.max_forward_n()) + "] (the curve's forward range)");
    }
    c.thrusters.push_back(s);
  }
  if (const std::string e =
          vehicle::validate_thrusters(c.thrusters, vehicle::pca9685::kChannels - 1);
      !e.empty()) {
    th.fail(e);
  }

  if (auto p = root.find("pwm")) {
    p->require_keys({"frequency"});
    c.pwm_frequency_hz = p->get_double("frequency", c.pwm_frequency_hz);
    if (!(c.pwm_frequency_hz >= 24 && c.pwm_frequency_hz <= 400)) {
      p->at("frequency").fail("must be in [24, 400] Hz (PCA9685 range for servo pulses)");
    }
    if (curve.max_pulse_us() * 1e-6 * c.pwm_frequency_hz >= 1.0) {
      p->at("frequency").fail("the longest pulse does not fit in one PWM period");
    }
  }
  if (auto s = root.find("serial")) {
    s->require_keys({"device", "baud"});
    if (auto d = s->find("device")) c.serial_device = d->as_string();
    if (auto b = s->find("baud")) c.serial_baud = static_cast<int>(b->as_int());
  }
  if (auto s = root.find("pca9685")) {
    s->require_keys({"device", "address", "oscillator"});
    if (auto d = s->find("device")) c.i2c_device = d->as_string();
    if (auto a = s->find("address")) {
      const long long v = a->as_int();
      if (v < 0x03 || v > 0x77) a->fail("must be a 7-bit I2C address in [0x03, 0x77]");
      c.i2c_address = static_cast<int>(v);
    }
    c.oscillator_hz = s->get_double("oscillator", c.oscillator_hz);
    if (!(c.oscillator_hz >= 20e6 && c.oscillator_hz <= 50e6)) {
      s->at("oscillator").fail("must be in [20e6, 50e6] Hz");
    }
  }
  return c;
}

}  // namespace

DriverConfig parse_driver_config(const std::string& text, const std::string& name) {
  return read(config::parse_text(text, name));
}

DriverConfig load_driver_config(const std::string& path) { return read(config::parse_file(path)); }

}  // namespace uuv::config
