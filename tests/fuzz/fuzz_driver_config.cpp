// Fuzz target: the thruster driver's --driver-config YAML (thruster table, allocation, thrust
// curve, PCA9685 settings). Only ConfigError may escape.
#include "fuzz_util.hpp"
#include "uuv/config/driver_config.hpp"
#include "uuv/config/yaml_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string yaml = uuv::fuzz::text(data, size);
  uuv::fuzz::expect_only<uuv::config::ConfigError>(
      "driver config", [&] { (void)uuv::config::parse_driver_config(yaml, "fuzz_driver.yaml"); });
  return 0;
}
