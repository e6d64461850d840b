// Fuzz target: the MCAP reader behind `uuv_bag info / export / recover / play`
// (uuv/mcap/reader.hpp, recover.hpp) and what export does with each message: parse the
// recorded omgidl schema and CDR-decode the payload with it. The input is the file's bytes
// (written to a private temporary file: the reader takes a path). Promises checked: open()
// and read_messages() never throw; recover() never throws and, when it succeeds, writes a
// file the strict reader opens again with the same number of messages.
#include <unistd.h>

#include <fstream>
#include <map>

#include "fuzz_util.hpp"
#include "uuv/mcap/cdr.hpp"
#include "uuv/mcap/idl.hpp"
#include "uuv/mcap/reader.hpp"
#include "uuv/mcap/recover.hpp"

namespace {

std::string temp_path(const char* tag) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir && *dir ? dir : "/tmp") + "/uuv_fuzz_mcap_" + std::to_string(::getpid()) +
         tag;
}

void read_everything(uuv::mcap::Reader& r) {
  std::map<std::uint16_t, uuv::mcap::idl::TypeSet> types;
  std::map<std::uint16_t, bool> parsed;
  std::uint64_t n = 0;
  (void)r.read_messages([&](const uuv::mcap::MessageView& m) {
    ++n;
    if (m.schema == nullptr || m.schema->encoding != "omgidl") return true;
    auto p = parsed.find(m.schema->id);
    if (p == parsed.end())
      p = parsed.emplace(m.schema->id, types[m.schema->id].parse(m.schema->data_string())).first;
    if (p->second)
      (void)uuv::mcap::cdr::decode(types[m.schema->id], m.schema->name, m.data, m.size);
    return n < 100000;
  });
  (void)r.read_all(uuv::mcap::ReadOrder::File);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string in = temp_path(".mcap"), out = temp_path("_recovered.mcap");
  {
    std::ofstream f(in, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  uuv::fuzz::expect_only<std::bad_alloc>("mcap reader", [&] {
    for (const bool summary : {true, false}) {
      uuv::mcap::ReaderOptions o;
      o.use_summary = summary;
      o.max_chunk_bytes = 1u << 24;
      uuv::mcap::Reader r;
      if (r.open(in, o)) read_everything(r);
    }
  });
  uuv::fuzz::expect_only<std::bad_alloc>("mcap recover", [&] {
    const uuv::mcap::RecoverResult res = uuv::mcap::recover(in, out);
    if (!res.ok) return;
    uuv::mcap::Reader r;
    if (!r.open(out))
      uuv::fuzz::finding("mcap recover", "recovered copy does not open: " + r.error());
    std::uint64_t n = 0;
    const auto count = [&](const uuv::mcap::MessageView&) {
      ++n;
      return true;
    };
    if (!r.read_messages(count))
      uuv::fuzz::finding("mcap recover", "recovered copy does not read: " + r.error());
    if (n != res.messages)
      uuv::fuzz::finding("mcap recover", "recovered copy holds " + std::to_string(n) +
                                             " messages, recover() wrote " +
                                             std::to_string(res.messages));
  });
  std::remove(out.c_str());
  return 0;
}
