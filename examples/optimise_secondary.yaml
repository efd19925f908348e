# Ride comfort against guiding forces: a Pareto front of the IRICo DMU car's secondary suspension on FRA
# class 5 at 120 km/h, the air springs from their physical data (eq. 6 of the seed paper). NSGA-II over the
# reservoir volume, the connecting pipe's diameter and the secondary lateral damper, for N_MV (worst floor
# point) and (sum Y)2m (worst wheelset), within every EN 14363 limit and with the air springs' compression
# under 40 mm. The car as written (40 L, 41.6 mm, 30 kN s/m) runs as the baseline.
# 4 generations of 8: 32 cases of 20 s, and the baseline.
# Run: railsim optimise examples/optimise_secondary.yaml -o results/optimise -j 2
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
  output: {plots: false}   # 33 cases: the tables of each case's report, without its plots
optimise:
  population: 8
  generations: 4
  seed: 1
  parameters:
    scenario.vehicle.secondary.air_spring.vertical.physical.reservoir_volume: {low: 20 L, high: 80 L}
    scenario.vehicle.secondary.air_spring.vertical.physical.pipe_diameter: {low: 25 mm, high: 60 mm}
    scenario.vehicle.secondary.lateral_damper: {low: 10 kN*s/m, high: 40 kN*s/m}
  objectives: [N_MV, sum_y_2m_p99_85_n]
  constraints:
    en14363: true
    channels:
      - {channel: "air_spring*_compression_z_m", max_abs: 40 mm}
  baseline: true
