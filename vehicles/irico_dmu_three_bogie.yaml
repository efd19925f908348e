# IRICo DMU car on three two-axle bogies: a layout study (docs/vehicle.md, "Layout").
# ASSUMPTION: the seed paper's car has two bogies; a third under the carbody's centre (as under some
# long low-floor cars) is put here to show a layout the engineer brings. Same bogies, wheelsets and
# suspension as vehicles/irico_dmu.yaml, same carbody: on equal secondary springs each bogie carries a
# third of it (the air springs 73.2 kN each instead of 109.8 kN; their pressure follows the load).
vehicle:
  extends: irico_dmu.yaml#vehicle
  name: IRICo DMU (three bogies)
  source: "the IRICo car (vehicles/irico_dmu.yaml) with an assumed third bogie at the carbody's centre"
  layout:
    bogies:                                       # front to back; x of the bogie centre from the carbody's centre of gravity
      - {x: 9.5 m, axles: [1.25 m, -1.25 m]}      # the IRICo bogies: 19 m bogie centres, 2.5 m wheelbase
      - {x: 0 m, axles: [1.25 m, -1.25 m]}        # assumption: the third bogie under the centre of gravity
      - {x: -9.5 m, axles: [1.25 m, -1.25 m]}
