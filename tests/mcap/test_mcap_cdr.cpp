// IDL parsing and XCDR1 decoding of every stack message type (idl/*.idl).
//
// The expected CDR bytes are built BY HAND: the Bytes helper below never
// aligns on its own; every padding run is an explicit pad(n) whose offset is
// documented. Rules (XCDR1 / plain CDR, OMG DDS-XTypes 7.4.1 + CORBA CDR):
//   * payload = 4-byte encapsulation header + body; header 00 01 00 00 = CDR_LE,
//     00 00 00 00 = CDR_BE. Offsets below are BODY offsets (after the header):
//     alignment is relative to the body start, not to the buffer start.
//   * a primitive of size n (1,2,4,8) starts at a multiple of n;
//   * string<N> / string: uint32 length INCLUDING the NUL, chars, NUL; no padding after;
//   * enum: uint32 ordinal; boolean: 1 byte 0/1;
//   * T a[N]: N elements, no count, each aligned as T;
//   * struct: members in declaration order, no header (final/appendable in XCDR1).
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "uuv/mcap/mcap.hpp"

namespace idl = uuv::mcap::idl;
namespace cdr = uuv::mcap::cdr;

namespace {

const std::string kIdlDir = std::string(UUV_SOURCE_DIR) + "/idl";
const std::vector<std::string> kFiles = {"DepthGoal.idl",      "DepthSetpoint.idl",
                                         "GoalStatus.idl",     "ThrustCommand.idl",
                                         "ThrusterStatus.idl", "VehicleState.idl"};

class Bytes {
 public:
  explicit Bytes(bool little) : le_(little) {
    b_ = {0x00, static_cast<std::uint8_t>(little ? 0x01 : 0x00), 0x00, 0x00};
  }
  std::size_t body() const { return b_.size() - 4; }  // current BODY offset
  Bytes& pad(std::size_t n) {
    b_.insert(b_.end(), n, 0);
    return *this;
  }
  Bytes& u8(std::uint8_t v) {
    b_.push_back(v);
    return *this;
  }
  Bytes& u32(std::uint32_t v) { return put(v, 4); }
  Bytes& u64(std::uint64_t v) { return put(v, 8); }
  Bytes& i64(std::int64_t v) { return put(static_cast<std::uint64_t>(v), 8); }
  Bytes& f64(double d) {
    std::uint64_t v;
    std::memcpy(&v, &d, 8);
    return put(v, 8);
  }
  Bytes& str(const std::string& s) {  // length incl. NUL, chars, NUL
    u32(static_cast<std::uint32_t>(s.size() + 1));
    for (char c : s) b_.push_back(static_cast<std::uint8_t>(c));
    b_.push_back(0);
    return *this;
  }
  const std::vector<std::uint8_t>& bytes() const { return b_; }

 private:
  Bytes& put(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i)
      b_.push_back(static_cast<std::uint8_t>(v >> (8 * (le_ ? i : n - 1 - i))));
    return *this;
  }
  bool le_;
  std::vector<std::uint8_t> b_;
};

using Expected = std::vector<std::pair<std::string, std::string>>;

idl::TypeSet load(const std::string& file) {
  idl::TypeSet ts;
  std::string err;
  const std::string text = idl::self_contained_idl(kIdlDir, file);
  EXPECT_TRUE(ts.parse(text, &err)) << file << ": " << err;
  return ts;
}

void expect_decoded(const std::string& file, const std::string& type,
                    const std::vector<std::uint8_t>& bytes, const Expected& want) {
  const auto ts = load(file);
  const auto r = cdr::decode(ts, type, bytes);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.fields.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(r.fields[i].path, want[i].first) << i;
    EXPECT_EQ(cdr::to_string(r.fields[i].value), want[i].second) << want[i].first;
  }
  // every strict prefix is an error, never a crash
  for (std::size_t n = 0; n + 1 < bytes.size(); ++n) {
    // (trailing alignment bytes can't exist here: all test payloads end on a value)
    const auto t = cdr::decode(ts, type, bytes.data(), n);
    EXPECT_FALSE(t.ok) << "prefix " << n;
    EXPECT_FALSE(t.error.empty());
  }
}

