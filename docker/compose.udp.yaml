# UDP-only variant of compose.yaml: the same services on a bridge network `uuvnet`, Fast DDS
# with configs/dds/profiles_udp.xml (no shared memory: containers on a bridge network share no
# /dev/shm; UDPv4 only) and a discovery server instead of multicast discovery (in bridge
# networks multicast is not routed beyond the bridge and the locators a participant advertises
# are container-internal; one server with a fixed address avoids both questions). Use it when
# host networking is not wanted or not possible, or as the model of a multi-host deployment
# (point ROS_DISCOVERY_SERVER at the server's host address).
#
#   docker compose -f docker/compose.udp.yaml --profile sim up \
#       --abort-on-container-exit --exit-code-from mission_planner
#
# discovery_server: fast-discovery-server -i 0 -l 172.28.231.2 -p 11811 (the binary, not the
# `fastdds discovery` Python wrapper, which does not forward SIGTERM); stopped with SIGINT (its
# clean exit; under docker's init, SIGTERM would kill it too). Every other service is a client
# through ROS_DISCOVERY_SERVER=172.28.231.2:11811. To move the network, change the subnet, the
# server address and ROS_DISCOVERY_SERVER together (all in this file).
# Profiles, settings, volumes: as in compose.yaml.
# DDS-Security: this file runs on an OPEN domain, explicitly (UUV_SECURITY: "" below; every
# service logs a WARNING at start): any participant that reaches the bridge network or the
# discovery server can command the thrusters. Secured participants discover by unicast
# ($UUV_DDS_PEERS, docs/security.md), and the discovery server, a participant of its own, has
# no identity in configs/security/policy.yaml, so the two do not combine. A vehicle runs
# compose.yaml, which is secured.

x-uuv: &uuv
  image: uuv-stack:latest
  build:
    context: ..
    dockerfile: docker/Dockerfile
  networks: [uuvnet]
  init: true                      # tini as PID 1: signals reach the service, zombies reaped
  restart: on-failure
  stop_grace_period: 5s
  depends_on: [discovery_server]
  environment:
    FASTRTPS_DEFAULT_PROFILES_FILE: /opt/uuv/configs/dds/profiles_udp.xml
    ROS_DISCOVERY_SERVER: 172.28.231.2:11811
    UUV_SECURITY: ""              # the explicit open domain (see above)
  volumes:
    - ../configs:/opt/uuv/configs:ro

x-health: &health
  interval: 10s
  timeout: 3s
  retries: 3
  start_period: 5s

