# Topside (operator) side of a two-computer deployment: the mission planner, the trajectory
# generator and the recorder. The vehicle side is vehicle.yaml (sensor + thrusters) or
# vehicle_sim.yaml (plant simulator). Paths are relative to this file.
#
# Link loss: with the generator here, a cut link loses the generator at the vehicle, whose
# controller flies the active plan to its end and holds its end depth (HOLD); when the link
# returns the generator watches the vehicle again and the mission goes on (tests/e2e/e2e_multihost.py). If the
# controller ran topside instead, the vehicle would lose its commands and the driver would
# output neutral thrust: the vehicle surfaces on its positive net buoyancy.
#
# The recorder (uuv_bag record) writes uuv_<vehicle>_<UTC>.mcap and latest.mcap into
# ./recordings (relative to the directory uuv_launch is started from). It is not required: the
# mission goes on if it fails. The launch ends when the mission planner exits.
domain_id: 42
vehicle_id: seamor-1
vehicle: ../vehicles/seamor.yaml
profiles: ../dds/profiles.xml       # one interface / discovery server: ../dds/profiles_udp.xml
mission: ../missions/demo.yaml
clock: realtime
control_rate_hz: 100
stop_when: mission_planner

# DDS-Security (docs/security.md): this launch shares its domain with the vehicle side, which
# drives the thrusters and is secured, so this side is secured with the SAME keystore: the
# one the vehicle side made, copied here (a second `uuv_keys init` would make CAs the vehicle
# does not trust, so this launch does not make one: create: false). uuv_launch checks the
# identities of these services (uuv_keys check) and starts nothing when that fails. Secured
# participants discover by unicast: list the vehicle's address in env: {UUV_DDS_PEERS: "IP"}.
# An open domain, on which any participant can command the thrusters: mode: open, or
# uuv_launch --insecure-open-domain.
security:
  mode: required                    # required | open
  keystore: ../../keystore          # copied from the vehicle; never committed
  create: false                     # a missing keystore is an error

services:
  - name: trajectory_generator
    exec: uuv_trajectory_generator
    restart: true                   # a restarted generator gets the active goal and replans
    args: [--domain, "${domain_id}", --vehicle-id, "${vehicle_id}", --vehicle, "${vehicle}",
           --profiles, "${profiles}", --clock, "${clock}", --rate, "${control_rate_hz}"]
  - name: recorder
    exec: uuv_bag
    required: false
    restart: true                   # a restart writes a new file; the old one stays readable
    args: [record, --domain, "${domain_id}", --vehicle-id, "${vehicle_id}",
           --profiles, "${profiles}", --clock, "${clock}", --rate, "${control_rate_hz}",
           --output-dir, recordings]
  - name: mission_planner            # no restart: it would start the mission again at leg 1
    exec: uuv_mission_planner
    args: [--domain, "${domain_id}", --vehicle-id, "${vehicle_id}", --vehicle, "${vehicle}",
           --profiles, "${profiles}", --clock, "${clock}", --rate, "${control_rate_hz}",
           --mission, "${mission}"]
