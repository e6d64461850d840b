// uuv::mcap writer / reader / recover tests (no DDS).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "uuv/mcap/mcap.hpp"

namespace mc = uuv::mcap;

namespace {

using Bytes = std::vector<std::uint8_t>;

std::string tmp_path(const std::string& name) {
  return ::testing::TempDir() + "uuv_mcap_" + std::to_string(::getpid()) + "_" + name;
}

Bytes slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

void spit(const std::string& p, const Bytes& b, std::size_t n) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(n));
}

std::uint64_t le64(const Bytes& b, std::size_t off) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(b.at(off + i)) << (8 * i);
  return v;
}
std::uint32_t le32(const Bytes& b, std::size_t off) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(b.at(off + i)) << (8 * i);
  return v;
}
std::uint16_t le16(const Bytes& b, std::size_t off) {
  return static_cast<std::uint16_t>(b.at(off) | (b.at(off + 1) << 8));
}

struct Written {
  std::uint16_t channel;
  std::uint32_t seq;
  std::uint64_t log_time, publish_time;
  Bytes data;
};

bool same(const mc::Message& m, const Written& w) {
  return m.channel_id == w.channel && m.sequence == w.seq && m.log_time == w.log_time &&
         m.publish_time == w.publish_time && m.data == w.data;
}

const std::vector<std::string> kTopics = {"uuv/vehicle_state", "uuv/thrust_command",
                                          "uuv/depth_setpoint"};
const std::string kQos =
    "- history: KEEP_LAST\n  reliability: BEST_EFFORT\n  durability: VOLATILE\n"
    "  ownership: SHARED\n  keyed: true\n";

Bytes payload(std::size_t i, std::uint16_t ch) {
  Bytes b = {0x00, 0x01, 0x00, 0x00};  // CDR_LE encapsulation header
  const std::size_t n = 8 + (i * 7 + ch) % 64;
  for (std::size_t k = 0; k < n; ++k) b.push_back(static_cast<std::uint8_t>(i * 31 + k * 7 + ch));
  return b;
}

/// Writes `n` messages round-robin on 3 channels. log_time steps 1 ms with a
/// -3 ms jitter on every 7th message so file order != log-time order.
std::vector<Written> write_sample(const std::string& path, std::size_t n, mc::WriterOptions opt,
                                  std::size_t flush_every = 0) {
  mc::Writer w(opt);
  w.open(path, "ros2", "uuv_mcap test");
  const auto s1 = w.add_schema("uuv::msg::VehicleState", "omgidl", "struct VehicleState {};");
  const auto s2 = w.add_schema("uuv::msg::ThrustCommand", "omgidl", "struct ThrustCommand {};");
  std::vector<std::uint16_t> ch;
  ch.push_back(w.add_channel(kTopics[0], s1, "cdr", {{"qos", kQos}}));
  ch.push_back(w.add_channel(kTopics[1], s2, "cdr", {{"qos", kQos}}));
  ch.push_back(w.add_channel(kTopics[2], 0, "cdr", {}));
  std::vector<Written> out;
  const std::uint64_t base = 1'700'000'000'000'000'000ULL;
  for (std::size_t i = 0; i < n; ++i) {
    Written m;
    m.channel = ch[i % 3];
    m.seq = static_cast<std::uint32_t>(i / 3 + 1);
    m.log_time = base + i * 1'000'000ULL - (i % 7 == 0 && i > 3 ? 3'000'000ULL : 0);
    m.publish_time = m.log_time - 12345;
    m.data = payload(i, m.channel);
    w.write(m.channel, m.seq, m.log_time, m.publish_time, m.data);
    out.push_back(std::move(m));
    if (flush_every && (i + 1) % flush_every == 0) w.flush_chunk();
  }
  w.close();
  return out;
}

std::vector<Written> log_time_sorted(std::vector<Written> v) {
  std::stable_sort(v.begin(), v.end(),
                   [](const Written& a, const Written& b) { return a.log_time < b.log_time; });
  return v;
}

void expect_messages(const std::vector<mc::Message>& got, const std::vector<Written>& want,
                     std::size_t n) {
  ASSERT_EQ(got.size(), n);
  for (std::size_t i = 0; i < n; ++i) ASSERT_TRUE(same(got[i], want[i])) << "message " << i;
}

std::string CompressionName(const ::testing::TestParamInfo<mc::Compression>& p) {
  return p.param == mc::Compression::Zstd ? "zstd" : "none";
}

}  // namespace

