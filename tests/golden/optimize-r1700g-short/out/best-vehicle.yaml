# vehicle file written by lhdopt (docs/vehicle-format.md)
name: r1700g
description: "R1700G-class LHD, 16 DOF: frame (6), oscillating rear axle (roll), cab on 4 mounts (6), suspension seat (x, y, z). Empty, loaded (12.5 t) and loaded-tramming (14 t) load cases.\n"
gravity: 9.80665
bodies:
  - name: frame
    mass: {value: 32607, source: "empty mass 38500 - rear axle assembly 5072 - cab 700 - seat 121 (r1700g.csv)"}
    cg: {value: [-1.80039, 0, 1.2], source: "x from empty axle loads (r1700g.csv); z estimated (ground clearance 0.429 m, hood 1.968 m)"}
    dofs: [x, y, z, rx, ry, rz]
    inertia:
      value:
        xx: 32234
        yy: 317830
        zz: 323760
        xy: 0
        xz: 0
        yz: 0
      source: "estimated: uniform box 10.589 x 2.65 x 2.2 m (tramming length, tyre width, r1700g.csv)"
  - name: rear_axle
    mass: {value: 5072, source: "2 wheels x 1736 kg (r1700g.csv) + axle housing and trunnion 1600 kg (estimated)"}
    cg: [-3.68, 0, 0.88]
    dofs: [x, y, z, rx, ry, rz]
    inertia:
      value:
        xx: 3936
        yy: 1400
        zz: 3936
        xy: 0
        xz: 0
        yz: 0
      source: "estimated: wheels as point masses at +-0.99 m plus a 2 m housing; spin inertia m r^2/2"
  - name: cab
    mass: {value: 700, source: "cab_mass (r1700g.csv)"}
    cg: {value: [-2.4, 0.55, 1.9], source: "estimated from the brochure side view: cab behind the hitch, left of centre, roof below ROPS 2.557 m"}
    dofs: [x, y, z, rx, ry, rz]
    inertia:
      value:
        xx: 220
        yy: 264
        zz: 185
        xy: 0
        xz: 0
        yz: 0
      source: "estimated: uniform box 1.4 x 1.1 x 1.6 m"
  - name: seat
    mass: {value: 121, source: "seat_mass (r1700g.csv); the seed lumps seat and operator as one mass"}
    cg: [-2.4, 0.55, 1.75]
    dofs: [x, y, z]
connections:
  - name: trunnion
    a: rear_axle
    b: frame
    point: {value: [-3.68, 0, 1], source: "estimated trunnion height above the axle centre"}
    rigid: [x, y, z, ry, rz]
  - name: tyre_fl
    param: tyre
    a: frame
    b: road
    point: {value: [0, 0.99, 0], source: "track 1.98 m estimated: overall tyre width 2.65 m minus one 0.67 m tyre (r1700g.csv)"}
    kz: {value: 1500000, source: "assumed 26.5R25 OTR radial tyre at the empty corner load (about 9.6 t); TMeasy's rule (design load at 16 % of section height) gives 2.0 MN/m for the loaded front tyre (181 kN over 16 % of a 0.56 m section); radial OTR tyres stiffen with load"}
    cz: {value: 12000, source: "5 % of critical on the empty corner mass 38500/4 = 9625 kg: 0.05 x 2 sqrt(kz m) (large OTR tyres 5-10 %)"}
    rolling:
      kx: {value: 1350000, source: "carcass 0.9 kz (TMeasy truck-tyre pattern: Rill, as in Project Chrono ChTMeasyTire::GuessTruck80Par)"}
      ky: {value: 1200000, source: "carcass 0.8 kz (same pattern)"}
      c_kappa: {value: 16, source: "longitudinal slip stiffness 17.7 Fz at the nominal load pn and 13.8 Fz at 2 pn (TMeasy truck pattern); 16 for these tyres between pn and 2 pn"}
      c_alpha: {value: 5.8, source: "cornering stiffness 5.9 Fz per rad at pn and 5.5 Fz at 2 pn (TMeasy truck pattern)"}
    track: left
  - name: tyre_fr
    param: tyre
    a: frame
    b: road
    point: [0, -0.99, 0]
    kz: 1500000
    cz: 12000
    rolling:
      kx: 1350000
      ky: 1200000
      c_kappa: 16
      c_alpha: 5.8
    track: right
  - name: tyre_rl
    param: tyre
    a: rear_axle
    b: road
    point: [-3.68, 0.99, 0]
    kz: 1500000
    cz: 12000
    rolling:
      kx: 1350000
      ky: 1200000
      c_kappa: 16
      c_alpha: 5.8
    track: left
  - name: tyre_rr
    param: tyre
    a: rear_axle
    b: road
    point: [-3.68, -0.99, 0]
    kz: 1500000
    cz: 12000
    rolling:
      kx: 1350000
      ky: 1200000
      c_kappa: 16
      c_alpha: 5.8
    track: right
  - name: cab_mount_fl
    param: cab_mount
    a: cab
    b: frame
    point: {value: [-1.85, 1, 1.25], source: "estimated mount pattern 1.1 x 0.9 m under the cab floor"}
    kx: {value: 221000, source: "assumed shear stiffness half the compression stiffness"}
    ky: 221000
    kz: {value: 442150, source: "assumed rubber mount: cab vertical mode 8 Hz, (2 pi 8)^2 x 700/4 kg"}
    cx: 1250
    cy: 1250
    cz: {value: 1760, source: "assumed rubber damping ratio 0.1: 2 x 0.1 x sqrt(kz x 175 kg)"}
  - name: cab_mount_fr
    param: cab_mount
    a: cab
    b: frame
    point: [-1.85, 0.1, 1.25]
    kx: 221000
    ky: 221000
    kz: 442150
    cx: 1250
    cy: 1250
    cz: 1760
  - name: cab_mount_rl
    param: cab_mount
    a: cab
    b: frame
    point: [-2.95, 1, 1.25]
    kx: 221000
    ky: 221000
    kz: 442150
    cx: 1250
    cy: 1250
    cz: 1760
  - name: cab_mount_rr
    param: cab_mount
    a: cab
    b: frame
    point: [-2.95, 0.1, 1.25]
    kx: 221000
    ky: 221000
    kz: 442150
    cx: 1250
    cy: 1250
    cz: 1760
  - name: seat
    a: seat
    b: cab
    point: [-2.4, 0.55, 1.5]
    kx: {value: 200000.00000000003, source: "optimize: best design of study r1700g-short"}
    ky: 76430
    kz: {value: 12678.245310813405, source: "optimize: best design of study r1700g-short"}
    cx: {value: 2335.117280818723, source: "optimize: best design of study r1700g-short"}
    cy: 1217
    cz: {value: 1124.783406681713, source: "optimize: best design of study r1700g-short"}
    stroke: {value: 0.1, source: "assumed 100 mm suspension stroke (typical mechanical suspension seat)"}
