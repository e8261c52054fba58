# The "true" machine and roads behind the synthetic measurements of studies/calibration-example.yaml
# (docs/calibration.md gives the commands that made the logs). The true values differ from the
# bundled vehicle file: the roads are half an ISO 8608 class rougher (Gd(n0) x 4^0.5), and two
# vehicle parameters are set on the command line of `lhdopt simulate` (--set seat.cz=1300
# --set traction.rms_force=5000).
name: calibration-truth
vehicle: ../vehicles/r1700g.yaml
ensemble:
  road_model: {coherence: rational, coherence_cutoff: 0.2}
  scenarios:
    - {name: haul_loaded, load_case: loaded_tramming, road: {gd_n0: 5.12e-4}, speed_kmh: 10, hours: 2.5}
    - {name: return_empty, load_case: empty, road: {gd_n0: 5.12e-4}, speed_kmh: 14, hours: 2.0}
simulation:
  duration: 120
  rate: 250            # enough for the 80 Hz band (upper edge 89 Hz < 125 Hz)
  road: {amplitudes: gaussian}   # a Gaussian road, so the logs scatter like measured ones
