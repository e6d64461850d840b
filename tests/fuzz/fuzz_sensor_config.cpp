// Fuzz target: the depth sensor's --sensor-config YAML (pressure conversion, filter). Only
// ConfigError may escape.
#include "fuzz_util.hpp"
#include "uuv/config/sensor_config.hpp"
#include "uuv/config/yaml_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string yaml = uuv::fuzz::text(data, size);
  uuv::fuzz::expect_only<uuv::config::ConfigError>(
      "sensor config", [&] { (void)uuv::config::parse_sensor_config(yaml, "fuzz_sensor.yaml"); });
  return 0;
}