load_cases:
  - name: empty
  - name: loaded
    payload:
      body: frame
      mass: {value: 12500, source: "nominal_payload (r1700g.csv)"}
      cg: {value: [2.248, 0, 1.2], source: "x reproduces the maker's loaded axle loads 37077/13923 kg (r1700g.csv)"}
      inertia:
        value:
          xx: 10200
          yy: 4400
          zz: 10500
          xy: 0
          xz: 0
          yz: 0
        source: "estimated: rock in a 2.8 x 1.5 x 1.4 m bucket"
  - name: loaded_tramming
    payload:
      body: frame
      mass: {value: 14000, source: "nominal_payload_tramming (r1700g.csv)"}
      cg: [2.248, 0, 1.2]
      inertia:
        xx: 11400
        yy: 4900
        zz: 11800
        xy: 0
        xz: 0
        yz: 0
seat:
  body: seat
  point: {value: [-2.4, 0.55, 1.75], source: "seat pad, where ISO 2631-1 places the seat accelerometer"}
  yaw_deg: 0
  base:
    body: cab
    point: {value: [-2.4, 0.55, 1.25], source: "cab floor below the seat suspension (connection seat at 1.5 m), at the height of the cab mounts under the floor; where ISO 10326-1 places the base accelerometer"}
  operator_mass_kg: {value: 98, source: "assumed: the seed's 121 kg seat mass read as a 98 kg operator (the heavy test mass of ISO 7096) on 23 kg of suspended seat"}
operating_forces:
  - name: traction
    body: frame
    point: {value: [0, 0, 0], source: "front axle ground contact: the driven wheels' longitudinal force fluctuation (throttle and brake modulation, torque-converter surge, wheel spin on a wet floor) acts at the contact patches"}
    direction: x
    rms: {value: 8140, source: "calibrated with this model on the seat vibration of the seven LHDs of Eger et al. (2008): road on their awz (Gd(n0) 7.0e-4 m^3), then this force and the other on awx and awy, loaded haul at 10 km/h (studies/validation/eger_loo.py, docs/validation-eger.md)"}
    centre_hz: {value: 1.5, source: "assumed: operator throttle/brake modulation and driveline surge, 0.5-5 Hz"}
    damping_ratio: {value: 0.7, source: "assumed broad band (half-power band about 0.6-3.5 Hz)"}
  - name: lateral
    body: frame
    point: {value: [0, 0, 0], source: "front axle ground contact: lateral tyre force fluctuation from steering corrections and the articulation's snaking in a drift"}
    direction: y
    rms: {value: 16700, source: "calibrated with this model on the seat vibration of the seven LHDs of Eger et al. (2008): road on their awz (Gd(n0) 7.0e-4 m^3), then this force and the other on awx and awy, loaded haul at 10 km/h (studies/validation/eger_loo.py, docs/validation-eger.md)"}
    centre_hz: {value: 1, source: "assumed: steering corrections and articulation snaking, 0.3-3 Hz"}
    damping_ratio: {value: 0.7, source: "assumed broad band"}
  - name: bucket
    body: frame
    point: {value: [3.47, 0, 0.5], source: "bucket cutting edge in the carry position (reach, r1700g.csv)"}
    direction: x
    rms: {value: 0, source: "off: the wheel forces above were calibrated on means over whole load-haul-dump cycles, digging included, so a bucket force would count the digging twice; give it (about 5-10 % of the 170 kN breakout force is a plausible fluctuation) with a digging-phase measurement and switch it on in draw-point scenarios only (scenario operating_forces: {bucket: 1}, others 0)"}
    centre_hz: {value: 2, source: "assumed: crowd/dig force fluctuation, 0.7-6 Hz"}
    damping_ratio: {value: 0.7, source: "assumed broad band"}
source: "lhdopt optimize, study r1700g-short, best design for a8_m_per_s2: seat.kz = 12678.2, seat.cz = 1124.78, seat.kx = 200000, seat.cx = 2335.12; masses reference/r1700g.csv (Cat brochure via the seed, Tables 7.1-7.4); others as noted"