TEST(McapCrc, KnownValue) {
  EXPECT_EQ(mc::crc32("123456789", 9), 0xCBF43926U);
  const std::uint32_t part = mc::crc32_update(0, "1234", 4);
  EXPECT_EQ(mc::crc32_update(part, "56789", 5), 0xCBF43926U);
}

class McapRoundTrip : public ::testing::TestWithParam<mc::Compression> {};

TEST_P(McapRoundTrip, TenThousandMessagesThreeChannels) {
  const std::string path =
      tmp_path(GetParam() == mc::Compression::Zstd ? "rt_zstd.mcap" : "rt_none.mcap");
  mc::WriterOptions opt;
  opt.compression = GetParam();
  opt.chunk_size = 64 * 1024;
  opt.chunk_duration_ns = 2'000'000'000ULL;  // 2 s (= 2000 messages)
  const auto written = write_sample(path, 10000, opt);

  mc::Reader r;
  ASSERT_TRUE(r.open(path)) << r.error();
  EXPECT_TRUE(r.used_summary());
  EXPECT_FALSE(r.truncated());
  EXPECT_TRUE(r.warnings().empty()) << r.warnings().front();
  EXPECT_TRUE(r.data_section_crc().has_value());
  EXPECT_TRUE(r.data_crc_verified());
  EXPECT_EQ(r.profile(), "ros2");
  EXPECT_EQ(r.library(), "uuv_mcap test");
  EXPECT_GE(r.chunks().size(), 5u);
  for (const auto& c : r.chunks())
    EXPECT_EQ(c.compression, GetParam() == mc::Compression::Zstd ? "zstd" : "");

  // schemas / channels / metadata
  ASSERT_EQ(r.schemas().size(), 2u);
  EXPECT_EQ(r.schema(1)->name, "uuv::msg::VehicleState");
  EXPECT_EQ(r.schema(1)->encoding, "omgidl");
  EXPECT_EQ(r.schema(1)->data_string(), "struct VehicleState {};");
  ASSERT_EQ(r.channels().size(), 3u);
  EXPECT_EQ(r.channel(1)->topic, kTopics[0]);
  EXPECT_EQ(r.channel(1)->message_encoding, "cdr");
  EXPECT_EQ(r.channel(1)->metadata.at("qos"), kQos);
  EXPECT_EQ(r.channel(3)->schema_id, 0);

  // file order = write order; log-time order = stable sort by log_time
  expect_messages(r.read_all(mc::ReadOrder::File), written, written.size());
  const auto sorted = log_time_sorted(written);
  const auto by_time = r.read_all(mc::ReadOrder::LogTime);
  expect_messages(by_time, sorted, sorted.size());

  // MessageView carries channel + schema
  std::size_t with_schema = 0;
  ASSERT_TRUE(r.read_messages([&](const mc::MessageView& v) {
    EXPECT_NE(v.channel, nullptr);
    if (v.schema) {
      ++with_schema;
      EXPECT_EQ(v.schema->id, v.channel->schema_id);
    }
    return true;
  }));
  EXPECT_EQ(with_schema, 6667u);

  // statistics
  const auto& st = r.statistics();
  EXPECT_EQ(st.message_count, 10000u);
  EXPECT_EQ(st.chunk_count, r.chunks().size());
  EXPECT_EQ(st.start_time, sorted.front().log_time);
  EXPECT_EQ(st.end_time, sorted.back().log_time);
  for (std::uint16_t c = 1; c <= 3; ++c) {
    std::uint64_t n = 0, lo = UINT64_MAX, hi = 0;
    for (const auto& m : written)
      if (m.channel == c) {
        ++n;
        lo = std::min(lo, m.log_time);
        hi = std::max(hi, m.log_time);
      }
    EXPECT_EQ(st.channels.at(c).message_count, n);
    EXPECT_EQ(st.channels.at(c).start_time, lo);
    EXPECT_EQ(st.channels.at(c).end_time, hi);
  }
  ASSERT_TRUE(r.summary_statistics().has_value());
  const auto& ss = *r.summary_statistics();
  EXPECT_EQ(ss.message_count, 10000u);
  EXPECT_EQ(ss.schema_count, 2u);
  EXPECT_EQ(ss.channel_count, 3u);
  EXPECT_EQ(ss.chunk_count, r.chunks().size());
  EXPECT_EQ(ss.start_time, st.start_time);
  EXPECT_EQ(ss.end_time, st.end_time);
  EXPECT_EQ(ss.channels.at(1).message_count, 3334u);
  EXPECT_EQ(ss.channels.at(2).message_count, 3333u);
  EXPECT_EQ(ss.channels.at(3).message_count, 3333u);

  // The same file read by linear scan gives the same result.
  mc::Reader scan;
  mc::ReaderOptions ro;
  ro.use_summary = false;
  ASSERT_TRUE(scan.open(path, ro)) << scan.error();
  EXPECT_EQ(scan.index_source(), mc::IndexSource::LinearScan);
  EXPECT_FALSE(scan.truncated());
  EXPECT_TRUE(scan.data_crc_verified());
  EXPECT_EQ(scan.chunks().size(), r.chunks().size());
  EXPECT_EQ(scan.channels().size(), 3u);
  EXPECT_EQ(scan.statistics().message_count, 10000u);
  expect_messages(scan.read_all(mc::ReadOrder::LogTime), sorted, sorted.size());
  std::remove(path.c_str());
}

