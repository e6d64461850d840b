# Vehicle side of a two-computer deployment: the controller, the thruster driver and the depth
# sensor run on the vehicle; the mission planner, the trajectory generator and the recorder run
# topside (topside.yaml). Loaded by uuv::config::load_launch; paths are relative to this file.
#
# Runnable without hardware (the default): the thruster driver's log backend (prints / logs
# what it would output) and the depth sensor replaying the recorded dive
# ../vehicle/dive_pressure.csv in real time. The recording does not respond to thrust (open
# loop): use it to check the wiring, not a mission.
#
# On the vehicle, change ONE argument per service:
#   thruster_driver: --backend log  ->  --backend serial   (ESC bridge on the driver config's
#                    serial.device, /dev/ttyUSB0; add --device /dev/ttyACM0 to override)
#                               or  ->  --backend pca9685  (I2C PWM board, pca9685.device /dev/i2c-1)
#   depth_sensor:    --backend file, --csv FILE  ->  --backend serial, --device /dev/ttyUSB1
#                    (the sensor's microcontroller; --baud 115200)
# Failsafes on this side (docs/failsafes.md): generator lost (topside or link down) ->
# the controller flies the active plan to its end and holds its end depth (HOLD;
# --on-generator-loss surface: 0 N instead); commands lost -> the driver outputs
# neutral thrust; sensor dropout -> no states -> the controller commands 0 N.
#
# The state -> command path (sensor, controller, driver) runs under SCHED_FIFO (--rt-priority;
# needs root or CAP_SYS_NICE, otherwise each logs a warning and runs normally).
# profiles.xml is UDPv4 only with multicast discovery (fine on one LAN); to pin the stack to one
# interface or use a discovery server, see configs/dds/profiles_udp.xml. No stop_when: runs until Ctrl-C / SIGTERM.
domain_id: 42
vehicle_id: seamor-1
vehicle: ../vehicles/seamor.yaml
profiles: ../dds/profiles.xml
clock: realtime                     # a real sensor runs in real time
control_rate_hz: 100

# DDS-Security (docs/security.md): this launch drives the thrusters, so its domain is secured.
# uuv_launch makes the keystore below when it is missing (uuv_keys init + add --all), checks the
# identities of these services (uuv_keys check) and starts nothing when that fails. Every
# computer of the vehicle's domain needs the SAME keystore (copy it; a second `init` makes CAs
# the others do not trust) and, secured participants discovering by unicast, the addresses of
# the other computers in env: {UUV_DDS_PEERS: "IP,..."}. An open domain, on which any
# participant can command the thrusters: mode: open, or uuv_launch --insecure-open-domain.
security:
  mode: required                    # required | open
  keystore: ../../keystore          # made when missing; never committed
  create: true                      # false: a missing keystore is an error

services:
  - name: controller                  # lost topside link: hold (brake, hold depth) | surface (0 N)
    exec: uuv_controller
    ownership_strength: 100           # EXCLUSIVE uuv/thrust_command: a weaker writer is ignored
    restart: true                     # stateless between samples: tracks again within ~1 s
    args: [--domain, "${domain_id}", --vehicle-id, "${vehicle_id}", --vehicle, "${vehicle}",
           --profiles, "${profiles}", --clock, "${clock}", --rate, "${control_rate_hz}",
           --on-generator-loss, hold, --rt-priority, "80"]
  - name: thruster_driver
    exec: uuv_thruster_driver
    restart: true                     # restarts disarmed: neutral for --arm-delay, then armed
    args: [--domain, "${domain_id}", --vehicle-id, "${vehicle_id}", --vehicle, "${vehicle}",
           --profiles, "${profiles}", --clock, "${clock}", --rate, "${control_rate_hz}",
           --backend, log, --driver-config, "${launch_dir}/../vehicle/driver.yaml",
           --arm, --arm-delay, "1.0", --rt-priority, "70"]
  - name: depth_sensor
    exec: uuv_depth_sensor
    restart: true                     # re-acquires (filter restarts); controller: NO_STATE meanwhile
    args: [--domain, "${domain_id}", --vehicle-id, "${vehicle_id}", --vehicle, "${vehicle}",
           --profiles, "${profiles}", --clock, "${clock}", --rate, "${control_rate_hz}",
           --backend, file, --csv, "${launch_dir}/../vehicle/dive_pressure.csv",
           --sensor-config, "${launch_dir}/../vehicle/depth_sensor.yaml", --rt-priority, "80"]
