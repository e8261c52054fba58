# A 23 t articulated wheel loader (front-end loader, FEL), Caterpillar 966-class: 3-D small-motion
# model on the same assembly as the LHD files, 17 independent DOF.
#
# Why this file exists: the seed's Appendix B applies its 6-DOF method to an FEL and prints a
# characteristic polynomial (seed Eq. B.4) whose roots in lambda = omega^2 are -114.8, -80.7,
# 20.9, 54.4, 106.0 and 167.7 s^-2: two negative roots, i.e. an unstable "machine", from the same
# sign and K2-K4 / K3-K5 errors as the LHD matrices (docs/seed-6dof.md). Here the machine is built
# from its physics instead, and `lhdopt modes` gives 17 positive frequencies.
#
# Public specifications used (23 t class, 4 m^3 bucket, 26.5R25 tyres): operating mass 23000 kg,
# wheelbase 3.45 m, tread 2.23 m, cab roof about 3.6 m, bucket 4.0 m^3. These are round values of
# the published specification sheets of 966-class loaders (Cat 966H/966M, Volvo L150-class), as
# recalled for this file, not re-read from a document in this repository: check them against the
# current specalog before using the model for more than a demonstration of the assembly.
# Everything else is an engineering estimate with its basis.
#
# Topology, as on an LHD (docs/architecture.md): no axle suspension, front axle bolted to the front frame,
# oscillating rear axle (trunnion free in roll), articulation hitch free in yaw and held by the
# steering cylinders, cab on four rubber mounts, suspension seat in x, y, z. Unlike the LHD the cab
# sits high and on the centreline, so the machine is left/right symmetric.
# Vehicle frame x forward, y left, z up; origin on the ground under the front axle.
name: wheel-loader-23t
description: >
  23 t articulated wheel loader (Cat 966 class), 17 DOF: front frame with loader linkage and
  bucket (6), rear frame on the articulation (yaw, 1), oscillating rear axle (roll, 1), cab on
  4 mounts (6), suspension seat x/y/z (3). Empty and loaded (7 t) load cases.
source: "class values of public 966-class specification sheets (see the header); others estimated as noted"
bodies:
  - name: front_frame
    mass: {value: 6500, source: "estimated: front frame 2500 kg + lift arms, Z-bar linkage and cylinders 2000 kg + 4 m^3 bucket 2000 kg"}
    cg: {value: [0.6, 0, 1.3], source: "estimated: linkage and bucket ahead of the front axle in carry position"}
    inertia: {value: [4772.1, 7648.3, 9647.1], source: "estimated: uniform box 3.4 x 2.5 x 1.6 m"}
    dofs: [x, y, z, rx, ry, rz]
  - name: front_axle
    mass: {value: 2600, source: "estimated: two 26.5R25 L3 tyre/rim assemblies of about 800 kg + axle housing, differential and final drives 1000 kg"}
    cg: {value: [0, 0, 0.80], source: "wheel centre, static loaded radius of a 26.5R25 tyre (estimated)"}
    inertia: {value: [2638.3, 543.2, 2638.3], source: "estimated: wheels as discs at y = +-1.115 m plus a 2 m housing bar"}
    dofs: [x, y, z, rx, ry, rz]
  - name: rear_frame
    mass: {value: 9979, source: "operating mass 23000 kg minus the other bodies: engine, transmission, counterweight, tanks, rear frame"}
    cg: {value: [-3.48138, 0, 1.3], source: "x puts 46 % of the empty operating mass on the front axle (assumed, typical of counterweighted articulated loaders); z estimated"}
    inertia: {value: [6918.8, 12906.2, 15567.2], source: "estimated: uniform box 3.6 x 2.4 x 1.6 m"}
    dofs: [x, y, z, rx, ry, rz]
  - name: rear_axle
    mass: {value: 2600, source: "estimated as the front axle"}
    cg: [-3.45, 0, 0.80]
    inertia: {value: [2638.3, 543.2, 2638.3], source: "estimated as the front axle"}
    dofs: [x, y, z, rx, ry, rz]
  - name: cab
    mass: {value: 1200, source: "estimated: ROPS/FOPS cab of a 23 t loader"}
    cg: {value: [-2.3, 0, 2.75], source: "estimated: cab on the rear frame behind the hitch, floor 1.9 m, roof 3.6 m"}
    inertia: {value: [468.2, 528.3, 452.0], source: "estimated: uniform box 1.6 x 1.4 x 1.65 m"}
    dofs: [x, y, z, rx, ry, rz]
  - name: seat
    mass: {value: 121, source: "as r1700g.yaml: seat and operator lumped (seat_mass, reference/r1700g.csv)"}
    cg: [-2.3, 0, 2.35]
    dofs: [x, y, z]
