// mcap_sample_writer OUT {zstd|none|recover} N
// Writes a recording of the six stack topics (omgidl schemas from idl/, CDR_LE
// payloads generated from the parsed IDL) with N messages per topic, then prints
// the expected per-topic counts as "topic=count,..." for verify.cjs.
// "recover": writes OUT.full, truncates a copy at 60 % and recover()s it into OUT.
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "uuv/mcap/mcap.hpp"

namespace mc = uuv::mcap;
namespace idl = uuv::mcap::idl;

namespace {

// Minimal XCDR1 little-endian encoder filling fields with values derived from k.
class Encoder {
 public:
  Encoder(const idl::TypeSet& ts, std::uint64_t k) : ts_(ts), k_(k) {
    b_ = {0x00, 0x01, 0x00, 0x00};
  }
  std::vector<std::uint8_t> encode(const idl::Struct& st) {
    put_struct(st);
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
  void put_struct(const idl::Struct& st) {
    for (const auto& m : st.members) put_dims(m.type, m.dims, 0, m.name);
  }
  void put_dims(const idl::TypeRef& t, const std::vector<std::uint32_t>& dims, std::size_t d,
                const std::string& name) {
    if (d == dims.size()) return put(t, name);
    for (std::uint32_t i = 0; i < dims[d]; ++i) put_dims(t, dims, d + 1, name);
  }
  void put(const idl::TypeRef& t, const std::string& name) {
    using K = idl::TypeRef::Kind;
    using P = idl::Primitive;
    switch (t.kind) {
      case K::String: {
        const std::string s = name == "vehicle_id" ? "auv1" : "sample " + std::to_string(k_);
        le(s.size() + 1, 4);
        b_.insert(b_.end(), s.begin(), s.end());
        b_.push_back(0);
        return;
      }
      case K::Sequence:
        le(0, 4);
        return;
      case K::Named:
        if (const auto* s = ts_.find_struct(t.name)) return put_struct(*s);
        if (const auto* e = ts_.find_enum(t.name)) return le(k_ % e->enumerators.size(), 4);
        if (const auto* td = ts_.find_typedef(t.name)) return put_dims(td->type, td->dims, 0, name);
        return;
      case K::Primitive:
        switch (t.primitive) {
          case P::Bool:
            return le(k_ % 2, 1);
          case P::Octet:
          case P::Char:
          case P::Int8:
          case P::UInt8:
            return le(k_ & 0x7F, 1);
          case P::Int16:
          case P::UInt16:
            return le(k_ & 0x7FFF, 2);
          case P::Int32:
          case P::UInt32:
            return le(k_, 4);
          case P::Int64:
          case P::UInt64:
            return le(k_, 8);
          case P::Float: {
            const float f = static_cast<float>(k_) * 0.5f;
            std::uint32_t u;
            std::memcpy(&u, &f, 4);
            return le(u, 4);
          }
          case P::Double: {
            const double v = static_cast<double>(k_) * 0.01;
            std::uint64_t u;
            std::memcpy(&u, &v, 8);
            return le(u, 8);
          }
        }
    }
  }
  const idl::TypeSet& ts_;
  std::uint64_t k_;
  std::vector<std::uint8_t> b_;
};

const char* kQos =
    "- history: KEEP_LAST\n  reliability: RELIABLE\n  durability: VOLATILE\n"
    "  ownership: SHARED\n  keyed: true\n";

std::map<std::string, std::uint64_t> write_recording(const std::string& path, mc::Compression c,
                                                     std::uint64_t n) {
  const std::string dir = std::string(UUV_SOURCE_DIR) + "/idl";
  const std::vector<std::pair<std::string, std::string>> topics = {
      {"uuv/vehicle_state", "VehicleState.idl"},   {"uuv/thrust_command", "ThrustCommand.idl"},
      {"uuv/depth_setpoint", "DepthSetpoint.idl"}, {"uuv/depth_goal", "DepthGoal.idl"},
      {"uuv/goal_status", "GoalStatus.idl"},       {"uuv/thruster_status", "ThrusterStatus.idl"}};
  mc::WriterOptions opt;
  opt.compression = c;
  opt.chunk_duration_ns = 1'000'000'000ULL;
  mc::Writer w(opt);
  w.open(path, "ros2", "uuv_mcap sample writer");
  std::vector<idl::TypeSet> types(topics.size());
  std::vector<std::string> names;
  std::vector<std::uint16_t> channels;
  for (std::size_t i = 0; i < topics.size(); ++i) {
    const std::string text = idl::self_contained_idl(dir, topics[i].second);
    std::string err;
    if (!types[i].parse(text, &err)) throw std::runtime_error(topics[i].second + ": " + err);
    names.push_back(types[i].struct_names().back());
    const auto s = w.add_schema(names.back(), "omgidl", text);
    channels.push_back(w.add_channel(topics[i].first, s, "cdr", {{"qos", kQos}}));
  }
  std::map<std::string, std::uint64_t> counts;
  const std::uint64_t t0 = 1'700'000'000'000'000'000ULL;
  for (std::uint64_t k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < topics.size(); ++i) {
      if (i >= 3 && k % 10 != 0) continue;  // goals/status at 1/10 the rate
      const auto payload = Encoder(types[i], k + 1).encode(*types[i].find_struct(names[i]));
      const std::uint64_t t = t0 + k * 10'000'000ULL + i * 1000;  // 100 Hz
      w.write(channels[i], static_cast<std::uint32_t>(k + 1), t, t - 500, payload);
      ++counts[topics[i].first];
    }
  }
  w.close();
  return counts;
}

void print(const std::map<std::string, std::uint64_t>& counts) {
  std::string s;
  for (const auto& [t, c] : counts) s += (s.empty() ? "" : ",") + t + "=" + std::to_string(c);
  std::cout << s << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: mcap_sample_writer OUT {zstd|none|recover} N\n";
    return 2;
  }
  const std::string out = argv[1], mode = argv[2];
  const std::uint64_t n = std::stoull(argv[3]);
  try {
    if (mode != "recover") {
      print(
          write_recording(out, mode == "zstd" ? mc::Compression::Zstd : mc::Compression::None, n));
      return 0;
    }
    const std::string full = out + ".full", cut = out + ".cut";
    write_recording(full, mc::Compression::Zstd, n);
    std::ifstream in(full, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(cut, std::ios::binary)
        .write(bytes.data(), static_cast<std::streamsize>(bytes.size() * 6 / 10));
    const auto res = mc::recover(cut, out);
    if (!res.ok) {
      std::cerr << "recover failed: " << res.error << "\n";
      return 1;
    }
    mc::Reader r;
    if (!r.open(out)) {
      std::cerr << r.error() << "\n";
      return 1;
    }
    std::map<std::string, std::uint64_t> counts;
    for (const auto& [cid, st] : r.statistics().channels)
      counts[r.channel(cid)->topic] = st.message_count;
    std::cerr << "recovered " << res.messages << " messages from " << res.chunks_read
              << " chunks of a file truncated at 60 %\n";
    print(counts);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
