# A suspended seat on the textbook quarter car (quarter-car.yaml): the smallest vehicle on which
# the seat's end-stops, its travel and the operator's exposure trade against each other. Used by
# the shock-aware optimization tests (tests/test_shock_eval.c) and studies/shock-seat.yaml.
name: quarter-car-seat
description: >
  Quarter car (sprung 250 kg, unsprung 35 kg, suspension 16 kN/m and 1 kN s/m, tyre 160 kN/m)
  carrying a suspended seat of 100 kg (seat and operator) on 6 kN/m and 400 N s/m: seat bounce
  about 1.2 Hz, damping ratio about 0.26, +-40 mm of free travel.
source: >
  representative textbook quarter-car values (not a specific vehicle); the seat: assumption, a
  mechanical suspension seat of the size ISO 7096 tests (operator and suspended seat parts
  about 100 kg, 1.2 Hz, 80 mm stroke)
bodies:
  - name: seat
    mass: 100
    cg: [0, 0, 1.0]
    dofs: [z]
  - name: sprung
    mass: 250
    cg: [0, 0, 0.6]
    dofs: [z]
  - name: unsprung
    mass: 35
    cg: [0, 0, 0.3]
    dofs: [z]
connections:
  - name: seat
    a: seat
    b: sprung
    point: [0, 0, 0.8]
    axis: z
    k: 6000
    c: 400
    stroke: 0.08
  - name: suspension
    a: sprung
    b: unsprung
    point: [0, 0, 0.45]
    axis: z
    k: 16000
    c: 1000
    stroke: 0.16
  - name: tyre
    a: unsprung
    b: road
    point: [0, 0, 0]
    axis: z
    k: 160000
seat:
  body: seat
  point: [0, 0, 1.0]
  source: the seat body's acceleration is the seat-pad output
