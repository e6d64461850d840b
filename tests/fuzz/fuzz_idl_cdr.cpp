// Fuzz target: the bag tool's schema text and CDR decoding with an ARBITRARY schema — what
// `uuv_bag export/info` does with a recording's omgidl schema (uuv/mcap/idl.hpp, cdr.hpp).
// Input: IDL text, a NUL byte, then the CDR payload decoded as the text's top-level struct
// (and as every other struct it defines). Promises: parse() and decode() never throw, every
// read is bounds-checked (ASan), a failed decode says why.
#include <cstring>

#include "fuzz_util.hpp"
#include "uuv/mcap/cdr.hpp"
#include "uuv/mcap/idl.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const void* nul = std::memchr(data, 0, size);
  const std::size_t idl_len =
      nul ? static_cast<std::size_t>(static_cast<const std::uint8_t*>(nul) - data) : size;
  const std::string idl(reinterpret_cast<const char*>(data), idl_len);
  const std::uint8_t* cdr = data + idl_len + (nul ? 1 : 0);
  const std::size_t cdr_len = size - idl_len - (nul ? 1 : 0);
  uuv::fuzz::expect_only<std::bad_alloc>("idl/cdr", [&] {
    uuv::mcap::idl::TypeSet types;
    std::string err;
    if (!types.parse(idl, &err)) {
      if (err.empty()) uuv::fuzz::finding("idl parse", "failed without a message");
      return;
    }
    (void)uuv::mcap::idl::top_level_type(idl);
    std::size_t n = 0;
    for (const std::string& name : types.struct_names()) {
      if (++n > 8) break;
      const auto res = uuv::mcap::cdr::decode(types, name, cdr, cdr_len);
      if (!res.ok && res.error.empty())
        uuv::fuzz::finding("cdr decode", "failed without a message");
      for (const auto& f : res.fields) (void)uuv::mcap::cdr::to_string(f.value);
    }
  });
  return 0;
}