std::string d(double v) { return cdr::to_string(cdr::Value{v}); }

}  // namespace

TEST(Idl, SelfContainedTextInlinesCommonAndDropsDirectives) {
  for (const auto& f : kFiles) {
    SCOPED_TRACE(f);
    const std::string text = idl::self_contained_idl(kIdlDir, f);
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
      const auto k = line.find_first_not_of(" \t");
      EXPECT_FALSE(k != std::string::npos && line[k] == '#') << line;
    }
    EXPECT_NE(text.find("typedef string<32> VehicleId;"), std::string::npos);
    EXPECT_EQ(text.find("typedef string<32> VehicleId;"),
              text.rfind("typedef string<32> VehicleId;"));
    EXPECT_NE(text.find("enum ControllerMode"), std::string::npos);
    const std::string type = "uuv::msg::" + f.substr(0, f.size() - 4);
    EXPECT_EQ(idl::top_level_type(text), type);
    idl::TypeSet ts;
    std::string err;
    ASSERT_TRUE(ts.parse(text, &err)) << err;
    const auto* st = ts.find_struct(type);
    ASSERT_NE(st, nullptr);
    ASSERT_GE(st->members.size(), 3u);
    EXPECT_EQ(st->members[0].name, "vehicle_id");
    EXPECT_TRUE(st->members[0].key);
    EXPECT_EQ(st->members[0].type.name, "uuv::msg::VehicleId");
    EXPECT_EQ(st->members[1].name, "stamp_ns");
    EXPECT_FALSE(st->members[1].key);
    EXPECT_EQ(st->members[2].name, "seq");
  }
  EXPECT_THROW(idl::self_contained_idl(kIdlDir, "Nope.idl"), std::runtime_error);
}

TEST(Idl, CommonTypes) {
  const auto ts = load("Common.idl");
  const auto* vid = ts.find_typedef("uuv::msg::VehicleId");
  ASSERT_NE(vid, nullptr);
  EXPECT_EQ(vid->type.kind, idl::TypeRef::Kind::String);
  EXPECT_EQ(vid->type.bound, 32u);
  EXPECT_EQ(ts.find_typedef("uuv::msg::StatusReason")->type.bound, 256u);
  const auto* gs = ts.find_enum("uuv::msg::GoalState");
  ASSERT_NE(gs, nullptr);
  EXPECT_EQ(gs->enumerators.size(), 5u);
  EXPECT_EQ(gs->name_of(4), "ABORTED");
  EXPECT_EQ(ts.find_enum("uuv::msg::ControllerMode")->name_of(4), "FAILSAFE_NO_SETPOINT");
  EXPECT_EQ(ts.find_enum("uuv::msg::GoalMode")->name_of(2), "TIMED_ARRIVAL");
}

