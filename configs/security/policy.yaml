# DDS-Security policy of the stack: which service may publish and subscribe which topic.
# `uuv_keys init KEYSTORE` turns it into the signed governance document and
# `uuv_keys add KEYSTORE SERVICE` into that service's signed permissions document
# (docs/security.md). A service name is the `name:` of the service in the launch file
# (its DDS identity); a topic not granted here cannot be published / subscribed by a secured
# participant, and every topic a secured participant creates must be listed under `topics`.
#
#   domains:     [N | "A-B", ...]   DDS domains the documents cover (0..232)
#   protection:  ENCRYPT | SIGN | NONE   RTPS message protection (whole submessages, discovery
#                                       and liveliness included); ENCRYPT keeps payloads and
#                                       metadata out of the clear
#   payload_protection: ENCRYPT | SIGN | NONE   extra per-sample protection on top (default NONE:
#                                       RTPS protection already covers the payload once)
#   discovery_protection: ENCRYPT | SIGN | NONE   extra protection of the secure discovery and
#                                       liveliness endpoints (default NONE: with RTPS protection
#                                       they are already encrypted, with the participant key;
#                                       endpoint-level protection adds a second key exchange per
#                                       builtin endpoint that start-up must wait for)
#   validity_days: N                 lifetime of the CAs and the service certificates
#   topics:      {TOPIC: {access_control: BOOL}}   access_control: read AND write access control
#                                       (false: any authenticated participant may use the topic)
#   services:    {NAME: {publish: [TOPIC...], subscribe: [TOPIC...]}}
domains: ["0-232"]
protection: ENCRYPT
payload_protection: NONE
discovery_protection: NONE
validity_days: 365

topics:
  uuv/thrust_command:  {access_control: true}
  uuv/vehicle_state:   {access_control: true}
  uuv/depth_plan:      {access_control: true}
  uuv/depth_setpoint:  {access_control: true}
  uuv/depth_goal:      {access_control: true}
  uuv/goal_status:     {access_control: true}
  uuv/thruster_status: {access_control: true}

services:
  mission_planner:
    publish: [uuv/depth_goal]
    subscribe: [uuv/goal_status, uuv/thruster_status, uuv/vehicle_state, uuv/depth_setpoint,
                uuv/thrust_command]
  trajectory_generator:
    publish: [uuv/depth_plan, uuv/goal_status]
    subscribe: [uuv/depth_goal, uuv/vehicle_state]
  # Only the controllers move the thrusters (the standby: a second, weaker writer, see
  # configs/launch/sim_standby.yaml).
  # (uuv/depth_setpoint: the reference each command tracked, an observation).
  controller:
    publish: [uuv/thrust_command, uuv/depth_setpoint]
    subscribe: [uuv/depth_plan, uuv/vehicle_state]
  controller_standby:
    publish: [uuv/thrust_command, uuv/depth_setpoint]
    subscribe: [uuv/depth_plan, uuv/vehicle_state]
  # Only the vehicle (simulator, or driver + depth sensor) says where the vehicle is.
  plant_simulator:
    publish: [uuv/vehicle_state, uuv/thruster_status]
    subscribe: [uuv/thrust_command]
  thruster_driver:
    publish: [uuv/thruster_status]
    subscribe: [uuv/thrust_command]
  # (its serial backend predicts the depth between pressure samples from the thrust applied).
  depth_sensor:
    publish: [uuv/vehicle_state]
    subscribe: [uuv/thrust_command, uuv/thruster_status]
  # The recorder only listens.
  recorder:
    publish: []
    subscribe: [uuv/thrust_command, uuv/vehicle_state, uuv/depth_plan, uuv/depth_setpoint,
                uuv/depth_goal, uuv/goal_status, uuv/thruster_status]
  # The operator view (uuv_bridge) reads everything and may send goals only (a control
  # client's goals and aborts, validated by the bridge).
  bridge:
    publish: [uuv/depth_goal]
    subscribe: [uuv/thrust_command, uuv/vehicle_state, uuv/depth_plan, uuv/depth_setpoint,
                uuv/depth_goal, uuv/goal_status, uuv/thruster_status]
  # uuv_goal (an operator's goal from the command line).
  goal:
    publish: [uuv/depth_goal]
    subscribe: [uuv/goal_status, uuv/vehicle_state]
