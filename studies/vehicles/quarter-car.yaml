# Textbook 2-DOF quarter car: sprung mass on a linear suspension, unsprung mass on a linear tyre.
# Units SI (kg, m, N/m, N s/m). Used as the reference problem for the closed-form tests
# (Gobbi & Mastinu 2001: no tyre damping; tests/test_response.c).
name: quarter-car
description: >
  Passenger-car quarter car with representative textbook values: sprung 250 kg, unsprung 35 kg,
  suspension 16 kN/m and 1 kN s/m (body bounce about 1.2 Hz, damping ratio about 0.25), tyre
  160 kN/m (wheel hop about 11 Hz).
source: representative textbook quarter-car values (not a specific vehicle)
bodies:
  - name: sprung
    mass: 250
    cg: [0, 0, 0.6]
    dofs: [z]
  - name: unsprung
    mass: 35
    cg: [0, 0, 0.3]
    dofs: [z]
connections:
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
  body: sprung
  point: [0, 0, 0.6]
  source: the body acceleration of the sprung mass is the output of the closed forms
