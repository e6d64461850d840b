#include "uuv/mcap/recover.hpp"

#include "uuv/mcap/reader.hpp"

namespace uuv::mcap {

RecoverResult recover(const std::string& in, const std::string& out, const WriterOptions& options) {
  RecoverResult res;
  Reader reader;
  ReaderOptions ro;
  ro.strict = false;  // skip corrupt chunks instead of failing
  if (!reader.open(in, ro)) {
    res.error = reader.error();
    return res;
  }
  res.input_had_summary = reader.used_summary();
  res.input_truncated = reader.truncated();
  try {
    Writer writer(options);
    writer.open(out, reader.profile(), reader.library());
    // Schemas/channels seen so far (summary, or every chunk during the scan).
    for (const auto& [id, s] : reader.schemas()) writer.add_schema(s);
    for (const auto& [id, ch] : reader.channels()) {
      Channel c = ch;
      if (c.schema_id != 0 && !reader.schema(c.schema_id)) {
        res.warnings.push_back("channel " + std::to_string(c.id) + " '" + c.topic +
                               "' refers to missing schema " + std::to_string(c.schema_id) +
                               ": written schemaless");
        c.schema_id = 0;
      }
      writer.add_channel(c);
    }
    std::uint64_t skipped_unknown = 0;
    const bool ok = reader.read_messages(
        [&](const MessageView& m) {
          if (!m.channel) {
            ++skipped_unknown;
            return true;
          }
          writer.write(m.channel_id, m.sequence, m.log_time, m.publish_time, m.data, m.size);
          ++res.messages;
          return true;
        },
        ReadOrder::File);
    if (!ok) {
      res.error = reader.error();
      return res;
    }
    if (skipped_unknown)
      res.warnings.push_back(std::to_string(skipped_unknown) +
                             " messages on unknown channels skipped");
    writer.close();
  } catch (const Error& e) {
    res.error = e.what();
    return res;
  }
  for (const auto& ci : reader.chunks())
    if (!ci.loose) ++res.chunks_read;
  for (const auto& w : reader.warnings()) res.warnings.push_back(w);
  res.ok = true;
  return res;
}

}  // namespace uuv::mcap
