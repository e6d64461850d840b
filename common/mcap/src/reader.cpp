#include "uuv/mcap/reader.hpp"

#include <zstd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <queue>
#include <sstream>

#include "bytes.hpp"
#include "chunk_codec.hpp"

namespace uuv::mcap {

using detail::Cursor;
using detail::ParseError;

namespace detail {
bool decompress(const std::string& compression, const std::uint8_t* data, std::size_t size,
                std::uint64_t uncompressed_size, std::vector<std::uint8_t>& out, std::string& err) {
  if (compression.empty()) {
    if (size != uncompressed_size) {
      err = "uncompressed chunk: records length " + std::to_string(size) +
            " != uncompressed_size " + std::to_string(uncompressed_size);
      return false;
    }
    out.assign(data, data + size);
    return true;
  }
  if (compression == "zstd") {
    const unsigned long long frame = ZSTD_getFrameContentSize(data, size);
    if (frame == ZSTD_CONTENTSIZE_ERROR) {
      err = "zstd: not a zstd frame";
      return false;
    }
    if (frame != ZSTD_CONTENTSIZE_UNKNOWN && frame != uncompressed_size) {
      err = "zstd: frame content size " + std::to_string(frame) + " != uncompressed_size " +
            std::to_string(uncompressed_size);
      return false;
    }
    out.resize(static_cast<std::size_t>(uncompressed_size));
    const std::size_t n = ZSTD_decompress(out.data(), out.size(), data, size);
    if (ZSTD_isError(n)) {
      err = std::string("zstd: ") + ZSTD_getErrorName(n);
      return false;
    }
    if (n != uncompressed_size) {
      err = "zstd: decompressed " + std::to_string(n) + " bytes, expected " +
            std::to_string(uncompressed_size);
      return false;
    }
    return true;
  }
  err = "unsupported chunk compression '" + compression + "'";
  return false;
}
}  // namespace detail

namespace {

std::string hex_off(std::uint64_t v) {
  std::ostringstream o;
  o << v << " (0x" << std::hex << v << ")";
  return o.str();
}

struct ParsedMessage {
  std::uint16_t channel_id;
  std::uint32_t sequence;
  std::uint64_t log_time, publish_time;
  std::size_t data_off, data_len;  // into the chunk records buffer
};

}  // namespace

struct Reader::Impl {
  std::FILE* f = nullptr;
  std::uint64_t size = 0;

  ~Impl() {
    if (f) std::fclose(f);
  }

  // Reads [off, off+len) — throws ParseError if outside the file or on I/O error.
  std::vector<std::uint8_t> read(std::uint64_t off, std::uint64_t len) const {
    if (off > size || len > size - off)
      throw ParseError("read beyond end of file at " + hex_off(off));
    std::vector<std::uint8_t> b(static_cast<std::size_t>(len));
    if (len == 0) return b;
    if (fseeko(f, static_cast<off_t>(off), SEEK_SET) != 0) throw ParseError("seek failed");
    if (std::fread(b.data(), 1, b.size(), f) != b.size()) throw ParseError("read failed");
    return b;
  }

