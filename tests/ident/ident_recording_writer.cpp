// ident_recording_writer — a synthetic uuv_bag recording of an excitation dive, for the
// uuv_ident CLI tests (tests/ident/cli_test.py) and to try uuv_ident by hand.
//   ident_recording_writer OUT.mcap --vehicle TRUE.yaml [--mission M.yaml | --hold-only]
//       [--vehicle-id ID] [--other-id ID2] [--no-status] [--seed N] [--truncate FRACTION]
//       [--duration S]
// The dive: the mission flown by uuv::core (ident::fly_mission) on the true plant with the
// Bar30-class sensor model and the depth filter; written with the project's MCAP writer as
// uuv_bag writes it (profile ros2, self-contained omgidl schemas from idl/, CDR_LE payloads,
// one state, command and thruster status per 10 ms; stamp_ns on the simulated clock).
// --other-id adds the same dive under a second vehicle id (a shared recording);
// --duration keeps the first S seconds of the dive (bench_ident: 120 s at 100 Hz);
// --truncate writes only the first FRACTION of the bytes (a recorder killed with -9: no
// summary, a cut chunk).
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "ident_fixtures.hpp"
#include "uuv/mcap/mcap.hpp"

namespace mc = uuv::mcap;
namespace idl = uuv::mcap::idl;

namespace {

using Value = std::variant<double, std::int64_t, std::uint64_t, bool, std::string>;

// XCDR1 little-endian encoder of a parsed IDL struct; fields by name (others zero).
class Encoder {
 public:
  Encoder(const idl::TypeSet& ts, const std::map<std::string, Value>& f) : ts_(ts), f_(f) {
    b_ = {0x00, 0x01, 0x00, 0x00};
  }
  std::vector<std::uint8_t> encode(const idl::Struct& st) {
    for (const auto& m : st.members) put_dims(m.type, m.dims, 0, m.name);
    return b_;
  }

