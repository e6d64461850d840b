# sim.yaml with a HOT-STANDBY controller: a second uuv_controller with a lower ownership
# strength computes commands all the time from the same states and setpoints (warm) and
# publishes them; the thrust consumers (EXCLUSIVE ownership) apply only the strongest alive
# writer's. When the primary dies or hangs it misses the consumers' deadline (2.5 periods)
# and the standby's commands are applied from the next one; when the primary comes back it
# owns the instance again. The standby is not required: the launch goes on without it.
# bench/secure_bench.py --standby-trials measures the handovers (kill -9 / SIGSTOP of the primary).
# Loaded by uuv::config::load_launch; paths are relative to this file's directory.
# In args, ${vehicle} ${profiles} ${mission} ${domain_id} ${vehicle_id} ${clock}
# ${control_rate_hz} ${launch_dir} are replaced by the resolved values.
domain_id: 42                       # DDS domain, 0..232
vehicle_id: seamor-1                # key of every message: 1..31 chars of [A-Za-z0-9_-]
vehicle: ../vehicles/seamor.yaml
profiles: ../dds/profiles.xml       # Fast DDS XML profiles
mission: ../missions/demo.yaml
clock: realtime                     # realtime | lockstep
control_rate_hz: 100                # (0, 10000]
stop_when: mission_planner          # the launch ends when the mission is over

# env: {NAME: value}               # optional extra environment for every service

services:
  # Records every topic to recordings/uuv_<vehicle>_<UTC time>.mcap (and recordings/latest.mcap,
  # a link to the newest) in the repository: `uuv_bag info|export|play` and `uuv_plot` read it.
  # Started first so the recording holds the whole run; not required: a recorder failure
  # never stops a dive. To write elsewhere, change --output-dir (or use -o FILE).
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
  - name: controller                # the primary; not required: the standby flies on without it
    exec: uuv_controller
    required: false
    ownership_strength: 100           # EXCLUSIVE uuv/thrust_command: a weaker writer is ignored
    args: [--domain, "${domain_id}", --vehicle-id, "${vehicle_id}", --vehicle, "${vehicle}",
           --profiles, "${profiles}", --clock, "${clock}", --rate, "${control_rate_hz}"]
  - name: controller_standby
    exec: uuv_controller
    required: false
    ownership_strength: 50            # < the primary's: applied only while the primary is silent
    args: [--domain, "${domain_id}", --vehicle-id, "${vehicle_id}", --vehicle, "${vehicle}",
           --profiles, "${profiles}", --clock, "${clock}", --rate, "${control_rate_hz}"]
  # The simulated vehicle in place of the thruster driver AND the depth sensor: the same
  # command interface, arming options and thruster status (vehicle.yaml: thruster_driver +
  # depth_sensor instead of this one service).
  - name: plant_simulator
    exec: uuv_plant_simulator
    args: [--domain, "${domain_id}", --vehicle-id, "${vehicle_id}", --vehicle, "${vehicle}",
           --profiles, "${profiles}", --clock, "${clock}", --rate, "${control_rate_hz}",
           --arm, --arm-delay, "1.0"]
