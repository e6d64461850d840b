# Hardware in the loop, on one computer: the vehicle side EXACTLY as on the vehicle
# (vehicle.yaml with the hardware backends: thruster driver --backend serial with arming, depth
# sensor --backend serial with its Kalman filter, controller, all under --rt-priority), the
# topside as usual (topside.yaml: planner, generator, recorder), and uuv_vehicle_emulator in
# place of the water: it makes the ESC bridge and the pressure sensor as pseudo-terminals
# (symlinks below) around the simulator's plant, and writes the driver's output as it arrived
# on the ESC line (hil_pwm.csv in the recordings folder). The emulator runs above the vehicle
# side (--rt-priority 90): the water must not be starved by the services it tests.
# The driver and the sensor are started by uuv_wait_device once the emulator's devices exist
# (it then execs the service unchanged). On the vehicle, use vehicle.yaml + topside.yaml.
# Paths are relative to this file. In args, ${...} as in sim.yaml.
domain_id: 42
vehicle_id: seamor-1
vehicle: ../vehicles/seamor.yaml
profiles: ../dds/profiles.xml
mission: ../missions/demo.yaml
clock: realtime                     # the devices run in real time
control_rate_hz: 100
stop_when: mission_planner          # the launch ends when the mission is over

# DDS-Security (docs/security.md): the vehicle side drives the thrusters (here the emulated
# ESC), so the domain is secured exactly as on the vehicle.
# uuv_launch makes the keystore below when it is missing (uuv_keys init + add --all), checks the
# identities of these services (uuv_keys check) and starts nothing when that fails; the
# emulator has no DDS participant and no identity. One computer: no $UUV_DDS_PEERS needed. An
# open domain, on which any participant can command the thrusters: mode: open, or
# uuv_launch --insecure-open-domain.
security:
  mode: required                    # required | open
  keystore: ../../keystore          # made when missing; never committed
  create: true                      # false: a missing keystore is an error

services:
  # ---- in place of the water -----------------------------------------------------------
  - name: vehicle_emulator
    exec: uuv_vehicle_emulator
    args: [--vehicle, "${vehicle}", --profiles, "${profiles}", --rate, "${control_rate_hz}",
           --driver-config, "${launch_dir}/../vehicle/driver.yaml",
           --sensor-config, "${launch_dir}/../vehicle/depth_sensor.yaml",
           --esc-link, "/tmp/uuv-hil-${vehicle_id}-esc", --sensor-link, "/tmp/uuv-hil-${vehicle_id}-pressure",
           --pwm-log, "${launch_dir}/../../recordings/hil_pwm.csv", --rt-priority, "90"]
  # ---- topside --------------------------------------------------------------------------
  - name: recorder
    exec: uuv_bag
    required: false
    args: [record, --output-dir, "${launch_dir}/../../recordings",
           --domain, "${domain_id}", --vehicle-id, "${vehicle_id}", --vehicle, "${vehicle}",
           --profiles, "${profiles}", --clock, "${clock}", --rate, "${control_rate_hz}"]
  - name: mission_planner
    exec: uuv_mission_planner
    args: [--domain, "${domain_id}", --vehicle-id, "${vehicle_id}", --vehicle, "${vehicle}",
           --profiles, "${profiles}", --clock, "${clock}", --rate, "${control_rate_hz}",
           --mission, "${mission}"]
  - name: trajectory_generator
    exec: uuv_trajectory_generator
    args: [--domain, "${domain_id}", --vehicle-id, "${vehicle_id}", --vehicle, "${vehicle}",
           --profiles, "${profiles}", --clock, "${clock}", --rate, "${control_rate_hz}"]
  # ---- the vehicle side, as in vehicle.yaml with the hardware backends ---------------------
  - name: controller
    exec: uuv_controller
    args: [--domain, "${domain_id}", --vehicle-id, "${vehicle_id}", --vehicle, "${vehicle}",
           --profiles, "${profiles}", --clock, "${clock}", --rate, "${control_rate_hz}",
           --on-generator-loss, hold, --rt-priority, "80"]
  - name: thruster_driver
    exec: uuv_wait_device
    args: ["/tmp/uuv-hil-${vehicle_id}-esc", --,
           uuv_thruster_driver, --domain, "${domain_id}", --vehicle-id, "${vehicle_id}", --vehicle, "${vehicle}",
           --profiles, "${profiles}", --clock, "${clock}", --rate, "${control_rate_hz}",
           --backend, serial, --driver-config, "${launch_dir}/../vehicle/driver.yaml",
           --device, "/tmp/uuv-hil-${vehicle_id}-esc",
           --arm, --arm-delay, "2.0", --rt-priority, "70"]
  - name: depth_sensor
    exec: uuv_wait_device
    args: ["/tmp/uuv-hil-${vehicle_id}-pressure", --,
           uuv_depth_sensor, --domain, "${domain_id}", --vehicle-id, "${vehicle_id}", --vehicle, "${vehicle}",
           --profiles, "${profiles}", --clock, "${clock}", --rate, "${control_rate_hz}",
           --backend, serial, --device, "/tmp/uuv-hil-${vehicle_id}-pressure",
           --sensor-config, "${launch_dir}/../vehicle/depth_sensor.yaml", --rt-priority, "80"]
