# IRICo DMU car with a motor bogie and a trailer bogie (docs/vehicle.md, "Layout"): bogies of two kinds
# under one car, as on many DMU cars (one powered bogie with its final drives, one trailer bogie).
# ASSUMPTION: the seed paper's car has two alike bogies. The front bogie below is given the parts of an
# assumed motor bogie; the rear keeps the IRICo car's bogie (vehicles/irico_dmu.yaml).
vehicle:
  extends: irico_dmu.yaml#vehicle
  name: IRICo DMU (motor and trailer bogie)
  source: "the IRICo car (vehicles/irico_dmu.yaml) with an assumed motor bogie in front"
  layout:
    bogies:
      - x: 9.5 m                          # the motor bogie
        axles: [1.25 m, -1.25 m]
        bogie:
          mass: 4200 kg                   # assumption: the frame with its two traction motors' share and reaction links
          inertia: [2600 kg*m**2, 2400 kg*m**2, 4700 kg*m**2]  # assumption: the trailer frame's scaled by the mass
        wheelset:
          mass: 1900 kg                   # assumption: with its axle-hung final drive (~500 kg)
          inertia: [1000 kg*m**2, 160 kg*m**2, 1000 kg*m**2]  # assumption
        primary:                          # per axlebox: assumption, stiffer longitudinally for the tractive effort
          stiffness: [15 MN/m, 5 MN/m, 1.0 MN/m]
          damping: [0 N*s/m, 0 N*s/m, 10 kN*s/m]
      - {x: -9.5 m, axles: [1.25 m, -1.25 m]}   # the IRICo car's bogie
