# UUV depth-control stack in containers: one service per process, one image (Dockerfile).
# Default transport: host network, UDPv4 (configs/dds/profiles.xml: no shared memory, it does
# not recover from kill -9 + restart in Fast DDS 2.9.1) and UDP multicast discovery on the
# host's interfaces, exactly like `uuv_launch configs/launch/sim.yaml`. Host IPC stays on so a
# profiles file with shared memory also works.
#
#   docker compose -f docker/compose.yaml --profile sim up \
#       --abort-on-container-exit --exit-code-from mission_planner     # the demo mission
#   docker compose -f docker/compose.yaml --profile vehicle up -d      # on the vehicle
#   docker compose -f docker/compose.udp.yaml --profile sim up ...     # UDP only, bridge
#                                                                      # network, discovery server
# Profiles:
#   sim      plant_simulator + thruster_driver (log backend)
#   vehicle  thruster_driver_serial (serial ESC bridge, device mapped) + depth_sensor
#            (serial, device mapped) instead of the simulator
#   (no profile: mission_planner, trajectory_generator, controller, recorder: always started)
# Settings from the environment (or docker/.env): UUV_DOMAIN (42), UUV_VEHICLE_ID (seamor-1),
# UUV_MISSION (demo.yaml, a file in configs/missions), UUV_THRUSTER_DEVICE (/dev/ttyUSB0),
# UUV_SENSOR_DEVICE (/dev/ttyUSB1).
# Volumes: ../configs is mounted read-only over the image's copy (edit configs without a
# rebuild); the recorder writes into the named volume `recordings` (/recordings; copy out with
# `docker compose cp recorder:/recordings ./recordings`).
# Works with docker-compose 1.29 (Debian 12; profiles need >= 1.28) and docker compose v2.

x-uuv: &uuv
  image: uuv-stack:latest
  build:
    context: ..
    dockerfile: docker/Dockerfile
  network_mode: host
  ipc: host
  init: true                      # tini as PID 1: signals reach the service, zombies reaped
  restart: on-failure
  stop_grace_period: 5s
  environment:
    FASTRTPS_DEFAULT_PROFILES_FILE: /opt/uuv/configs/dds/profiles.xml
  volumes:
    - ../configs:/opt/uuv/configs:ro

x-health: &health
  interval: 10s
  timeout: 3s
  retries: 3
  start_period: 5s

services:
  mission_planner:
    <<: *uuv
    restart: "no"                 # exits 0 when the mission is over (3 failed, 4 interrupted)
    depends_on: [trajectory_generator, controller]
    command: [uuv_mission_planner, --domain, "${UUV_DOMAIN:-42}", --vehicle-id, "${UUV_VEHICLE_ID:-seamor-1}",
              --vehicle, /opt/uuv/configs/vehicles/seamor.yaml, --profiles, /opt/uuv/configs/dds/profiles.xml,
              --clock, realtime, --rate, "100",
              --mission, "/opt/uuv/configs/missions/${UUV_MISSION:-demo.yaml}"]
    healthcheck:
      <<: *health
      test: [CMD, uuv-healthcheck, uuv_mission_planner]

  trajectory_generator:
    <<: *uuv
    command: [uuv_trajectory_generator, --domain, "${UUV_DOMAIN:-42}", --vehicle-id, "${UUV_VEHICLE_ID:-seamor-1}",
              --vehicle, /opt/uuv/configs/vehicles/seamor.yaml, --profiles, /opt/uuv/configs/dds/profiles.xml,
              --clock, realtime, --rate, "100"]
    healthcheck:
      <<: *health
      test: [CMD, uuv-healthcheck, uuv_trajectory_generator]

  controller:
    <<: *uuv
    command: [uuv_controller, --domain, "${UUV_DOMAIN:-42}", --vehicle-id, "${UUV_VEHICLE_ID:-seamor-1}",
              --vehicle, /opt/uuv/configs/vehicles/seamor.yaml, --profiles, /opt/uuv/configs/dds/profiles.xml,
              --clock, realtime, --rate, "100"]
    healthcheck:
      <<: *health
      test: [CMD, uuv-healthcheck, uuv_controller]

  recorder:
    <<: *uuv
    command: [uuv_bag, record, --domain, "${UUV_DOMAIN:-42}", --vehicle-id, "${UUV_VEHICLE_ID:-seamor-1}",
              --profiles, /opt/uuv/configs/dds/profiles.xml, --clock, realtime, --rate, "100",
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
              --vehicle, /opt/uuv/configs/vehicles/seamor.yaml, --profiles, /opt/uuv/configs/dds/profiles.xml,
              --clock, realtime, --rate, "100"]
    healthcheck:
      <<: *health
      test: [CMD, uuv-healthcheck, uuv_plant_simulator]

  thruster_driver:
    <<: *uuv
    profiles: [sim]
    command: [uuv_thruster_driver, --domain, "${UUV_DOMAIN:-42}", --vehicle-id, "${UUV_VEHICLE_ID:-seamor-1}",
              --vehicle, /opt/uuv/configs/vehicles/seamor.yaml, --profiles, /opt/uuv/configs/dds/profiles.xml,
              --clock, realtime, --rate, "100",
              --backend, log, --driver-config, /opt/uuv/configs/vehicle/driver.yaml, --arm, --arm-delay, "1.0"]
    healthcheck:
      <<: *health
      test: [CMD, uuv-healthcheck, uuv_thruster_driver]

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
              --vehicle, /opt/uuv/configs/vehicles/seamor.yaml, --profiles, /opt/uuv/configs/dds/profiles.xml,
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
              --vehicle, /opt/uuv/configs/vehicles/seamor.yaml, --profiles, /opt/uuv/configs/dds/profiles.xml,
              --clock, realtime, --rate, "100",
              --backend, serial, --device, /dev/ttyUSB1, --sensor-config, /opt/uuv/configs/vehicle/depth_sensor.yaml]
    healthcheck:
      <<: *health
      test: [CMD, uuv-healthcheck, uuv_depth_sensor]

volumes:
  recordings:
