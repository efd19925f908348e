# Three-car DMU: two IRICo driving motor cars with an intermediate trailer between them, coupled in a row
# (docs/vehicle.md, "Units of several cars"): a unit of cars of different kinds.
# ASSUMPTION: the seed paper describes one car. The trailer, the unit, its couplers and its gangway
# dampers below are assumed values, each with its reasoning.
vehicle:
  extends: irico_dmu.yaml#vehicle
  name: IRICo DMU, three-car unit (DM + T + DM)
  source: "driving motor cars: the IRICo car (vehicles/irico_dmu.yaml); trailer, unit, couplers, gangway dampers: assumptions stated per value"
  unit:
    cars:
      - {}                                   # car 1: the IRICo car as described (driving motor car, power pack under the floor)
      - name: IRICo DMU trailer              # car 2: an intermediate trailer
        carbody:
          mass: 36000 kg                     # assumption: the motor car's 44.77 t less a ~9 t power pack, fuel and radiators
          inertia: [65e3 kg*m**2, 1.65e6 kg*m**2, 1.65e6 kg*m**2]  # assumption: the motor car's scaled by the mass
        bogie:
          mass: 2500 kg                      # assumption: a trailer bogie, no final drives
          inertia: [1700 kg*m**2, 1500 kg*m**2, 2900 kg*m**2]  # assumption: the motor bogie's scaled by the mass
      - {}                                   # car 3: the IRICo car again (facing the other way, alike both ways)
    car_spacing: 24.5 m                      # assumption: as vehicles/irico_dmu_two_car.yaml
    coupler:                                 # as vehicles/irico_dmu_two_car.yaml (assumptions stated there)
      slack: 5 mm
      stiffness:
        displacement: [0 mm, 20 mm, 40 mm]
        force: [0 kN, 200 kN, 800 kN]
      damping: 50 kN*s/m
    gangway_damper: {lateral: 20 kN*s/m, yaw: 100 kN*m*s/rad}  # as vehicles/irico_dmu_two_car.yaml
