/* lhd_vehicle.h - the plain-data description of a machine: rigid bodies, the spring-damper
 * (or rigid) connections between them and to the ground or road, load cases and the seat point.
 *
 * All quantities SI, in the vehicle frame: x forward, y left, z up (ISO 8855), origin anywhere
 * (the bundled files put it on the ground below the front axle). Files in this format are read
 * by lhd_vehicle_file_load() (studies); core only computes with the structs.
 */
#ifndef LHD_VEHICLE_H
#define LHD_VEHICLE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define LHD_NAME_MAX 64

/* Generalized coordinates of a rigid body about its centre of gravity. */
enum lhd_dof { LHD_DOF_X, LHD_DOF_Y, LHD_DOF_Z, LHD_DOF_RX, LHD_DOF_RY, LHD_DOF_RZ, LHD_DOF_COUNT };
#define LHD_DOF_ALL 0x3Fu

/* Body index of the ground (fixed) and of the road (moving input) as a connection end. */
#define LHD_GROUND (-1)
#define LHD_ROAD (-2)

enum lhd_track { LHD_TRACK_CENTER, LHD_TRACK_LEFT, LHD_TRACK_RIGHT };

typedef struct {
  char name[LHD_NAME_MAX];
  double mass_kg;               /* > 0 */
  double inertia_kg_m2[3][3];   /* about the CG in vehicle axes, symmetric positive definite */
  double cg_m[3];               /* centre of gravity, vehicle frame, m */
  unsigned dof_mask;            /* bit (1u << enum lhd_dof) set: that DOF is active */
} lhd_body;

/* A series spring-damper (Maxwell branch) acting along one relative direction of a
 * connection, in parallel with the connection's own k and c: a spring k in series with a damper
 * c. It carries no static load (the damper relaxes), adds one first-order state (the spring's
 * deflection s: c (delta' - s') = k s, force k s) and has the complex stiffness
 * k c i w / (k + c i w). Parameter names "<param>.series_k<dir>", "<param>.series_c<dir>". */
typedef struct {
  int direction;                /* enum lhd_dof */
  double k;                     /* series spring, N/m or N m/rad, > 0 */
  double c;                     /* series damper, N s/m or N m s/rad, > 0 */
} lhd_maxwell;

/* At most one series branch per direction of a connection. */
#define LHD_MAXWELL_MAX LHD_DOF_COUNT

/* The in-plane behaviour of a rolling tyre on a road contact: in x (longitudinal) and y
 * (lateral) the carcass spring in series with a slip damper C/v, v the scenario's speed, where
 * the slip stiffness C = coefficient * Fz follows the tyre's static load Fz in the load case
 * (C_kappa per unit slip longitudinally, C_alpha per radian laterally). The relaxation length
 * is C / k_carcass. Parameter names "<param>.carcass_kx", "<param>.carcass_ky",
 * "<param>.c_kappa_per_load", "<param>.c_alpha_per_load". */
typedef struct {
  int enabled;                  /* 1: x and y are slip-based (the connection's kx ky cx cy are 0) */
  double carcass_k[2];          /* carcass stiffness x, y, N/m, > 0 */
  double slip_per_load[2];      /* C_kappa / Fz (1 per unit slip), C_alpha / Fz (1 per rad), > 0 */
} lhd_rolling_tyre;

typedef struct {
  char name[LHD_NAME_MAX];      /* unique among connections */
  char param[LHD_NAME_MAX];     /* parameter prefix, e.g. "cab_mount" for four mounts; design
                                   variables address "<param>.kz"; defaults to name */
  int body_a;                   /* index into lhd_vehicle.bodies */
  int body_b;                   /* index, LHD_GROUND or LHD_ROAD */
  double point_a_m[3];          /* attachment on body a, vehicle frame, m */
  double point_b_m[3];          /* attachment on body b (ground/road: the contact point), m */
  double k[LHD_DOF_COUNT];      /* stiffness kx ky kz (N/m), krx kry krz (N m/rad), >= 0 */
  double c[LHD_DOF_COUNT];      /* damping cx cy cz (N s/m), crx cry crz (N m s/rad), >= 0 */
  unsigned rigid_mask;          /* relative DOFs held rigid (a constraint, not a stiff spring) */
  enum lhd_track track;         /* road connections: which wheel track the contact runs in */
  double stroke_m;              /* free travel along z (end stop to end stop), m; 0 = none given
                                   (seat suspensions: the manufacturer's stroke) */
  lhd_maxwell maxwell[LHD_MAXWELL_MAX]; /* [n_maxwell] series branches, distinct directions */
  size_t n_maxwell;
  lhd_rolling_tyre rolling;     /* road contacts only */
} lhd_connection;

/* Most operating forces a vehicle may have. */
#define LHD_OPERATING_FORCES_MAX 16

/* An operating force (traction/braking fluctuation, bucket forces) at a point of a body: a
 * stationary random force along one vehicle axis whose one-sided PSD is a second-order band-pass
 *   G_F(f) = 2 q |H(i 2 pi f)|^2,  H(s) = 2 zeta w_c s / (s^2 + 2 zeta w_c s + w_c^2),
 *   q = rms^2 / (zeta w_c)  (so that the integral of G_F over f is rms^2),
 * independent of the road and of the other forces. Its intensity is the named parameter
 * "<name>.rms_force". */
