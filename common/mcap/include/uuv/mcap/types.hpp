// uuv::mcap — common MCAP types (record model shared by Writer, Reader, recover).
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace uuv::mcap {

/// 8-byte magic at both ends of an MCAP file: 89 4D 43 41 50 30 0D 0A.
inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

/// Record opcodes (MCAP spec, version 0).
enum class Opcode : std::uint8_t {
  Header = 0x01,
  Footer = 0x02,
  Schema = 0x03,
  Channel = 0x04,
  Message = 0x05,
  Chunk = 0x06,
  MessageIndex = 0x07,
  ChunkIndex = 0x08,
  Attachment = 0x09,
  AttachmentIndex = 0x0A,
  Statistics = 0x0B,
  Metadata = 0x0C,
  MetadataIndex = 0x0D,
  SummaryOffset = 0x0E,
  DataEnd = 0x0F,
};

/// Thrown by the Writer (I/O failures, misuse such as an unknown channel id).
/// The Reader never throws on file content; it reports errors through error().
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Schema {
  std::uint16_t id = 0;  // never 0 for a real schema (0 = "no schema")
  std::string name;      // e.g. "uuv::msg::VehicleState"
  std::string encoding;  // e.g. "omgidl"
  std::vector<std::uint8_t> data;
  std::string data_string() const { return std::string(data.begin(), data.end()); }
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  // e.g. "cdr"
  std::map<std::string, std::string> metadata;
};

/// One chunk of the data section, from a Chunk Index (summary) or a linear scan.
struct ChunkInfo {
  std::uint64_t offset = 0;      // file offset of the Chunk record's opcode byte
  std::uint64_t length = 0;      // record length incl. the 9-byte opcode+length prefix
  std::uint64_t start_time = 0;  // message_start_time
  std::uint64_t end_time = 0;    // message_end_time
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
  std::uint32_t uncompressed_crc = 0;
  std::string compression;                 // "" or "zstd" (lz4 is not supported by this reader)
  std::uint64_t message_index_offset = 0;  // first Message Index record after the chunk (0 = none)
  std::uint64_t message_index_length = 0;
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_count = 0;  // from the message indexes (summary) or the records (scan)
  /// Set for a pseudo-chunk covering Message records written outside any chunk
  /// (other writers may do that); its "records" are the raw file bytes.
  bool loose = false;
};

/// Summary Offset record: where one opcode group of the summary section lives.
struct SummaryOffset {
  std::uint8_t group_opcode = 0;
  std::uint64_t group_start = 0;
  std::uint64_t group_length = 0;
};

struct ChannelStatistics {
  std::uint64_t message_count = 0;
  std::uint64_t start_time = 0;  // min log_time (0 when no message)
  std::uint64_t end_time = 0;    // max log_time
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t start_time = 0;  // message_start_time
  std::uint64_t end_time = 0;    // message_end_time
  /// Per channel. The Statistics *record* only carries counts; start/end are
  /// filled by the Reader from message indexes / chunk contents.
  std::map<std::uint16_t, ChannelStatistics> channels;
};

/// zlib/IEEE CRC-32 (crc32("123456789") == 0xCBF43926). Incremental like zlib:
/// crc = crc32_update(0, a, n); crc = crc32_update(crc, b, m);
std::uint32_t crc32_update(std::uint32_t crc, const void* data, std::size_t size);
inline std::uint32_t crc32(const void* data, std::size_t size) {
  return crc32_update(0, data, size);
}

}  // namespace uuv::mcap
