# BlueROV2 Heavy (Blue Robotics, 8-thruster frame) — heave parameters published by
#   M. von Benzon, F. F. Sorensen, E. Uth, J. Jouffroy, J. Liniger, S. Pedersen, "An
#   Open-Source Benchmark Simulator: Control of a BlueROV2 Underwater Robot", J. Mar. Sci.
#   Eng. 10(12), 1898, 2022 (Table of hydrodynamic parameters):
#     m = 13.5 kg, Z_wdot = -18.68 kg, Z_w|w| = -190 kg/m (linear Z_w = -33 kg/s),
#     displaced volume V = 0.0134 m^3: B - W = +2.7 N in sea water (rho 1028, g 9.82) but
#     -1.0 N in fresh water (rho 1000); net buoyancy taken as B - W = 2.0 N (slightly
#     positive, as trimmed in practice and as for the standard frame).
#   Checked: the paper exists as cited (doi 10.3390/jmse10121898); the numbers
#   match public BlueROV2 Heavy model configurations (MATLAB and YAML: m 13.5, V 0.0134,
#   Zw_a 18.68, Zw_l 33.0, Zw_q 190.0); the paper's table itself was not read here.
#   a = m - Z_wdot = 32.18 kg, b = -Z_w|w| = 190 kg/m, N = 2.0 N (Eq. 8 -> 9).
#   (The two published BlueROV2 heave drags, 37 and 190 kg/m, differ by 5x — the reason to
#   identify them on the vehicle.)
# Thrust: four vertical T200 (~51 N forward / ~40 N reverse each at 16 V), limits with margin.
# Not flown on a real vehicle here: a test vehicle of tests/ident and a commissioning guess.
# Depth-plane model a*z'' + b*z'|z'| + N = u + d  [Eqs. 6-9, 88]
model:
  a: 32.18
  b: 190.0
  N: 2.0

# Half-widths of the parameter intervals and disturbance bound |d| <= D (the seed's rule of
# Table 6.3: 20 % of a and b) — replace them by the ones uuv_ident derives.
uncertainty:
  delta_a: 6.4
  delta_b: 38.0
  delta_N: 0.0
  D: 5.0

# Designed constant thrusts in the descent convention [N] (u1 < N < u2; checked against the
# Ch. 5.2 margins by uuv_ident / uuv_design margins).
thrust:
  time_optimal:
    u1: -60.0
    u2: 60.0
  energy_saving:
    u1: 0.0
    u2: 40.0
  limits:
    low: -140.0
    high: 140.0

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