INSTANTIATE_TEST_SUITE_P(Compression, McapRoundTrip,
                         ::testing::Values(mc::Compression::Zstd, mc::Compression::None),
                         CompressionName);

/// Uncompressed, chunks closed by time only (the size limit out of reach).
static mc::WriterOptions time_chunks(std::uint64_t chunk_duration_ns) {
  mc::WriterOptions opt;
  opt.compression = mc::Compression::None;
  opt.chunk_duration_ns = chunk_duration_ns;
  opt.chunk_size = 1ULL << 30;
  return opt;
}

TEST(McapWriter, ChunkDurationAndSizeLimits) {
  const std::string path = tmp_path("limits.mcap");
  mc::WriterOptions opt = time_chunks(100'000'000ULL);  // 100 messages at 1 ms
  write_sample(path, 1000, opt);
  mc::Reader r;
  ASSERT_TRUE(r.open(path)) << r.error();
  for (const auto& c : r.chunks()) EXPECT_LT(c.end_time - c.start_time, opt.chunk_duration_ns);
  EXPECT_GE(r.chunks().size(), 10u);
  EXPECT_LE(r.chunks().size(), 12u);

  opt.chunk_duration_ns = 0;
  opt.chunk_size = 4096;
  write_sample(path, 1000, opt);
  ASSERT_TRUE(r.open(path)) << r.error();
  EXPECT_GT(r.chunks().size(), 10u);
  for (const auto& c : r.chunks()) EXPECT_LT(c.uncompressed_size, 4096u + 200u);
  std::remove(path.c_str());
}

TEST(McapWriter, Misuse) {
  const std::string path = tmp_path("misuse.mcap");
  mc::Writer w;
  EXPECT_THROW(w.add_schema("a", "omgidl", "x"), mc::Error);
  w.open(path);
  EXPECT_THROW(w.add_channel("t", 7, "cdr"), mc::Error);  // unknown schema
  const auto c = w.add_channel("t", 0, "cdr");
  EXPECT_THROW(w.write(static_cast<std::uint16_t>(c + 1), 0, 0, 0, nullptr, 0), mc::Error);
  w.close();
  EXPECT_THROW(w.write(c, 0, 0, 0, nullptr, 0), mc::Error);
  EXPECT_THROW(w.open("/nonexistent_dir_xyz/f.mcap"), mc::Error);
  // an empty file (no messages) is valid and indexed
  mc::Reader r;
  ASSERT_TRUE(r.open(path)) << r.error();
  EXPECT_TRUE(r.used_summary());
  EXPECT_EQ(r.statistics().message_count, 0u);
  EXPECT_TRUE(r.read_all().empty());
  std::remove(path.c_str());
}

// The recorder's "kept" count after a disk-full stop is the closed chunks' messages: a
// write() that crosses the time boundary closes the chunk before adding its own message
// (e2e_recorder_disk_full once reported 756 kept for a file of 755).
TEST(McapWriter, MessagesInClosedChunksExcludeTheOpenChunk) {
  const std::string path = tmp_path("closed.mcap");
  mc::Writer w(time_chunks(10'000'000ULL));  // 10 messages at 1 ms
  w.open(path);
  const auto c = w.add_channel("t", 0, "cdr");
  const std::vector<std::uint8_t> payload(8, 1);
  std::uint32_t chunks = 0;
  for (std::uint32_t i = 0; i < 95; ++i) {
    w.write(c, i, 1'000'000ULL * i, 0, payload.data(), payload.size());
    if (w.chunk_count() !=
        chunks) {  // this write closed a chunk by time: its message is in the next
      chunks = w.chunk_count();
      EXPECT_EQ(w.messages_in_closed_chunks(), 10u * chunks) << "after message " << i;
      EXPECT_EQ(w.message_count(), 10u * chunks + 1);
    }
  }
  EXPECT_EQ(chunks, 9u);
  w.close();
  EXPECT_EQ(w.messages_in_closed_chunks(), 95u);
  std::remove(path.c_str());
}

