// Fuzz target: the mission YAML loader (configs/missions/*.yaml). Only ConfigError may escape.
#include "fuzz_util.hpp"
#include "uuv/config/mission_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string yaml = uuv::fuzz::text(data, size);
  uuv::fuzz::expect_only<uuv::config::ConfigError>(
      "mission yaml", [&] { (void)uuv::config::parse_mission(yaml, "fuzz_mission.yaml"); });
  return 0;
}
