# Example seat retrofit (lhdopt retrofit) for the R1700G-class loader of the default study:
# which seat suspension to fit, from a catalogue and as a continuous optimum, keeping 3 sigma
# of seat travel within half the stroke. The catalogue entries are illustrative generic seat
# classes (stiffness and damping from a stated natural frequency and damping ratio with the
# 121 kg seated mass; one fitted to a vendor-style transmissibility curve measured with 98 kg,
# seats/README.md), not manufacturers' data. Every seat is judged for operators of 55, 75 and
# 98 kg (the default population). On this machine the fore-aft axis sets the EU A(8): a softer
# vertical suspension alone barely moves it, stiffening the seat's fore-aft compliance (moving
# its 4 Hz resonance up) does.
name: retrofit-seat
vehicle: vehicles/r1700g.yaml
ensemble:
  scenarios:
    - {name: haul_loaded, load_case: loaded_tramming, road: C, speed_kmh: 10, hours: 2.5}
    - {name: return_empty, load_case: empty, road: C, speed_kmh: 14, hours: 2.0}
    - {name: main_drive_loaded, load_case: loaded_tramming, road: B, speed_kmh: 15, hours: 0.75}
    - {name: main_drive_empty, load_case: empty, road: B, speed_kmh: 20, hours: 0.75}
    - {name: draw_point, load_case: empty, road: D, speed_kmh: 4, hours: 1.0, seat_isolators: locked}
retrofit:
  seat: seat
  sigma: 3
  fraction_of_stroke: 0.5
  catalogue:
    - {name: "mechanical, 2.2 Hz, zeta 0.3", natural_frequency_hz: 2.2, damping_ratio: 0.3,
       mass_kg: 121, stroke: 0.08}
    - {name: "mechanical, 1.6 Hz, zeta 0.35", natural_frequency_hz: 1.6, damping_ratio: 0.35,
       mass_kg: 121, stroke: 0.10}
    - {name: "air, 1.2 Hz, zeta 0.3", type: air, natural_frequency_hz: 1.2, damping_ratio: 0.3,
       mass_kg: 121, stroke: 0.12}
    - {name: "air, 1.0 Hz, zeta 0.45", type: air, natural_frequency_hz: 1.0, damping_ratio: 0.45,
       mass_kg: 121, stroke: 0.14}
    - {name: "air 1.2 Hz + stiff fore-aft", type: air, kz: 6879, cz: 547, mass_kg: 121,
       kx: 190000, cx: 6000, stroke: 0.12}
    - {name: "air 1.2 Hz + stiff fore-aft and lateral", type: air, kz: 6879, cz: 547,
       mass_kg: 121, kx: 190000, cx: 6000, ky: 190000, cy: 6000, stroke: 0.12}
    # a soft fore-aft isolator (1.5 Hz, zeta 0.4 with 121 kg), free everywhere or locked while
    # loading at the draw point (seat_isolators: locked there): the lock's cost on the day
    - {name: "air 1.2 Hz + soft fore-aft isolator", type: air, kz: 6879, cz: 547, mass_kg: 121,
       kx: 10750, cx: 910, stroke: 0.12}
    - {name: "air 1.2 Hz + soft fore-aft isolator, lockable", type: air, kz: 6879, cz: 547,
       mass_kg: 121, kx: 10750, cx: 910, stroke: 0.12, lockable: true}
    # rates fitted to a transmissibility curve measured with a 98 kg test mass
    - {name: "air, vendor curve", type: air, transmissibility: seats/air-seat.csv, mass_kg: 98,
       stroke: 0.12, source: "illustrative curve of a suspension-and-cushion model, not a
       manufacturer's measurement (seats/README.md)"}
  # kx, cx (ky, cy): the seat's fore-aft (lateral) compliance; fore-aft sets the EU highest
  # axis (1.4 awx) here, lateral the next one
  continuous: {kz: [3000, 60000], cz: [100, 5000], kx: [20000, 200000], cx: [200, 8000]}
