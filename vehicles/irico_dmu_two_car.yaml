# Two IRICo DMU cars coupled in a row: a unit of identical cars (docs/vehicle.md, "Units of several cars").
# ASSUMPTION: the seed paper describes one car; the unit, its coupler and its gangway dampers below are
# assumed values for a DMU with semi-permanent bar couplers between its cars. Each car is exactly
# vehicles/irico_dmu.yaml (same bodies, running gear and suspension).
vehicle:
  extends: irico_dmu.yaml#vehicle
  name: IRICo DMU, two-car unit
  source: "two IRICo cars (vehicles/irico_dmu.yaml); unit, coupler and gangway dampers: assumptions stated per value"
  unit:
    cars: 2
    car_spacing: 24.5 m            # assumption: carbody centre to centre of a ~24.5 m car over couplers
                                   #   (19 m bogie centres, 2.5 m bogie wheelbase: 1.5 m from each outer axle
                                   #   to the car's end)
    coupler:                       # between the carbodies, along x, at their centre-of-gravity height, midway
      slack: 5 mm                  # assumption: free play of a semi-permanent bar coupler's joints (a few mm;
                                   #   Iwnicki (ed.), Handbook of Railway Vehicle Dynamics, 2006: couplers and draft gear)
      stiffness:                   # assumption: rubber draft gear beyond the slack, progressive, alike in buff and draw
        displacement: [0 mm, 20 mm, 40 mm]
        force: [0 kN, 200 kN, 800 kN]   # 10 MN/m, then 30 MN/m
      damping: 50 kN*s/m           # assumption: the draft gear's dissipation as a linear damper
    gangway_damper:                # between the carbody ends, at the coupler's point
      lateral: 20 kN*s/m           # assumption: an inter-car lateral damper
      yaw: 100 kN*m*s/rad          # assumption: a pair of 35 kN*s/m longitudinal dampers 1.2 m either side (2 c b^2)
