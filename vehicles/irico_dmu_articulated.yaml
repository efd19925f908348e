# Three-car articulated DMU: the cars rest on shared Jacobs bogies between them (docs/vehicle.md,
# "Units of several cars"), the end cars on a conventional bogie at their outer end.
# ASSUMPTION: the seed paper describes one car on two bogies. The articulated unit below (its cars'
# lengths and masses, the Jacobs bogies' positions, the articulation joints) is assumed, each value with
# its reasoning; the bogies, wheelsets and suspension are the IRICo car's (vehicles/irico_dmu.yaml), the
# air springs' pressure following each one's load (the Jacobs bogies carry two carbody ends).
vehicle:
  extends: irico_dmu.yaml#vehicle
  name: IRICo DMU, three-car articulated unit
  source: "bogies and suspension: the IRICo car (vehicles/irico_dmu.yaml); articulated unit: assumptions stated per value"
  carbody:
    mass: 33000 kg                           # assumption: a ~19 m end car with a power pack (shorter than the 25 m IRICo car)
    inertia: [60e3 kg*m**2, 1.0e6 kg*m**2, 1.0e6 kg*m**2]  # assumption: m L^2 / 12 of a 19 m, 33 t body for pitch and yaw
  layout:                                    # car 1 (and, mirrored, car 3): front bogie 7.5 m ahead, Jacobs bogie 9 m behind
    bogies:
      - {x: 7.5 m, axles: [1.25 m, -1.25 m]}
      - {x: -9.0 m, axles: [1.25 m, -1.25 m]}  # shared with car 2 (its front bogie, 9 m ahead of its centre)
  unit:
    cars:
      - {}                                   # car 1: the end car above
      - name: intermediate car               # car 2: on the two Jacobs bogies only
        carbody:
          mass: 28000 kg                     # assumption: an 18 m trailer body without power pack
          inertia: [50e3 kg*m**2, 0.76e6 kg*m**2, 0.76e6 kg*m**2]  # assumption: m L^2 / 12 of 18 m, 28 t
        layout:
          bogies:
            - {x: 9.0 m, axles: [1.25 m, -1.25 m]}   # the Jacobs bogie shared with car 1
            - {x: -9.0 m, axles: [1.25 m, -1.25 m]}  # the Jacobs bogie shared with car 3
      - layout:                              # car 3: the end car, facing backwards
          bogies:
            - {x: 9.0 m, axles: [1.25 m, -1.25 m]}   # the Jacobs bogie shared with car 2
            - {x: -7.5 m, axles: [1.25 m, -1.25 m]}
    car_spacing: 18 m                        # carbody centre to centre = articulation to articulation of car 2
    articulation:                            # at each Jacobs bogie's centre, the secondary springs' top (0.95 m)
      stiffness: [50 MN/m, 50 MN/m, 50 MN/m]  # assumption: a spherical rubber-metal articulation bearing, stiff
      roll_stiffness: 5 MN*m/rad             # assumption: the articulation's anti-roll links (the rear car's end
                                             #   rests on the front car's through them)
      damping: [20 kN*s/m, 20 kN*s/m, 20 kN*s/m]   # assumption: the bearing's rubber (keeps the joint's ~20 Hz modes damped)
      rotational_damping: [0 N*m*s/rad, 100 kN*m*s/rad, 100 kN*m*s/rad]  # assumption: inter-car pitch and yaw
                                             #   dampers (a pair of 35 kN*s/m longitudinal dampers 1.2 m either side)
