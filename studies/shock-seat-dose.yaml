# The spinal dose as a design limit on the quarter car with a suspended seat
# (docs/optimization.md, "Time-domain verification and polish"): as shock-seat.yaml, but the
# seat must keep the ISO 2631-5 daily compressive stress Sd and the MTVV below limits instead of
# counting impacts. Neither has a frequency-domain estimate: the search minimizes A(8) without
# them, the time domain judges them and the polish enforces them.
# The road, speed and hours are those of shock-seat.yaml (assumptions: a rough site road).
name: shock-seat-dose
vehicle: vehicles/quarter-car-seat.yaml
ensemble:
  scenarios:
    - {name: site_road, load_case: empty, road: D, speed_kmh: 30, hours: 4}
design:
  - {param: seat.kz, lower: 2000, upper: 40000}    # N/m
  - {param: seat.cz, lower: 100, upper: 4000}      # N s/m
objectives: [a8]
constraints:
  - {name: spine, type: sd, limit: 0.25,
     source: "assumption: half of the 0.5 MPa below which ISO 2631-5 reads a low probability
       of an adverse health effect, a margin for the seeds and operators not simulated"}
  - {name: shocks, type: mtvv, limit: 0.9,
     source: "assumption: a 1 s running r.m.s. (seated-health factors) below 0.9 m/s^2"}
optimizer: {algorithm: slsqp, starts: 3, seed: 1, max_evaluations: 200}
simulation:
  end_stops:   # as shock-seat.yaml (its stops' provenance there)
    - {connection: seat, axis: z, stiffness: 1.2e5, damping: 1500, compression: 0.04, extension: 0.04}
time_domain:
  duration: 30
  seeds: [1, 2]
  verify: best
