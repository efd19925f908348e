# Two IRICo DMU cars coupled, their carbodies flexible (vehicles/irico_dmu_two_car_flexible.yaml), at 120 km/h over
# tangent track with FRA class 5 irregularities: examples/irico_dmu_two_car_tangent_fra5.yaml with flexible carbodies.
# The track is 2.2 km long instead of 2.1 km (the run needs the unit's length twice beyond the 2 km run), so its
# irregularities are another realisation of the same spectra.
scenario:
  vehicle: {extends: ../vehicles/irico_dmu_two_car_flexible.yaml#vehicle}
  track: {extends: ../tracks/tangent_fra5.yaml#track, length: 2.2 km}
  speed: 120 km/h
  duration: 60 s
  solver: {integrator: RK44, step: 1 ms}
  output: {sample_rate: 200 Hz}
  comfort_points_lateral_offset: 1 m   # EN 12299 floor points of each car above its bogie centres, 1 m off the centreline
