# Caterpillar R1700G-class underground loader (LHD): 3-D small-motion model, 28 independent DOF
# (24 without the optional seated-operator model). docs/architecture.md.
#
# Vehicle frame: x forward, y left, z up (ISO 8855); origin on the ground under the front axle.
# Front axle x = 0, rear axle x = -3.68 m (wheelbase), articulation hitch x = -1.84 m (front and
# rear axle to hitch 1840 mm each), rear bumper x = -7.119 m (rear axle to bumper 3439 mm), bucket
# tip x = +3.470 m (overall tramming length 10589 mm) - all reference/r1700g.csv.
#
# Physics, and why each joint is what it is:
#  - No axle suspension: the tyres are the only springs between the machine and the road.
#  - Front axle bolted to the front frame: connection axle_front, rigid in all six directions.
#  - Rear axle oscillating on a trunnion: connection trunnion, rigid in x y z ry rz and free in
#    roll. The trunnion carrier (rear_cradle) is bolted to the rear frame by axle_rear (rigid).
#  - axle_front and axle_rear are the places where a retrofit axle suspension goes. They are rigid
#    (absent) by default; a design study replaces their z (and ry) rigidity by springs. The rear
#    one sits between the trunnion carrier and the frame, so the axle stays free in roll whatever
#    suspension is added.
#  - Articulation: the hitch pins are rigid in x y z rx ry; the yaw about the vertical hitch axis
#    is held by the two steering cylinders with their oil trapped (steering valve centred while
#    tramming straight): connection steering, a hydraulic yaw spring. So the articulation is
#    neither locked nor free: one DOF, rear_frame.rz.
#  - Boom and bucket pivot on the boom pins (rigid in x y z rx rz, free in pitch) and are held by
#    the oil columns of the two lift cylinders: connection lift_cylinders (one DOF, boom.ry). The
#    tilt cylinder is stiffer and shorter; the bucket is taken as rigid on the boom. A ride
#    control (an accumulator on the lift cylinders, offered on many loaders) is modelled by
#    lowering lift_cylinder.kz.
#  - Engine (with torque converter) on four rubber mounts (6 DOF); cab on four rubber mounts
#    (6 DOF); suspension seat in x, y, z (3 DOF) with its stroke (end-stops at +-stroke/2 in
#    lhdopt simulate).
#  - Seated operator: the 4-DOF vertical model of Boileau & Rakheja (1998) on the seat pad
#    (pelvis, lower torso, upper torso, head; z only). In x and y the operator's segments move
#    with the seat (rigid in x, y: the low-frequency limit of the horizontal apparent mass, whose
#    value there is the seated mass), so the seat's fore-aft/lateral modes carry the whole
#    121 kg as in r1700g.yaml. To drop the operator model, delete the four operator bodies and
#    their connections and give the seat body the 121 kg (seat_mass, r1700g.csv).
#
# DOF count after the rigid constraints: front_frame 6, boom 1 (ry), rear_frame 1 (rz,
# articulation yaw), rear_axle 1 (rx, oscillation), engine 6, cab 6, seat 3, operator 4 = 28.
# front_axle and rear_cradle have none (rigid to their frames).
#
# Masses: total empty 38500 kg and the axle loads are the maker's (r1700g.csv); the split between
# bodies is estimated (basis stated per body) and the rear frame's CG closes the maker's empty axle
# loads 16940/21560 kg exactly. ISO 6016 operating mass includes a 75 kg operator; here the seat
# plus operator are the seed's 121 kg (seat_mass). Values marked "estimated" or "assumed" are
# engineering estimates with the stated basis: the maker publishes no stiffness, damping, inertia
# or detailed geometry. Stiffness/damping values shared with r1700g.yaml (tyres, cab mounts, seat)
# are the same numbers, so the 16-DOF and this model differ by structure only.
name: r1700g-3d
description: >
  R1700G-class LHD, 28 DOF: front frame (6) with boom/bucket on lift-cylinder compliance (1),
  rear frame on the articulation with steering-cylinder yaw compliance (1), oscillating rear
  axle (1), engine on 4 mounts (6), cab on 4 mounts (6), suspension seat x/y/z (3), seated
  operator (Boileau & Rakheja 1998, 4 vertical DOF). Axle suspensions absent (rigid) by default.
  Empty, loaded (12.5 t) and loaded-tramming (14 t) load cases.
