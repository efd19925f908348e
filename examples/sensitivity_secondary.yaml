# Which secondary-suspension value matters most for ride comfort and running safety? Morris screening of the
# IRICo DMU car on FRA class 5 at 120 km/h, the air springs from their physical data (eq. 6 of the seed paper):
# the reservoir volume, the connecting pipe's diameter and the secondary lateral damper, each over a range an
# engineer might choose. 4 trajectories of 4 cases: 16 cases of 20 s.
# Run: railsim sensitivity examples/sensitivity_secondary.yaml -o results/sensitivity -j 2
scenario:
  vehicle:
    extends: ../vehicles/irico_dmu.yaml#vehicle
    secondary:
      air_spring:
        extends: ../vehicles/airsprings/irico_dmu_physical.yaml
        vertical: {lumped: null, physical: {pipe_area: null, pipe_diameter: 41.6 mm}}
  track: {extends: ../tracks/tangent_fra5.yaml#track}
  speed: 120 km/h
  duration: 20 s
  output: {plots: false}   # 16 cases: the tables of each case's report, without its plots
sensitivity:
  method: morris
  samples: 4
  levels: 4
  seed: 1
  parameters:
    scenario.vehicle.secondary.air_spring.vertical.physical.reservoir_volume: {low: 20 L, high: 80 L}
    scenario.vehicle.secondary.air_spring.vertical.physical.pipe_diameter: {low: 25 mm, high: 60 mm}
    scenario.vehicle.secondary.lateral_damper: {low: 10 kN*s/m, high: 40 kN*s/m}
  outputs: [N_MV, Wz_vertical, Wz_lateral, y_over_q_2m_p99_85, sum_y_2m_p99_85_n]