// A full disk: /dev/full takes fwrite into the stdio buffer and fails the flush with
// ENOSPC; the error names the cause (the recorder's report shows it, e2e_recorder_disk_full
// once saw "flush failed" without it).
TEST(McapWriter, FullDiskErrorNamesTheCause) {
  if (std::FILE* probe = std::fopen("/dev/full", "wb")) {
    std::fclose(probe);
  } else {
    GTEST_SKIP() << "no /dev/full";
  }
  mc::WriterOptions opt;
  opt.compression = mc::Compression::None;
  opt.chunk_size = 256;  // a chunk (and its flush) after a few messages
  mc::Writer w(opt);
  std::string what;
  try {
    w.open("/dev/full");
    const auto c = w.add_channel("t", 0, "cdr");
    const std::vector<std::uint8_t> payload(64, 0xab);
    for (std::uint32_t i = 0; i < 100; ++i)
      w.write(c, i, 1000u * i, 1000u * i, payload.data(), payload.size());
    w.close();
  } catch (const mc::Error& e) {
    what = e.what();
  }
  EXPECT_NE(what.find("No space left on device"), std::string::npos) << "error: '" << what << "'";
}

// Summary Offset records, chunk indexes, message indexes, footer and Data End
// all point at the right bytes (checked with an independent byte-level walk).
TEST(McapLayout, OffsetsPointAtTheRightRecords) {
  const std::string path = tmp_path("layout.mcap");
  mc::WriterOptions opt;
  opt.compression = mc::Compression::Zstd;
  opt.chunk_duration_ns = 500'000'000ULL;
  write_sample(path, 3000, opt);
  const Bytes b = slurp(path);
  mc::Reader r;
  ASSERT_TRUE(r.open(path)) << r.error();

  // magic, header, footer
  ASSERT_GT(b.size(), 100u);
  EXPECT_EQ(0, std::memcmp(b.data(), mc::kMagic, 8));
  EXPECT_EQ(0, std::memcmp(b.data() + b.size() - 8, mc::kMagic, 8));
  EXPECT_EQ(b[8], 0x01);  // Header first
  const std::size_t footer = b.size() - 8 - 29;
  EXPECT_EQ(b[footer], 0x02);
  EXPECT_EQ(le64(b, footer + 1), 20u);
  const std::uint64_t summary_start = le64(b, footer + 9);
  const std::uint64_t summary_offset_start = le64(b, footer + 17);
  EXPECT_EQ(summary_start, r.summary_start());
  EXPECT_EQ(mc::crc32(b.data() + summary_start, footer + 25 - summary_start), le32(b, footer + 25));

  // Data End directly before the summary; its CRC covers [0, data_end)
  const std::size_t data_end = summary_start - 13;
  EXPECT_EQ(b[data_end], 0x0F);
  EXPECT_EQ(le64(b, data_end + 1), 4u);
  EXPECT_EQ(mc::crc32(b.data(), data_end), le32(b, data_end + 9));

  // Summary Offset records: one per group, each group exactly the records of that opcode
  std::set<std::uint8_t> groups;
  std::uint64_t covered = summary_start;
  std::size_t p = summary_offset_start;
  ASSERT_EQ(r.summary_offsets().size(), 4u);
  for (const auto& so : r.summary_offsets()) {
    EXPECT_EQ(b[p], 0x0E);
    EXPECT_EQ(b[p + 9], so.group_opcode);
    EXPECT_EQ(le64(b, p + 10), so.group_start);
    EXPECT_EQ(le64(b, p + 18), so.group_length);
    p += 9 + 17;
    groups.insert(so.group_opcode);
    EXPECT_EQ(so.group_start, covered);  // groups are contiguous, in order
    std::size_t q = so.group_start;
    while (q < so.group_start + so.group_length) {
      EXPECT_EQ(b[q], so.group_opcode) << "at " << q;
      q += 9 + le64(b, q + 1);
    }
    EXPECT_EQ(q, so.group_start + so.group_length);
    covered = q;
  }
  EXPECT_EQ(covered, summary_offset_start);
  EXPECT_EQ(p, footer);
  EXPECT_EQ(groups, (std::set<std::uint8_t>{0x03, 0x04, 0x0B, 0x08}));

  // Chunk indexes -> Chunk records; message index offsets -> Message Index records
  ASSERT_GE(r.chunks().size(), 6u);
  std::uint64_t prev_end = 0;
  for (const auto& c : r.chunks()) {
    EXPECT_EQ(b[c.offset], 0x06);
    EXPECT_EQ(le64(b, c.offset + 1) + 9, c.length);
    EXPECT_EQ(le64(b, c.offset + 9), c.start_time);
    EXPECT_EQ(le64(b, c.offset + 17), c.end_time);
    EXPECT_EQ(le64(b, c.offset + 25), c.uncompressed_size);
    EXPECT_NE(le32(b, c.offset + 33), 0u);  // uncompressed_crc is always written
    EXPECT_EQ(le32(b, c.offset + 37), 4u);  // compression "zstd"
    EXPECT_EQ(0, std::memcmp(b.data() + c.offset + 41, "zstd", 4));
    EXPECT_EQ(le64(b, c.offset + 45), c.compressed_size);
    if (prev_end) {
      EXPECT_EQ(c.offset, prev_end);  // chunk, its message indexes, next chunk, ...
    }
    ASSERT_EQ(c.message_index_offsets.size(), 3u);
    std::uint64_t mi_total = 0;
    for (const auto& [cid, off] : c.message_index_offsets) {
      EXPECT_EQ(b[off], 0x07);
      EXPECT_EQ(le16(b, off + 9), cid);
      mi_total += 9 + le64(b, off + 1);
    }
    EXPECT_EQ(c.message_index_offsets.begin()->second, c.offset + c.length);
    EXPECT_EQ(mi_total, c.message_index_length);
    prev_end = c.offset + c.length + c.message_index_length;
  }
  EXPECT_EQ(prev_end, data_end);
  std::remove(path.c_str());
}