TEST(Idl, SubsetFeaturesAndErrors) {
  idl::TypeSet ts;
  std::string err;
  const char* text = R"(
    /* block
       comment */
    #pragma once
    module a { module b {
      enum E { @value(3) X, Y };
      typedef double Vec3[3];
      struct Inner { int8 i8; unsigned short us; long l; long long ll; char c; float f; };
      struct Outer {
        @key @id(1) string name;
        Inner inner;
        Vec3 v;
        ::a::b::E e;
        octet grid[2][3];
        sequence<uint16, 4> seq;
        string<8> s, t;
      };
    }; };
  )";
  ASSERT_TRUE(ts.parse(text, &err)) << err;
  const auto* o = ts.find_struct("a::b::Outer");
  ASSERT_NE(o, nullptr);
  ASSERT_EQ(o->members.size(), 8u);
  EXPECT_TRUE(o->members[0].key);
  EXPECT_EQ(o->members[4].dims, (std::vector<std::uint32_t>{2, 3}));
  EXPECT_EQ(o->members[7].name, "t");
  EXPECT_EQ(ts.find_enum("a::b::E")->name_of(4), "Y");
  EXPECT_EQ(ts.struct_names(), (std::vector<std::string>{"a::b::Inner", "a::b::Outer"}));

  // CDR_LE body; offsets relative to the body:
  Bytes b(true);
  b.str("n");                  // 0: len=2, 'n', NUL -> 6
  b.u8(0xFE);                  // 6: inner.i8 = -2
  b.pad(1).u8(0x34).u8(0x12);  // 7: pad; 8: inner.us = 0x1234
  b.pad(2).u32(0xFFFFFFFF);    // 10: pad 2; 12: inner.l = -1
  b.i64(-5);                   // 16: inner.ll
  b.u8('Z');                   // 24: inner.c
  b.pad(3);                    // 25..27
  {                            // 28: inner.f
    float f = 1.5f;
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    b.u32(u);
  }
  EXPECT_EQ(b.body(), 32u);
  b.f64(1).f64(2).f64(3);                        // 32: v[0..2]
  b.u32(4);                                      // 56: e = Y (4)
  for (std::uint8_t i = 0; i < 6; ++i) b.u8(i);  // 60: grid[2][3]
  b.pad(2).u32(2);                               // 66: pad 2; 68: seq count = 2
  b.u8(7).u8(0).u8(8).u8(0);                     // 72: seq[0]=7, seq[1]=8
  b.str("abc").str("");                          // 76: s; 84: t (len 1)
  const auto r = cdr::decode(ts, "::a::b::Outer", b.bytes());
  ASSERT_TRUE(r.ok) << r.error;
  std::vector<std::string> got;
  for (const auto& f : r.fields) got.push_back(f.path + "=" + cdr::to_string(f.value));
  EXPECT_EQ(got, (std::vector<std::string>{"name=n",       "inner.i8=-2",  "inner.us=4660",
                                           "inner.l=-1",   "inner.ll=-5",  "inner.c=Z",
                                           "inner.f=1.5",  "v[0]=1",       "v[1]=2",
                                           "v[2]=3",       "e=Y",          "grid[0][0]=0",
                                           "grid[0][1]=1", "grid[0][2]=2", "grid[1][0]=3",
                                           "grid[1][1]=4", "grid[1][2]=5", "seq[0]=7",
                                           "seq[1]=8",     "s=abc",        "t="}));

  idl::TypeSet bad;
  EXPECT_FALSE(bad.parse("module m { struct S { Unknown x; }; };", &err));
  EXPECT_NE(err.find("unknown type 'Unknown'"), std::string::npos) << err;
  EXPECT_FALSE(bad.parse("union U switch (long) { case 1: long a; };", &err));
  EXPECT_NE(err.find("unsupported"), std::string::npos) << err;
  EXPECT_FALSE(bad.parse("struct S { long a[N]; };", &err));
  EXPECT_FALSE(bad.parse("struct S { long a; }", &err));
  EXPECT_NE(err.find("line 1"), std::string::npos) << err;
  EXPECT_FALSE(bad.parse("struct S { long a; long a; };", &err));
  EXPECT_FALSE(bad.parse("/* unterminated", &err));
  EXPECT_TRUE(bad.struct_names().empty());  // failed parses leave the set untouched
}