source: "masses and dimensions reference/r1700g.csv (Cat brochure via the seed, Tables 7.1-7.4); everything else as noted"
bodies:
  - name: front_frame
    mass: {value: 6500, source: "estimated: front chassis plate structure, boom tower, hitch halves, lift/tilt cylinders and front hydraulics of a 14 t LHD (total empty 38500 kg fixed, r1700g.csv)"}
    cg: {value: [-0.7, 0, 1.0], source: "estimated: between the front axle (x = 0) and the hitch (x = -1.84); height between ground clearance 0.429 m and hood 1.968 m"}
    inertia: {value: [2946.7, 4441.7, 5828.3], source: "estimated: uniform box 2.6 x 2.0 x 1.2 m"}
    dofs: [x, y, z, rx, ry, rz]
  - name: front_axle
    mass: {value: 5072, source: "2 tyre/wheel assemblies x 1736 kg (r1700g.csv) + axle housing, differential and final drives 1600 kg (estimated, as r1700g.yaml)"}
    cg: {value: [0, 0, 0.80], source: "wheel centre: static loaded radius of a 26.5R25 tyre (about 1.75 m overall diameter, about 9 % deflection), estimated"}
    inertia: {value: [4621.6, 1161.0, 4621.6], source: "estimated: wheels as discs (r 0.80 m, width 0.67 m) at y = +-0.99 m plus a 2 m housing bar"}
    dofs: [x, y, z, rx, ry, rz]
  - name: boom
    mass: {value: 5500, source: "estimated: lift arms and tilt linkage 2000 kg + 5.7 m^3 bucket 3500 kg (bucket_capacity, r1700g.csv; LHD buckets weigh about 0.6 t per m^3)"}
    cg: {value: [1.7636, 0, 0.9636], source: "arms at (0.65, 1.25) and bucket at (2.4, 0.8) m in tramming position (bucket carried low, tip at x = 3.47 m), estimated"}
    inertia:
      value: {xx: 5037.3, yy: 6706.3, zz: 10242.3, xz: 1002.3}
      source: "estimated: bucket as a 1.5 x 2.8 x 1.3 m box, arms as two 2.9 m bars at y = +-1.0 m, parallel-axis theorem"
    dofs: [x, y, z, rx, ry, rz]
  - name: rear_frame
    mass: {value: 14135, source: "empty mass 38500 kg (r1700g.csv) minus every other body: rear chassis, transmission, tanks, radiator, hood, counterweight"}
    cg: {value: [-3.98389, 0, 1.2], source: "x closes the maker's empty axle loads 16940/21560 kg (r1700g.csv) with the other bodies where they are; z estimated"}
    inertia: {value: [10978.2, 35853.9, 40801.1], source: "estimated: uniform box 5.28 x 2.6 x 1.6 m (hitch to rear bumper, r1700g.csv)"}
    dofs: [x, y, z, rx, ry, rz]
  - name: rear_cradle
    mass: {value: 300, source: "estimated: trunnion carrier (front and rear trunnion bearing housings); taken from the 1600 kg rear axle housing of r1700g.yaml"}
    cg: [-3.68, 0, 1.0]
    inertia: {value: [13.0, 40.0, 45.0], source: "estimated: box 1.2 x 0.6 x 0.4 m"}
    dofs: [x, y, z, rx, ry, rz]
  - name: rear_axle
    mass: {value: 4772, source: "2 tyre/wheel assemblies x 1736 kg (r1700g.csv) + housing and final drives 1300 kg (estimated; 1600 kg with the trunnion carrier)"}
    cg: {value: [-3.68, 0, 0.80], source: "wheel centre, as the front axle"}
    inertia: {value: [4521.6, 1151.7, 4521.6], source: "estimated as the front axle, 1300 kg housing"}
    dofs: [x, y, z, rx, ry, rz]
  - name: engine
    mass: {value: 1400, source: "estimated: 11-litre six-cylinder diesel (Cat C11 class, about 1.1 t dry) with flywheel housing and torque converter about 0.3 t; not in r1700g.csv"}
    cg: {value: [-5.3, 0, 1.35], source: "estimated: engine compartment behind the rear axle, under the hood (1.968 m)"}
    inertia: {value: [257.8, 369.8, 345.3], source: "estimated: uniform box 1.4 x 1.0 x 1.1 m"}
    dofs: [x, y, z, rx, ry, rz]
  - name: cab
    mass: {value: 700, source: "cab_mass (r1700g.csv)"}
    cg: {value: [-2.55, 0.55, 1.75], source: "estimated from the brochure side view: cab behind the hitch, left of centre; floor 1.05 m, roof 2.55 m (height to top of ROPS 2.557 m, r1700g.csv)"}
    inertia: {value: [201.8, 245.6, 184.9], source: "estimated: uniform box 1.4 x 1.1 x 1.5 m"}
    dofs: [x, y, z, rx, ry, rz]
  - name: seat
    mass: {value: 65.8, source: "seat_mass 121 kg (r1700g.csv; the seed lumps seat and operator) minus the 55.2 kg of the operator model: suspended seat frame and cushion plus the operator's legs and arms, which the operator model leaves out"}
    cg: [-2.55, 0.55, 1.40]
    dofs: [x, y, z]
  - name: pelvis
    mass: {value: 12.78, source: "Boileau & Rakheja (1998), Int. J. Ind. Ergonomics 22:449-472, 4-DOF seated-driver model: thighs and pelvis in contact with the seat"}
    cg: {value: [-2.55, 0.55, 1.62], source: "estimated segment heights above the seat pad (1.50 m)"}
    dofs: [x, y, z]
  - name: lower_torso
    mass: {value: 8.62, source: "Boileau & Rakheja (1998): lower torso"}
    cg: [-2.55, 0.55, 1.80]
    dofs: [x, y, z]
  - name: upper_torso
    mass: {value: 28.49, source: "Boileau & Rakheja (1998): chest and upper torso"}
    cg: [-2.55, 0.55, 2.02]
    dofs: [x, y, z]
  - name: head
    mass: {value: 5.31, source: "Boileau & Rakheja (1998): head and neck"}
    cg: {value: [-2.55, 0.55, 2.35], source: "estimated: top of the head below the cab roof at 2.55 m"}
    dofs: [x, y, z]
