# Two IRICo DMU cars coupled, their carbodies flexible (vehicles/irico_dmu_two_car_flexible.yaml), through the R 1200 m
# curve with 150 mm cant at 150 km/h: examples/irico_dmu_two_car_curve_r1200.yaml with flexible carbodies (readable contact).
scenario:
  vehicle: {extends: ../vehicles/irico_dmu_two_car_flexible.yaml#vehicle}
  track: {extends: ../tracks/curve_r1200_cant150.yaml#track}
  speed: 150 km/h
  duration: 36 s
  solver: {integrator: RK44, step: 1 ms}
  output: {sample_rate: 200 Hz}
