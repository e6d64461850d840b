// The launch files: swapping the simulated vehicle for the real one is one service each.
//   vehicle_sim.yaml: ... + plant_simulator
//   vehicle.yaml:     ... + thruster_driver + depth_sensor
// Everything else (header, every other service with its arguments) is identical; the
// simulator takes exactly the driver's arming options. sim.yaml / sim_lockstep.yaml run the
// simulator INSTEAD of the driver (never both: both would subscribe to the command).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "uuv/config/launch_config.hpp"

namespace uuv {
namespace {

const std::string kDir = std::string(UUV_SOURCE_DIR) + "/configs/launch/";

std::vector<const config::ServiceSpec*> without(const config::LaunchSpec& l,
                                                const std::vector<std::string>& names) {
  std::vector<const config::ServiceSpec*> out;
  for (const auto& s : l.services) {
    if (std::find(names.begin(), names.end(), s.name) == names.end()) out.push_back(&s);
  }
  return out;
}

/// The arming options of a service: "--arm" and "--arm-delay VALUE" as they appear.
std::vector<std::string> arming(const config::ServiceSpec& s) {
  std::vector<std::string> a;
  for (std::size_t i = 0; i < s.args.size(); ++i) {
    if (s.args[i] == "--arm") a.push_back("--arm");
    if (s.args[i] == "--arm-delay" && i + 1 < s.args.size()) {
      a.push_back("--arm-delay=" + s.args[i + 1]);
    }
  }
  return a;
}

TEST(LaunchSwap, VehicleSimAndVehicleDifferByOneServiceEach) {
  // GIVEN the two vehicle-side launch files
  const config::LaunchSpec sim = config::load_launch(kDir + "vehicle_sim.yaml");
  const config::LaunchSpec hw = config::load_launch(kDir + "vehicle.yaml");
  // THEN their headers are the same
  EXPECT_EQ(sim.domain_id, hw.domain_id);
  EXPECT_EQ(sim.vehicle_id, hw.vehicle_id);
  EXPECT_EQ(sim.vehicle_file, hw.vehicle_file);
  EXPECT_EQ(sim.profiles_file, hw.profiles_file);
  EXPECT_EQ(sim.stop_when, hw.stop_when);
  // AND both are secured alike: the same keystore, made when missing
  EXPECT_EQ(hw.security_mode, config::SecurityMode::Required);
  EXPECT_EQ(sim.security_mode, hw.security_mode);
  EXPECT_EQ(sim.security_dir, hw.security_dir);
  EXPECT_TRUE(hw.create_keystore);
  EXPECT_EQ(sim.create_keystore, hw.create_keystore);
  // AND removing plant_simulator from one and thruster_driver + depth_sensor from the other
  // leaves identical service lists (names, executables, arguments, order)
  ASSERT_NE(sim.find_service("plant_simulator"), nullptr);
  ASSERT_NE(hw.find_service("thruster_driver"), nullptr);
  ASSERT_NE(hw.find_service("depth_sensor"), nullptr);
  EXPECT_EQ(sim.find_service("thruster_driver"), nullptr);
  EXPECT_EQ(sim.find_service("depth_sensor"), nullptr);
  EXPECT_EQ(hw.find_service("plant_simulator"), nullptr);
  const auto a = without(sim, {"plant_simulator"});
  const auto b = without(hw, {"thruster_driver", "depth_sensor"});
  EXPECT_EQ(sim.services.size(), a.size() + 1);
  EXPECT_EQ(hw.services.size(), b.size() + 2);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i]->name, b[i]->name);
    EXPECT_EQ(a[i]->exec, b[i]->exec) << a[i]->name;
    EXPECT_EQ(a[i]->args, b[i]->args) << a[i]->name;
  }
  // AND the simulator arms exactly like the driver
  EXPECT_EQ(arming(*sim.find_service("plant_simulator")),
            arming(*hw.find_service("thruster_driver")));
  EXPECT_FALSE(arming(*sim.find_service("plant_simulator")).empty());
}

TEST(LaunchSwap, SimLaunchesRunTheSimulatorInsteadOfTheDriver) {
  const config::LaunchSpec hw = config::load_launch(kDir + "vehicle.yaml");
  for (const char* f : {"sim.yaml", "sim_lockstep.yaml"}) {
    const config::LaunchSpec l = config::load_launch(kDir + f);
    EXPECT_EQ(l.find_service("thruster_driver"), nullptr) << f << ": both would take the command";
    EXPECT_EQ(l.find_service("depth_sensor"), nullptr) << f;
    const config::ServiceSpec* s = l.find_service("plant_simulator");
    ASSERT_NE(s, nullptr) << f;
    EXPECT_EQ(arming(*s), arming(*hw.find_service("thruster_driver"))) << f;
  }
}

}  // namespace
}  // namespace uuv
