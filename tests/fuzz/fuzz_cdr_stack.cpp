// Fuzz target: CDR decoding of the stack's own message types (idl/*.idl, the schemas every
// recording carries) — what `uuv_bag export` does with a corrupt or hostile payload.
// Input: one byte choosing the type, then the payload. Promises: never throws, every read is
// bounds-checked (ASan), a failed decode says why.
#include "fuzz_util.hpp"
#include "uuv/mcap/cdr.hpp"
#include "uuv/mcap/idl.hpp"

namespace {

struct Types {
  std::vector<uuv::mcap::idl::TypeSet> sets;
  std::vector<std::string> names;
  Types() {
    for (const char* f :
         {"VehicleState.idl", "ThrustCommand.idl", "DepthSetpoint.idl", "DepthPlan.idl",
          "DepthGoal.idl", "GoalStatus.idl", "ThrusterStatus.idl"}) {
      uuv::mcap::idl::TypeSet one;
      const std::string text = uuv::mcap::idl::self_contained_idl(UUV_IDL_DIR, f);
      std::string err;
      if (!one.parse(text, &err)) uuv::fuzz::finding("stack idl", std::string(f) + ": " + err);
      names.push_back(uuv::mcap::idl::top_level_type(text));
      sets.push_back(std::move(one));
    }
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Types types;
  if (size == 0) return 0;
  const std::size_t i = data[0] % types.sets.size();
  uuv::fuzz::expect_only<std::bad_alloc>("cdr decode", [&] {
    const auto res = uuv::mcap::cdr::decode(types.sets[i], types.names[i], data + 1, size - 1);
    if (!res.ok && res.error.empty()) uuv::fuzz::finding("cdr decode", "failed without a message");
    for (const auto& f : res.fields) (void)uuv::mcap::cdr::to_string(f.value);
  });
  return 0;
}
