// uuv_bag info / export / recover — read side, on uuv::mcap::Reader (indexed, or a linear
// scan of a file without a valid summary, e.g. after a kill -9).
#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <ctime>
#include <set>
#include <unordered_map>

#include "bag.hpp"
#include "uuv/mcap/cdr.hpp"
#include "uuv/mcap/idl.hpp"
#include "uuv/mcap/reader.hpp"
#include "uuv/mcap/recover.hpp"

namespace uuv::bag {
namespace {

std::string utc(std::uint64_t ns) {
  const std::time_t s = static_cast<std::time_t>(ns / 1'000'000'000ULL);
  std::tm tm{};
  gmtime_r(&s, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  char out[64];
  std::snprintf(out, sizeof out, "%s.%09" PRIu64 "Z", buf,
                static_cast<std::uint64_t>(ns % 1'000'000'000ULL));
  return out;
}

std::string csv_field(const std::string& v) {
  if (v.find_first_of(",\"\n\r") == std::string::npos) return v;
  std::string q = "\"";
  for (char ch : v) {
    if (ch == '"') q += '"';
    q += ch;
  }
  return q + "\"";
}

std::int64_t channel_deadline_ns(const mcap::Channel& ch) {
  const auto it = ch.metadata.find("qos");
  if (it == ch.metadata.end()) return 0;
  const auto kv = parse_flat_yaml(it->second);
  const auto d = kv.find("deadline_ns");
  if (d == kv.end()) return 0;
  try {
    return std::stoll(d->second);
  } catch (const std::exception&) {
    return 0;
  }
}

}  // namespace

int info(const std::string& file) {
  mcap::Reader r;
  if (!r.open(file)) {
    std::fprintf(stderr, "uuv_bag info: %s: %s\n", file.c_str(), r.error().c_str());
    return 1;
  }
  struct TopicStats {
    std::uint64_t count = 0, first = 0, last = 0, prev = 0;
    std::uint64_t gaps = 0, max_gap = 0;
    std::int64_t deadline = 0;
  };
  std::map<std::uint16_t, TopicStats> st;
  for (const auto& [id, ch] : r.channels()) st[id].deadline = channel_deadline_ns(ch);
  std::uint64_t total = 0, t0 = 0, t1 = 0;
  const bool ok = r.read_messages([&](const mcap::MessageView& m) {
    auto& s = st[m.channel_id];
    if (s.count == 0) {
      s.first = m.log_time;
    } else {
      const std::uint64_t gap = m.log_time - s.prev;
      s.max_gap = std::max(s.max_gap, gap);
      if (s.deadline > 0 && gap > static_cast<std::uint64_t>(s.deadline)) ++s.gaps;
    }
    s.prev = s.last = m.log_time;
    ++s.count;
    if (total == 0 || m.log_time < t0) t0 = m.log_time;
    t1 = std::max(t1, m.log_time);
    ++total;
    return true;
  });
  std::set<std::string> comps;
  for (const auto& c : r.chunks()) comps.insert(c.compression.empty() ? "none" : c.compression);
  std::string comp;
  for (const auto& c : comps) comp += (comp.empty() ? "" : ",") + c;
  if (comp.empty()) comp = "-";

  std::printf("file:        %s\n", file.c_str());
  std::printf("size:        %" PRIu64 " bytes\n", r.file_size());
  std::printf("profile:     %s (library %s)\n", r.profile().c_str(), r.library().c_str());
  if (r.used_summary()) {
    std::printf("index:       indexed (summary with %zu chunk indexes)\n", r.chunks().size());
  } else {
    std::printf("index:       scanned (no valid summary%s%s%s)\n",
                r.truncated() ? ": file truncated" : "", r.scan_stop_reason().empty() ? "" : ", ",
                r.scan_stop_reason().c_str());
  }
  std::printf("compression: %s (%zu chunks)\n", comp.c_str(), r.chunks().size());
  std::printf("messages:    %" PRIu64 "\n", total);
  if (total > 0) {
    std::printf("start:       %s (%" PRIu64 " ns)\n", utc(t0).c_str(), t0);
    std::printf("end:         %s (%" PRIu64 " ns)\n", utc(t1).c_str(), t1);
    std::printf("duration:    %.3f s\n", 1e-9 * static_cast<double>(t1 - t0));
  }
  std::printf("topics:\n");
  for (const auto& [id, ch] : r.channels()) {
    const auto& s = st[id];
    const mcap::Schema* sc = r.schema(ch.schema_id);
    const auto cls =
        ch.metadata.count("qos_class") ? ch.metadata.at("qos_class") : std::string("?");
    const double span = 1e-9 * static_cast<double>(s.last - s.first);
    const double rate = (s.count > 1 && span > 0) ? static_cast<double>(s.count - 1) / span : 0.0;
    std::printf("  %-22s %-26s %8" PRIu64 " msgs %9.2f Hz  qos %-17s", ch.topic.c_str(),
                sc ? sc->name.c_str() : "(no schema)", s.count, rate, cls.c_str());
    if (s.deadline > 0)
      std::printf(" deadline %.1f ms, gaps > deadline: %" PRIu64 " (max gap %.1f ms)\n",
                  1e-6 * static_cast<double>(s.deadline), s.gaps,
                  1e-6 * static_cast<double>(s.max_gap));
    else
      std::printf(" no deadline (max gap %.1f ms)\n", 1e-6 * static_cast<double>(s.max_gap));
  }
  for (const auto& w : r.warnings()) std::printf("warning:     %s\n", w.c_str());
  if (!ok) {
    std::fprintf(stderr, "uuv_bag info: %s: %s\n", file.c_str(), r.error().c_str());
    return 1;
  }
  return 0;
}

int export_csv(const ExportOptions& o) {
  mcap::Reader r;
  if (!r.open(o.file)) {
    std::fprintf(stderr, "uuv_bag export: %s: %s\n", o.file.c_str(), r.error().c_str());
    return 1;
  }
  std::set<std::uint16_t> ids;
  for (const auto& [id, ch] : r.channels())
    if (ch.topic == o.topic) ids.insert(id);
  if (ids.empty()) {
    std::fprintf(stderr, "uuv_bag export: topic '%s' is not in %s (topics:", o.topic.c_str(),
                 o.file.c_str());
    for (const auto& [id, ch] : r.channels()) std::fprintf(stderr, " %s", ch.topic.c_str());
    std::fprintf(stderr, ")\n");
    return 2;
  }
  // One parsed type set per schema (decoding uses the RECORDED schema, not this build's IDL).
  std::map<std::uint16_t, mcap::idl::TypeSet> types;
  for (auto id : ids) {
    const mcap::Channel& ch = r.channels().at(id);
    const mcap::Schema* sc = r.schema(ch.schema_id);
    if (sc == nullptr || sc->encoding != "omgidl" || ch.message_encoding != "cdr") {
      std::fprintf(stderr, "uuv_bag export: channel %u (%s) is not cdr + omgidl\n", id,
                   ch.topic.c_str());
      return 1;
    }
    std::string err;
    if (!types[ch.schema_id].parse(sc->data_string(), &err)) {
      std::fprintf(stderr, "uuv_bag export: schema %s: %s\n", sc->name.c_str(), err.c_str());
      return 1;
    }
  }
  std::FILE* f = o.csv == "-" ? stdout : std::fopen(o.csv.c_str(), "w");
  if (f == nullptr) {
    std::fprintf(stderr, "uuv_bag export: cannot write %s\n", o.csv.c_str());
    return 1;
  }
  std::vector<std::string> columns;
  std::unordered_map<std::string, std::size_t> col_index;
  std::vector<std::string> row;
  std::uint64_t rows = 0, bad = 0;
  const bool ok = r.read_messages([&](const mcap::MessageView& m) {
    if (ids.count(m.channel_id) == 0 || m.schema == nullptr) return true;
    const auto res = mcap::cdr::decode(types[m.schema->id], m.schema->name, m.data, m.size);
    if (!res.ok) {
      if (bad++ == 0)
        std::fprintf(stderr, "uuv_bag export: undecodable message: %s\n", res.error.c_str());
      return true;
    }
    if (columns.empty()) {
      for (const auto& fld : res.fields) {
        col_index[fld.path] = columns.size();
        columns.push_back(fld.path);
      }
      std::fprintf(f, "log_time_ns,publish_time_ns");
      for (const auto& c : columns) std::fprintf(f, ",%s", csv_field(c).c_str());
      std::fprintf(f, "\n");
    }
    row.assign(columns.size(), std::string());
    for (const auto& fld : res.fields) {
      const auto it = col_index.find(fld.path);
      if (it != col_index.end()) row[it->second] = mcap::cdr::to_string(fld.value);
    }
    std::fprintf(f, "%" PRIu64 ",%" PRIu64, m.log_time, m.publish_time);
    for (const auto& v : row) std::fprintf(f, ",%s", csv_field(v).c_str());
    std::fprintf(f, "\n");
    ++rows;
    return true;
  });
  if (f != stdout) std::fclose(f);
  std::fprintf(stderr, "uuv_bag export: %" PRIu64 " rows of %s (%s)%s\n", rows, o.topic.c_str(),
               r.used_summary() ? "indexed" : "scanned",
               bad ? (", " + std::to_string(bad) + " undecodable messages skipped").c_str() : "");
  if (!ok) {
    std::fprintf(stderr, "uuv_bag export: %s\n", r.error().c_str());
    return 1;
  }
  return 0;
}

int recover(const std::string& in, const std::string& out) {
  const auto res = mcap::recover(in, out);
  for (const auto& w : res.warnings)
    std::fprintf(stderr, "uuv_bag recover: warning: %s\n", w.c_str());
  if (!res.ok) {
    std::fprintf(stderr, "uuv_bag recover: %s\n", res.error.c_str());
    return 1;
  }
  std::printf(
      "recovered %" PRIu64 " messages from %" PRIu64 " readable chunks of %s%s into %s (indexed)\n",
      res.messages, res.chunks_read, in.c_str(),
      res.input_truncated ? " (truncated)" : (res.input_had_summary ? " (had a summary)" : ""),
      out.c_str());
  return 0;
}

}  // namespace uuv::bag