TEST(Cdr, VehicleStateLittleAndBigEndian) {
  for (bool le : {true, false}) {
    SCOPED_TRACE(le ? "CDR_LE" : "CDR_BE");
    Bytes b(le);
    b.str("auv-7");                               // 0: len=6 | 4..9: "auv-7\0"
    b.pad(6);                                     // 10..15 -> int64 at 16
    b.i64(-1234567890123LL);                      // 16: stamp_ns
    b.u64(42);                                    // 24: seq
    b.u64(7);                                     // 32: step_k
    b.f64(12.5);                                  // 40: depth_m
    b.f64(-0.25);                                 // 48: velocity_mps
    b.f64(0.125);                                 // 56: accel_mps2
    b.u8(1);                                      // 64: has_six_dof
    b.pad(7);                                     // 65..71 -> double at 72
    for (int i = 0; i < 6; ++i) b.f64(i + 0.5);   // 72..119: pose_m_rad[6]
    for (int i = 0; i < 6; ++i) b.f64(-i - 1.0);  // 120..167: twist_mps_rps[6]
    ASSERT_EQ(b.body(), 168u);
    Expected want = {{"vehicle_id", "auv-7"}, {"stamp_ns", "-1234567890123"},
                     {"seq", "42"},           {"step_k", "7"},
                     {"depth_m", "12.5"},     {"velocity_mps", "-0.25"},
                     {"accel_mps2", "0.125"}, {"has_six_dof", "true"}};
    for (int i = 0; i < 6; ++i)
      want.push_back({"pose_m_rad[" + std::to_string(i) + "]", d(i + 0.5)});
    for (int i = 0; i < 6; ++i)
      want.push_back({"twist_mps_rps[" + std::to_string(i) + "]", d(-i - 1.0)});
    expect_decoded("VehicleState.idl", "uuv::msg::VehicleState", b.bytes(), want);
  }
}

TEST(Cdr, DepthGoal) {
  Bytes b(true);
  b.str("auv1");  // 0: len=5 | 4..8
  b.pad(7);       // 9..15
  b.i64(1000);    // 16: stamp_ns
  b.u64(3);       // 24: seq
  b.u32(17);      // 32: goal_id
  b.pad(4);       // 36..39
  b.f64(30.0);    // 40: depth_m
  b.u32(2);       // 48: mode = TIMED_ARRIVAL
  b.pad(4);       // 52..55
  b.f64(120.0);   // 56: arrival_time_s
  ASSERT_EQ(b.body(), 64u);
  expect_decoded("DepthGoal.idl", "uuv::msg::DepthGoal", b.bytes(),
                 {{"vehicle_id", "auv1"},
                  {"stamp_ns", "1000"},
                  {"seq", "3"},
                  {"goal_id", "17"},
                  {"depth_m", "30"},
                  {"mode", "TIMED_ARRIVAL"},
                  {"arrival_time_s", "120"}});
}

TEST(Cdr, DepthSetpoint) {
  Bytes b(true);
  b.str("auv1").pad(7);  // 0..8 string, 9..15 pad
  b.i64(5);              // 16: stamp_ns
  b.u64(6);              // 24: seq
  b.u32(17);             // 32: goal_id
  b.u32(2);              // 36: segment_index (already 4-aligned, no pad)
  b.f64(10.0);           // 40: depth_m
  b.f64(0.5);            // 48: velocity_mps
  b.f64(-0.05);          // 56: accel_mps2
  b.f64(12.75);          // 64: thrust_ff_n
  b.i64(9000000000LL);   // 72: valid_until_ns
  ASSERT_EQ(b.body(), 80u);
  expect_decoded("DepthSetpoint.idl", "uuv::msg::DepthSetpoint", b.bytes(),
                 {{"vehicle_id", "auv1"},
                  {"stamp_ns", "5"},
                  {"seq", "6"},
                  {"goal_id", "17"},
                  {"segment_index", "2"},
                  {"depth_m", "10"},
                  {"velocity_mps", "0.5"},
                  {"accel_mps2", d(-0.05)},
                  {"thrust_ff_n", "12.75"},
                  {"valid_until_ns", "9000000000"}});
}