TEST(McapCrc, FlippedByteIsDetected) {
  for (auto comp : {mc::Compression::None, mc::Compression::Zstd}) {
    SCOPED_TRACE(comp == mc::Compression::Zstd ? "zstd" : "none");
    const std::string path = tmp_path("flip.mcap");
    mc::WriterOptions opt;
    opt.compression = comp;
    opt.chunk_duration_ns = 500'000'000ULL;
    const auto written = write_sample(path, 2000, opt);
    Bytes b = slurp(path);
    mc::Reader r;
    ASSERT_TRUE(r.open(path)) << r.error();
    const auto c1 = r.chunks().at(1);
    const std::string bad = tmp_path("flip_bad.mcap");

    // 1. flip one byte in the middle of chunk 1's records
    Bytes f = b;
    f[c1.offset + c1.length - c1.compressed_size / 2] ^= 0x10;
    spit(bad, f, f.size());
    mc::Reader r1;
    EXPECT_FALSE(r1.open(bad));
    EXPECT_NE(r1.error().find("data section CRC mismatch"), std::string::npos) << r1.error();
    // without the data CRC check the chunk CRC (or zstd) catches it at read time
    mc::ReaderOptions no_data_crc;
    no_data_crc.verify_data_crc = false;
    ASSERT_TRUE(r1.open(bad, no_data_crc)) << r1.error();
    EXPECT_FALSE(r1.read_messages([](const mc::MessageView&) { return true; }));
    const bool crc_or_zstd = r1.error().find("CRC mismatch") != std::string::npos ||
                             r1.error().find("zstd") != std::string::npos;
    EXPECT_TRUE(crc_or_zstd) << r1.error();
    if (comp == mc::Compression::None) {
      EXPECT_NE(r1.error().find("CRC mismatch"), std::string::npos) << r1.error();
    }
    // recover() skips the bad chunk and keeps the rest
    const std::string rec = tmp_path("flip_rec.mcap");
    const auto res = mc::recover(bad, rec);
    ASSERT_TRUE(res.ok) << res.error;
    EXPECT_FALSE(res.warnings.empty());
    mc::Reader rr;
    ASSERT_TRUE(rr.open(rec)) << rr.error();
    // chunk k holds a contiguous range of the written messages (file order)
    const std::size_t skip_from = r.chunks().at(0).message_count;
    const std::size_t skip_to = skip_from + c1.message_count;
    std::vector<Written> expected(written.begin(), written.begin() + static_cast<long>(skip_from));
    expected.insert(expected.end(), written.begin() + static_cast<long>(skip_to), written.end());
    EXPECT_EQ(res.messages, expected.size());
    expect_messages(rr.read_all(mc::ReadOrder::File), expected, expected.size());
    // 2. flip one byte in the summary: summary CRC fails -> linear scan, all messages
    Bytes g = b;
    g[r.summary_start() + 20] ^= 0x01;
    spit(bad, g, g.size());
    mc::Reader r2;
    ASSERT_TRUE(r2.open(bad)) << r2.error();
    EXPECT_FALSE(r2.used_summary());
    ASSERT_FALSE(r2.warnings().empty());
    EXPECT_NE(r2.warnings().front().find("summary CRC mismatch"), std::string::npos);
    EXPECT_TRUE(r2.data_crc_verified());
    expect_messages(r2.read_all(mc::ReadOrder::File), written, written.size());
    std::remove(path.c_str());
    std::remove(bad.c_str());
    std::remove(rec.c_str());
  }
}

