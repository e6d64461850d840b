// uuv::mcap::recover — rewrite the readable part of a (possibly truncated or
// summary-less) MCAP file as a fresh, fully indexed file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "uuv/mcap/writer.hpp"

namespace uuv::mcap {

struct RecoverResult {
  bool ok = false;
  std::string error;
  std::uint64_t messages = 0;         // messages written to `out`
  std::uint64_t chunks_read = 0;      // chunks of `in` that were readable
  bool input_truncated = false;       // `in` ended mid-record / without Data End
  bool input_had_summary = false;     // `in` had a valid summary (copy is still rewritten)
  std::vector<std::string> warnings;  // skipped corrupt chunks etc.
};

/// Reads `in` leniently (chunk CRC mismatches / corrupt chunks are skipped and
/// reported), writes messages in file order to `out` with the same profile,
/// library, schemas and channels. Channel/schema ids are preserved.
RecoverResult recover(const std::string& in, const std::string& out,
                      const WriterOptions& options = {});

}  // namespace uuv::mcap
