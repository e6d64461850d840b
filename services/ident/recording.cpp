#include "recording.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "uuv/mcap/cdr.hpp"
#include "uuv/mcap/idl.hpp"
#include "uuv/mcap/reader.hpp"

namespace uuv::ident_cli {
namespace {

const char* kState = "uuv/vehicle_state";
const char* kStatus = "uuv/thruster_status";
const char* kCommand = "uuv/thrust_command";

bool number(const mcap::cdr::Value& v, double& out) {
  if (const auto* d = std::get_if<double>(&v)) {
    out = *d;
    return true;
  }
  if (const auto* i = std::get_if<std::int64_t>(&v)) {
    out = static_cast<double>(*i);
    return true;
  }
  if (const auto* u = std::get_if<std::uint64_t>(&v)) {
    out = static_cast<double>(*u);
    return true;
  }
  if (const auto* b = std::get_if<bool>(&v)) {
    out = *b ? 1.0 : 0.0;
    return true;
  }
  return false;
}

struct Row {
  std::int64_t stamp_ns = 0;
  double a = 0, b = 0;
  double commanded = NAN;  ///< status only: its commanded_force_n
};

void sort_unique(std::vector<Row>& rows) {
  std::stable_sort(rows.begin(), rows.end(),
                   [](const Row& x, const Row& y) { return x.stamp_ns < y.stamp_ns; });
  // a re-delivered sample (same stamp) keeps its last value
  std::vector<Row> out;
  for (const auto& r : rows) {
    if (!out.empty() && out.back().stamp_ns == r.stamp_ns)
      out.back() = r;
    else
      out.push_back(r);
  }
  rows = std::move(out);
}

}  // namespace

/// The applied force of every command: clamped to the limits, 0 N while the latest status
/// (at or before the command's stamp) says neutral. Counts the statuses whose applied force
/// is not the clamp of their commanded force (other limits than the vehicle file's).
std::vector<Row> applied_from_commands(const std::vector<Row>& commands,
                                       const std::vector<Row>& statuses, const ForceLimits& lim,
                                       std::size_t& mismatched) {
  std::vector<Row> out;
  out.reserve(commands.size());
  std::size_t j = 0;
  bool neutral = !statuses.empty() && statuses.front().stamp_ns > commands.front().stamp_ns;
  for (const auto& c : commands) {
    while (j < statuses.size() && statuses[j].stamp_ns <= c.stamp_ns)
      neutral = statuses[j++].b != 0;
    Row r = c;
    r.a = neutral ? 0.0 : std::clamp(c.a, lim.low_n, lim.high_n);
    out.push_back(r);
  }
  mismatched = 0;
  for (const auto& s : statuses)
    if (s.b == 0 && std::isfinite(s.commanded) &&
        std::fabs(std::clamp(s.commanded, lim.low_n, lim.high_n) - s.a) > 1e-6)
      ++mismatched;
  return out;
}

bool read_recording(const std::string& path, const std::string& vid, ForceSource src,
                    ident::DiveRecord& out, RecordingInfo& info, std::string& error,
                    const ForceLimits& limits) {
  mcap::Reader r;
  if (!r.open(path)) {
    error = path + ": " + r.error();
    return false;
  }
  info.index = r.used_summary()
                   ? "indexed"
                   : std::string("scanned (no valid summary") +
                         (r.truncated() ? ": file truncated" : "") +
                         (r.scan_stop_reason().empty() ? "" : ", " + r.scan_stop_reason()) + ")";
  for (const auto& w : r.warnings()) info.warnings.push_back("recording: " + w);
  std::map<std::uint16_t, mcap::idl::TypeSet> types;
  std::map<std::uint16_t, std::string> topic_of;
  for (const auto& [id, ch] : r.channels()) {
    if (ch.topic != kState && ch.topic != kStatus && ch.topic != kCommand) continue;
    const mcap::Schema* sc = r.schema(ch.schema_id);
    if (sc == nullptr || sc->encoding != "omgidl" || ch.message_encoding != "cdr") {
      info.warnings.push_back("channel " + std::to_string(id) + " (" + ch.topic +
                              ") is not cdr + omgidl: skipped");
      continue;
    }
    std::string err;
    if (types.count(ch.schema_id) == 0 && !types[ch.schema_id].parse(sc->data_string(), &err)) {
      error = path + ": schema " + sc->name + ": " + err;
      return false;
    }
    topic_of[id] = ch.topic;
  }
  if (topic_of.empty()) {
    error = path + ": no " + std::string(kState) + " / " + kStatus + " / " + kCommand +
            " channel in the recording";
    return false;
  }
  std::vector<Row> states, statuses, commands;
  const bool ok = r.read_messages([&](const mcap::MessageView& m) {
    const auto it = topic_of.find(m.channel_id);
    if (it == topic_of.end() || m.schema == nullptr) return true;
    const auto res = mcap::cdr::decode(types[m.schema->id], m.schema->name, m.data, m.size);
    if (!res.ok) {
      ++info.undecodable;
      return true;
    }
    std::string id;
    Row row;
    double stamp = NAN;
    double depth = NAN;
    double vel = NAN;
    double force = NAN;
    double applied = NAN;
    double neutral = 0;
    double commanded = NAN;
    for (const auto& f : res.fields) {
      if (f.path == "vehicle_id") {
        if (const auto* s = std::get_if<std::string>(&f.value)) id = *s;
      } else if (f.path == "stamp_ns") {
        if (const auto* i = std::get_if<std::int64_t>(&f.value)) row.stamp_ns = *i;
        number(f.value, stamp);
      } else if (f.path == "depth_m")
        number(f.value, depth);
      else if (f.path == "velocity_mps")
        number(f.value, vel);
      else if (f.path == "heave_force_n")
        number(f.value, force);
      else if (f.path == "applied_force_n")
        number(f.value, applied);
      else if (f.path == "commanded_force_n")
        number(f.value, commanded);
      else if (f.path == "neutral")
        number(f.value, neutral);
    }
    info.vehicles.insert(id);
    if (id != vid) return true;
    if (it->second == kState) {
      row.a = depth;
      row.b = vel;
      states.push_back(row);
    } else if (it->second == kStatus) {
      row.a = applied;
      row.b = neutral;
      row.commanded = commanded;
      statuses.push_back(row);
    } else {
      row.a = force;
      commands.push_back(row);
    }
    return true;
  });
  if (!ok) info.warnings.push_back("recording: read stopped early: " + r.error());
  info.states = states.size();
  info.statuses = statuses.size();
  info.commands = commands.size();
  if (states.empty() && statuses.empty() && commands.empty()) {
    std::string seen;
    for (const auto& v : info.vehicles) seen += (seen.empty() ? "" : ", ") + ("'" + v + "'");
    error = path + ": no samples of vehicle '" + vid +
            "' in the recording (vehicles: " + (seen.empty() ? std::string("none") : seen) + ")";
    return false;
  }
  if (states.empty()) {
    error = path + ": vehicle '" + vid + "' has no " + kState + " samples (the depth)";
    return false;
  }
  sort_unique(states);
  sort_unique(statuses);
  sort_unique(commands);
  // A status at less than half the command rate misses most force changes (the simulator
  // and the driver publish it at 10 Hz): then the commands, through the status's picture.
  const bool sparse_status = 2 * statuses.size() < commands.size();
  std::vector<Row> f;
  if (src == ForceSource::Status ||
      (src == ForceSource::Auto && !statuses.empty() && !sparse_status)) {
    f = std::move(statuses);  // moved, not copied: GCC 12 -O3 flags a false -Wnonnull in the copy
    info.force_topic = std::string(kStatus) + " applied_force_n";
  } else if (src == ForceSource::Auto && !statuses.empty()) {
    std::size_t mismatched = 0;
    f = applied_from_commands(commands, statuses, limits, mismatched);
    info.force_topic = std::string(kCommand) +
                       " heave_force_n clamped to the thrust limits, 0 N while " + kStatus +
                       " says neutral (" + std::to_string(statuses.size()) + " statuses for " +
                       std::to_string(commands.size()) + " commands)";
    if (mismatched > 0)
      info.warnings.push_back(
          std::to_string(mismatched) +
          " thruster statuses applied another force than the command "
          "clamped to the vehicle file's thrust.limits: are they the vehicle's limits?");
  } else {
    f = std::move(commands);
    info.force_topic = std::string(kCommand) + " heave_force_n";
  }
  if (f.empty()) {
    error = path + ": vehicle '" + vid + "' has no force samples on " + info.force_topic;
    return false;
  }
  const std::int64_t t0 = states.front().stamp_ns;
  info.t0_ns = static_cast<double>(t0);
  out = ident::DiveRecord{};
  bool any_vel = false;
  for (const auto& s : states) any_vel |= std::isfinite(s.b);
  for (const auto& s : states) {
    if (!std::isfinite(s.a)) continue;
    out.t_s.push_back(1e-9 * static_cast<double>(s.stamp_ns - t0));
    out.depth_m.push_back(s.a);
    if (any_vel) out.velocity_mps.push_back(s.b);
  }
  for (const auto& c : f) {
    if (!std::isfinite(c.a)) continue;
    out.force_t_s.push_back(1e-9 * static_cast<double>(c.stamp_ns - t0));
    out.force_n.push_back(c.a);
  }
  return true;
}

}  // namespace uuv::ident_cli