// A 2-chunk file truncated at every 97th byte (and right at each record
// boundary) is readable up to its last complete chunk, and recover() turns it
// into an indexed file with exactly those messages.
class McapTruncation : public ::testing::TestWithParam<mc::Compression> {};

TEST_P(McapTruncation, EveryNinetySeventhByte) {
  const std::string path = tmp_path("trunc_full.mcap");
  const std::string cut = tmp_path("trunc_cut.mcap");
  const std::string rec = tmp_path("trunc_rec.mcap");
  mc::WriterOptions opt;
  opt.compression = GetParam();
  opt.chunk_duration_ns = 0;
  const auto written = write_sample(path, 300, opt, 150);  // 2 chunks of 150
  const Bytes b = slurp(path);
  mc::Reader full;
  ASSERT_TRUE(full.open(path)) << full.error();
  ASSERT_EQ(full.chunks().size(), 2u);
  const auto& chunks = full.chunks();

  std::vector<std::size_t> cuts;
  for (std::size_t t = 0; t < b.size(); t += 97) cuts.push_back(t);
  for (const auto& c : chunks) {
    cuts.push_back(c.offset + c.length - 1);
    cuts.push_back(c.offset + c.length);
    cuts.push_back(c.offset + c.length + c.message_index_length);
  }
  cuts.push_back(b.size() - 1);
  std::size_t checked = 0;
  for (const std::size_t t : cuts) {
    SCOPED_TRACE("truncated at " + std::to_string(t) + " of " + std::to_string(b.size()));
    spit(cut, b, t);
    std::size_t expect_n = 0;
    for (const auto& c : chunks)
      if (c.offset + c.length <= t) expect_n += c.message_count;
    mc::Reader r;
    if (t < 8) {
      EXPECT_FALSE(r.open(cut));
      EXPECT_FALSE(r.error().empty());
      continue;
    }
    ASSERT_TRUE(r.open(cut)) << r.error();
    EXPECT_FALSE(r.used_summary());
    EXPECT_EQ(r.index_source(), mc::IndexSource::LinearScan);
    if (t < full.data_end_offset() + 13) {
      EXPECT_TRUE(r.truncated());
      EXPECT_FALSE(r.scan_stop_reason().empty());
      EXPECT_LE(r.valid_end_offset(), t);
    }
    EXPECT_EQ(r.statistics().message_count, expect_n);
    expect_messages(r.read_all(mc::ReadOrder::File), written, expect_n);
    if (expect_n > 0) {
      // every chunk is self-describing: channels + schemas known from the chunks alone
      EXPECT_EQ(r.channels().size(), 3u);
      EXPECT_EQ(r.schemas().size(), 2u);
    }

    const auto res = mc::recover(cut, rec);
    ASSERT_TRUE(res.ok) << res.error;
    EXPECT_EQ(res.messages, expect_n);
    mc::Reader rr;
    ASSERT_TRUE(rr.open(rec)) << rr.error();
    EXPECT_TRUE(rr.used_summary());
    EXPECT_TRUE(rr.data_crc_verified());
    EXPECT_EQ(rr.statistics().message_count, expect_n);
    ASSERT_TRUE(rr.summary_statistics().has_value());
    EXPECT_EQ(rr.summary_statistics()->message_count, expect_n);
    expect_messages(rr.read_all(mc::ReadOrder::File), written, expect_n);
    if (expect_n > 0) {
      EXPECT_EQ(rr.channel(1)->topic, kTopics[0]);
      EXPECT_EQ(rr.channel(1)->metadata.at("qos"), kQos);
      EXPECT_EQ(rr.schema(2)->name, "uuv::msg::ThrustCommand");
    }
    ++checked;
  }
  EXPECT_GT(checked, 50u);
  std::remove(path.c_str());
  std::remove(cut.c_str());
  std::remove(rec.c_str());
}

