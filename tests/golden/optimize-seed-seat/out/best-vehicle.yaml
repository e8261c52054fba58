# vehicle file written by lhdopt (docs/vehicle-format.md)
name: seed-6dof
description: "Seed 6-DOF LHD (Caterpillar R1700G masses), seed section 7.3 parameter procedure, tyre stiffness 1.5 MN/m per tyre (assumed, see the tyre connections).\n"
gravity: 9.80665
bodies:
  - name: body
    mass: {value: 30735, source: "empty mass 38500 kg minus 4 wheels (4 x 1736), cab 700 and seat 121 (r1700g.csv)"}
    cg: [-2.1093878, 0, 1.2]
    dofs: [z, ry]
    inertia:
      xx: 30000
      yy: {value: 303931, source: "box estimate m (L^2 + H^2)/12, L = 10.589 m, H = 2.557 m (r1700g.csv)"}
      zz: 300000
      xy: 0
      xz: 0
      yz: 0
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
  - name: seat
    a: seat
    b: cab
    point: [-2.1093878, 0, 1.6]
    kz: {value: 2000.0000000000125, source: "optimize: best design of study seed-seat"}
    cz: {value: 544.7898983201794, source: "optimize: best design of study seed-seat"}
  - name: front_body
    a: body
    b: front_wheels
    point: [0, 0, 0.88]
    kz: 531695.33
    cz: 67697.552
  - name: rear_body
    a: body
    b: rear_wheels
    point: [-3.68, 0, 0.88]
    kz: 714085.62
    cz: 90920.205
  - name: front_tyres
    param: tyre
    a: front_wheels
    b: road
    point: [0, 0, 0]
    kz: 3000000
    cz: 10206
    track: center
  - name: rear_tyres
    param: tyre
    a: rear_wheels
    b: road
    point: [-3.68, 0, 0]
    kz: 3000000
    cz: 10206
    track: center
  - name: cab_mount
    a: cab
    b: body
    point: [-2.1093878, 0, 1.3]
    kz: 27634.892
    cz: 3518.5838
load_cases:
  - name: empty
  - name: loaded
    payload:
      body: body
      mass: {value: 12500, source: "nominal_payload (r1700g.csv)"}
      cg: [2.248, 0, 1.2]
      inertia:
        xx: 10200
        yy: 4400
        zz: 10500
        xy: 0
        xz: 0
        yz: 0
      source: "payload CG from the maker's loaded axle loads; inertia of a 2.8 x 1.5 x 1.4 m box of rock"
seat:
  body: seat
  point: [-2.1093878, 0, 1.9]
  yaw_deg: 0
  base:
    body: cab
    point: {value: [-2.1093878, 0, 1.6], source: "the seat suspension's attachment to the cab (connection seat); the cab moves in z only, so every point below the seat moves alike"}
source: "lhdopt optimize, study seed-seat, best design for a8_m_per_s2: seat.kz = 2000, seat.cz = 544.79; seed dissertation Eq. 3.9-3.11 and section 7.3; masses from reference/r1700g.csv; connections[1].k: (2 pi 1 Hz)^2 x front sprung mass 13468 kg = 16940 - 3472 (seed Eq. 7.5); connections[1].c: 2 x 0.4 x sqrt(K2 x 13468 kg) (seed Eq. 7.3); connections[2].k: (2 pi 1 Hz)^2 x rear sprung mass 18088 kg = 21560 - 3472 (seed Eq. 7.5); connections[2].c: 2 x 0.4 x sqrt(K3 x 18088 kg) (seed Eq. 7.3); connections[3].k: assumed 1.5 MN/m per 26.5R25 OTR tyre (large OTR tyres are roughly 1-2.5 MN/m each; the seed gives none), 2 tyres; connections[3].c: assumed tyre damping ratio 0.05 on the wheel mass: 2 x 0.05 x sqrt(K4 x 3472 kg); connections[4].k: as front_tyres; connections[4].c: as front_tyres; connections[5].k: (2 pi 1 Hz)^2 x 700 kg (seed Eq. 7.5); connections[5].c: 2 x 0.4 x sqrt(K6 x 700 kg) (seed Eq. 7.3)"