connections:
  # --- machine structure -------------------------------------------------------------------
  - name: axle_front
    a: front_axle
    b: front_frame
    point: {value: [0, 0, 0.80], source: "axle centre"}
    rigid: true   # bolted; a retrofit front axle suspension replaces z (and ry) by springs
  - name: boom_pin
    a: boom
    b: front_frame
    point: {value: [-0.7, 0, 1.75], source: "estimated boom pin position on the front frame tower"}
    rigid: [x, y, z, rx, rz]   # the two boom pins: free in pitch only
  - name: lift_cylinders
    param: lift_cylinder
    a: boom
    b: front_frame
    point: {value: [0.8, 0, 1.75], source: "equivalent attachment 1.5 m ahead of the boom pin"}
    kz: {value: 8.4086e7, source: "estimated oil-column stiffness of two lift cylinders, k = beta A^2 / V each: bore 0.18 m (A 0.02545 m^2), head-side column 0.10 m in the carry position plus 3 l hose/valve volume, effective bulk modulus 1.0 GPa (oil with hoses) -> 1.168e8 N/m per cylinder; lever 0.9 m about the pin -> 1.892e8 N m/rad, as a vertical spring 1.5 m from the pin k_rot / 1.5^2"}
    cz: {value: 5.105e5, source: "assumed damping ratio 0.1 of the loaded (14 t) boom pitch mode about the pin (inertia 1.743e5 kg m^2): 2 x 0.1 x sqrt(k_rot I) / 1.5^2"}
  - name: hitch
    a: rear_frame
    b: front_frame
    point: {value: [-1.84, 0, 1.0], source: "hitch x from front_axle_to_hitch 1840 mm (r1700g.csv); height estimated"}
    rigid: [x, y, z, rx, ry]   # upper and lower hitch pins: free about the vertical axis
  - name: steering
    a: rear_frame
    b: front_frame
    point: [-1.84, 0, 1.0]
    krz: {value: 1.7424e7, source: "estimated: two steering cylinders with both chambers blocked (valve centred), bore 0.10 m, rod 0.05 m, 0.25 m oil column each side plus 1 l hose each, bulk modulus 1.0 GPa -> 3.48e7 N/m per cylinder, 0.5 m lever about the hitch axis: 2 k r^2"}
    crz: {value: 3.9e5, source: "assumed: damping ratio about 0.1 of the articulation yaw mode (rear-frame group yaw inertia about the hitch about 2.2e5 kg m^2)"}
  - name: axle_rear
    a: rear_cradle
    b: rear_frame
    point: {value: [-3.68, 0, 1.0], source: "trunnion carrier under the rear frame"}
    rigid: true   # bolted; a retrofit rear axle suspension replaces z (and ry) by springs
  - name: trunnion
    a: rear_axle
    b: rear_cradle
    point: {value: [-3.68, 0, 1.0], source: "estimated oscillation axis 0.2 m above the axle centre (as r1700g.yaml)"}
    rigid: [x, y, z, ry, rz]   # free roll: the oscillating rear axle
  # --- tyres: 26.5R25 on all four wheels -------------------------------------------------------
  - name: tyre_fl
    param: tyre
    a: front_axle
    b: road
    point: {value: [0, 0.99, 0], source: "track 1.98 m estimated: overall tyre width 2.65 m minus one 0.67 m tyre (r1700g.csv)"}
    kz: {value: 1.5e6, source: "assumed 26.5R25 OTR radial tyre, 1.5 MN/m (large OTR tyres 1-2.5 MN/m); as r1700g.yaml"}
    cz: {value: 12000, source: "5 % of critical on the empty corner mass 38500/4 = 9625 kg: 0.05 x 2 sqrt(kz m) (large OTR tyres 5-10 %)"}
    # rolling tyre: carcass springs in series with slip dampers C/v, C = coefficient x static load
    rolling:
      kx: {value: 1.35e+06, source: "carcass 0.9 kz (TMeasy truck-tyre pattern: Rill, as in Project Chrono ChTMeasyTire::GuessTruck80Par)"}
      ky: {value: 1.2e+06, source: "carcass 0.8 kz (same pattern)"}
      c_kappa: {value: 16, source: "longitudinal slip stiffness 17.7 Fz at the nominal load pn and 13.8 Fz at 2 pn (TMeasy truck pattern); 16 for these tyres between pn and 2 pn"}
      c_alpha: {value: 5.8, source: "cornering stiffness 5.9 Fz per rad at pn and 5.5 Fz at 2 pn (TMeasy truck pattern)"}
  - name: tyre_fr
    param: tyre
    a: front_axle
    b: road
    point: [0, -0.99, 0]
    kz: 1.5e6
    cz: 12000
    rolling: {kx: 1.35e+06, ky: 1.2e+06, c_kappa: 16, c_alpha: 5.8}
  - name: tyre_rl
    param: tyre
    a: rear_axle
    b: road
    point: [-3.68, 0.99, 0]
    kz: 1.5e6
    cz: 12000
    rolling: {kx: 1.35e+06, ky: 1.2e+06, c_kappa: 16, c_alpha: 5.8}
  - name: tyre_rr
    param: tyre
    a: rear_axle
    b: road
    point: [-3.68, -0.99, 0]
    kz: 1.5e6
    cz: 12000
    rolling: {kx: 1.35e+06, ky: 1.2e+06, c_kappa: 16, c_alpha: 5.8}
  # --- engine on four rubber mounts ------------------------------------------------------------
  - name: engine_mount_fl
    param: engine_mount
    a: engine
    b: rear_frame
    point: {value: [-4.8, 0.4, 1.0], source: "estimated mount pattern 1.0 x 0.8 m below the engine CG"}
    kz: {value: 1.1192e6, source: "assumed rubber isolator: engine vertical mode 9 Hz (below the 35 Hz idle firing frequency of a six-cylinder four-stroke at 700 rpm), (2 pi 9)^2 x 1400 / 4 kg"}
    cz: {value: 3958, source: "assumed rubber damping ratio 0.1: 2 x 0.1 x sqrt(kz x 350 kg)"}
    kx: {value: 5.596e5, source: "assumed shear stiffness half the compression stiffness"}
    cx: 2799
    ky: 5.596e5
    cy: 2799
  - name: engine_mount_fr
    param: engine_mount
    a: engine
    b: rear_frame
    point: [-4.8, -0.4, 1.0]
    kz: 1.1192e6
    cz: 3958
    kx: 5.596e5
    cx: 2799
    ky: 5.596e5
    cy: 2799
  - name: engine_mount_rl
    param: engine_mount
    a: engine
    b: rear_frame
    point: [-5.8, 0.4, 1.0]
    kz: 1.1192e6
    cz: 3958
    kx: 5.596e5
    cx: 2799
    ky: 5.596e5
    cy: 2799
  - name: engine_mount_rr
    param: engine_mount
    a: engine
    b: rear_frame
    point: [-5.8, -0.4, 1.0]
    kz: 1.1192e6
    cz: 3958
    kx: 5.596e5
    cx: 2799
    ky: 5.596e5
    cy: 2799
  # --- cab on four rubber mounts (values as r1700g.yaml) --------------------------------------
  - name: cab_mount_fl
    param: cab_mount
    a: cab
    b: rear_frame
    point: {value: [-2.0, 1.0, 1.05], source: "estimated mount pattern 1.1 x 0.9 m under the cab floor"}
    kz: {value: 442150, source: "assumed rubber mount: cab vertical mode 8 Hz, (2 pi 8)^2 x 700/4 kg"}
    cz: {value: 1760, source: "assumed rubber damping ratio 0.1: 2 x 0.1 x sqrt(kz x 175 kg)"}
    kx: {value: 221000, source: "assumed shear stiffness half the compression stiffness"}
    cx: 1250
    ky: 221000
    cy: 1250
  - name: cab_mount_fr
    param: cab_mount
    a: cab
    b: rear_frame
    point: [-2.0, 0.1, 1.05]
    kz: 442150
    cz: 1760
    kx: 221000
    cx: 1250
    ky: 221000
    cy: 1250
  - name: cab_mount_rl
    param: cab_mount
    a: cab
    b: rear_frame
    point: [-3.1, 1.0, 1.05]
    kz: 442150
    cz: 1760
    kx: 221000
    cx: 1250
    ky: 221000
    cy: 1250
  - name: cab_mount_rr
    param: cab_mount
    a: cab
    b: rear_frame
    point: [-3.1, 0.1, 1.05]
    kz: 442150
    cz: 1760
    kx: 221000
    cx: 1250
    ky: 221000
    cy: 1250
  # --- suspension seat (values as r1700g.yaml) --------------------------------------------------
  - name: seat
    a: seat
    b: cab
    point: {value: [-2.55, 0.55, 1.30], source: "seat suspension mechanism 0.25 m above the cab floor, estimated"}
    kz: {value: 15476, source: "assumed mechanical suspension seat (KAB 525 class, as fitted to Eger's LHDs A-1, A-2, B-1): 1.8 Hz with 121 kg seat + operator"}
    cz: {value: 820, source: "assumed seat damper: damping ratio 0.3 with 121 kg"}
    kx: {value: 76430, source: "assumed fore-aft compliance of seat and cushion: 4 Hz with 121 kg"}
    cx: {value: 1217, source: "assumed damping ratio 0.2"}
    ky: 76430
    cy: 1217
    stroke: {value: 0.1, source: "assumed 100 mm suspension stroke (typical mechanical suspension seat)"}
  # --- seated operator: Boileau & Rakheja (1998) 4-DOF vertical model ---------------------------
  # k and c as published (thighs-pelvis on the seat, lower torso, upper torso, head); rigid in x, y
  # (the operator moves with the seat horizontally). Its seat-pad apparent mass peaks at 4.5 Hz,
  # 1.64 x the static 55.2 kg (checked while building this file), as ISO 5982-type data do.
  - name: buttocks
    param: operator_seat
    a: pelvis
    b: seat
    point: {value: [-2.55, 0.55, 1.50], source: "seat pad"}
    kz: {value: 90000, source: "Boileau & Rakheja (1998): pelvis-seat stiffness"}
    cz: {value: 2064, source: "Boileau & Rakheja (1998)"}
    rigid: [x, y]
  - name: lumbar
    param: operator_lumbar
    a: lower_torso
    b: pelvis
    point: [-2.55, 0.55, 1.70]
    kz: {value: 162800, source: "Boileau & Rakheja (1998): lower torso-pelvis"}
    cz: {value: 4585, source: "Boileau & Rakheja (1998)"}
    rigid: [x, y]
  - name: thoracic
    param: operator_thoracic
    a: upper_torso
    b: lower_torso
    point: [-2.55, 0.55, 1.90]
    kz: {value: 183000, source: "Boileau & Rakheja (1998): upper-lower torso"}
    cz: {value: 4750, source: "Boileau & Rakheja (1998)"}
    rigid: [x, y]
  - name: neck
    param: operator_neck
    a: head
    b: upper_torso
    point: [-2.55, 0.55, 2.20]
    kz: {value: 310000, source: "Boileau & Rakheja (1998): head-upper torso"}
    cz: {value: 400, source: "Boileau & Rakheja (1998)"}
    rigid: [x, y]
