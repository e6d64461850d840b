# BlueROV2 (Blue Robotics, standard 6-thruster frame) — heave parameters published by
#   C.-J. Wu, "6-DoF Modelling and Control of a Remotely Operated Vehicle", M.Eng. thesis,
#   Flinders University, 2018 (identified on the vehicle):
#     m = 11.5 kg, Z_wdot = -14.57 kg, Z_w|w| = -36.99 kg/m, W = 112.8 N, B = 114.8 N.
#   a = m - Z_wdot = 26.07 kg, b = -Z_w|w| = 36.99 kg/m, N = B - W = 2.0 N (Eq. 8 -> 9).
#   The thesis also has a linear term Z_w = -5.18 kg/s, which the seed's model has not (the
#   quadratic term dominates above ~0.15 m/s); uuv_ident lumps it into b and N.
#   Checked against the same values in the public Simulink model of the thesis'
#   group, github.com/OsloMet-OceanLab/BlueROV2 (BlueRov_m_script.m: m_t = 11.5, W = 112.8,
#   B = 114.8, Z_wdot = -14.57, Zw = -5.18, Zww = -36.99; docs/commissioning.md cites Wu 2018).
# Thrust: two vertical T200 (Blue Robotics datasheet at 16 V: ~51 N forward, ~40 N reverse
# each); the limits keep a margin for the battery sag. Not flown on a real vehicle here:
# the test vehicle of tests/ident (synthetic dives) and a starting guess for commissioning.
# Depth-plane model a*z'' + b*z'|z'| + N = u + d  [Eqs. 6-9, 88]
model:
  a: 26.07
  b: 36.99
  N: 2.0

# Half-widths of the parameter intervals and disturbance bound |d| <= D (the seed's rule of
# Table 6.3: 20 % of a and b) — replace them by the ones uuv_ident derives.
uncertainty:
  delta_a: 5.2
  delta_b: 7.4
  delta_N: 0.0
  D: 3.0

# Designed constant thrusts in the descent convention [N] (u1 < N < u2; checked against the
# Ch. 5.2 margins by uuv_ident / uuv_design margins).
thrust:
  time_optimal:
    u1: -30.0
    u2: 35.0
  energy_saving:
    u1: 0.0
    u2: 25.0
  limits:
    low: -70.0
    high: 70.0

# Sliding-mode controller [Eqs. 94, 103, 109]                               Table 6.4
controller:
  lambda: 5.0   # [1/s]   weight of the position error in s
  phi: 0.1      # [m/s]   boundary-layer thickness
  eta: 0.001    # [m/s^2] reaching-condition margin

# Desired trajectory [Eqs. 47-48]
trajectory:
  xi: 0.996            # lower edge of the critical-velocity band, in (0, 1)
  continuity: smooth   # smooth | paper (paper = Eqs. 49-54 exactly, with the velocity step)

# Optional: thruster power model P = coefficient * |u|^exponent [W] (momentum theory: 1.5).
# Not from the seed; used only to compare manoeuvres by number.
energy:
  coefficient: 0.5
  exponent: 1.5


operation:
  max_depth: 100.0
