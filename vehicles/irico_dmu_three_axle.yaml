# IRICo DMU car on two three-axle bogies: a layout study (docs/vehicle.md, "Layout").
# ASSUMPTION: the seed paper's car has two two-axle bogies; three-axle bogies (as under heavy power
# cars and Co-Co locomotives) are put here to show a layout the engineer brings. Same bogie frame,
# wheelsets, primary springs (per axlebox) and secondary suspension as vehicles/irico_dmu.yaml; the
# carbody, and so the air springs' 109.8 kN each, is unchanged. The axles' load falls to 48.4 kN per
# wheel (6 wheelsets: (carbody / 2 + bogie) / 3 + wheelset, per wheel).
vehicle:
  extends: irico_dmu.yaml#vehicle
  name: IRICo DMU (three-axle bogies)
  source: "the IRICo car (vehicles/irico_dmu.yaml) with an assumed layout of two three-axle bogies"
  layout:
    bogies:                                      # front to back; x of the bogie centre from the carbody's centre of gravity
      - {x: 9.5 m, axles: [1.5 m, 0 m, -1.5 m]}  # assumption: 3.0 m bogie wheelbase, 1.5 m between axles
      - {x: -9.5 m, axles: [1.5 m, 0 m, -1.5 m]}