load_cases:
  - name: empty
  - name: loaded
    payload:
      body: boom
      mass: {value: 12500, source: "nominal_payload (r1700g.csv); the maker's loaded axle loads 37077/13923 kg are for this payload"}
      cg: {value: [2.2483, 0, 1.2], source: "x reproduces the maker's loaded axle loads 37077/13923 kg (r1700g.csv); z estimated (heaped rock in the carried bucket)"}
      inertia: {value: [10208, 4385, 10510], source: "estimated: rock as a uniform 1.5 x 2.8 x 1.4 m block (bucket width 2.772 m, r1700g.csv)"}
  - name: loaded_tramming
    payload:
      body: boom
      mass: {value: 14000, source: "nominal_payload_tramming (r1700g.csv); no maker axle loads for this case"}
      cg: {value: [2.2483, 0, 1.2], source: "as the 12.5 t case"}
      inertia: {value: [11433, 4912, 11772], source: "the 12.5 t block scaled by 14/12.5"}
seat:
  body: seat
  point: {value: [-2.55, 0.55, 1.50], source: "seat pad, where ISO 2631-1 places the seat accelerometer (vehicle axes; see docs/validation-eger.md on the operator's facing direction)"}
  base:
    body: cab
    point: {value: [-2.55, 0.55, 1.05], source: "cab floor (1.05 m) below the seat suspension (connection seat at 1.30 m); where ISO 10326-1 places the base accelerometer"}

