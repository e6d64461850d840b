// uuv_bag — record, replay and inspect MCAP recordings of the stack's DDS topics.
//
//   uuv_bag record  [-o FILE | --output-dir DIR] [--topics T...] [--compression zstd|none]
//                   [--chunk-duration S] [--duration S] [--fsync] [--report FILE] [common]
//   uuv_bag play    FILE [--rate R] [--start-offset S] [--loop] [--topics T...]
//                   [--lockstep [--commands-csv FILE] [--step-timeout S]] [common, but the
//                   control rate is --control-rate: --rate is the playback speed]
//   uuv_bag info    FILE
//   uuv_bag export  FILE --topic T --csv OUT
//   uuv_bag recover IN OUT
// common: --domain N --vehicle-id ID --vehicle FILE --profiles FILE --clock realtime|lockstep
//         --rate HZ --deadline-periods P --log-level L (as every service of the stack).
// Exit codes: 0 ok, 1 runtime failure, 2 bad command line.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "bag.hpp"
#include "uuv/config/default_files.hpp"
#include "uuv/dds/convert.hpp"
#include "uuv/dds/signals.hpp"

namespace {

void add_common(CLI::App* app, uuv::bag::Common& c, bool play = false) {
  app->add_option("--domain", c.domain_id, "DDS domain id")->check(CLI::Range(0, 232));
  app->add_option("--vehicle-id", c.vehicle_id,
                  "only this vehicle id (default: every vehicle on the domain)");
  app->add_option("--vehicle", c.vehicle_file, "vehicle YAML file (accepted for symmetry, unused)")
      ->check(CLI::ExistingFile);
  app->add_option("--profiles", c.profiles_file, "Fast DDS XML profiles file")
      ->check(CLI::ExistingFile);
  app->add_option("--clock", c.clock,
                  "realtime | lockstep (lockstep: periodic topics use periodic_lockstep)")
      ->check(CLI::IsMember({"realtime", "lockstep"}));
  // play: --rate is the playback speed, the control rate is --control-rate.
  app->add_option(play ? "--control-rate" : "--rate", c.rate_hz,
                  "control rate [Hz] (deadline of the periodic topics)")
      ->check(CLI::Range(0.1, 10000.0));
  app->add_option("--deadline-periods", c.deadline_periods, "periodic deadline in control periods")
      ->check(CLI::Range(1.0, 100.0));
  app->add_option("--log-level", c.log_level, "trace | debug | info | warn | error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
}

}  // namespace

int main(int argc, char** argv) {
  using namespace uuv::bag;
  CLI::App app{"uuv_bag: record / play / info / export / recover MCAP recordings of the UUV stack"};
  app.require_subcommand(1);
  Common common;

  RecordOptions ro;
  CLI::App* rec = app.add_subcommand("record", "record the stack's topics to an indexed MCAP file");
  rec->add_option("-o,--output", ro.output,
                  "output file (default: --output-dir/uuv_<vehicle>_<UTC>.mcap)");
  rec->add_option(
      "--output-dir", ro.output_dir,
      "directory for a time-stamped file name (created; also updates latest.mcap there)");
  rec->add_option("--topics", ro.topics, "topics to record (default: every topic of topics.hpp)");
  rec->add_option("--compression", ro.compression, "chunk compression")
      ->check(CLI::IsMember({"zstd", "none"}));
  rec->add_option(
         "--chunk-duration", ro.chunk_duration_s,
         "close a chunk once it is this old, even when idle [s] (bounds the loss of a kill -9)")
      ->check(CLI::Range(0.01, 3600.0));
  rec->add_option("--duration", ro.duration_s,
                  "stop after this many seconds (default: until SIGINT/SIGTERM)")
      ->check(CLI::Range(0.0, 1e7));
  rec->add_flag("--fsync", ro.fsync, "fsync() after every chunk");
  rec->add_option("--report", ro.report,
                  "JSON report written at exit (messages, bytes, rates, cpu_s, rss_bytes)");
  add_common(rec, common);

  PlayOptions po;
  CLI::App* pl = app.add_subcommand("play", "republish a recording on its topics");
  pl->add_option("file", po.file, "MCAP file")->required()->check(CLI::ExistingFile);
  pl->add_option("--rate", po.rate, "time scale of the recorded timing (2 = twice as fast)")
      ->check(CLI::Range(0.001, 1000.0));
  pl->add_option("--start-offset", po.start_offset_s, "skip the first S seconds of the recording")
      ->check(CLI::Range(0.0, 1e7));
  pl->add_flag("--loop", po.loop, "play again and again until SIGINT/SIGTERM");
  pl->add_option("--topics", po.topics, "topics to play (default: every recorded topic)");
  pl->add_option("--wait-match", po.wait_match_s,
                 "wait up to S seconds for subscribers before playing")
      ->check(CLI::Range(0.0, 3600.0));
  pl->add_flag(
      "--lockstep", po.lockstep,
      "exact replay into a controller started alone (--clock lockstep): for each recorded "
      "ThrustCommand, its setpoints (acknowledged), then its state, then wait for the answer");
  pl->add_option("--step-timeout", po.step_timeout_s,
                 "--lockstep: wait for each command at most S seconds (more than the controller's "
                 "--step-timeout)")
      ->check(CLI::Range(0.001, 3600.0));
  pl->add_option("--commands-csv", po.commands_csv,
                 "--lockstep: write the received ThrustCommands here");
  add_common(pl, common, true);

  std::string info_file;
  CLI::App* inf = app.add_subcommand("info", "summary of a recording (indexed or scanned)");
  inf->add_option("file", info_file, "MCAP file")->required()->check(CLI::ExistingFile);

  ExportOptions eo;
  CLI::App* ex = app.add_subcommand("export", "one topic as CSV, decoded with the recorded schema");
  ex->add_option("file", eo.file, "MCAP file")->required()->check(CLI::ExistingFile);
  ex->add_option("--topic", eo.topic, "topic to export")->required();
  ex->add_option("--csv", eo.csv, "output CSV file ('-' = stdout)")->required();

  std::string rin, rout;
  CLI::App* rc =
      app.add_subcommand("recover", "rewrite the readable part of a (truncated) file, indexed");
  rc->add_option("in", rin, "input MCAP file")->required()->check(CLI::ExistingFile);
  rc->add_option("out", rout, "output MCAP file")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  // The default profiles file lives beside the executable (<exe_dir>/../share/uuv).
  if (std::string why;
      (rec->parsed() || pl->parsed()) &&
      !uuv::config::resolve_default(common.profiles_file, "dds/profiles.xml", "--profiles", why)) {
    std::fprintf(stderr, "uuv_bag: %s\n", why.c_str());
    return 2;
  }
  if (pl->parsed() && !po.commands_csv.empty() && !po.lockstep) {
    std::fprintf(stderr, "uuv_bag play: --commands-csv needs --lockstep\n");
    return 2;
  }
  if (rec->parsed() && !ro.output.empty() && !ro.output_dir.empty()) {
    std::fprintf(stderr, "uuv_bag record: give -o FILE or --output-dir DIR, not both\n");
    return 2;
  }
  if ((rec->parsed() || pl->parsed()) && !common.vehicle_id.empty() &&
      !uuv::dds::is_valid_vehicle_id(common.vehicle_id)) {
    std::fprintf(stderr, "uuv_bag: --vehicle-id '%s' must be 1..%zu characters\n",
                 common.vehicle_id.c_str(), uuv::dds::kMaxVehicleIdLength);
    return 2;
  }
  for (const auto* list : {&ro.topics, &po.topics}) {
    for (const auto& t : *list) {
      if (!with_topic(t, [](auto) {})) {
        std::fprintf(stderr, "uuv_bag: unknown topic '%s' (known:", t.c_str());
        for (const auto& ti : uuv::dds::kAllTopics)
          std::fprintf(stderr, " %s", std::string(ti.name).c_str());
        std::fprintf(stderr, ")\n");
        return 2;
      }
    }
  }

  auto log = spdlog::stderr_color_mt("bag");
  log->set_pattern("[%H:%M:%S.%e] [bag] [%^%l%$] %v");
  log->set_level(spdlog::level::from_str(common.log_level));
  spdlog::set_default_logger(log);
  try {
    if (rec->parsed()) {
      uuv::dds::install_shutdown_handlers();
      return record(common, ro);
    }
    if (pl->parsed()) {
      uuv::dds::install_shutdown_handlers();
      return play(common, po);
    }
    if (inf->parsed()) return info(info_file);
    if (ex->parsed()) return export_csv(eo);
    if (rc->parsed()) return recover(rin, rout);
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    return 1;
  }
  return 2;
}
