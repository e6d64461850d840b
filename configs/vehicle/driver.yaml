# uuv_thruster_driver --driver-config (common/config/include/uuv/config/driver_config.hpp).
# Two vertical Blue Robotics T200 thrusters on ESCs; heave force positive DOWN (+z).

# Force -> pulse width. APPROXIMATION of the T200's published performance chart at 16 V
# (shape read off the chart and rounded: about 5.25 kgf forward at 1900 us, 4.07 kgf reverse
# at 1100 us, +-25 us deadband); NOT the manufacturer's table — measure your thrusters.
thrust_curve:
  neutral: 1500              # [us] stop and arming signal
  deadband: [1475, 1525]     # [us] no thrust inside
  points:                    # [pulse_us, force_n]
    - [1100, -39.91]   # -4.07 kgf
    - [1150, -34.52]   # -3.52 kgf
    - [1200, -28.44]   # -2.90 kgf
    - [1250, -22.06]   # -2.25 kgf
    - [1300, -16.18]   # -1.65 kgf
    - [1350, -10.59]   # -1.08 kgf
    - [1400, -5.88]   # -0.60 kgf
    - [1450, -2.06]   # -0.21 kgf
    - [1550, 2.65]   # +0.27 kgf
    - [1600, 7.85]   # +0.80 kgf
    - [1650, 14.12]   # +1.44 kgf
    - [1700, 20.99]   # +2.14 kgf
    - [1750, 28.44]   # +2.90 kgf
    - [1800, 36.38]   # +3.71 kgf
    - [1850, 44.13]   # +4.50 kgf
    - [1900, 51.48]   # +5.25 kgf

# The vertical thrusters. direction +1: forward thrust pushes the vehicle down; -1: the
# thruster is mounted the other way round (forward pushes up). Equal weights share the heave
# force equally; limits default to the curve's extremes (+51.48 / -39.91 N).
# Heave capacity: down = 2 x 39.91 (stbd reverses) = 79.8 N, up = -79.8 N, i.e. less than
# the vehicle file's +-100 N: larger commands are saturated by the allocation (reported).
thrusters:
  - {name: heave_port, channel: 0, direction: 1, weight: 1.0}
  - {name: heave_stbd, channel: 1, direction: -1, weight: 1.0}

pwm:
  frequency: 50              # [Hz] (pca9685 output; ESCs accept 50-400 Hz)

serial:                      # --backend serial defaults (--device / --baud override)
  device: /dev/ttyUSB0
  baud: 115200

pca9685:                     # --backend pca9685 defaults (--device / --i2c-address override)
  device: /dev/i2c-1
  address: 0x40
  oscillator: 25000000       # [Hz] nominal; calibrate per board