TEST(Cdr, GoalStatusLittleAndBigEndian) {
  for (bool le : {true, false}) {
    SCOPED_TRACE(le ? "CDR_LE" : "CDR_BE");
    Bytes b(le);
    b.str("auv1").pad(7);         // 0..8 string, 9..15 pad
    b.i64(77);                    // 16: stamp_ns
    b.u64(8);                     // 24: seq
    b.u32(17);                    // 32: goal_id
    b.u32(1);                     // 36: state = REJECTED
    b.str("depth out of range");  // 40: len=19 | 44..62 chars+NUL
    b.pad(1);                     // 63
    b.f64(350.0);                 // 64: target_depth_m
    b.u32(1);                     // 72: mode = ENERGY_SAVING
    b.pad(4);                     // 76..79
    b.f64(10.5);                  // 80: plan_start_s
    b.f64(99.25);                 // 88: planned_arrival_s
    ASSERT_EQ(b.body(), 96u);
    expect_decoded("GoalStatus.idl", "uuv::msg::GoalStatus", b.bytes(),
                   {{"vehicle_id", "auv1"},
                    {"stamp_ns", "77"},
                    {"seq", "8"},
                    {"goal_id", "17"},
                    {"state", "REJECTED"},
                    {"reason", "depth out of range"},
                    {"target_depth_m", "350"},
                    {"mode", "ENERGY_SAVING"},
                    {"plan_start_s", "10.5"},
                    {"planned_arrival_s", "99.25"}});
  }
  // empty reason (len 1 = just the NUL) shifts the layout
  Bytes b(true);
  b.str("auv1").pad(7).i64(1).u64(2).u32(3).u32(2);  // ..36: state = ACTIVE
  b.str("");                                         // 40: len=1 | 44: NUL
  b.pad(3);                                          // 45..47
  b.f64(5.0);                                        // 48: target_depth_m
  b.u32(0);                                          // 56: mode = TIME_OPTIMAL
  b.pad(4).f64(1.0).f64(2.0);                        // 60..63 pad; 64; 72
  ASSERT_EQ(b.body(), 80u);
  expect_decoded("GoalStatus.idl", "uuv::msg::GoalStatus", b.bytes(),
                 {{"vehicle_id", "auv1"},
                  {"stamp_ns", "1"},
                  {"seq", "2"},
                  {"goal_id", "3"},
                  {"state", "ACTIVE"},
                  {"reason", ""},
                  {"target_depth_m", "5"},
                  {"mode", "TIME_OPTIMAL"},
                  {"plan_start_s", "1"},
                  {"planned_arrival_s", "2"}});
}

TEST(Cdr, ThrustCommand) {
  Bytes b(true);
  b.str("auv1").pad(7);  // 0..15
  b.i64(100);            // 16: stamp_ns
  b.u64(9);              // 24: seq
  b.f64(-42.5);          // 32: heave_force_n
  b.u32(4);              // 40: mode = FAILSAFE_NO_SETPOINT
  b.pad(4);              // 44..47
  b.f64(0.01);           // 48: s_mps
  b.u64(41);             // 56: state_seq
  b.u64(1041);           // 64: state_step_k
  b.i64(-3);             // 72: state_stamp_ns
  b.u64(0);              // 80: setpoint_seq
  ASSERT_EQ(b.body(), 88u);
  expect_decoded("ThrustCommand.idl", "uuv::msg::ThrustCommand", b.bytes(),
                 {{"vehicle_id", "auv1"},
                  {"stamp_ns", "100"},
                  {"seq", "9"},
                  {"heave_force_n", "-42.5"},
                  {"mode", "FAILSAFE_NO_SETPOINT"},
                  {"s_mps", d(0.01)},
                  {"state_seq", "41"},
                  {"state_step_k", "1041"},
                  {"state_stamp_ns", "-3"},
                  {"setpoint_seq", "0"}});
}

TEST(Cdr, ThrusterStatusFromRawHex) {
  // Fully literal bytes (CDR_LE), no helper at all.
  const std::vector<std::uint8_t> bytes = {
      0x00, 0x01, 0x00, 0x00,                                // encapsulation CDR_LE, options 0
      0x05, 0x00, 0x00, 0x00, 'a',  'u',  'v',  '1',  0x00,  // 0: vehicle_id len 5 "auv1\0"
      0,    0,    0,    0,    0,    0,    0,                 // 9..15 pad
      0x10, 0x27, 0,    0,    0,    0,    0,    0,           // 16: stamp_ns = 10000
      0x02, 0,    0,    0,    0,    0,    0,    0,           // 24: seq = 2
      0x01,                                                  // 32: armed = true
      0x00,                                                  // 33: neutral = false
      0x01,                                                  // 34: saturated = true
      0,    0,    0,    0,    0,                             // 35..39 pad
      0,    0,    0,    0,    0,    0,    0x59, 0x40,        // 40: commanded_force_n = 100.0
      0,    0,    0,    0,    0,    0,    0x54, 0xC0,        // 48: applied_force_n = -80.0
      0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF,        // 56: command_seq = 2^64-1
  };
  expect_decoded("ThrusterStatus.idl", "uuv::msg::ThrusterStatus", bytes,
                 {{"vehicle_id", "auv1"},
                  {"stamp_ns", "10000"},
                  {"seq", "2"},
                  {"armed", "true"},
                  {"neutral", "false"},
                  {"saturated", "true"},
                  {"commanded_force_n", "100"},
                  {"applied_force_n", "-80"},
                  {"command_seq", "18446744073709551615"}});
}

