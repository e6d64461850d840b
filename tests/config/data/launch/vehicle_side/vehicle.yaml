# Test fixture: a vehicle-side launch (no mission, no stop_when), paths into the parent dir.
domain_id: 0
vehicle_id: v
vehicle: ../vehicle.yaml
profiles: ../profiles.xml
clock: realtime
control_rate_hz: 100
security: {mode: required, keystore: keystore}  # a vehicle launch must say
services:
  - {name: thruster_driver, exec: uuv_thruster_driver, args: [--vehicle, "${vehicle}"]}