 private:
  void align(std::size_t a) {
    while ((b_.size() - 4) % a) b_.push_back(0);
  }
  void le(std::uint64_t v, std::size_t n) {
    align(n);
    for (std::size_t i = 0; i < n; ++i) b_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void put_dims(const idl::TypeRef& t, const std::vector<std::uint32_t>& dims, std::size_t d,
                const std::string& name) {
    if (d == dims.size()) return put(t, name);
    for (std::uint32_t i = 0; i < dims[d]; ++i) put_dims(t, dims, d + 1, "");
  }
  double num(const std::string& name) const {
    const auto it = f_.find(name);
    if (it == f_.end()) return 0;
    if (const auto* d = std::get_if<double>(&it->second)) return *d;
    if (const auto* i = std::get_if<std::int64_t>(&it->second)) return static_cast<double>(*i);
    if (const auto* u = std::get_if<std::uint64_t>(&it->second)) return static_cast<double>(*u);
    if (const auto* b = std::get_if<bool>(&it->second)) return *b ? 1 : 0;
    return 0;
  }
  std::uint64_t integer(const std::string& name) const {
    const auto it = f_.find(name);
    if (it == f_.end()) return 0;
    if (const auto* i = std::get_if<std::int64_t>(&it->second))
      return static_cast<std::uint64_t>(*i);
    if (const auto* u = std::get_if<std::uint64_t>(&it->second)) return *u;
    if (const auto* b = std::get_if<bool>(&it->second)) return *b ? 1 : 0;
    return static_cast<std::uint64_t>(num(name));
  }
  void put(const idl::TypeRef& t, const std::string& name) {
    using K = idl::TypeRef::Kind;
    using P = idl::Primitive;
    switch (t.kind) {
      case K::String: {
        std::string s;
        if (const auto it = f_.find(name); it != f_.end())
          if (const auto* p = std::get_if<std::string>(&it->second)) s = *p;
        le(s.size() + 1, 4);
        b_.insert(b_.end(), s.begin(), s.end());
        b_.push_back(0);
        return;
      }
      case K::Sequence:
        le(0, 4);
        return;
      case K::Named:
        if (const auto* s = ts_.find_struct(t.name)) {
          for (const auto& m : s->members) put_dims(m.type, m.dims, 0, m.name);
          return;
        }
        if (ts_.find_enum(t.name)) return le(integer(name), 4);
        if (const auto* td = ts_.find_typedef(t.name)) return put_dims(td->type, td->dims, 0, name);
        return;
      case K::Primitive:
        switch (t.primitive) {
          case P::Bool:
          case P::Octet:
          case P::Char:
          case P::Int8:
          case P::UInt8:
            return le(integer(name) & 0xFF, 1);
          case P::Int16:
          case P::UInt16:
            return le(integer(name) & 0xFFFF, 2);
          case P::Int32:
          case P::UInt32:
            return le(integer(name) & 0xFFFFFFFFu, 4);
          case P::Int64:
          case P::UInt64:
            return le(integer(name), 8);
          case P::Float: {
            const float x = static_cast<float>(num(name));
            std::uint32_t u;
            std::memcpy(&u, &x, 4);
            return le(u, 4);
          }
          case P::Double: {
            const double x = num(name);
            std::uint64_t u;
            std::memcpy(&u, &x, 8);
            return le(u, 8);
          }
        }
    }
  }
  const idl::TypeSet& ts_;
  const std::map<std::string, Value>& f_;
  std::vector<std::uint8_t> b_;
};

int usage() {
  std::cerr << "usage: ident_recording_writer OUT.mcap --vehicle TRUE.yaml [--mission M.yaml | "
               "--hold-only]\n"
               "       [--vehicle-id ID] [--other-id ID2] [--no-status] [--seed N] [--truncate "
               "FRACTION]\n"
               "       [--duration S]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace uuv;
  if (argc < 2) return usage();
  std::string out = argv[1];
  std::string vehicle_file;
  std::string mission_file;
  std::string id = "auv1";
  std::string other;
  bool hold_only = false, status = true;
  std::uint64_t seed = 1;
  double truncate = 1.0, duration = 0.0;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--vehicle")
      vehicle_file = next();
    else if (a == "--mission")
      mission_file = next();
    else if (a == "--hold-only")
      hold_only = true;
    else if (a == "--vehicle-id")
      id = next();
    else if (a == "--other-id")
      other = next();
    else if (a == "--no-status")
      status = false;
    else if (a == "--seed")
      seed = std::stoull(next());
    else if (a == "--truncate")
      truncate = std::stod(next());
    else if (a == "--duration")
      duration = std::stod(next());
    else
      return usage();
  }
  if (vehicle_file.empty() || (mission_file.empty() && !hold_only)) return usage();
  try {
    const core::VehicleParams v = config::load_vehicle(vehicle_file);
    ident::SensorModel s;
    s.seed = seed;
    ident::DiveOptions o;
    o.sensor = s;
    std::vector<ident::Leg> legs;
    if (hold_only) {
      o.start_depth_m = 5.0;
      ident::Leg h;
      h.depth_m = 5.0;
      h.hold_s = 60.0;
      h.timeout_s = 100.0;
      legs.push_back(h);
    } else {
      legs = ident::testing::legs_of(config::load_mission(mission_file));
    }
    ident::Dive d = ident::fly_mission(v, ident::Truth{v.model, {}, v.limits}, legs, o);
    if (duration > 0 && d.samples.size() > static_cast<std::size_t>(duration * 100.0 + 1.5))
      d.samples.resize(static_cast<std::size_t>(duration * 100.0 + 1.5));
    if (!d.ok) {
      std::cerr << "ident_recording_writer: the dive failed: " << d.error << "\n";
      return 1;
    }
    const std::string dir = std::string(UUV_SOURCE_DIR) + "/idl";
    mc::WriterOptions wo;
    wo.chunk_duration_ns = 1'000'000'000ULL;
    mc::Writer w(wo);
    const std::string path = truncate < 1.0 ? out + ".full" : out;
    w.open(path, "ros2", "ident_recording_writer");
    struct Topic {
      std::string name, file;
      idl::TypeSet types;
      std::string type;
      std::uint16_t channel = 0;
    };
    std::vector<Topic> topics = {{"uuv/vehicle_state", "VehicleState.idl", {}, {}, 0},
                                 {"uuv/thrust_command", "ThrustCommand.idl", {}, {}, 0},
                                 {"uuv/thruster_status", "ThrusterStatus.idl", {}, {}, 0}};
    if (!status) topics.pop_back();
    for (auto& t : topics) {
      const std::string text = idl::self_contained_idl(dir, t.file);
      std::string err;
      if (!t.types.parse(text, &err)) throw std::runtime_error(t.file + ": " + err);
      t.type = t.types.struct_names().back();
      const auto sid = w.add_schema(t.type, "omgidl", text);
      t.channel = w.add_channel(t.name, sid, "cdr",
                                {{"qos",
                                  "- history: KEEP_LAST\n  reliability: RELIABLE\n  durability: "
                                  "VOLATILE\n  keyed: true\n"}});
    }
    const std::uint64_t base = 1'800'000'000'000'000'000ULL;  // log_time: a wall clock
    std::uint32_t seq = 0;
    std::vector<std::string> ids{id};
    if (!other.empty()) ids.push_back(other);
    for (std::size_t k = 0; k < d.samples.size(); ++k) {
      const auto& smp = d.samples[k];
      const std::int64_t stamp = static_cast<std::int64_t>(k) * 10'000'000LL;  // lockstep clock
      for (const auto& vid : ids) {
        ++seq;
        std::map<std::string, Value> st{
            {"vehicle_id", vid},           {"stamp_ns", stamp},
            {"seq", std::uint64_t{k + 1}}, {"step_k", std::uint64_t{k}},
            {"depth_m", smp.depth_m},      {"velocity_mps", smp.velocity_mps},
            {"accel_mps2", smp.accel_mps2}};
        std::map<std::string, Value> cmd{{"vehicle_id", vid},
                                         {"stamp_ns", stamp},
                                         {"seq", std::uint64_t{k + 1}},
                                         {"heave_force_n", smp.force_n},
                                         {"mode", std::uint64_t{1}},
                                         {"state_seq", std::uint64_t{k + 1}},
                                         {"state_step_k", std::uint64_t{k}},
                                         {"state_stamp_ns", stamp}};
        std::map<std::string, Value> ts{{"vehicle_id", vid},
                                        {"stamp_ns", stamp},
                                        {"seq", std::uint64_t{k + 1}},
                                        {"armed", true},
                                        {"neutral", false},
                                        {"commanded_force_n", smp.force_n},
                                        {"applied_force_n", smp.force_n},
                                        {"command_seq", std::uint64_t{k + 1}}};
        const std::map<std::string, Value>* fields[3] = {&st, &cmd, &ts};
        for (std::size_t i = 0; i < topics.size(); ++i) {
          const auto payload = Encoder(topics[i].types, *fields[i])
                                   .encode(*topics[i].types.find_struct(topics[i].type));
          const std::uint64_t lt = base + static_cast<std::uint64_t>(stamp) + 200'000ULL * (i + 1);
          w.write(topics[i].channel, seq, lt, base + static_cast<std::uint64_t>(stamp), payload);
        }
      }
    }
    w.close();
    if (truncate < 1.0) {
      std::ifstream in(path, std::ios::binary);
      std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
      std::ofstream(out, std::ios::binary)
          .write(bytes.data(),
                 static_cast<std::streamsize>(static_cast<double>(bytes.size()) * truncate));
    }
    std::printf("%zu states of %.1f s written to %s\n", d.samples.size(), d.samples.back().t_s,
                out.c_str());
  } catch (const std::exception& e) {
    std::cerr << "ident_recording_writer: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
