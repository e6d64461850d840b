# Vehicle side with the plant simulator in place of the sensor and the thrusters: the
# controller and uuv_plant_simulator (vehicle.yaml differs by this one service: there
# thruster_driver + depth_sensor; tests/vehicle/test_launch_swap.cpp checks it). Together with
# topside.yaml on another computer (or another network namespace, tests/e2e/e2e_multihost.py)
# it runs the demo mission across the network; the two launches are sim.yaml split in two.
# Paths are relative to this file. No stop_when: runs until Ctrl-C / SIGTERM.
domain_id: 42
vehicle_id: seamor-1
vehicle: ../vehicles/seamor.yaml
profiles: ../dds/profiles.xml       # one interface / discovery server: ../dds/profiles_udp.xml
clock: realtime
control_rate_hz: 100

# DDS-Security (docs/security.md): this launch shares its domain with the vehicle side, which
# drives the thrusters and is secured, so this side is secured with the same keystore.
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
  # The simulated vehicle in place of thruster_driver + depth_sensor (vehicle.yaml): the same
  # command interface, arming options (--arm, --arm-delay) and uuv/thruster_status.
  - name: plant_simulator            # no restart: it is the vehicle (a restart resets its depth)
    exec: uuv_plant_simulator
    args: [--domain, "${domain_id}", --vehicle-id, "${vehicle_id}", --vehicle, "${vehicle}",
           --profiles, "${profiles}", --clock, "${clock}", --rate, "${control_rate_hz}",
           --arm, --arm-delay, "1.0"]
