# uuv_depth_sensor --sensor-config (common/config/include/uuv/config/sensor_config.hpp). SI units.
# Pressure -> depth: z = (p - surface_pressure) / (density * gravity), z positive down.
fluid:
  density: 1025.0            # [kg/m^3] sea water (fresh water ~997)
  gravity: 9.80665           # [m/s^2]
  surface_pressure: 101325.0 # [Pa] absolute; measure it at the surface before the dive

sensor:                      # e.g. a 30 bar absolute sensor (MS5837-30BA class)
  min_pressure: 80000.0      # [Pa] readings outside [min, max] are out of range
  max_pressure: 3000000.0    # [Pa]
  dropout_timeout: 0.5       # [s] no valid reading this long = dropout (states stop)
  recover_readings: 3        # consecutive valid readings that end a dropout

kalman:                      # uuv::vehicle::DepthFilter
  measurement_sigma: 0.003   # [m] one reading (30 Pa of sensor noise ~ 3 mm)
  # Prediction with the vehicle model a z'' + b z'|z'| + N = u + d [Eq. 88] (a, b, N of the
  # vehicle file) and the applied force (uuv/thrust_command gated by uuv/thruster_status),
  # while that force is known; constant acceleration (white jerk) otherwise.
  prediction: model          # model | constant-acceleration (never uses the force)
  accel_psd: 0.001           # [m^2/s^3] white acceleration on the model (thrust ripple, PWM steps, latency)
  bias_psd: 0.01             # [m^2/s^5] random walk of the unmodelled acceleration d/a (currents, a/b/N errors)
  force_timeout: 0.5         # [s] a force not renewed for this long is unknown
  status_timeout: 0.35       # [s] no uuv/thruster_status for this long: the force is unknown
  jerk_psd: 0.02             # [m^2/s^5] constant acceleration: process noise q (tuned on dive_pressure.csv)
  initial_velocity_sigma: 0.5  # [m/s]
  initial_accel_sigma: 0.5     # [m/s^2]
