# Carbody bounce of the IRICo DMU against the air springs' reservoir volume (0, 40 and 80 L),
# physical route (Table 1 via eq. 6). Run: railsim modes examples/irico_dmu_modes_reservoir.yaml --speed '120 km/h'
vehicle:
  extends: ../vehicles/irico_dmu_physical.yaml#vehicle
variants:
  Vr0L: {vehicle.secondary.air_spring.vertical.physical.reservoir_volume: 0 L}
  Vr40L: {vehicle.secondary.air_spring.vertical.physical.reservoir_volume: 40 L}
  Vr80L: {vehicle.secondary.air_spring.vertical.physical.reservoir_volume: 80 L}