connections:
  - name: axle_front
    a: front_axle
    b: front_frame
    point: [0, 0, 0.80]
    rigid: true   # bolted; a retrofit axle suspension replaces z (and ry) by springs
  - name: hitch
    a: rear_frame
    b: front_frame
    point: {value: [-1.725, 0, 1.2], source: "estimated: hitch midway between the axles, as on most articulated loaders"}
    rigid: [x, y, z, rx, ry]
  - name: steering
    a: rear_frame
    b: front_frame
    point: [-1.725, 0, 1.2]
    krz: {value: 1.0e7, source: "estimated as r1700g-3d.yaml (two blocked steering cylinders, oil column k = beta A^2 / V), scaled to the smaller cylinders of a 23 t loader"}
    crz: {value: 1.5e5, source: "assumed damping ratio about 0.1 of the articulation yaw mode"}
  - name: trunnion
    a: rear_axle
    b: rear_frame
    point: {value: [-3.45, 0, 1.0], source: "estimated oscillation axis 0.2 m above the axle centre"}
    rigid: [x, y, z, ry, rz]   # free roll: the oscillating rear axle
  - name: tyre_fl
    param: tyre
    a: front_axle
    b: road
    point: {value: [0, 1.115, 0], source: "tread 2.23 m (public class value)"}
    kz: {value: 1.0e6, source: "assumed 26.5R25 L3 loader tyre at loader inflation, 1.0 MN/m (lower end of the 1-2.5 MN/m of large OTR tyres)"}
    cz: {value: 7600, source: "5 % of critical on the empty corner mass 23000/4 = 5750 kg: 0.05 x 2 sqrt(kz m) (large OTR tyres 5-10 %)"}
    # rolling tyre: carcass springs in series with slip dampers C/v, C = coefficient x static load
    rolling:
      kx: {value: 9e+05, source: "carcass 0.9 kz (TMeasy truck-tyre pattern: Rill, as in Project Chrono ChTMeasyTire::GuessTruck80Par)"}
      ky: {value: 8e+05, source: "carcass 0.8 kz (same pattern)"}
      c_kappa: {value: 16, source: "longitudinal slip stiffness 17.7 Fz at the nominal load pn and 13.8 Fz at 2 pn (TMeasy truck pattern); 16 for these tyres between pn and 2 pn"}
      c_alpha: {value: 5.8, source: "cornering stiffness 5.9 Fz per rad at pn and 5.5 Fz at 2 pn (TMeasy truck pattern)"}
  - name: tyre_fr
    param: tyre
    a: front_axle
    b: road
    point: [0, -1.115, 0]
    kz: 1.0e6
    cz: 7600
    rolling: {kx: 9e+05, ky: 8e+05, c_kappa: 16, c_alpha: 5.8}
  - name: tyre_rl
    param: tyre
    a: rear_axle
    b: road
    point: [-3.45, 1.115, 0]
    kz: 1.0e6
    cz: 7600
    rolling: {kx: 9e+05, ky: 8e+05, c_kappa: 16, c_alpha: 5.8}
  - name: tyre_rr
    param: tyre
    a: rear_axle
    b: road
    point: [-3.45, -1.115, 0]
    kz: 1.0e6
    cz: 7600
    rolling: {kx: 9e+05, ky: 8e+05, c_kappa: 16, c_alpha: 5.8}
  - name: cab_mount_fl
    param: cab_mount
    a: cab
    b: rear_frame
    point: {value: [-1.75, 0.6, 1.9], source: "estimated mount pattern 1.1 x 1.2 m under the cab floor"}
    kz: {value: 757986, source: "assumed viscous-rubber cab mount: cab vertical mode 8 Hz, (2 pi 8)^2 x 1200/4 kg"}
    cz: {value: 3016, source: "assumed damping ratio 0.1: 2 x 0.1 x sqrt(kz x 300 kg)"}
    kx: {value: 379000, source: "assumed shear stiffness half the compression stiffness"}
    cx: 2100
    ky: 379000
    cy: 2100
  - name: cab_mount_fr
    param: cab_mount
    a: cab
    b: rear_frame
    point: [-1.75, -0.6, 1.9]
    kz: 757986
    cz: 3016
    kx: 379000
    cx: 2100
    ky: 379000
    cy: 2100
  - name: cab_mount_rl
    param: cab_mount
    a: cab
    b: rear_frame
    point: [-2.85, 0.6, 1.9]
    kz: 757986
    cz: 3016
    kx: 379000
    cx: 2100
    ky: 379000
    cy: 2100
  - name: cab_mount_rr
    param: cab_mount
    a: cab
    b: rear_frame
    point: [-2.85, -0.6, 1.9]
    kz: 757986
    cz: 3016
    kx: 379000
    cx: 2100
    ky: 379000
    cy: 2100
  - name: seat
    a: seat
    b: cab
    point: {value: [-2.3, 0, 2.15], source: "seat suspension 0.25 m above the cab floor, estimated"}
    kz: {value: 15476, source: "as r1700g.yaml: mechanical suspension seat, 1.8 Hz with 121 kg"}
    cz: {value: 820, source: "as r1700g.yaml: damping ratio 0.3"}
    kx: {value: 76430, source: "as r1700g.yaml: fore-aft compliance, 4 Hz with 121 kg"}
    cx: {value: 1217, source: "as r1700g.yaml: damping ratio 0.2"}
    ky: 76430
    cy: 1217
    stroke: {value: 0.1, source: "assumed 100 mm suspension stroke"}
load_cases:
  - name: empty
  - name: loaded
    payload:
      body: front_frame
      mass: {value: 7000, source: "4.0 m^3 heaped bucket of gravel at 1.75 t/m^3 (assumed material density)"}
      cg: {value: [1.9, 0, 1.0], source: "estimated: bucket carried low ahead of the front axle; gives about 71/29 % front/rear axle loads, typical of a loaded wheel loader"}
      inertia: {value: [5833.3, 1423.3, 6090.0], source: "estimated: uniform 1.2 x 3.0 x 1.0 m block"}
seat:
  body: seat
  point: {value: [-2.3, 0, 2.40], source: "seat pad"}
  base:
    body: cab
    point: {value: [-2.3, 0, 1.90], source: "cab floor below the seat suspension (connection seat at 2.15 m, 0.25 m above the floor)"}