services:
  discovery_server:
    <<: *uuv
    depends_on: []
    environment:                  # its participant: UDP only, like the clients (no server list)
      FASTRTPS_DEFAULT_PROFILES_FILE: /opt/uuv/configs/dds/profiles_udp.xml
    command: [fast-discovery-server, -i, "0", -l, 172.28.231.2, -p, "11811"]
    stop_signal: SIGINT
    networks:
      uuvnet:
        ipv4_address: 172.28.231.2
    healthcheck:
      <<: *health
      test: [CMD, uuv-healthcheck, fast-discovery-server]

  mission_planner:
    <<: *uuv
    restart: "no"                 # exits 0 when the mission is over (3 failed, 4 interrupted)
    depends_on: [discovery_server, trajectory_generator, controller]
    command: [uuv_mission_planner, --domain, "${UUV_DOMAIN:-42}", --vehicle-id, "${UUV_VEHICLE_ID:-seamor-1}",
              --vehicle, /opt/uuv/configs/vehicles/seamor.yaml, --profiles, /opt/uuv/configs/dds/profiles_udp.xml,
              --clock, realtime, --rate, "100",
              --mission, "/opt/uuv/configs/missions/${UUV_MISSION:-demo.yaml}"]
    healthcheck:
      <<: *health
      test: [CMD, uuv-healthcheck, uuv_mission_planner]

  trajectory_generator:
    <<: *uuv
    command: [uuv_trajectory_generator, --domain, "${UUV_DOMAIN:-42}", --vehicle-id, "${UUV_VEHICLE_ID:-seamor-1}",
              --vehicle, /opt/uuv/configs/vehicles/seamor.yaml, --profiles, /opt/uuv/configs/dds/profiles_udp.xml,
              --clock, realtime, --rate, "100"]
    healthcheck:
      <<: *health
      test: [CMD, uuv-healthcheck, uuv_trajectory_generator]

  controller:
    <<: *uuv
    command: [uuv_controller, --domain, "${UUV_DOMAIN:-42}", --vehicle-id, "${UUV_VEHICLE_ID:-seamor-1}",
              --vehicle, /opt/uuv/configs/vehicles/seamor.yaml, --profiles, /opt/uuv/configs/dds/profiles_udp.xml,
              --clock, realtime, --rate, "100"]
    healthcheck:
      <<: *health
      test: [CMD, uuv-healthcheck, uuv_controller]

  recorder:
    <<: *uuv
    command: [uuv_bag, record, --domain, "${UUV_DOMAIN:-42}", --vehicle-id, "${UUV_VEHICLE_ID:-seamor-1}",
              --profiles, /opt/uuv/configs/dds/profiles_udp.xml, --clock, realtime, --rate, "100",
              --output-dir, /recordings]
    volumes:
      - ../configs:/opt/uuv/configs:ro
      - recordings:/recordings
    healthcheck:
      <<: *health
      test: [CMD, uuv-healthcheck, uuv_bag]

  # ---- profile sim ----------------------------------------------------------------------
  plant_simulator:
    <<: *uuv
    profiles: [sim]
    command: [uuv_plant_simulator, --domain, "${UUV_DOMAIN:-42}", --vehicle-id, "${UUV_VEHICLE_ID:-seamor-1}",
              --vehicle, /opt/uuv/configs/vehicles/seamor.yaml, --profiles, /opt/uuv/configs/dds/profiles_udp.xml,
              --clock, realtime, --rate, "100", --arm, --arm-delay, "1.0"]
    healthcheck:
      <<: *health
      test: [CMD, uuv-healthcheck, uuv_plant_simulator]

  # ---- profile vehicle: the hardware backends -------------------------------------------
  # pca9685 instead of serial: --backend pca9685 --device /dev/i2c-1, map /dev/i2c-1 and add
  # the host's i2c group id to group_add.
  thruster_driver_serial:
    <<: *uuv
    profiles: [vehicle]
    devices:
      - "${UUV_THRUSTER_DEVICE:-/dev/ttyUSB0}:/dev/ttyUSB0"
    group_add: [dialout]
    command: [uuv_thruster_driver, --domain, "${UUV_DOMAIN:-42}", --vehicle-id, "${UUV_VEHICLE_ID:-seamor-1}",
              --vehicle, /opt/uuv/configs/vehicles/seamor.yaml, --profiles, /opt/uuv/configs/dds/profiles_udp.xml,
              --clock, realtime, --rate, "100",
              --backend, serial, --driver-config, /opt/uuv/configs/vehicle/driver.yaml, --device, /dev/ttyUSB0,
              --arm, --arm-delay, "2.0"]
    healthcheck:
      <<: *health
      test: [CMD, uuv-healthcheck, uuv_thruster_driver]

  depth_sensor:
    <<: *uuv
    profiles: [vehicle]
    devices:
      - "${UUV_SENSOR_DEVICE:-/dev/ttyUSB1}:/dev/ttyUSB1"
    group_add: [dialout]
    command: [uuv_depth_sensor, --domain, "${UUV_DOMAIN:-42}", --vehicle-id, "${UUV_VEHICLE_ID:-seamor-1}",
              --vehicle, /opt/uuv/configs/vehicles/seamor.yaml, --profiles, /opt/uuv/configs/dds/profiles_udp.xml,
              --clock, realtime, --rate, "100",
              --backend, serial, --device, /dev/ttyUSB1, --sensor-config, /opt/uuv/configs/vehicle/depth_sensor.yaml]
    healthcheck:
      <<: *health
      test: [CMD, uuv-healthcheck, uuv_depth_sensor]

volumes:
  recordings:

networks:
  uuvnet:
    driver: bridge
    ipam:
      config:
        - subnet: 172.28.231.0/24
