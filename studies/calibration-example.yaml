# Calibration example (lhdopt calibrate, docs/calibration.md): the R1700G-class loader of the
# default study fitted to two synthetic seat-pad logs. The logs were made by `lhdopt simulate`
# from studies/calibration/truth.yaml with stated true values (roads half a class rougher than
# class C, seat.cz 1300 N s/m, traction.rms_force 5000 N); the fit should recover them within
# its standard errors. The ensemble below is what the engineer believes before calibrating:
# class C roads and the vehicle file's parameters.
name: calibration-example
description: R1700G-class LHD calibrated on synthetic seat-pad logs
vehicle: vehicles/r1700g.yaml
ensemble:
  road_model: {coherence: rational, coherence_cutoff: 0.2}
  scenarios:
    - {name: haul_loaded, load_case: loaded_tramming, road: C, speed_kmh: 10, hours: 2.5}
    - {name: return_empty, load_case: empty, road: C, speed_kmh: 14, hours: 2.0}
calibration:
  parameters:
    - {param: road.class_offset, lower: -2, upper: 2}
    - {param: seat.cz, lower: 200, upper: 5000, scale: log}              # N s/m
    - {param: traction.rms_force, lower: 500, upper: 30000, scale: log}  # N
  targets:
    - {scenario: haul_loaded, log: calibration/haul_loaded.csv}    # 120 s at 250 Hz
    - {scenario: return_empty, log: calibration/return_empty.csv}  # 120 s at 250 Hz
  starts: 2
  seed: 1
# After calibrating, the seat design problem of the default study on the calibrated machine:
# `lhdopt optimize` runs DIR/calibrated-study.yaml as it is.
design:
  - {param: seat.kz, lower: 4000, upper: 80000, scale: log}        # N/m
  - {param: seat.cz, lower: 100, upper: 8000, scale: log}          # N s/m
objectives:
  - a8
constraints:
  - {name: seat_travel, type: travel, connection: seat, direction: z, sigma: 3,
     fraction_of_stroke: 0.5}
optimizer: {algorithm: slsqp, starts: 1, seed: 1, max_evaluations: 60}
