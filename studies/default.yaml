# The bundled default study: an R1700G-class loader over one working day.
#
# Mine haul-road roughness is not standardised: the ISO 8608 classes below (B for a graded
# main drive, C for a production drive, D for the muck pile at the draw point) are assumptions,
# as are the speeds (within the machine's gear speeds, reference/r1700g.csv) and the hours
# (about 7 h of tramming and loading in a shift). Replace them with your mine's measurements.
# The machine's operating forces (traction and lateral wheel-force fluctuation, calibrated on
# measured LHDs over whole cycles) act in every scenario; a scenario may scale any of them with
# operating_forces: {NAME: multiplier} (e.g. {bucket: 1} at the draw point once the vehicle
# file gives the bucket's digging force an intensity; it is 0 there).
name: default
description: R1700G-class LHD, one shift of load-haul-dump cycles
vehicle: vehicles/r1700g.yaml
ensemble:
  road_model:
    coherence: rational       # left/right track coherence n_c^2 / (n^2 + n_c^2)
    coherence_cutoff: 0.2     # cycles/m, assumption (docs/study-format.md)
  scenarios:
    - {name: haul_loaded, load_case: loaded_tramming, road: C, speed_kmh: 10, hours: 2.5}
    - {name: return_empty, load_case: empty, road: C, speed_kmh: 14, hours: 2.0}
    - {name: main_drive_loaded, load_case: loaded_tramming, road: B, speed_kmh: 15, hours: 0.75}
    - {name: main_drive_empty, load_case: empty, road: B, speed_kmh: 20, hours: 0.75}
    - {name: draw_point, load_case: empty, road: D, speed_kmh: 4, hours: 1.0}

# Optimization (lhdopt optimize): the seat suspension (vertical and fore-aft) and the cab mounts
# of the machine above. With rolling tyres and the calibrated wheel forces the EU A(8) of this
# machine is set by the fore-aft axis (1.4 awx; so it is on five of the seven LHDs Eger et al.
# measured), so the seat's fore-aft isolator is a design variable beside its vertical spring and
# damper, and the Pareto axis is the isolator's travel (docs/optimization.md).
design:
  - {param: seat.kz, lower: 4000, upper: 80000, scale: log}        # N/m
  - {param: seat.cz, lower: 100, upper: 8000, scale: log}          # N s/m
  - {param: seat.kx, lower: 4000, upper: 200000, scale: log}       # N/m, fore-aft compliance
  - {param: seat.cx, lower: 100, upper: 8000, scale: log}          # N s/m
  - {param: cab_mount.kz, lower: 50000, upper: 3.0e6, scale: log}  # N/m, each of the 4 mounts
  - {param: cab_mount.cz, lower: 200, upper: 30000, scale: log}    # N s/m, each mount
objectives:
  - a8                                                  # EU highest-axis daily exposure A(8)
  - {metric: travel, connection: seat, direction: x, sigma: 3}   # Pareto axis: fore-aft travel
constraints:
  - {name: seat_travel, type: travel, connection: seat, direction: z, sigma: 3, fraction_of_stroke: 0.5}
  - {name: cab_mount_travel, type: travel, connection: cab_mount, direction: z, sigma: 3, limit: 0.012,
     source: "assumed +-12 mm working travel of an elastomeric cab mount"}
  - {name: seat_fore_aft_travel, type: travel, connection: seat, direction: x, sigma: 3, limit: 0.025,
     source: "assumed +-25 mm travel of a seat fore-aft isolator"}
  - {name: seat_out_of_4_8_hz, type: frequency_band, body: seat, direction: z, lower_hz: 4, upper_hz: 8}
  # what real parts deliver: a hydraulic seat damper, an elastomer mount, a mount's sag
  - {name: seat_damping, type: damping_ratio, connection: seat, direction: z, lower: 0.15, upper: 0.5,
     source: "adjustable hydraulic seat dampers: damping ratio about 0.15-0.5 (docs/optimization.md)"}
  - {name: cab_mount_damping, type: damping_ratio, connection: cab_mount, direction: z, upper: 0.3,
     source: "elastomer cab mounts: loss factor below about 0.6, damping ratio below about 0.3"}
  - {name: cab_mount_sag, type: static_deflection, connection: cab_mount, direction: z, limit: 0.015,
     source: "assumed 15 mm static sag an elastomer cab mount can carry"}
# Not constrained here: tyre lift-off (type tyre_lift_off) - neither the seat nor the cab mounts
# change the tyre loads; an axle suspension could (docs/optimization.md).
optimizer: {algorithm: slsqp, starts: 3, seed: 1, max_evaluations: 400, pareto_points: 15}
# Time-domain verification (docs/optimization.md): every design of the front simulated with the
# default end-stops (the seat's, at half its stroke) and tyre lift-off, in every scenario, one
# seed, 5 s each: the shock metrics (VDV(8), MTVV, ISO 2631-5 Dzd and Sd, end-stop impacts)
# beside the frequency-domain ones in pareto.csv. 5 s keep the run within a few times the
# search's time; a run this short pins down VDV and Dzd only roughly (lengthen `duration` and
# add `seeds` to judge a design).
time_domain: {duration: 5, verify: pareto}
