// uuv::mcap::Writer — append-only, chunked, indexed MCAP writer.
//
// File layout produced:
//   Magic, Header,
//   { Chunk(Schema*, Channel*, Message+), Message Index (one per channel in the chunk) }*,
//   Data End(data_section_crc),
//   Summary: Schema*, Channel*, Statistics, Chunk Index*,
//   Summary Offset (one per group), Footer(summary_start, summary_offset_start, summary_crc),
//   Magic.
// Every chunk carries the Schema and Channel records of every channel it holds,
// so each chunk is self-describing. After each chunk (+ its message indexes) the
// file is flushed (and optionally fsync'ed): a kill -9 loses at most the open chunk.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "uuv/mcap/types.hpp"

namespace uuv::mcap {

enum class Compression { None, Zstd };

struct WriterOptions {
  Compression compression = Compression::Zstd;
  int zstd_level = 3;
  /// Close the chunk once its uncompressed records reach this many bytes.
  std::uint64_t chunk_size = 1024 * 1024;
  /// Close the chunk before a message whose log_time would make the chunk span
  /// (max-min log_time) reach this duration (--chunk-duration). 0 = no limit.
  std::uint64_t chunk_duration_ns = 1'000'000'000ULL;
  /// fsync() after each chunk (in addition to the always-done fflush()).
  bool fsync = false;
};

class Writer {
 public:
  explicit Writer(WriterOptions options = {});
  ~Writer();  // close()s, swallowing errors
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Creates/truncates `path`, writes Magic + Header. Throws uuv::mcap::Error.
  void open(const std::string& path, const std::string& profile = "ros2",
            const std::string& library = "uuv_mcap");
  bool is_open() const { return file_ != nullptr; }

  /// Returns the new schema id (1, 2, ...).
  std::uint16_t add_schema(const std::string& name, const std::string& encoding,
                           const std::string& data);
  std::uint16_t add_schema(const std::string& name, const std::string& encoding,
                           const std::vector<std::uint8_t>& data);
  /// schema_id 0 = schemaless channel. Returns the new channel id (1, 2, ...).
  std::uint16_t add_channel(const std::string& topic, std::uint16_t schema_id,
                            const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata = {});

  /// Register with an explicit id (recover() keeps the input's ids). Throws if
  /// the id is 0 or taken, or the channel's schema is unknown.
  void add_schema(const Schema& schema);
  void add_channel(const Channel& channel);

  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
             std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size);
  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
             std::uint64_t publish_time_ns, const std::vector<std::uint8_t>& data) {
    write(channel_id, sequence, log_time_ns, publish_time_ns, data.data(), data.size());
  }

  /// Closes the open chunk now (no-op if empty). Use it from a timer so that an
  /// idle recorder also bounds its crash loss.
  void flush_chunk();
  /// Closes the last chunk, writes Data End, summary, summary offsets, footer, magic.
  void close();

  std::uint64_t message_count() const { return message_count_; }
  std::uint32_t chunk_count() const { return static_cast<std::uint32_t>(chunk_indexes_.size()); }
  /// Messages in the closed chunks (written and flushed); the open chunk's are not counted.
  /// A write() can close the chunk BEFORE adding its message (the time boundary), so
  /// message_count() after it is one more than the closed chunks hold.
  std::uint64_t messages_in_closed_chunks() const;
  std::uint64_t bytes_written() const { return position_; }

 private:
  struct PendingChunk {
    std::vector<std::uint8_t> records;
    std::uint64_t start_time = 0;
    std::uint64_t end_time = 0;
    std::uint64_t message_count = 0;
    std::set<std::uint16_t> schemas_written;
    std::set<std::uint16_t> channels_written;
    // channel -> (log_time, offset into records)
    std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> index;
  };
  struct ChunkIndexEntry {
    std::uint64_t start_time;
    std::uint64_t end_time;
    std::uint64_t chunk_start_offset;
    std::uint64_t chunk_length;
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
    std::uint64_t message_index_length;
    std::string compression;
    std::uint64_t compressed_size, uncompressed_size;
  };

  void write_raw(const std::vector<std::uint8_t>& bytes, bool data_section);
  void sync();

  WriterOptions options_;
  std::FILE* file_ = nullptr;
  std::string path_;
  std::uint64_t position_ = 0;
  std::uint32_t data_crc_ = 0;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  PendingChunk chunk_;
  std::vector<ChunkIndexEntry> chunk_indexes_;
  std::uint64_t message_count_ = 0;
  std::uint64_t start_time_ = 0, end_time_ = 0;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
};

}  // namespace uuv::mcap
