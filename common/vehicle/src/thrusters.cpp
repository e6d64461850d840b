#include "uuv/vehicle/thrusters.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <utility>

namespace uuv::vehicle {

namespace {

bool finite(double v) { return std::isfinite(v); }

/// Linear interpolation of y(x) on points sorted by x, clamped to the ends.
double interp(const std::vector<CurvePoint>& pts, double x, bool x_is_force) {
  auto xv = [&](const CurvePoint& p) { return x_is_force ? p.force_n : p.pulse_us; };
  auto yv = [&](const CurvePoint& p) { return x_is_force ? p.pulse_us : p.force_n; };
  if (x <= xv(pts.front())) return yv(pts.front());
  if (x >= xv(pts.back())) return yv(pts.back());
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const double x0 = xv(pts[i - 1]), x1 = xv(pts[i]);
    if (x <= x1) {
      if (x1 == x0) return yv(pts[i]);
      const double w = (x - x0) / (x1 - x0);
      return yv(pts[i - 1]) + w * (yv(pts[i]) - yv(pts[i - 1]));
    }
  }
  return yv(pts.back());
}

}  // namespace

std::string ThrustCurveParams::validate() const {
  if (!(finite(neutral_us) && finite(deadband_low_us) && finite(deadband_high_us)))
    return "pulse widths must be finite";
  if (!(deadband_low_us <= neutral_us && neutral_us <= deadband_high_us))
    return "deadband must satisfy low <= neutral <= high";
  if (points.size() < 2) return "the table needs at least one reverse and one forward point";
  bool rev = false, fwd = false;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    const std::string at = "point " + std::to_string(i) + ": ";
    if (!(finite(p.pulse_us) && finite(p.force_n))) return at + "must be finite";
    if (i > 0 && !(p.pulse_us > points[i - 1].pulse_us))
      return at + "pulse widths must be strictly increasing";
    if (i > 0 && p.force_n < points[i - 1].force_n) return at + "forces must not decrease";
    if (p.pulse_us >= deadband_low_us && p.pulse_us <= deadband_high_us)
      return at + "inside the deadband";
    if (p.pulse_us < deadband_low_us) {
      if (!(p.force_n < 0)) return at + "a point below the deadband must have a force < 0";
      rev = true;
    } else {
      if (!(p.force_n > 0)) return at + "a point above the deadband must have a force > 0";
      fwd = true;
    }
  }
  if (!rev || !fwd) return "the table needs at least one reverse and one forward point";
  return {};
}

ThrustCurveParams ThrustCurveParams::t200_16v_approx() {
  // kgf read off the published T200 16 V chart shape, rounded, times 9.80665.
  constexpr double g = 9.80665;
  ThrustCurveParams p;
  const std::pair<double, double> kgf[] = {
      {1100, -4.07}, {1150, -3.52}, {1200, -2.90}, {1250, -2.25}, {1300, -1.65}, {1350, -1.08},
      {1400, -0.60}, {1450, -0.21}, {1550, 0.27},  {1600, 0.80},  {1650, 1.44},  {1700, 2.14},
      {1750, 2.90},  {1800, 3.71},  {1850, 4.50},  {1900, 5.25}};
  for (const auto& [us, f] : kgf) p.points.push_back({us, f * g});
  return p;
}

ThrustCurve::ThrustCurve(ThrustCurveParams p) : p_(std::move(p)) {
  if (const std::string e = p_.validate(); !e.empty()) throw std::invalid_argument(e);
  for (const auto& pt : p_.points) {
    if (pt.pulse_us < p_.deadband_low_us) rev_.push_back(pt);
  }
  rev_.push_back({p_.deadband_low_us, 0.0});
  fwd_.push_back({p_.deadband_high_us, 0.0});
  for (const auto& pt : p_.points) {
    if (pt.pulse_us > p_.deadband_high_us) fwd_.push_back(pt);
  }
}

double ThrustCurve::pulse_us(double f) const {
  if (!finite(f) || f == 0.0) return p_.neutral_us;
  return interp(f > 0 ? fwd_ : rev_, f, true);
}

std::uint16_t ThrustCurve::pulse_us_rounded(double f) const {
  return static_cast<std::uint16_t>(std::lround(pulse_us(f)));
}

double ThrustCurve::force_n(double us) const {
  if (!finite(us)) return 0.0;
  if (us >= p_.deadband_low_us && us <= p_.deadband_high_us) return 0.0;
  return interp(us > p_.deadband_high_us ? fwd_ : rev_, us, false);
}

std::string validate_thrusters(const std::vector<ThrusterSpec>& t, int max_channel) {
  if (t.empty()) return "at least one thruster is required";
  if (t.size() > kMaxThrusters) return "at most " + std::to_string(kMaxThrusters) + " thrusters";
  std::set<int> channels;
  double wsum = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const auto& s = t[i];
    const std::string at = "thruster " + std::to_string(i) + " (" + s.name + "): ";
    if (s.channel < 0 || s.channel > max_channel)
      return at + "channel must be in [0, " + std::to_string(max_channel) + "]";
    if (!channels.insert(s.channel).second) return at + "channel used twice";
    if (!(s.direction == 1.0 || s.direction == -1.0)) return at + "direction must be 1 or -1";
    if (!(finite(s.weight) && s.weight >= 0)) return at + "weight must be >= 0";
    if (!(finite(s.min_n) && s.min_n < 0)) return at + "min_n must be < 0";
    if (!(finite(s.max_n) && s.max_n > 0)) return at + "max_n must be > 0";
    wsum += s.weight;
  }
  if (!(wsum > 0)) return "the weights must have a positive sum";
  return {};
}

Allocation allocate(const std::vector<ThrusterSpec>& t, double heave_n) {
  Allocation a;
  a.count = std::min(t.size(), kMaxThrusters);
  if (!finite(heave_n) || heave_n == 0.0) return a;
  double wsum = 0;
  for (std::size_t i = 0; i < a.count; ++i) wsum += t[i].weight;
  if (!(wsum > 0)) return a;
  double s = 1.0;
  for (std::size_t i = 0; i < a.count; ++i) {
    const double f = t[i].direction * heave_n * t[i].weight / wsum;
    a.force_n[i] = f;
    if (f > t[i].max_n) s = std::min(s, t[i].max_n / f);
    if (f < t[i].min_n) s = std::min(s, t[i].min_n / f);
  }
  if (s < 1.0) {
    for (std::size_t i = 0; i < a.count; ++i) a.force_n[i] *= s;
    a.saturated = true;
  }
  a.scale = s;
  a.heave_n = s * heave_n;
  return a;
}

HeaveRange heave_range(const std::vector<ThrusterSpec>& t) {
  // The achieved force is s * F with s limited by the tightest thruster: find F where s = 1
  // exactly, for each direction, as the minimum of the per-thruster limits.
  double wsum = 0;
  for (const auto& s : t) wsum += s.weight;
  HeaveRange r;
  if (!(wsum > 0)) return r;
  double down = INFINITY, up = -INFINITY;
  for (const auto& s : t) {
    if (s.weight <= 0) continue;
    const double share = s.weight / wsum;
    // F > 0: own force direction * F * share within [min, max].
    const double lim_down = (s.direction > 0 ? s.max_n : -s.min_n) / share;
    const double lim_up = (s.direction > 0 ? s.min_n : -s.max_n) / share;
    down = std::min(down, lim_down);
    up = std::max(up, lim_up);
  }
  r.max_n = down;
  r.min_n = up;
  return r;
}

}  // namespace uuv::vehicle