TEST(Cdr, ErrorsAreReportedNotCrashed) {
  const auto ts = load("VehicleState.idl");
  std::vector<std::uint8_t> pl = {0x00, 0x03, 0x00, 0x00};  // PL_CDR_LE: unsupported
  EXPECT_FALSE(cdr::decode(ts, "uuv::msg::VehicleState", pl).ok);
  EXPECT_FALSE(cdr::decode(ts, "uuv::msg::Nope", pl).ok);
  // vehicle_id longer than string<32>
  Bytes b(true);
  b.str(std::string(33, 'x'));
  const auto r = cdr::decode(ts, "uuv::msg::VehicleState", b.bytes());
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("exceeds bound"), std::string::npos) << r.error;
  // string without NUL / huge length / invalid boolean
  Bytes nonul(true);
  nonul.u32(2).u8('a').u8('b');
  EXPECT_FALSE(cdr::decode(ts, "uuv::msg::VehicleState", nonul.bytes()).ok);
  Bytes huge(true);
  huge.u32(0xFFFFFFF0u);
  EXPECT_FALSE(cdr::decode(ts, "uuv::msg::VehicleState", huge.bytes()).ok);
  Bytes badbool(true);
  badbool.str("a").pad(2).i64(0).u64(0).u64(0).f64(0).f64(0).f64(0).u8(2);
  const auto bb = cdr::decode(ts, "uuv::msg::VehicleState", badbool.bytes());
  EXPECT_FALSE(bb.ok);
  EXPECT_NE(bb.error.find("has_six_dof"), std::string::npos) << bb.error;
  // random payloads
  std::mt19937 rng(3);
  for (int i = 0; i < 2000; ++i) {
    std::vector<std::uint8_t> x(rng() % 300);
    for (auto& c : x) c = static_cast<std::uint8_t>(rng());
    if (x.size() >= 2 && i % 2 == 0) {
      x[0] = 0;
      x[1] = static_cast<std::uint8_t>(i % 4 == 0);
    }
    const auto rr = cdr::decode(ts, "uuv::msg::VehicleState", x);
    if (!rr.ok) {
      EXPECT_FALSE(rr.error.empty());
    }
  }
}

// The omgidl schema text round-trips through an MCAP file.
TEST(Cdr, SchemaTextInMcap) {
  const std::string path = ::testing::TempDir() + "uuv_mcap_schema.mcap";
  {
    uuv::mcap::Writer w;
    w.open(path);
    for (const auto& f : kFiles) {
      const std::string text = idl::self_contained_idl(kIdlDir, f);
      const auto s = w.add_schema(idl::top_level_type(text), "omgidl", text);
      w.add_channel("uuv/" + f, s, "cdr");
    }
    w.close();
  }
  uuv::mcap::Reader r;
  ASSERT_TRUE(r.open(path)) << r.error();
  ASSERT_EQ(r.schemas().size(), kFiles.size());
  for (const auto& [id, s] : r.schemas()) {
    idl::TypeSet ts;
    ASSERT_TRUE(ts.parse(s.data_string()));
    EXPECT_NE(ts.find_struct(s.name), nullptr) << s.name;
  }
  std::remove(path.c_str());
}
