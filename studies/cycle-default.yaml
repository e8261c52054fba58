# One load-haul-dump cycle of the R1700G-class loader of default.yaml, in the time domain:
#   lhdopt simulate cycle-default.yaml --scenario lhd_cycle --out cycle-out
# The scenarios are those of default.yaml (the stationary view of the same shift); the cycle
# below strings the work together as the operator does it, with the shocks a stationary
# spectrum cannot hold: the stall in the muck pile, shuttle reversals, braking, potholes and
# rocks. Every duration, speed, road event and pulse is an assumption for a ramp-free
# tramming distance of about 230 m each way (replace them with a time study of your mine);
# speeds are within the machine's gears (reference/r1700g.csv: forward 4.7 / 8.3 / 14.3 km/h
# in gears 1-3, reverse 5.4 / 9.4 km/h in gears 1-2). A braking or traction pulse changes the
# speed by deceleration x (duration - rise): each is sized to the speed change at its place
# (to or from standstill at the phase's speed). Loading is short here (two settling passes);
# a real fill often takes several passes.
name: cycle-default
description: R1700G-class LHD, one load-haul-dump cycle in the time domain
vehicle: vehicles/r1700g.yaml
ensemble:
  road_model:
    coherence: rational       # as default.yaml
    coherence_cutoff: 0.2     # cycles/m, assumption (docs/study-format.md)
  scenarios:
    - {name: haul_loaded, load_case: loaded_tramming, road: C, speed_kmh: 10, hours: 2.5}
    - {name: return_empty, load_case: empty, road: C, speed_kmh: 14, hours: 2.0}
    - {name: main_drive_loaded, load_case: loaded_tramming, road: B, speed_kmh: 15, hours: 0.75}
    - {name: main_drive_empty, load_case: empty, road: B, speed_kmh: 20, hours: 0.75}
    - {name: draw_point, load_case: empty, road: D, speed_kmh: 4, hours: 1.0}

cycles:
  - name: lhd_cycle
    hours: 7.0                # the shift's 7 h of tramming and loading (default.yaml's sum)
    road: C                   # production drive (assumption, as default.yaml)
    phases:
      # at the draw point: the machine drives into the pile in first gear and stalls there
      - name: enter_pile
        duration: 6
        load_case: empty
        speed_kmh: 4.7        # first gear (r1700g.csv)
        road: D               # broken rock at the draw point (assumption, as default.yaml)
        braking: {deceleration: -1.0, start: 0.0, duration: 1.8, rise: 0.5}  # pulling away: 1.3 m/s
        bucket_entry:         # the pile stops the bucket: rearward force at the bucket, the
          force: 90000        # tyres push with the same force (N; assumption: two thirds of
          start: 4.0          # the traction limit 0.35-0.4 x 38.5 t empty mass (r1700g.csv)
          duration: 2.0       # x g = 130-150 kN, a wet broken-rock floor; a dry rock floor
          rise: 0.5           # grips better, so the force is on the low side)
      - name: dig
        duration: 12          # the last settling pass at 7 s rings down before the load case changes
        load_case: empty
        speed_kmh: 0          # standing: the bucket is crowded and racked back
        operating_forces: {traction: 0, lateral: 0}   # no tramming fluctuation while standing
        bucket_entry: {force: 60000, start: 0.0, duration: 5.0, rise: 1.0}  # crowding, assumption
        bucket:               # rock settling in the bucket as it is racked back (assumption)
          mass_per_pass: 1500   # kg, about a tenth of the 14 t payload (r1700g.csv)
          drop_height: 0.2      # m, rock sliding back into the racked bucket
          contact_time: 0.1     # s, as simulation.bucket's default (docs/simulation.md)
          passes: 2
          first: 5.5
          interval: 1.5
      # the payload is in: the load case changes quasi-statically at the boundary
      - name: reverse_out
        duration: 10
        load_case: loaded_tramming
        speed_kmh: 5.4        # reverse first gear (r1700g.csv)
        road: D
        braking:              # shuttle reversal: pulling away in reverse accelerates the
          - {deceleration: 1.0, start: 0.0, duration: 2.0, rise: 0.5}    # machine rearward,
          - {deceleration: -1.0, start: 8.1, duration: 1.9, rise: 0.4}   # braking it: 1.5 m/s
      - name: haul_loaded
        duration: 75
        load_case: loaded_tramming
        speed_kmh: 10
        braking: {deceleration: -1.0, start: 0.0, duration: 3.3, rise: 0.5}  # pulling away: 2.8 m/s
        events:
          # potholes and spilled rocks (assumptions), written as the profile a tyre's centre
          # follows: a 26.5R25 (1.75 m, r1700g.yaml) bridges a short hole and rides up a rock
          # over about half its contact patch, so the lengths are the holes' and rocks' own
          # plus about 0.5 m, and a pothole is felt shallower than it is deep
          - {shape: half_sine, height: -0.03, length: 1.5, track: both,
             spacing: {distribution: exponential, mean: 50}}
          - {shape: ramp, height: 0.05, length: 0.8, track: left,
             spacing: {distribution: uniform, mean: 100}}
      - name: brake_to_dump
        duration: 4
        load_case: loaded_tramming
        speed_kmh: 5
        braking: {deceleration: 1.4, start: 0.5, duration: 2.5, rise: 0.5}  # from 10 km/h: 2.8 m/s
      - name: dump
        duration: 10
        load_case: loaded_tramming
        speed_kmh: 0
        operating_forces: {traction: 0, lateral: 0}
      # the bucket is empty: the load case changes quasi-statically at the boundary
      - name: return_empty
        duration: 60
        load_case: empty
        speed_kmh: 14
        braking:
          - {deceleration: -1.0, start: 0.0, duration: 4.4, rise: 0.5}   # pulling away: 3.9 m/s
          - {deceleration: 1.55, start: 56.0, duration: 3.0, rise: 0.5}  # braking at the pile
        events:
          - {shape: half_sine, height: -0.03, length: 1.5, track: both,
             spacing: {distribution: exponential, mean: 50}}
          - {shape: ramp, height: 0.05, length: 0.8, track: right,
             spacing: {distribution: uniform, mean: 100}}
