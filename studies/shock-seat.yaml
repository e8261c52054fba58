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
# A demonstration, not a seat to buy: the spring's lower bound (2 kN/m with 100 kg: 0.71 Hz and
# 0.49 m of static sag on a mechanical spring) is below what commercial suspension seats offer
# (about 1-1.5 Hz; an air seat re-levels its sag), and the optimum sits on it.
design:
  - {param: seat.kz, lower: 2000, upper: 40000}    # N/m, demonstration bound (above)
  - {param: seat.cz, lower: 100, upper: 4000}      # N s/m
objectives: [a8]
constraints:
  - {name: seat_end_stops, type: end_stop_impacts, connection: seat, limit: 2000,
     source: "demonstration value: about one impact every 7 s of driving, far more than a
       seat should take; a real limit is near zero"}
optimizer: {algorithm: slsqp, starts: 3, seed: 1, max_evaluations: 200}
simulation:
  # the seat's rubber bump stops, +-40 mm from mid-stroke (half the 80 mm stroke); stiffness 20
  # x the baseline seat spring (6 kN/m), as the simulation's default stop; damping an
  # assumption, 0.22 of critical for the 100 kg seat on the stop (1500 = 0.22 x 2 sqrt(1.2e5 x 100))
  end_stops:
    - {connection: seat, axis: z, stiffness: 1.2e5, damping: 1500, compression: 0.04, extension: 0.04}
time_domain:
  duration: 30
  seeds: [1, 2]
  verify: pareto
  polish: {max_evaluations: 30}
