# IRICo DMU car with the physical-route air springs: Table 1 of the seed paper through eq. 6
# (vehicles/airsprings/irico_dmu_physical.yaml), for reservoir and pipe studies. Everything else
# as vehicles/irico_dmu.yaml.
vehicle:
  extends: irico_dmu.yaml#vehicle
  name: IRICo DMU (physical air springs)
  secondary:
    air_spring:
      extends: airsprings/irico_dmu_physical.yaml
      vertical: {lumped: null}           # drop the identified set that irico_dmu.yaml brings
