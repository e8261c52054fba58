# Shock-aware seat design on the quarter car with a suspended seat (docs/optimization.md,
# "Time-domain verification and polish"): the seat's spring and damper minimize the daily
# exposure A(8) while the seat may hit its end-stops at most `limit` times a day. The search
# uses the frequency-domain (Rice) estimate of the impacts; the front is then simulated with the
# seat's end-stops and the best design polished in the time domain.
# The road, speed and hours are assumptions chosen so that the seat uses its stroke: a rough
# (ISO 8608 class D) site road at 30 km/h for 4 h a day.
name: shock-seat
vehicle: vehicles/quarter-car-seat.yaml
ensemble:
  scenarios:
    - {name: site_road, load_case: empty, road: D, speed_kmh: 30, hours: 4}
design:
  - {param: seat.kz, lower: 2000, upper: 40000}    # N/m
  - {param: seat.cz, lower: 100, upper: 4000}      # N s/m
objectives: [a8]
constraints:
  - {name: seat_end_stops, type: end_stop_impacts, connection: seat, limit: 2000,
     source: "assumption: about one impact every 7 s of driving is tolerated"}
optimizer: {algorithm: slsqp, starts: 3, seed: 1, max_evaluations: 200}
simulation:
  end_stops:   # the seat's rubber bump stops, +-40 mm from mid-stroke (half the 80 mm stroke)
    - {connection: seat, axis: z, stiffness: 1.2e5, damping: 1500, compression: 0.04, extension: 0.04}
time_domain:
  duration: 30
  seeds: [1, 2]
  verify: pareto
  polish: {max_evaluations: 30}
