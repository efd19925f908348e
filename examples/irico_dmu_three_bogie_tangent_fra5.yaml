# The IRICo DMU car on three bogies (an assumed layout: vehicles/irico_dmu_three_bogie.yaml) at
# 120 km/h over tangent track with FRA class 5 irregularities: the reference run's scenario
# (examples/irico_dmu_tangent_fra5.yaml) with another running gear, for comparison.
scenario:
  vehicle: {extends: ../vehicles/irico_dmu_three_bogie.yaml#vehicle}
  track: {extends: ../tracks/tangent_fra5.yaml#track}
  speed: 120 km/h
  duration: 60 s
  solver: {integrator: RK44, step: 1 ms}
  output: {sample_rate: 200 Hz}
  comfort_points_lateral_offset: 1 m   # EN 12299 floor points above the front and rear bogie centres, 1 m off the centreline