# Operating forces beside the road (docs/vehicle-format.md). Shapes are assumptions; the r.m.s.
# intensities are calibrated on the seat vibration of Eger et al.'s seven LHDs with this model
# (docs/validation-eger.md); rms: named parameters <name>.rms_force.
operating_forces:
  - name: traction
    body: front_axle
    point: {value: [0, 0, 0], source: "front axle ground contact: the driven wheels' longitudinal force fluctuation (throttle and brake modulation, torque-converter surge, wheel spin on a wet floor) acts at the contact patches"}
    direction: x
    rms: {value: 5330, source: "calibrated with this model on the seat vibration of the seven LHDs of Eger et al. (2008): road on their awz (Gd(n0) 7.70e-4 m^3), then this force and the other on awx and awy, loaded haul at 10 km/h (studies/validation/eger_loo.py, docs/validation-eger.md)"}
    centre_hz: {value: 1.5, source: "assumed: operator throttle/brake modulation and driveline surge, 0.5-5 Hz"}
    damping_ratio: {value: 0.7, source: "assumed broad band (half-power band about 0.6-3.5 Hz)"}
  - name: lateral
    body: front_axle
    point: {value: [0, 0, 0], source: "front axle ground contact: lateral tyre force fluctuation from steering corrections and the articulation's snaking in a drift"}
    direction: y
    rms: {value: 3920, source: "calibrated with this model on the seat vibration of the seven LHDs of Eger et al. (2008): road on their awz (Gd(n0) 7.70e-4 m^3), then this force and the other on awx and awy, loaded haul at 10 km/h (studies/validation/eger_loo.py, docs/validation-eger.md)"}
    centre_hz: {value: 1.0, source: "assumed: steering corrections and articulation snaking, 0.3-3 Hz"}
    damping_ratio: {value: 0.7, source: "assumed broad band"}
  - name: bucket
    body: boom
    point: {value: [3.47, 0, 0.5], source: "bucket cutting edge in the carry position (reach, r1700g.csv)"}
    direction: x
    rms: {value: 0, source: "off: the wheel forces above were calibrated on means over whole load-haul-dump cycles, digging included, so a bucket force would count the digging twice; give it (about 5-10 % of the 170 kN breakout force is a plausible fluctuation) with a digging-phase measurement and switch it on in draw-point scenarios only (scenario operating_forces: {bucket: 1}, others 0)"}
    centre_hz: {value: 2.0, source: "assumed: crowd/dig force fluctuation, 0.7-6 Hz"}
    damping_ratio: {value: 0.7, source: "assumed broad band"}
