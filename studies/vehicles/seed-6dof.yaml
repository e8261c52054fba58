# The seed dissertation's 6-DOF vertical/pitch LHD model (seed Eq. 3.9-3.11), built from its
# energy functions on the general assembly - not from its printed matrices, which are wrong
# (docs/seed-6dof.md). DOFs: body z and pitch, seat z, front wheels z, rear wheels z, cab z.
#
# Geometry: vehicle frame x forward, z up, origin on the ground under the front axle; the rear
# axle is at x = -3.68 m (R1700G wheelbase, reference/r1700g.csv). Pitch is ry (ISO 8855, nose
# down positive), i.e. minus the seed's phi; the test maps one onto the other.
#
# Parameters follow the seed's section 7.3 procedure: stiffness K = (2 pi f_n)^2 M with
# f_n = 1 Hz (Gillespie 1992, via the seed) and damping C = 2 zeta sqrt(K M) with zeta = 0.4.
name: seed-6dof
description: >
  Seed 6-DOF LHD (Caterpillar R1700G masses), seed section 7.3 parameter procedure, tyre
  stiffness 1.5 MN/m per tyre (assumed, see the tyre connections).
source: seed dissertation Eq. 3.9-3.11 and section 7.3; masses from reference/r1700g.csv
bodies:
  - name: body
    mass: {value: 30735, source: "empty mass 38500 kg minus 4 wheels (4 x 1736), cab 700 and seat 121 (r1700g.csv)"}
    # CG a = 2.1094 m behind the front axle, b = 1.5706 m ahead of the rear: the empty axle loads
    # 16940/21560 kg (r1700g.csv) with the wheels on the axles and cab and seat above the body CG.
    cg: {value: [-2.1093878, 0, 1.2]}
    inertia:
      # Pitch inertia is not given by the seed or the maker: a uniform box of the tramming length
      # 10.589 m and ROPS height 2.557 m, I = m (L^2 + H^2) / 12. Roll/yaw are unused (pitch only).
      xx: 30000
      yy: {value: 303931, source: "box estimate m (L^2 + H^2)/12, L = 10.589 m, H = 2.557 m (r1700g.csv)"}
      zz: 300000
    dofs: [z, ry]
  - name: seat
    mass: {value: 121, source: "seed Table 7.4 / r1700g.csv seat_mass (seed: seat and operator as m2)"}
    cg: [-2.1093878, 0, 1.9]
    dofs: [z]
  - name: front_wheels
    mass: {value: 3472, source: "2 x tire_wheel_assembly_mass_each 1736 kg (r1700g.csv)"}
    cg: [0, 0, 0.88]
    dofs: [z]
  - name: rear_wheels
    mass: {value: 3472, source: "2 x tire_wheel_assembly_mass_each 1736 kg (r1700g.csv)"}
    cg: [-3.68, 0, 0.88]
    dofs: [z]
  - name: cab
    mass: {value: 700, source: "cab_mass (r1700g.csv)"}
    cg: [-2.1093878, 0, 1.8]
    dofs: [z]
connections:
  - name: seat           # K1, C1: seat on cab, V term K1 (z5 - z2)^2
    a: seat
    b: cab
    point: [-2.1093878, 0, 1.6]
    axis: z
    k: {value: 4776.8885, source: "(2 pi 1 Hz)^2 x 121 kg (seed Eq. 7.5)"}
    c: {value: 608.21234, source: "2 x 0.4 x sqrt(K1 x 121 kg) (seed Eq. 7.3)"}
  - name: front_body     # K2, C2: body on front wheels, V term K2 (z3 - z1 - a phi)^2
    a: body
    b: front_wheels
    point: [0, 0, 0.88]
    axis: z
    k: {value: 531695.33, source: "(2 pi 1 Hz)^2 x front sprung mass 13468 kg = 16940 - 3472 (seed Eq. 7.5)"}
    c: {value: 67697.552, source: "2 x 0.4 x sqrt(K2 x 13468 kg) (seed Eq. 7.3)"}
  - name: rear_body      # K3, C3: body on rear wheels, V term K3 (z4 - z1 + b phi)^2
    a: body
    b: rear_wheels
    point: [-3.68, 0, 0.88]
    axis: z
    k: {value: 714085.62, source: "(2 pi 1 Hz)^2 x rear sprung mass 18088 kg = 21560 - 3472 (seed Eq. 7.5)"}
    c: {value: 90920.205, source: "2 x 0.4 x sqrt(K3 x 18088 kg) (seed Eq. 7.3)"}
  - name: front_tyres    # K4, C4: V term K4 z3^2
    param: tyre
    a: front_wheels
    b: road
    point: [0, 0, 0]
    axis: z
    k: {value: 3.0e6, source: "assumed 1.5 MN/m per 26.5R25 OTR tyre (large OTR tyres are roughly 1-2.5 MN/m each; the seed gives none), 2 tyres"}
    c: {value: 10206, source: "assumed tyre damping ratio 0.05 on the wheel mass: 2 x 0.05 x sqrt(K4 x 3472 kg)"}
  - name: rear_tyres     # K5, C5: V term K5 z4^2
    param: tyre
    a: rear_wheels
    b: road
    point: [-3.68, 0, 0]
    axis: z
    k: {value: 3.0e6, source: "as front_tyres"}
    c: {value: 10206, source: "as front_tyres"}
  - name: cab_mount      # K6, C6: cab on body at the body CG (no pitch coupling), V term K6 (z1 - z5)^2
    a: cab
    b: body
    point: [-2.1093878, 0, 1.3]
    axis: z
    k: {value: 27634.892, source: "(2 pi 1 Hz)^2 x 700 kg (seed Eq. 7.5)"}
    c: {value: 3518.5838, source: "2 x 0.4 x sqrt(K6 x 700 kg) (seed Eq. 7.3)"}
load_cases:
  - name: empty
  - name: loaded
    payload:
      body: body
      mass: {value: 12500, source: "nominal_payload (r1700g.csv)"}
      # 2.248 m ahead of the front axle reproduces the loaded axle loads 37077/13923 kg (r1700g.csv)
      cg: [2.248, 0, 1.2]
      inertia: [10200, 4400, 10500]
      source: payload CG from the maker's loaded axle loads; inertia of a 2.8 x 1.5 x 1.4 m box of rock
seat:
  body: seat
  point: [-2.1093878, 0, 1.9]
  base:
    body: cab
    point: {value: [-2.1093878, 0, 1.6], source: "the seat suspension's attachment to the cab (connection seat); the cab moves in z only, so every point below the seat moves alike"}