INSTANTIATE_TEST_SUITE_P(Compression, McapTruncation,
                         ::testing::Values(mc::Compression::Zstd, mc::Compression::None),
                         CompressionName);

TEST(McapRecover, CompleteFileKeepsIdsAndMessages) {
  const std::string path = tmp_path("rec_in.mcap");
  const std::string out = tmp_path("rec_out.mcap");
  const auto written = write_sample(path, 1000, {});
  mc::WriterOptions wo;
  wo.compression = mc::Compression::None;
  const auto res = mc::recover(path, out, wo);
  ASSERT_TRUE(res.ok) << res.error;
  EXPECT_TRUE(res.input_had_summary);
  EXPECT_FALSE(res.input_truncated);
  EXPECT_EQ(res.messages, 1000u);
  mc::Reader r;
  ASSERT_TRUE(r.open(out)) << r.error();
  EXPECT_EQ(r.profile(), "ros2");
  EXPECT_EQ(r.library(), "uuv_mcap test");
  EXPECT_EQ(r.channel(2)->topic, kTopics[1]);
  EXPECT_EQ(r.channel(2)->schema_id, 2);
  expect_messages(r.read_all(mc::ReadOrder::File), written, written.size());
  EXPECT_FALSE(mc::recover(tmp_path("does_not_exist.mcap"), out).ok);
  std::remove(path.c_str());
  std::remove(out.c_str());
}

// Only one chunk (the second) present after the header: it alone describes its channels.
TEST(McapLayout, EachChunkIsSelfDescribing) {
  const std::string path = tmp_path("selfdesc.mcap");
  const std::string part = tmp_path("selfdesc_part.mcap");
  mc::WriterOptions opt;
  opt.chunk_duration_ns = 0;
  const auto written = write_sample(path, 300, opt, 150);
  const Bytes b = slurp(path);
  mc::Reader full;
  ASSERT_TRUE(full.open(path));
  const auto c0 = full.chunks().at(0);
  const auto c1 = full.chunks().at(1);
  Bytes p(b.begin(), b.begin() + static_cast<long>(c0.offset));  // magic + header
  p.insert(p.end(), b.begin() + static_cast<long>(c1.offset),
           b.begin() + static_cast<long>(c1.offset + c1.length));
  spit(part, p, p.size());
  mc::Reader r;
  ASSERT_TRUE(r.open(part)) << r.error();
  EXPECT_EQ(r.channels().size(), 3u);
  std::size_t n = 0;
  ASSERT_TRUE(r.read_messages(
      [&](const mc::MessageView& v) {
        EXPECT_NE(v.channel, nullptr);
        if (v.channel_id != 3) {
          EXPECT_NE(v.schema, nullptr);
        }
        EXPECT_TRUE(v.size == written[150 + n].data.size());
        ++n;
        return true;
      },
      mc::ReadOrder::File));
  EXPECT_EQ(n, 150u);
  std::remove(path.c_str());
  std::remove(part.c_str());
}