  /// Decodes the chunk (or loose region) into its uncompressed records.
  /// Returns false + err on corruption.
  bool load_chunk(const ChunkInfo& ci, const ReaderOptions& opt, std::vector<std::uint8_t>& out,
                  std::string& err) const {
    try {
      if (ci.loose) {
        out = read(ci.offset, ci.length);
        return true;
      }
      if (ci.length < 9 || ci.length - 9 > opt.max_chunk_bytes + 64) {
        err = "chunk length " + std::to_string(ci.length) + " out of range";
        return false;
      }
      const auto rec = read(ci.offset, ci.length);
      Cursor c(rec.data(), rec.size());
      const auto op = c.u8();
      const auto len = c.u64();
      if (op != static_cast<std::uint8_t>(Opcode::Chunk)) {
        err = "no Chunk record at " + hex_off(ci.offset) + " (opcode " + std::to_string(op) + ")";
        return false;
      }
      if (len != ci.length - 9) {
        err = "chunk record length mismatch at " + hex_off(ci.offset);
        return false;
      }
      c.u64("chunk.start");
      c.u64("chunk.end");
      const auto usize = c.u64("chunk.uncompressed_size");
      const auto crc = c.u32("chunk.uncompressed_crc");
      const auto compression = c.str("chunk.compression");
      const auto rlen = c.u64("chunk.records_length");
      c.need(rlen, "chunk.records");
      if (usize > opt.max_chunk_bytes) {
        err = "chunk uncompressed_size " + std::to_string(usize) + " exceeds limit";
        return false;
      }
      if (!detail::decompress(compression, c.here(), static_cast<std::size_t>(rlen), usize, out,
                              err)) {
        err = "chunk at " + hex_off(ci.offset) + ": " + err;
        return false;
      }
      if (opt.verify_chunk_crc && crc != 0) {
        const auto actual = crc32(out.data(), out.size());
        if (actual != crc) {
          std::ostringstream o;
          o << "chunk at " << hex_off(ci.offset) << ": CRC mismatch (stored 0x" << std::hex << crc
            << ", computed 0x" << actual << ")";
          err = o.str();
          return false;
        }
      }
      return true;
    } catch (const ParseError& e) {
      err = "chunk at " + hex_off(ci.offset) + ": " + e.what();
      return false;
    }
  }
};

/// Walks the records of a decoded chunk. Registers schemas/channels into the
/// maps and appends messages. Throws ParseError on malformed records.
static void parse_chunk_records(const std::vector<std::uint8_t>& recs,
                                std::map<std::uint16_t, Schema>& schemas,
                                std::map<std::uint16_t, Channel>& channels,
                                std::vector<ParsedMessage>& msgs) {
  Cursor c(recs.data(), recs.size());
  while (c.remaining() > 0) {
    const auto op = c.u8("record opcode");
    const auto len = c.u64("record length");
    c.need(len, "record content");
    const std::size_t start = c.pos();
    Cursor rc(c.here(), static_cast<std::size_t>(len));
    switch (static_cast<Opcode>(op)) {
      case Opcode::Schema: {
        Schema s = detail::parse_schema(rc);
        if (s.id != 0) schemas.emplace(s.id, std::move(s));
        break;
      }
      case Opcode::Channel: {
        Channel ch = detail::parse_channel(rc);
        channels.emplace(ch.id, std::move(ch));
        break;
      }
      case Opcode::Message: {
        ParsedMessage m{};
        m.channel_id = rc.u16("message.channel_id");
        m.sequence = rc.u32("message.sequence");
        m.log_time = rc.u64("message.log_time");
        m.publish_time = rc.u64("message.publish_time");
        m.data_off = start + rc.pos();
        m.data_len = rc.remaining();
        msgs.push_back(m);
        break;
      }
      default:
        break;  // unknown / unexpected records inside a chunk are skipped
    }
    c.skip(len, "record content");
  }
}

Reader::Reader() = default;
Reader::~Reader() = default;

void Reader::close() {
  impl_.reset();
  error_.clear();
  warnings_.clear();
  source_ = IndexSource::LinearScan;
  truncated_ = false;
  valid_end_ = 0;
  stop_reason_.clear();
  profile_.clear();
  library_.clear();
  file_size_ = 0;
  schemas_.clear();
  channels_.clear();
  chunks_.clear();
  summary_offsets_.clear();
  summary_start_ = 0;
  data_end_offset_ = 0;
  stats_ = Statistics{};
  summary_stats_.reset();
  data_crc_.reset();
  data_crc_ok_ = false;
}

bool Reader::fail(const std::string& msg) {
  error_ = path_.empty() ? msg : path_ + ": " + msg;
  return false;
}

const Channel* Reader::channel(std::uint16_t id) const {
  auto it = channels_.find(id);
  return it == channels_.end() ? nullptr : &it->second;
}

const Schema* Reader::schema(std::uint16_t id) const {
  auto it = schemas_.find(id);
  return it == schemas_.end() ? nullptr : &it->second;
}

bool Reader::open(const std::string& path, const ReaderOptions& options) {
  close();
  options_ = options;
  path_ = path;
  impl_ = std::make_unique<Impl>();
  impl_->f = std::fopen(path.c_str(), "rb");
  if (!impl_->f) return fail(std::string("cannot open: ") + std::strerror(errno));
  if (fseeko(impl_->f, 0, SEEK_END) != 0) return fail("cannot seek");
  const off_t end = ftello(impl_->f);
  if (end < 0) return fail("cannot determine file size");
  impl_->size = file_size_ = static_cast<std::uint64_t>(end);

  if (file_size_ < 8)
    return fail("not an MCAP file: too short (" + std::to_string(file_size_) + " bytes)");
  const auto magic = impl_->read(0, 8);
  if (std::memcmp(magic.data(), kMagic, 8) != 0) return fail("not an MCAP file: bad magic");

  if (options_.use_summary) {
    const bool ok = open_summary();
    if (!error_.empty()) return false;
    if (ok) {
      source_ = IndexSource::Summary;
      return true;
    }
    // summary unusable: reset what it may have filled, then scan
    schemas_.clear();
    channels_.clear();
    chunks_.clear();
    summary_offsets_.clear();
    summary_start_ = 0;
    data_end_offset_ = 0;
    stats_ = Statistics{};
    summary_stats_.reset();
    data_crc_.reset();
    profile_.clear();
    library_.clear();
  }
  source_ = IndexSource::LinearScan;
  return scan();
}

bool Reader::verify_data_section() {
  if (!data_crc_ || !options_.verify_data_crc) return true;
  std::uint32_t crc = 0;
  constexpr std::uint64_t kBlock = 1 << 20;
  try {
    for (std::uint64_t off = 0; off < data_end_offset_; off += kBlock) {
      const auto b = impl_->read(off, std::min(kBlock, data_end_offset_ - off));
      crc = crc32_update(crc, b.data(), b.size());
    }
  } catch (const ParseError& e) {
    return fail(std::string("data section CRC: ") + e.what());
  }
  if (crc != *data_crc_) {
    std::ostringstream o;
    o << "data section CRC mismatch (Data End says 0x" << std::hex << *data_crc_ << ", computed 0x"
      << crc << ")";
    if (options_.strict) return fail(o.str());
    warn(o.str());
    return true;
  }
  data_crc_ok_ = true;
  return true;
}

// Returns true if the summary was used; false with a warning if unusable;
// false with error_ set if a hard error (data CRC mismatch in strict mode).
bool Reader::open_summary() {
  const std::uint64_t size = file_size_;
  constexpr std::uint64_t kFooterRec = 9 + 20;
  if (size < 8 + kFooterRec + 8) {
    warn("no footer (file too short): linear scan");
    return false;
  }
  try {
    const auto tail = impl_->read(size - 8 - kFooterRec, kFooterRec + 8);
    if (std::memcmp(tail.data() + kFooterRec, kMagic, 8) != 0) {
      warn("no trailing magic (truncated or still being written): linear scan");
      return false;
    }
    Cursor fc(tail.data(), kFooterRec);
    if (fc.u8() != static_cast<std::uint8_t>(Opcode::Footer) || fc.u64() != 20) {
      warn("no Footer record before trailing magic: linear scan");
      return false;
    }
    const std::uint64_t footer_off = size - 8 - kFooterRec;
    const auto summary_start = fc.u64();
    const auto summary_offset_start = fc.u64();
    const auto summary_crc = fc.u32();
    if (summary_start == 0) {
      warn("footer has no summary: linear scan");
      return false;
    }
    if (summary_start < 8 + 13 || summary_start > footer_off ||
        (summary_offset_start != 0 &&
         (summary_offset_start < summary_start || summary_offset_start > footer_off))) {
      warn("footer offsets out of range: linear scan");
      return false;
    }
    const auto summary = impl_->read(summary_start, footer_off + 9 + 16 - summary_start);
    if (summary_crc != 0) {
      const auto crc = crc32(summary.data(), summary.size());
      if (crc != summary_crc) {
        warn("summary CRC mismatch: linear scan");
        return false;
      }
    }
    summary_start_ = summary_start;
    const std::uint64_t groups_end = summary_offset_start ? summary_offset_start : footer_off;

    // Header (first record after the magic).
    {
      const auto pre = impl_->read(8, 9);
      Cursor hc(pre.data(), pre.size());
      if (hc.u8() != static_cast<std::uint8_t>(Opcode::Header))
        throw ParseError("first record is not a Header");
      const auto hlen = hc.u64();
      if (hlen > summary_start) throw ParseError("header length out of range");
      const auto hb = impl_->read(17, hlen);
      Cursor h(hb.data(), hb.size());
      profile_ = h.str("header.profile");
      library_ = h.str("header.library");
    }
    // Data End just before the summary.
    {
      const auto de = impl_->read(summary_start - 13, 13);
      Cursor dc(de.data(), de.size());
      if (dc.u8() == static_cast<std::uint8_t>(Opcode::DataEnd) && dc.u64() == 4) {
        data_end_offset_ = summary_start - 13;
        const auto crc = dc.u32();
        if (crc != 0) data_crc_ = crc;
      } else {
        warn("no Data End record directly before the summary");
        data_end_offset_ = summary_start;
      }
    }

    bool have_stats = false;
    Cursor c(summary.data(), static_cast<std::size_t>(footer_off - summary_start));
    while (c.remaining() > 0) {
      const std::uint64_t rec_off = summary_start + c.pos();
      const auto op = c.u8("summary opcode");
      const auto len = c.u64("summary record length");
      c.need(len, "summary record");
      Cursor rc(c.here(), static_cast<std::size_t>(len));
      const bool in_offsets = rec_off >= groups_end;
      switch (static_cast<Opcode>(op)) {
        case Opcode::Schema: {
          Schema s = detail::parse_schema(rc);
          if (s.id != 0) schemas_[s.id] = std::move(s);
          break;
        }
        case Opcode::Channel: {
          Channel ch = detail::parse_channel(rc);
          channels_[ch.id] = std::move(ch);
          break;
        }
        case Opcode::Statistics: {
          Statistics st;
          st.message_count = rc.u64();
          st.schema_count = rc.u16();
          st.channel_count = rc.u32();
          st.attachment_count = rc.u32();
          st.metadata_count = rc.u32();
          st.chunk_count = rc.u32();
          st.start_time = rc.u64();
          st.end_time = rc.u64();
          Cursor m = rc.sub32("statistics.channel_message_counts");
          while (m.remaining() > 0) {
            const auto cid = m.u16();
            st.channels[cid].message_count = m.u64();
          }
          summary_stats_ = st;
          have_stats = true;
          break;
        }
        case Opcode::ChunkIndex: {
          ChunkInfo ci;
          ci.start_time = rc.u64();
          ci.end_time = rc.u64();
          ci.offset = rc.u64();
          ci.length = rc.u64();
          Cursor m = rc.sub32("chunk_index.message_index_offsets");
          while (m.remaining() > 0) {
            const auto cid = m.u16();
            ci.message_index_offsets[cid] = m.u64();
          }
          ci.message_index_length = rc.u64();
          ci.compression = rc.str();
          ci.compressed_size = rc.u64();
          ci.uncompressed_size = rc.u64();
          if (ci.offset < 8 || ci.length < 9 || ci.offset > data_end_offset_ ||
              ci.length > data_end_offset_ - ci.offset)
            throw ParseError("chunk index points outside the data section");
          ci.message_index_offset = ci.offset + ci.length;
          if (ci.message_index_length > data_end_offset_ - ci.message_index_offset)
            throw ParseError("message index range outside the data section");
          chunks_.push_back(std::move(ci));
          break;
        }
        case Opcode::SummaryOffset: {
          if (!in_offsets) break;
          SummaryOffset so;
          so.group_opcode = rc.u8();
          so.group_start = rc.u64();
          so.group_length = rc.u64();
          summary_offsets_.push_back(so);
          break;
        }
        default:
          break;
      }
      c.skip(len, "summary record");
    }
    std::sort(chunks_.begin(), chunks_.end(),
              [](const ChunkInfo& a, const ChunkInfo& b) { return a.offset < b.offset; });
    if (chunks_.empty() && (!have_stats || summary_stats_->message_count > 0)) {
      warn("summary has no chunk indexes: linear scan");
      return false;
    }
    if (!compute_stats_from_indexes()) return false;
  } catch (const ParseError& e) {
    warn(std::string("summary unusable (") + e.what() + "): linear scan");
    return false;
  }
  if (summary_stats_ && summary_stats_->message_count != stats_.message_count)
    warn("Statistics record says " + std::to_string(summary_stats_->message_count) +
         " messages, indexes hold " + std::to_string(stats_.message_count));
  return verify_data_section();
}

static void add_stat(Statistics& st, std::uint16_t cid, std::uint64_t t) {
  auto& cs = st.channels[cid];
  if (cs.message_count == 0) {
    cs.start_time = cs.end_time = t;
  } else {
    cs.start_time = std::min(cs.start_time, t);
    cs.end_time = std::max(cs.end_time, t);
  }
  ++cs.message_count;
  if (st.message_count == 0) {
    st.start_time = st.end_time = t;
  } else {
    st.start_time = std::min(st.start_time, t);
    st.end_time = std::max(st.end_time, t);
  }
  ++st.message_count;
}

static void finish_stats(Statistics& st, const std::map<std::uint16_t, Schema>& schemas,
                         const std::map<std::uint16_t, Channel>& channels, std::size_t chunks) {
  st.schema_count = static_cast<std::uint16_t>(schemas.size());
  st.channel_count = static_cast<std::uint32_t>(channels.size());
  st.chunk_count = static_cast<std::uint32_t>(chunks);
}

// Summary mode: per-channel counts and time ranges from the Message Index
// records (no decompression). Chunks without message indexes are decoded.
bool Reader::compute_stats_from_indexes() {
  stats_ = Statistics{};
  for (auto& ci : chunks_) {
    if (ci.message_index_length == 0) {
      std::vector<std::uint8_t> recs;
      std::string err;
      if (!impl_->load_chunk(ci, options_, recs, err)) throw ParseError(err);
      std::vector<ParsedMessage> msgs;
      parse_chunk_records(recs, schemas_, channels_, msgs);
      for (const auto& m : msgs) add_stat(stats_, m.channel_id, m.log_time);
      ci.message_count = msgs.size();
      continue;
    }
    const auto b = impl_->read(ci.message_index_offset, ci.message_index_length);
    Cursor c(b.data(), b.size());
    while (c.remaining() > 0) {
      const auto op = c.u8();
      const auto len = c.u64();
      c.need(len, "message index");
      Cursor rc(c.here(), static_cast<std::size_t>(len));
      if (op == static_cast<std::uint8_t>(Opcode::MessageIndex)) {
        const auto cid = rc.u16();
        Cursor e = rc.sub32("message_index.records");
        while (e.remaining() > 0) {
          const auto t = e.u64();
          e.u64();  // offset
          add_stat(stats_, cid, t);
          ++ci.message_count;
        }
      }
      c.skip(len, "message index");
    }
  }
  finish_stats(stats_, schemas_, channels_, chunks_.size());
  return true;
}

bool Reader::scan() {
  const std::uint64_t size = file_size_;
  std::uint64_t pos = 8;
  valid_end_ = 8;
  bool seen_header = false;
  long loose = -1;  // index in chunks_ of the open loose run
  stats_ = Statistics{};
  truncated_ = true;
  while (true) {
    if (pos == size) {
      stop_reason_ = "end of file at " + hex_off(pos) + " without Data End";
      break;
    }
    if (size - pos < 9) {
      stop_reason_ = "incomplete record prefix at " + hex_off(pos);
      break;
    }
    std::vector<std::uint8_t> pre;
    try {
      pre = impl_->read(pos, 9);
    } catch (const ParseError& e) {
      return fail(e.what());
    }
    Cursor pc(pre.data(), pre.size());
    const auto op = pc.u8();
    const auto len = pc.u64();
    if (len > size - pos - 9) {
      stop_reason_ = "incomplete record (opcode " + std::to_string(op) + ", length " +
                     std::to_string(len) + ") at " + hex_off(pos);
      break;
    }
    const std::uint64_t rec_end = pos + 9 + len;
    const auto opc = static_cast<Opcode>(op);
    if (opc == Opcode::DataEnd) {
      try {
        const auto b = impl_->read(pos + 9, len);
        Cursor dc(b.data(), b.size());
        const auto crc = dc.u32("data_end.crc");
        if (crc != 0) data_crc_ = crc;
      } catch (const ParseError& e) {
        warn(std::string("Data End: ") + e.what());
      }
      data_end_offset_ = pos;
      valid_end_ = rec_end;
      truncated_ = false;
      stop_reason_ = "Data End at " + hex_off(pos);
      break;
    }
    if (opc == Opcode::Footer) {
      truncated_ = false;
      stop_reason_ = "Footer at " + hex_off(pos) + " (no Data End)";
      valid_end_ = rec_end;
      break;
    }
    if (opc != Opcode::Message && opc != Opcode::Schema && opc != Opcode::Channel) loose = -1;

    std::string err;
    try {
      switch (opc) {
        case Opcode::Header: {
          const auto b = impl_->read(pos + 9, len);
          Cursor h(b.data(), b.size());
          if (!seen_header) {
            profile_ = h.str("header.profile");
            library_ = h.str("header.library");
            seen_header = true;
          }
          break;
        }
        case Opcode::Schema:
        case Opcode::Channel:
        case Opcode::Message: {
          if (len > options_.max_chunk_bytes) throw ParseError("record too large");
          const auto b = impl_->read(pos + 9, len);
          Cursor rc(b.data(), b.size());
          if (opc == Opcode::Schema) {
            Schema s = detail::parse_schema(rc);
            if (s.id != 0) schemas_.emplace(s.id, std::move(s));
          } else if (opc == Opcode::Channel) {
            Channel ch = detail::parse_channel(rc);
            channels_.emplace(ch.id, std::move(ch));
          } else {
            const auto cid = rc.u16();
            rc.u32();
            const auto t = rc.u64();
            rc.u64();
            add_stat(stats_, cid, t);
            if (loose < 0) {
              ChunkInfo ci;
              ci.loose = true;
              ci.offset = pos;
              ci.start_time = ci.end_time = t;
              chunks_.push_back(ci);
              loose = static_cast<long>(chunks_.size() - 1);
            }
            auto& ci = chunks_[static_cast<std::size_t>(loose)];
            ++ci.message_count;
            ci.length = rec_end - ci.offset;
            ci.uncompressed_size = ci.compressed_size = ci.length;
            ci.start_time = std::min(ci.start_time, t);
            ci.end_time = std::max(ci.end_time, t);
          }
          if (loose >= 0 && opc != Opcode::Message)
            chunks_[static_cast<std::size_t>(loose)].length =
                rec_end - chunks_[static_cast<std::size_t>(loose)].offset;
          break;
        }
        case Opcode::Chunk: {
          ChunkInfo ci;
          ci.offset = pos;
          ci.length = 9 + len;
          {
            const auto hb = impl_->read(pos + 9, std::min<std::uint64_t>(len, 64 + 4096));
            Cursor h(hb.data(), hb.size());
            ci.start_time = h.u64("chunk.start");
            ci.end_time = h.u64("chunk.end");
            ci.uncompressed_size = h.u64("chunk.uncompressed_size");
            ci.uncompressed_crc = h.u32("chunk.crc");
            ci.compression = h.str("chunk.compression");
            ci.compressed_size = h.u64("chunk.records_length");
          }
          std::vector<std::uint8_t> recs;
          if (!impl_->load_chunk(ci, options_, recs, err)) throw ParseError(err);
          std::vector<ParsedMessage> msgs;
          auto schemas = schemas_;
          auto channels = channels_;
          parse_chunk_records(recs, schemas, channels, msgs);
          schemas_ = std::move(schemas);
          channels_ = std::move(channels);
          for (const auto& m : msgs) add_stat(stats_, m.channel_id, m.log_time);
          ci.message_count = msgs.size();
          ci.message_index_offset = rec_end;
          chunks_.push_back(std::move(ci));
          break;
        }
        default:
          break;  // Message Index, attachments, metadata, unknown: skipped
      }
    } catch (const ParseError& e) {
      const std::string msg =
          "corrupt record (opcode " + std::to_string(op) + ") at " + hex_off(pos) + ": " + e.what();
      if (options_.strict) return fail(msg);
      warn(msg + " — skipped");
      loose = -1;
    }
    pos = rec_end;
    valid_end_ = rec_end;
  }
  if (!seen_header) warn("no Header record");
  finish_stats(stats_, schemas_, channels_, chunks_.size());
  if (truncated_) warn("linear scan stopped: " + stop_reason_);
  return verify_data_section();
}

bool Reader::read_messages(const std::function<bool(const MessageView&)>& fn, ReadOrder order) {
  if (!impl_ || !impl_->f) return fail("reader not open");
  struct Loaded {
    std::vector<std::uint8_t> recs;
    std::vector<ParsedMessage> msgs;
  };
  auto load = [&](const ChunkInfo& ci, Loaded& out) -> int {  // 1 ok, 0 skipped, -1 error
    std::string err;
    bool ok = impl_->load_chunk(ci, options_, out.recs, err);
    if (ok) {
      try {
        parse_chunk_records(out.recs, schemas_, channels_, out.msgs);
      } catch (const ParseError& e) {
        err = "chunk at " + hex_off(ci.offset) + ": " + e.what();
        ok = false;
      }
    }
    if (ok) return 1;
    if (options_.strict) {
      fail(err);
      return -1;
    }
    warn(err + " — skipped");
    out.msgs.clear();
    return 0;
  };
  auto view = [&](const Loaded& l, const ParsedMessage& m) {
    MessageView v;
    v.channel_id = m.channel_id;
    v.sequence = m.sequence;
    v.log_time = m.log_time;
    v.publish_time = m.publish_time;
    v.data = l.recs.data() + m.data_off;
    v.size = m.data_len;
    v.channel = channel(m.channel_id);
    v.schema = v.channel && v.channel->schema_id ? schema(v.channel->schema_id) : nullptr;
    return v;
  };

  if (order == ReadOrder::File) {
    for (const auto& ci : chunks_) {
      Loaded l;
      const int r = load(ci, l);
      if (r < 0) return false;
      for (const auto& m : l.msgs)
        if (!fn(view(l, m))) return true;
    }
    return true;
  }

  // Log-time order: k-way merge; a chunk is decoded only once the merge
  // frontier reaches its message_start_time, so memory holds overlapping chunks only.
  std::vector<std::size_t> by_start(chunks_.size());
  for (std::size_t i = 0; i < by_start.size(); ++i) by_start[i] = i;
  std::stable_sort(by_start.begin(), by_start.end(), [&](std::size_t a, std::size_t b) {
    return chunks_[a].start_time < chunks_[b].start_time;
  });
  struct Item {
    std::uint64_t t;
    std::size_t chunk;  // index into chunks_ (file order) — tie-break
    std::size_t idx;    // message index within that chunk's record order
  };
  auto greater = [](const Item& a, const Item& b) {
    if (a.t != b.t) return a.t > b.t;
    if (a.chunk != b.chunk) return a.chunk > b.chunk;
    return a.idx > b.idx;
  };
  std::priority_queue<Item, std::vector<Item>, decltype(greater)> heap(greater);
  std::map<std::size_t, std::pair<Loaded, std::size_t>> loaded;  // chunk -> (data, remaining)
  std::size_t next = 0;
  while (true) {
    while (next < by_start.size() &&
           (heap.empty() || chunks_[by_start[next]].start_time <= heap.top().t)) {
      const std::size_t ci = by_start[next++];
      Loaded l;
      const int r = load(chunks_[ci], l);
      if (r < 0) return false;
      if (l.msgs.empty()) continue;
      for (std::size_t i = 0; i < l.msgs.size(); ++i) heap.push(Item{l.msgs[i].log_time, ci, i});
      const std::size_t n = l.msgs.size();
      loaded.emplace(ci, std::make_pair(std::move(l), n));
    }
    if (heap.empty()) break;
    const Item it = heap.top();
    heap.pop();
    auto& entry = loaded.at(it.chunk);
    if (!fn(view(entry.first, entry.first.msgs[it.idx]))) return true;
    if (--entry.second == 0) loaded.erase(it.chunk);
  }
  return true;
}

std::vector<Message> Reader::read_all(ReadOrder order) {
  std::vector<Message> out;
  const bool ok = read_messages(
      [&](const MessageView& v) {
        Message m;
        m.channel_id = v.channel_id;
        m.sequence = v.sequence;
        m.log_time = v.log_time;
        m.publish_time = v.publish_time;
        m.data.assign(v.data, v.data + v.size);
        out.push_back(std::move(m));
        return true;
      },
      order);
  if (!ok) out.clear();
  return out;
}

}  // namespace uuv::mcap
