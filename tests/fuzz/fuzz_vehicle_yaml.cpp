// Fuzz target: the vehicle YAML loader (configs/vehicles/*.yaml) — the physical parameters,
// the rigid body, thrusters and the optional sections. Only ConfigError may escape.
#include "fuzz_util.hpp"
#include "uuv/config/vehicle_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string yaml = uuv::fuzz::text(data, size);
  uuv::fuzz::expect_only<uuv::config::ConfigError>(
      "vehicle yaml", [&] { (void)uuv::config::parse_vehicle_file(yaml, "fuzz_vehicle.yaml"); });
  uuv::fuzz::expect_only<uuv::config::ConfigError>(
      "vehicle params", [&] { (void)uuv::config::parse_vehicle(yaml, "fuzz_vehicle.yaml"); });
  return 0;
}
