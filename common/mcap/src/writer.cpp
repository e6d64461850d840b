#include "uuv/mcap/writer.hpp"

#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "bytes.hpp"

namespace uuv::mcap {

using detail::Buf;
using detail::record;

Writer::Writer(WriterOptions options) : options_(options) {}

Writer::~Writer() {
  try {
    close();
  } catch (...) {
    // destructor must not throw; the file keeps every flushed chunk. After an I/O error the
    // FILE is still open: close it now (else exit() flushes its buffer into the file later).
    if (file_ != nullptr) std::fclose(file_);
    file_ = nullptr;
  }
}

void Writer::open(const std::string& path, const std::string& profile, const std::string& library) {
  if (file_) throw Error("mcap writer: already open");
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw Error("mcap writer: cannot create " + path + ": " + std::strerror(errno));
  path_ = path;
  position_ = 0;
  data_crc_ = 0;
  schemas_.clear();
  channels_.clear();
  chunk_ = PendingChunk{};
  chunk_indexes_.clear();
  message_count_ = 0;
  start_time_ = end_time_ = 0;
  channel_counts_.clear();

  std::vector<std::uint8_t> magic(kMagic, kMagic + 8);
  write_raw(magic, true);
  Buf h;
  h.str(profile);
  h.str(library);
  write_raw(record(Opcode::Header, h), true);
  sync();
}

std::uint16_t Writer::add_schema(const std::string& name, const std::string& encoding,
                                 const std::string& data) {
  return add_schema(name, encoding, std::vector<std::uint8_t>(data.begin(), data.end()));
}

std::uint16_t Writer::add_schema(const std::string& name, const std::string& encoding,
                                 const std::vector<std::uint8_t>& data) {
  Schema s;
  s.id = static_cast<std::uint16_t>(schemas_.empty() ? 1 : schemas_.rbegin()->first + 1);
  if (s.id == 0) throw Error("mcap writer: too many schemas");
  s.name = name;
  s.encoding = encoding;
  s.data = data;
  add_schema(s);
  return s.id;
}

void Writer::add_schema(const Schema& schema) {
  if (!file_) throw Error("mcap writer: not open");
  if (schema.id == 0) throw Error("mcap writer: schema id 0 is reserved");
  if (schemas_.count(schema.id)) throw Error("mcap writer: duplicate schema id");
  schemas_[schema.id] = schema;
}

std::uint16_t Writer::add_channel(const std::string& topic, std::uint16_t schema_id,
                                  const std::string& message_encoding,
                                  const std::map<std::string, std::string>& metadata) {
  Channel ch;
  ch.id = static_cast<std::uint16_t>(channels_.empty() ? 1 : channels_.rbegin()->first + 1);
  if (ch.id == 0) throw Error("mcap writer: too many channels");
  ch.schema_id = schema_id;
  ch.topic = topic;
  ch.message_encoding = message_encoding;
  ch.metadata = metadata;
  add_channel(ch);
  return ch.id;
}

void Writer::add_channel(const Channel& channel) {
  if (!file_) throw Error("mcap writer: not open");
  if (channels_.count(channel.id)) throw Error("mcap writer: duplicate channel id");
  if (channel.schema_id != 0 && !schemas_.count(channel.schema_id))
    throw Error("mcap writer: channel '" + channel.topic + "' refers to unknown schema id " +
                std::to_string(channel.schema_id));
  channels_[channel.id] = channel;
}

void Writer::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                   std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size) {
  if (!file_) throw Error("mcap writer: not open");
  auto it = channels_.find(channel_id);
  if (it == channels_.end())
    throw Error("mcap writer: unknown channel id " + std::to_string(channel_id));

  // Time-based chunk boundary: close before the message that would make the span reach it.
  if (options_.chunk_duration_ns > 0 && chunk_.message_count > 0) {
    const std::uint64_t lo = std::min(chunk_.start_time, log_time_ns);
    const std::uint64_t hi = std::max(chunk_.end_time, log_time_ns);
    if (hi - lo >= options_.chunk_duration_ns) flush_chunk();
  }

  // Make the chunk self-describing: Schema + Channel before the first message of a channel.
  const Channel& ch = it->second;
  if (!chunk_.channels_written.count(ch.id)) {
    if (ch.schema_id != 0 && !chunk_.schemas_written.count(ch.schema_id)) {
      auto rec = record(Opcode::Schema, detail::schema_content(schemas_.at(ch.schema_id)));
      chunk_.records.insert(chunk_.records.end(), rec.begin(), rec.end());
      chunk_.schemas_written.insert(ch.schema_id);
    }
    auto rec = record(Opcode::Channel, detail::channel_content(ch));
    chunk_.records.insert(chunk_.records.end(), rec.begin(), rec.end());
    chunk_.channels_written.insert(ch.id);
  }

  const std::uint64_t offset = chunk_.records.size();
  Buf m;
  m.u16(channel_id);
  m.u32(sequence);
  m.u64(log_time_ns);
  m.u64(publish_time_ns);
  m.raw(data, size);
  auto rec = record(Opcode::Message, m);
  chunk_.records.insert(chunk_.records.end(), rec.begin(), rec.end());
  chunk_.index[channel_id].emplace_back(log_time_ns, offset);

  if (chunk_.message_count == 0) {
    chunk_.start_time = chunk_.end_time = log_time_ns;
  } else {
    chunk_.start_time = std::min(chunk_.start_time, log_time_ns);
    chunk_.end_time = std::max(chunk_.end_time, log_time_ns);
  }
  ++chunk_.message_count;

  if (message_count_ == 0) {
    start_time_ = end_time_ = log_time_ns;
  } else {
    start_time_ = std::min(start_time_, log_time_ns);
    end_time_ = std::max(end_time_, log_time_ns);
  }
  ++message_count_;
  ++channel_counts_[channel_id];

  if (chunk_.records.size() >= options_.chunk_size) flush_chunk();
}

