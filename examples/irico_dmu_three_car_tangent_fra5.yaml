# The three-car DMU of two IRICo motor cars and a trailer (vehicles/irico_dmu_three_car.yaml) at 120 km/h over
# tangent track with FRA class 5 irregularities: the reference run's scenario (examples/irico_dmu_tangent_fra5.yaml)
# for a unit of cars of different kinds. The track is 2.3 km long (the run needs the unit's length twice beyond
# the 2 km run), so its irregularities are another realisation of the same spectra.
scenario:
  vehicle: {extends: ../vehicles/irico_dmu_three_car.yaml#vehicle}
  track: {extends: ../tracks/tangent_fra5.yaml#track, length: 2.3 km}
  speed: 120 km/h
  duration: 60 s
  solver: {integrator: RK44, step: 1 ms}
  output: {sample_rate: 200 Hz}
  comfort_points_lateral_offset: 1 m   # EN 12299 floor points of each car above its bogie centres, 1 m off the centreline
