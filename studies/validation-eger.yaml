# Validation of the 3-D R1700G-class model against the seat vibration Eger et al. (2008) measured
# on seven underground LHDs (studies/validation/eger2008-seat-wbv.csv; results and discussion in
# docs/validation-eger.md).
#
# What is calibrated, on what: three fleet-wide unknowns, by studies/validation/eger_loo.py -
#  - the road roughness Gd(n0), on the seven machines' awz (weighted by 1/cv^2 in log space);
#  - the r.m.s. of the vehicle's two operating forces `traction` (5331 N) and `lateral` (3924 N),
#    on their awx and awy with that road; both are in vehicles/r1700g-3d.yaml.
# The same script leaves each machine out in turn and predicts it from the other six: those
# leave-one-out errors are the validation. Everything else is the vehicle file as it is.
#
# The operating point is fixed beforehand, not fitted: load case loaded_tramming (14 t, the
# maker's tramming payload, r1700g.csv), the longest steady part of a load-haul-dump cycle;
# 10 km/h, between second (8.3 km/h) and third gear (14.3 km/h); the default rational left/right
# coherence (n_c = 0.2 cycles/m, an assumption); 7 h, Eger et al.'s estimate of machine
# operation in an 8 h shift.
name: validation-eger
description: R1700G-class 3-D model on the road and operating forces calibrated on Eger et al.'s seven LHDs
vehicle: vehicles/r1700g-3d.yaml
ensemble:
  road_model:
    coherence: rational
    coherence_cutoff: 0.2
  scenarios:
    - name: fleet_haul_loaded
      load_case: loaded_tramming
      road: {gd_n0: 7.69716e-4, waviness: 2}
      speed_kmh: 10
      hours: 7
      operating_forces: {bucket: 0}
