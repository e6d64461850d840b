# UUV depth-control stack in containers: one service per process, one image (Dockerfile).
# Default transport: host network, UDPv4 (configs/dds/profiles.xml: no shared memory, it does
# not recover from kill -9 + restart in Fast DDS 2.9.1) and UDP multicast discovery on the
# host's interfaces, exactly like `uuv_launch configs/launch/sim.yaml`. Host IPC stays on so a
# profiles file with shared memory also works.
#
#   docker compose -f docker/compose.yaml --profile sim up \
#       --abort-on-container-exit --exit-code-from mission_planner     # the demo mission
#   docker compose -f docker/compose.yaml --profile vehicle up -d      # on the vehicle
#   docker compose -f docker/compose.yaml --profile hil up \
#       --abort-on-container-exit --exit-code-from mission_planner     # vehicle side vs emulator
#   docker compose -f docker/compose.udp.yaml --profile sim up ...     # UDP only, bridge
#                                                                      # network, discovery server
# Profiles:
#   sim      plant_simulator: the simulated vehicle (thrusters behind the driver's contract,
#            plant, sensor) in one service, as configs/launch/sim.yaml
#   vehicle  thruster_driver_serial (serial ESC bridge, device mapped) + depth_sensor
#            (serial, device mapped) instead of the simulator
#   hil      the vehicle side exactly as in `vehicle` (serial backends, arming, Kalman filter)
#            against uuv_vehicle_emulator (ESC bridge + pressure sensor on ptys) instead of
#            the hardware: configs/launch/hil.yaml in containers
#   (no profile: mission_planner, trajectory_generator, controller, recorder: always started)
# Settings from the environment (or docker/.env): UUV_DOMAIN (42), UUV_VEHICLE_ID (seamor-1),
# UUV_MISSION (demo.yaml, a file in configs/missions), UUV_THRUSTER_DEVICE (/dev/ttyUSB0),
# UUV_SENSOR_DEVICE (/dev/ttyUSB1), UUV_IMAGE (uuv-stack:latest).
# Real-time priority (vehicle, hil and the controller): cap_add SYS_NICE + --rt-priority; without
# the capability (or with a cgroup that has no real-time budget) a service logs a warning and
# runs with normal scheduling.
# Volumes: ../configs is mounted read-only over the image's copy (edit configs without a
# rebuild); the recorder writes into the named volume `recordings` (/recordings; copy out with
# `docker compose cp recorder:/recordings ./recordings`).
# DDS-Security (docs/security.md): every profile runs SECURED. Each DDS service authenticates
# with its identity (its program's service name; the recorder: `recorder`) from the keystore
# mounted read-only at /keystore: UUV_KEYSTORE on the host (default ../keystore, i.e. keystore/
# of the repository, where the vehicle launch files keep theirs). The image has no uuv_keys:
# make it on the host first (build/bin/uuv_keys init keystore && build/bin/uuv_keys add
# keystore --all, or one start of uuv_launch configs/launch/vehicle.yaml) and let the
# containers' user read it (chown -R 10001 keystore). Without a keystore the services exit
# naming the missing file. Open domain, on which any participant can command the thrusters:
# UUV_SECURITY= (empty) in the environment or docker/.env; every service then logs a WARNING.
# Works with docker-compose 1.29 (Debian 12; profiles need >= 1.28) and docker compose v2.