typedef struct {
  char name[LHD_NAME_MAX];      /* unique among operating forces */
  int body;                     /* index into lhd_vehicle.bodies */
  double point_m[3];            /* point of application, vehicle frame, m */
  int direction;                /* LHD_DOF_X, _Y or _Z (vehicle frame) */
  double rms_N;                 /* r.m.s. force, N, >= 0 */
  double centre_hz;             /* band-pass centre frequency f_c = w_c / 2 pi, Hz, > 0 */
  double damping_ratio;         /* band-pass damping ratio zeta (bandwidth 2 zeta f_c), > 0 */
} lhd_operating_force;

typedef struct {
  char name[LHD_NAME_MAX];
  int payload_body;             /* body carrying the payload, -1 = no payload */
  double payload_mass_kg;       /* >= 0 */
  double payload_inertia_kg_m2[3][3]; /* payload about its own CG, vehicle axes */
  double payload_cg_m[3];       /* payload CG, vehicle frame, m */
} lhd_load_case;

/* Where a value came from ("dotted key path" -> free text), for reports and audits. */
typedef struct {
  char *key;
  char *source;
} lhd_provenance;

typedef struct {
  char name[LHD_NAME_MAX];
  char *description;            /* owned, may be NULL */
  double gravity_m_per_s2;      /* default 9.80665 */
  lhd_body *bodies;             /* [n_bodies], owned */
  size_t n_bodies;
  lhd_connection *connections;  /* [n_connections], owned */
  size_t n_connections;
  lhd_load_case *load_cases;    /* [n_load_cases] >= 1 (an "empty" case is implied), owned */
  size_t n_load_cases;
  int seat_body;                /* body whose point is the seat-pad output, -1 = none given */
  double seat_point_m[3];       /* seat-pad (operator interface) point, vehicle frame, m */
  double seat_yaw_deg;          /* the operator's facing direction, degrees counter-clockwise
                                   from the vehicle's x (90: facing left); the seat output's ISO
                                   x and y axes follow the operator */
  int seat_base_body;            /* body of the seat's base point (cab floor under the seat), -1 =
                                    none given */
  double seat_base_point_m[3];   /* seat base point, vehicle frame, m */
  double seat_operator_mass_kg;  /* operator's body mass included in the seat body's mass, kg; 0 =
                                    not given */
  lhd_operating_force *operating_forces; /* [n_operating_forces <= LHD_OPERATING_FORCES_MAX],
                                            owned */
  size_t n_operating_forces;
  lhd_provenance *provenance;   /* [n_provenance], owned */
  size_t n_provenance;
} lhd_vehicle;

/* Free everything a vehicle owns and zero it. NULL is a no-op. */
void lhd_vehicle_free(lhd_vehicle *vehicle);

/* Deep copy (*out zeroed first; src and out must differ). Errors: LHD_EINVAL, LHD_ENOMEM. */
int lhd_vehicle_copy(const lhd_vehicle *src, lhd_vehicle *out);

/* Index of the body / load case with this name, or -1. */
int lhd_vehicle_body_index(const lhd_vehicle *vehicle, const char *name);
int lhd_vehicle_load_case_index(const lhd_vehicle *vehicle, const char *name);

/* Named model parameters. `name` is "<param>.<field>" where field is one of kx ky kz krx kry krz
 * cx cy cz crx cry crz, series_k<dir> series_c<dir> (a series branch), carcass_kx carcass_ky
 * c_kappa_per_load c_alpha_per_load (a rolling tyre), stroke - every connection whose param prefix
 * matches is addressed -, "<body>.mass", "<force>.rms_force", or "<load case>.payload_mass" (a
 * load case with a payload: its CG stays, its inertia scales with the mass).
 * lhd_vehicle_param_get returns the value of the first match; _set sets all matches.
 * Errors: LHD_ENOTFOUND (unknown name), LHD_EINVAL (set: negative or non-finite; zero for a
 * mass, series or rolling-tyre value). */
int lhd_vehicle_param_get(const lhd_vehicle *vehicle, const char *name, double *value);
int lhd_vehicle_param_set(lhd_vehicle *vehicle, const char *name, double value);

/* Record where the value of parameter `name` now comes from, for every place it addresses
 * (replacing the file's source there), e.g. after a design was applied. Errors: LHD_EINVAL,
 * LHD_ENOTFOUND, LHD_ENOMEM. */
int lhd_vehicle_param_set_source(lhd_vehicle *vehicle, const char *name, const char *source);

/* Turn the rigid direction named by a stiffness or damping parameter ("axle_rear.kz" -> z of
 * every axle_rear connection) into a spring-damper direction, so that a retrofit suspension can
 * be sized where the machine has none. Returns the number of connections released (0 when the
 * direction was not rigid anywhere). Errors: LHD_ENOTFOUND (unknown name), LHD_EINVAL. */
int lhd_vehicle_param_release(lhd_vehicle *vehicle, const char *name);

/* Short name of a DOF ("x", "ry", ...) and its unit ("m" or "rad"). */
const char *lhd_dof_name(int dof);
const char *lhd_dof_unit(int dof);

#ifdef __cplusplus
}
#endif

#endif
