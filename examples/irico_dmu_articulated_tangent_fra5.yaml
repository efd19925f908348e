# The three-car articulated DMU on Jacobs bogies (vehicles/irico_dmu_articulated.yaml) at 120 km/h over tangent
# track with FRA class 5 irregularities: the reference run's scenario (examples/irico_dmu_tangent_fra5.yaml) for an
# articulated unit. The track is 2.3 km long (the run needs the unit's length twice beyond the 2 km run), so its
# irregularities are another realisation of the same spectra.
scenario:
  vehicle: {extends: ../vehicles/irico_dmu_articulated.yaml#vehicle}
  track: {extends: ../tracks/tangent_fra5.yaml#track, length: 2.3 km}
  speed: 120 km/h
  duration: 60 s
  solver: {integrator: RK44, step: 1 ms}
  output: {sample_rate: 200 Hz}
  comfort_points_lateral_offset: 1 m   # EN 12299 floor points of each car above its bogie centres, 1 m off the centreline
