# Two IRICo DMU cars coupled in a row (vehicles/irico_dmu_two_car.yaml), each with the flexible carbody of
# vehicles/irico_dmu_flexible.yaml (docs/vehicle.md, "Flexible carbody" and "Units of several cars").
# ASSUMPTION: the flexible carbody's values are the assumptions stated in vehicles/irico_dmu_flexible.yaml.
vehicle:
  extends: irico_dmu_two_car.yaml#vehicle
  name: IRICo DMU, two-car unit (flexible carbodies)
  source: "two IRICo cars (vehicles/irico_dmu_two_car.yaml) with the flexible carbody of vehicles/irico_dmu_flexible.yaml"
  carbody:
    flexible:                              # as vehicles/irico_dmu_flexible.yaml (its assumptions stated there)
      source: "assumptions: first bending 8-12 Hz is typical of long passenger carbodies (Zhou, Goodall, Ren and Zhang, Proc. IMechE F 223 (2009))"
      length: 24 m
      vertical_bending: {frequency: 10 Hz, damping_ratio: 0.02}
      lateral_bending: {frequency: 14 Hz, damping_ratio: 0.02}
      torsion: {frequency: 12 Hz, damping_ratio: 0.02}