x-uuv: &uuv
  image: ${UUV_IMAGE:-uuv-stack:latest}
  build:
    context: ..
    dockerfile: docker/Dockerfile
  network_mode: host
  ipc: host
  init: true                      # tini as PID 1: signals reach the service, zombies reaped
  restart: on-failure
  stop_grace_period: 5s
  environment: &uuv-env
    FASTRTPS_DEFAULT_PROFILES_FILE: /opt/uuv/configs/dds/profiles.xml
    UUV_SECURITY: "${UUV_SECURITY-/keystore}"
  volumes:
    - ../configs:/opt/uuv/configs:ro
    - ${UUV_KEYSTORE:-../keystore}:/keystore:ro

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
              --mission, "/opt/uuv/configs/missions/${UUV_MISSION:-demo.yaml}",
              --report, /recordings/mission_report.json]
    volumes:
      - ../configs:/opt/uuv/configs:ro
      - ${UUV_KEYSTORE:-../keystore}:/keystore:ro
      - recordings:/recordings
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
    cap_add: [SYS_NICE]           # --rt-priority (SCHED_FIFO)
    command: [uuv_controller, --domain, "${UUV_DOMAIN:-42}", --vehicle-id, "${UUV_VEHICLE_ID:-seamor-1}",
              --vehicle, /opt/uuv/configs/vehicles/seamor.yaml, --profiles, /opt/uuv/configs/dds/profiles.xml,
              --clock, realtime, --rate, "100", --on-generator-loss, hold, --rt-priority, "80"]
    healthcheck:
      <<: *health
      test: [CMD, uuv-healthcheck, uuv_controller]

  recorder:
    <<: *uuv
    command: [uuv_bag, record, --domain, "${UUV_DOMAIN:-42}", --vehicle-id, "${UUV_VEHICLE_ID:-seamor-1}",
              --profiles, /opt/uuv/configs/dds/profiles.xml, --clock, realtime, --rate, "100",
              --output-dir, /recordings]
    environment:
      <<: *uuv-env
      UUV_SECURITY_IDENTITY: recorder   # uuv_bag's participant is named uuv_bag_record
    volumes:
      - ../configs:/opt/uuv/configs:ro
      - ${UUV_KEYSTORE:-../keystore}:/keystore:ro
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
    cap_add: [SYS_NICE]
    command: [uuv_thruster_driver, --domain, "${UUV_DOMAIN:-42}", --vehicle-id, "${UUV_VEHICLE_ID:-seamor-1}",
              --vehicle, /opt/uuv/configs/vehicles/seamor.yaml, --profiles, /opt/uuv/configs/dds/profiles.xml,
              --clock, realtime, --rate, "100",
              --backend, serial, --driver-config, /opt/uuv/configs/vehicle/driver.yaml, --device, /dev/ttyUSB0,
              --arm, --arm-delay, "2.0", --rt-priority, "70"]
    healthcheck:
      <<: *health
      test: [CMD, uuv-healthcheck, uuv_thruster_driver]

  depth_sensor:
    <<: *uuv
    profiles: [vehicle]
    devices:
      - "${UUV_SENSOR_DEVICE:-/dev/ttyUSB1}:/dev/ttyUSB1"
    group_add: [dialout]
    cap_add: [SYS_NICE]
    command: [uuv_depth_sensor, --domain, "${UUV_DOMAIN:-42}", --vehicle-id, "${UUV_VEHICLE_ID:-seamor-1}",
              --vehicle, /opt/uuv/configs/vehicles/seamor.yaml, --profiles, /opt/uuv/configs/dds/profiles.xml,
              --clock, realtime, --rate, "100",
              --backend, serial, --device, /dev/ttyUSB1, --sensor-config, /opt/uuv/configs/vehicle/depth_sensor.yaml,
              --rt-priority, "80"]
    healthcheck:
      <<: *health
      test: [CMD, uuv-healthcheck, uuv_depth_sensor]

  # ---- profile hil: the vehicle side against the emulated vehicle ------------------------
  # The emulator makes the ESC bridge and the pressure sensor as ptys of the HOST's devpts
  # (the host's /dev/ptmx mapped to /dev/uuv-ptmx, the host's /dev/pts mounted), so that the
  # driver's and the sensor's containers, which mount the same /dev/pts, can open the slaves;
  # the symlinks /hil/esc and /hil/pressure are in the shared volume hil-devices. Every
  # container runs as uid 10001: the slaves (mode 600) are theirs only. The driver and the
  # sensor start once the emulator is healthy (its devices exist). The driver's output as it
  # arrived on the ESC line: /recordings/hil_pwm.csv; the water (the plant's depth, velocity
  # and applied force at every 1 ms step, ~3 MB per minute), to judge the vehicle side
  # against: /recordings/hil_trace.csv.
  vehicle_emulator:
    <<: *uuv
    profiles: [hil]
    devices:
      - /dev/ptmx:/dev/uuv-ptmx
    volumes:
      - ../configs:/opt/uuv/configs:ro
      - /dev/pts:/dev/pts
      - hil-devices:/hil
      - recordings:/recordings
    command: [uuv_vehicle_emulator, --vehicle, /opt/uuv/configs/vehicles/seamor.yaml, --rate, "100",
              --driver-config, /opt/uuv/configs/vehicle/driver.yaml,
              --sensor-config, /opt/uuv/configs/vehicle/depth_sensor.yaml,
              --ptmx, /dev/uuv-ptmx, --esc-link, /hil/esc, --sensor-link, /hil/pressure,
              --pwm-log, /recordings/hil_pwm.csv, --trace, /recordings/hil_trace.csv]
    healthcheck:
      <<: *health
      interval: 2s
      start_period: 2s
      test: [CMD, uuv-healthcheck, uuv_vehicle_emulator]

  thruster_driver_hil:
    <<: *uuv
    profiles: [hil]
    depends_on:
      vehicle_emulator: {condition: service_healthy}
    cap_add: [SYS_NICE]
    volumes:
      - ../configs:/opt/uuv/configs:ro
      - ${UUV_KEYSTORE:-../keystore}:/keystore:ro
      - /dev/pts:/dev/pts
      - hil-devices:/hil:ro
    command: [uuv_thruster_driver, --domain, "${UUV_DOMAIN:-42}", --vehicle-id, "${UUV_VEHICLE_ID:-seamor-1}",
              --vehicle, /opt/uuv/configs/vehicles/seamor.yaml, --profiles, /opt/uuv/configs/dds/profiles.xml,
              --clock, realtime, --rate, "100",
              --backend, serial, --driver-config, /opt/uuv/configs/vehicle/driver.yaml, --device, /hil/esc,
              --arm, --arm-delay, "2.0", --rt-priority, "70"]
    healthcheck:
      <<: *health
      test: [CMD, uuv-healthcheck, uuv_thruster_driver]

  depth_sensor_hil:
    <<: *uuv
    profiles: [hil]
    depends_on:
      vehicle_emulator: {condition: service_healthy}
    cap_add: [SYS_NICE]
    volumes:
      - ../configs:/opt/uuv/configs:ro
      - ${UUV_KEYSTORE:-../keystore}:/keystore:ro
      - /dev/pts:/dev/pts
      - hil-devices:/hil:ro
    command: [uuv_depth_sensor, --domain, "${UUV_DOMAIN:-42}", --vehicle-id, "${UUV_VEHICLE_ID:-seamor-1}",
              --vehicle, /opt/uuv/configs/vehicles/seamor.yaml, --profiles, /opt/uuv/configs/dds/profiles.xml,
              --clock, realtime, --rate, "100",
              --backend, serial, --device, /hil/pressure, --sensor-config, /opt/uuv/configs/vehicle/depth_sensor.yaml,
              --rt-priority, "80"]
    healthcheck:
      <<: *health
      test: [CMD, uuv-healthcheck, uuv_depth_sensor]

volumes:
  recordings:
  hil-devices:
