# Commissioning excitation mission: fly it, record it (uuv_bag record), then
#   uuv_ident RECORDING.mcap --vehicle-id ID --vehicle GUESS.yaml -o IDENTIFIED.yaml
# identifies a, b and N (docs/commissioning.md). Loaded by uuv::config::load_mission.
#
# Only the existing leg types, inside the safe band 1-8 m (start at the surface), with the
# normal failsafes of every mission (timeouts, the controller's watchdogs). What each leg
# gives the estimator (a z'' + b z'|z'| + N = u, Eq. 88):
#   holds (3-4 s)                         u = N: the net buoyancy from the hover thrust
#   time-optimal legs (2 <-> 8 m)         bang-bang thrust: hard accelerations and brakes
#                                         (a), cruise near v_m (b at the top speed)
#   timed legs (slow, several speeds)     steady descents/ascents at 0.3-0.6 m/s: b and N
#                                         separated by speed (drag ~ v^2, buoyancy constant)
#   energy-saving legs                    the EST ascent floats up with u = 0 at sqrt(N/b):
#                                         b and N with no thrust at all; the EST descent
#                                         cruises at its own speed
# ~2 minutes of flight for the seed's vehicle. Tested: tests/ident (IdentMission.*) flies
# exactly this file with uuv::core for the Seamor, the BlueROV2 and the BlueROV2 Heavy with
# the Bar30-class sensor model and identifies a, b within 5 % and N within max(0.3 N, 10 %).
name: identify

defaults:
  hold: 3.0         # [s]
  tolerance: 0.3    # [m] wide: flown with a guess, a hold settles off its target when the guessed N
                    # is wrong (the BlueROV2 with the Seamor's N = 6 N: 0.11 m below); the
                    # estimator needs the motion, not the arrival
  timeout: 20.0     # [s]

legs:
  - {depth: 2.0, mode: time-optimal, hold: 4.0}    # leave the surface, hover
  - {depth: 8.0, mode: timed, arrival_time: 20.0}  # slow steady descent (~0.3 m/s)
  - {depth: 2.0, mode: timed, arrival_time: 12.0}  # steady ascent (~0.5 m/s)
  - {depth: 8.0, mode: time-optimal, hold: 4.0}    # hard acceleration, cruise, hard brake
  - {depth: 2.0, mode: time-optimal, hold: 4.0}    # the same upwards
  - {depth: 6.0, mode: timed, arrival_time: 9.0}   # medium descent (~0.45 m/s)
  - {depth: 3.0, mode: energy-saving}              # EST ascent: floats up with u = 0
  - {depth: 8.0, mode: energy-saving}              # EST descent
  - {depth: 4.0, mode: time-optimal}               # short time-optimal ascent (Plan II)
  - {depth: 1.0, mode: timed, arrival_time: 10.0}  # back up to the band's top, then done