std::uint64_t Writer::messages_in_closed_chunks() const {
  return message_count_ - chunk_.message_count;
}

void Writer::flush_chunk() {
  if (!file_ || chunk_.message_count == 0) return;

  const std::uint64_t uncompressed_size = chunk_.records.size();
  const std::uint32_t crc = crc32(chunk_.records.data(), chunk_.records.size());
  std::string compression;
  std::vector<std::uint8_t> compressed;
  const std::vector<std::uint8_t>* payload = &chunk_.records;
  if (options_.compression == Compression::Zstd) {
    compression = "zstd";
    compressed.resize(ZSTD_compressBound(chunk_.records.size()));
    const std::size_t n = ZSTD_compress(compressed.data(), compressed.size(), chunk_.records.data(),
                                        chunk_.records.size(), options_.zstd_level);
    if (ZSTD_isError(n)) throw Error(std::string("mcap writer: zstd: ") + ZSTD_getErrorName(n));
    compressed.resize(n);
    payload = &compressed;
  }

  Buf c;
  c.u64(chunk_.start_time);
  c.u64(chunk_.end_time);
  c.u64(uncompressed_size);
  c.u32(crc);
  c.str(compression);
  c.u64(payload->size());
  c.raw(payload->data(), payload->size());

  ChunkIndexEntry ci;
  ci.start_time = chunk_.start_time;
  ci.end_time = chunk_.end_time;
  ci.chunk_start_offset = position_;
  const auto chunk_rec = record(Opcode::Chunk, c);
  ci.chunk_length = chunk_rec.size();
  ci.compression = compression;
  ci.compressed_size = payload->size();
  ci.uncompressed_size = uncompressed_size;

  // Message Index records follow the chunk, one per channel (ascending id),
  // entries sorted by log_time (stable: file order for equal times).
  std::vector<std::uint8_t> indexes;
  const std::uint64_t index_start = position_ + chunk_rec.size();
  for (auto& [cid, entries] : chunk_.index) {
    std::stable_sort(entries.begin(), entries.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    Buf mi;
    mi.u16(cid);
    mi.u32(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      mi.u64(t);
      mi.u64(off);
    }
    ci.message_index_offsets[cid] = index_start + indexes.size();
    auto rec = record(Opcode::MessageIndex, mi);
    indexes.insert(indexes.end(), rec.begin(), rec.end());
  }
  ci.message_index_length = indexes.size();

  write_raw(chunk_rec, true);
  write_raw(indexes, true);
  chunk_indexes_.push_back(std::move(ci));
  chunk_ = PendingChunk{};
  sync();
}

void Writer::close() {
  if (!file_) return;
  flush_chunk();

  // Data End (its own bytes are not part of the data section CRC).
  Buf de;
  de.u32(data_crc_);
  write_raw(record(Opcode::DataEnd, de), false);

  const std::uint64_t summary_start = position_;
  std::uint32_t summary_crc = 0;
  std::vector<SummaryOffset> offsets;
  auto emit_group = [&](Opcode op, const std::vector<std::vector<std::uint8_t>>& recs) {
    if (recs.empty()) return;
    SummaryOffset so{static_cast<std::uint8_t>(op), position_, 0};
    for (const auto& r : recs) {
      summary_crc = crc32_update(summary_crc, r.data(), r.size());
      write_raw(r, false);
      so.group_length += r.size();
    }
    offsets.push_back(so);
  };

  std::vector<std::vector<std::uint8_t>> recs;
  for (const auto& [id, s] : schemas_)
    recs.push_back(record(Opcode::Schema, detail::schema_content(s)));
  emit_group(Opcode::Schema, recs);
  recs.clear();
  for (const auto& [id, ch] : channels_)
    recs.push_back(record(Opcode::Channel, detail::channel_content(ch)));
  emit_group(Opcode::Channel, recs);
  recs.clear();
  {
    Buf st;
    st.u64(message_count_);
    st.u16(static_cast<std::uint16_t>(schemas_.size()));
    st.u32(static_cast<std::uint32_t>(channels_.size()));
    st.u32(0);  // attachment_count
    st.u32(0);  // metadata_count
    st.u32(static_cast<std::uint32_t>(chunk_indexes_.size()));
    st.u64(start_time_);
    st.u64(end_time_);
    st.u32(static_cast<std::uint32_t>(channel_counts_.size() * 10));
    for (const auto& [cid, n] : channel_counts_) {
      st.u16(cid);
      st.u64(n);
    }
    recs.push_back(record(Opcode::Statistics, st));
  }
  emit_group(Opcode::Statistics, recs);
  recs.clear();
  for (const auto& ci : chunk_indexes_) {
    Buf c;
    c.u64(ci.start_time);
    c.u64(ci.end_time);
    c.u64(ci.chunk_start_offset);
    c.u64(ci.chunk_length);
    c.u32(static_cast<std::uint32_t>(ci.message_index_offsets.size() * 10));
    for (const auto& [cid, off] : ci.message_index_offsets) {
      c.u16(cid);
      c.u64(off);
    }
    c.u64(ci.message_index_length);
    c.str(ci.compression);
    c.u64(ci.compressed_size);
    c.u64(ci.uncompressed_size);
    recs.push_back(record(Opcode::ChunkIndex, c));
  }
  emit_group(Opcode::ChunkIndex, recs);

  const std::uint64_t summary_offset_start = position_;
  for (const auto& so : offsets) {
    Buf c;
    c.u8(so.group_opcode);
    c.u64(so.group_start);
    c.u64(so.group_length);
    auto r = record(Opcode::SummaryOffset, c);
    summary_crc = crc32_update(summary_crc, r.data(), r.size());
    write_raw(r, false);
  }

  // Footer: the summary CRC covers summary start .. footer's summary_offset_start field.
  Buf f;
  f.u8(static_cast<std::uint8_t>(Opcode::Footer));
  f.u64(20);
  f.u64(summary_start);
  f.u64(summary_offset_start);
  summary_crc = crc32_update(summary_crc, f.b.data(), f.size());
  f.u32(summary_crc);
  f.raw(kMagic, 8);
  write_raw(f.b, false);

  sync();
  std::FILE* fp = file_;
  file_ = nullptr;
  if (std::fclose(fp) != 0)
    throw Error("mcap writer: close failed for " + path_ + ": " + std::strerror(errno));
}

void Writer::write_raw(const std::vector<std::uint8_t>& bytes, bool data_section) {
  if (bytes.empty()) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size())
    throw Error("mcap writer: write failed for " + path_ + ": " + std::strerror(errno));
  if (data_section) data_crc_ = crc32_update(data_crc_, bytes.data(), bytes.size());
  position_ += bytes.size();
}

void Writer::sync() {
  // Every failure names its errno: a full disk fails in fflush as often as in fwrite (the
  // recorder's report must say "No space left on device" either way).
  if (std::fflush(file_) != 0)
    throw Error("mcap writer: flush failed for " + path_ + ": " + std::strerror(errno));
  if (options_.fsync && ::fsync(::fileno(file_)) != 0)
    throw Error("mcap writer: fsync failed for " + path_ + ": " + std::strerror(errno));
}

}  // namespace uuv::mcap
