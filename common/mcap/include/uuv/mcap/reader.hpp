// uuv::mcap::Reader — indexed reader with linear-scan fallback.
//
// open() never throws on file content; it returns false and sets error().
// If the footer + summary are valid (magic, summary CRC, parseable records,
// chunk indexes inside the file) they are used. Otherwise (truncated file,
// no summary, corrupt summary, or ReaderOptions::use_summary = false) the
// data section is scanned linearly, stopping at the first incomplete record;
// index_source() == LinearScan and truncated()/scan_stop_reason() say why.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "uuv/mcap/types.hpp"

namespace uuv::mcap {

struct ReaderOptions {
  bool use_summary = true;       // false: always linear-scan
  bool verify_data_crc = true;   // check Data End's data_section_crc (if non-zero) at open()
  bool verify_chunk_crc = true;  // check each chunk's uncompressed_crc (if non-zero) when decoded
  /// strict: a CRC mismatch or a corrupt *complete* record is an error.
  /// lenient (used by recover()): such chunks are skipped with a warning.
  bool strict = true;
  std::uint64_t max_chunk_bytes = 1ULL << 30;  // refuse larger (un)compressed chunks
};

enum class IndexSource { Summary, LinearScan };
enum class ReadOrder { LogTime, File };

struct MessageView {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;
  std::uint64_t publish_time = 0;
  const std::uint8_t* data = nullptr;  // valid during the callback only
  std::size_t size = 0;
  const Channel* channel = nullptr;  // nullptr if the channel id is unknown
  const Schema* schema = nullptr;    // nullptr for schemaless / unknown schema
};

struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;
  std::uint64_t publish_time = 0;
  std::vector<std::uint8_t> data;
};

class Reader {
 public:
  Reader();
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  bool open(const std::string& path, const ReaderOptions& options = {});
  void close();

  const std::string& error() const { return error_; }
  const std::vector<std::string>& warnings() const { return warnings_; }

  IndexSource index_source() const { return source_; }
  bool used_summary() const { return source_ == IndexSource::Summary; }
  /// Linear scan only: the file ended before Data End (mid-record or without it).
  bool truncated() const { return truncated_; }
  /// Linear scan only: end offset of the last complete record that was read.
  std::uint64_t valid_end_offset() const { return valid_end_; }
  const std::string& scan_stop_reason() const { return stop_reason_; }

  const std::string& profile() const { return profile_; }
  const std::string& library() const { return library_; }
  std::uint64_t file_size() const { return file_size_; }

  const std::map<std::uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<std::uint16_t, Channel>& channels() const { return channels_; }
  const std::vector<ChunkInfo>& chunks() const { return chunks_; }  // file order
  const std::vector<SummaryOffset>& summary_offsets() const { return summary_offsets_; }
  std::uint64_t summary_start() const { return summary_start_; }
  std::uint64_t data_end_offset() const { return data_end_offset_; }  // 0 if not seen

  /// Computed from message indexes (summary) or chunk contents (scan).
  const Statistics& statistics() const { return stats_; }
  /// The Statistics record of the summary, if any.
  const std::optional<Statistics>& summary_statistics() const { return summary_stats_; }

  /// Data End's CRC if present and non-zero; data_crc_verified() says whether it was checked OK.
  std::optional<std::uint32_t> data_section_crc() const { return data_crc_; }
  bool data_crc_verified() const { return data_crc_ok_; }

  const Channel* channel(std::uint16_t id) const;
  const Schema* schema(std::uint16_t id) const;

  /// Calls fn for each message; fn returns false to stop early. Returns false
  /// on error (e.g. chunk CRC mismatch in strict mode), with error() set.
  bool read_messages(const std::function<bool(const MessageView&)>& fn,
                     ReadOrder order = ReadOrder::LogTime);
  /// Convenience: all messages copied (empty + error() on failure).
  std::vector<Message> read_all(ReadOrder order = ReadOrder::LogTime);

  struct Impl;  // internal

 private:
  bool fail(const std::string& msg);
  void warn(const std::string& msg) { warnings_.push_back(msg); }
  bool open_summary();
  bool scan();
  bool compute_stats_from_indexes();
  bool verify_data_section();

  std::unique_ptr<Impl> impl_;
  ReaderOptions options_;
  std::string path_;
  std::string error_;
  std::vector<std::string> warnings_;
  IndexSource source_ = IndexSource::LinearScan;
  bool truncated_ = false;
  std::uint64_t valid_end_ = 0;
  std::string stop_reason_;
  std::string profile_, library_;
  std::uint64_t file_size_ = 0;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  std::vector<ChunkInfo> chunks_;
  std::vector<SummaryOffset> summary_offsets_;
  std::uint64_t summary_start_ = 0;
  std::uint64_t data_end_offset_ = 0;
  Statistics stats_;
  std::optional<Statistics> summary_stats_;
  std::optional<std::uint32_t> data_crc_;
  bool data_crc_ok_ = false;
};

}  // namespace uuv::mcap