// kill -9 while recording: everything up to the last closed chunk survives.
TEST(McapCrashSafety, KillNineLosesAtMostTheOpenChunk) {
  const std::string path = tmp_path("killed.mcap");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    mc::WriterOptions opt;
    opt.chunk_duration_ns = 0;
    opt.fsync = true;
    mc::Writer w(opt);
    w.open(path);
    const auto s = w.add_schema("uuv::msg::VehicleState", "omgidl", "x");
    const auto c = w.add_channel("uuv/vehicle_state", s, "cdr");
    for (std::uint32_t i = 0; i < 250; ++i) {
      const Bytes d = payload(i, c);
      w.write(c, i, 1000 + i, 1000 + i, d);
      if (i == 99 || i == 199) w.flush_chunk();
    }
    ::kill(::getpid(), SIGKILL);  // messages 200..249 are in the open chunk
    ::_exit(3);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  mc::Reader r;
  ASSERT_TRUE(r.open(path)) << r.error();
  EXPECT_FALSE(r.used_summary());
  EXPECT_TRUE(r.truncated());
  EXPECT_EQ(r.statistics().message_count, 200u);
  const auto msgs = r.read_all();
  ASSERT_EQ(msgs.size(), 200u);
  for (std::uint32_t i = 0; i < 200; ++i) {
    EXPECT_EQ(msgs[i].sequence, i);
    EXPECT_EQ(msgs[i].log_time, 1000u + i);
  }
  std::remove(path.c_str());
}

// Random / mutated input never crashes and yields a clear error or a partial read.
TEST(McapRobustness, RandomBytesGiveAnError) {
  const std::string path = tmp_path("random.mcap");
  std::mt19937_64 rng(12345);
  Bytes junk(8192);
  for (auto& x : junk) x = static_cast<std::uint8_t>(rng());
  spit(path, junk, junk.size());
  mc::Reader r;
  EXPECT_FALSE(r.open(path));
  EXPECT_NE(r.error().find("not an MCAP file"), std::string::npos) << r.error();
  spit(path, junk, 3);
  EXPECT_FALSE(r.open(path));
  EXPECT_FALSE(r.open(tmp_path("missing.mcap")));
  EXPECT_NE(r.error().find("cannot open"), std::string::npos);
  EXPECT_FALSE(mc::recover(path, tmp_path("random_out.mcap")).ok);

  // magic + random bytes (with some plausible opcodes and small lengths)
  for (int round = 0; round < 300; ++round) {
    Bytes f(8);
    std::memcpy(f.data(), mc::kMagic, 8);
    const std::size_t n = 16 + rng() % 4000;
    for (std::size_t i = 0; i < n; ++i) f.push_back(static_cast<std::uint8_t>(rng()));
    if (round % 2 == 0) {  // make the first record prefix plausible
      f[8] = static_cast<std::uint8_t>(1 + rng() % 15);
      const std::uint64_t len = rng() % 200;
      for (int k = 0; k < 8; ++k) f[9 + k] = static_cast<std::uint8_t>(len >> (8 * k));
    }
    if (round % 3 == 0) std::memcpy(f.data() + f.size() - 8, mc::kMagic, 8);
    spit(path, f, f.size());
    for (bool strict : {true, false}) {
      mc::ReaderOptions ro;
      ro.strict = strict;
      mc::Reader rr;
      if (rr.open(path, ro)) {
        (void)rr.read_all(mc::ReadOrder::LogTime);
        (void)rr.read_all(mc::ReadOrder::File);
      } else {
        EXPECT_FALSE(rr.error().empty());
      }
    }
  }
  std::remove(path.c_str());
}

TEST(McapRobustness, MutatedValidFileNeverCrashes) {
  const std::string path = tmp_path("mut_src.mcap");
  const std::string bad = tmp_path("mut_bad.mcap");
  const std::string out = tmp_path("mut_out.mcap");
  mc::WriterOptions opt;
  opt.chunk_duration_ns = 100'000'000ULL;
  write_sample(path, 600, opt);
  const Bytes b = slurp(path);
  std::mt19937_64 rng(777);
  for (int round = 0; round < 400; ++round) {
    Bytes f = b;
    const int flips = 1 + static_cast<int>(rng() % 8);
    for (int k = 0; k < flips; ++k)
      f[8 + rng() % (f.size() - 8)] = static_cast<std::uint8_t>(rng());
    const std::size_t len = round % 4 == 0 ? 8 + rng() % (f.size() - 8) : f.size();
    spit(bad, f, len);
    for (bool use_summary : {true, false}) {
      mc::ReaderOptions ro;
      ro.use_summary = use_summary;
      ro.strict = round % 2 == 0;
      mc::Reader r;
      if (r.open(bad, ro)) {
        (void)r.read_all(mc::ReadOrder::LogTime);
        (void)r.read_all(mc::ReadOrder::File);
      } else {
        EXPECT_FALSE(r.error().empty());
      }
    }
    if (round % 10 == 0) (void)mc::recover(bad, out);
  }
  std::remove(path.c_str());
  std::remove(bad.c_str());
  std::remove(out.c_str());
}
