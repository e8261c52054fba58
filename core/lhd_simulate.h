/* lhd_simulate.h - time-domain simulation of a vehicle model with SUNDIALS CVODE (the third
 * evaluation path, docs/simulation.md): road input at the contacts, bucket loading impacts,
 * seat end-stops, tyre lift-off and smoothed friction; fixed-rate output through the ISO 2631-1
 * digital weightings and metrics.
 *
 * Equations (about the static equilibrium of the load case, as lhd_model.h):
 *   M q'' + C q' + K q + sum_m d_m^T k_m s_m = Bk u(t) + Bc u'(t) + Bf f(t) + F_bucket(t)
 *                                              + sum_e F_e(q, q', t)
 *   s_m' = d_m q' (+ u'_p) - k_m / c_m(v) s_m,   c_m(v) = c_m + c_speed_m / v
 * The state is [q, q', s]: the n DOFs, their velocities and the deflection s_m of the spring of
 * every series branch m of the model (a connection's Maxwell branch, a rolling tyre's x/y slip
 * branch; d_m = model->series_map row m, u_p the road displacement of its contact when it has
 * one). The series springs start undeflected (they carry no static load). The rolling tyres'
 * slip dampers C / v need the speed v (config speed_m_s). K may be singular (a machine on
 * rolling tyres drifts freely fore-aft): the integration keeps the full q and q' and does not
 * care. f are the vehicle's operating forces, synthesized (below) when config operating_forces
 * is set, applied through model->Bf.
 *
 * Every nonlinear element e acts along one relative coordinate of a connection,
 * delta = D_r q (+ u_p for the vertical direction of road contact p), with a force f on body a
 * (positive = compression for "a carried by b", lhd_model.h) entering as F_e = -D_r^T f:
 *  - end-stop (per connection direction): free travel `compression_m` (delta > 0) and
 *    `extension_m` (delta < 0) from the static position; beyond it a Kelvin-Voigt stop with
 *    penetration p = |delta| - travel: f = +-max(0, k_s p + c_s p') (it pushes, never pulls);
 *  - tyre lift-off (per road contact): the vertical force is unilateral,
 *    F_z = max(0, F_static + k_z delta_z + c_z delta_z' + k_m s_m of its z series branches);
 *    while it is 0 the contact carries no force in any direction: the linear model's x/y tyre
 *    forces are removed too, and so are the forces of every series branch of the contact's
 *    connection (its rolling slip branches included). Such a branch's deflection keeps following
 *    its equation while lifted (as the removed x/y deflections do), so its force returns with
 *    the touch-down and F_z stays continuous for the switch;
 *  - smoothed Coulomb friction: f = F_c tanh(delta' / v_s).
 * The piecewise definitions are handled exactly as a hybrid system: the element states
 * (free/contact, lifted/on ground) are frozen between events, CVODE's root finding locates
 * every switch, and the integrator is re-initialised there, so no step straddles a kink.
 *
 * Bucket loading impact (per pass i at t_i = first_s + i interval_s): a half-sine vertical
 * (downward) force at the bucket point, F(t) = F_pk sin(pi (t - t_i) / t_c) for
 * t_i <= t <= t_i + t_c, sized so that its impulse equals the momentum of the payload falling
 * from the drop height: J = m sqrt(2 g h), F_pk = pi J / (2 t_c). With add_weight the settled
 * payload's weight m g is added too (ramped in linearly over the contact time, then held).
 * Pulse starts and ends are integration breakpoints.
 *
 * Operating forces (lhd_vehicle.h, spectrum lhd_operating_force_psd): each is synthesized as a
 * sum of sinusoids on the uniform frequency lines f_k = k / T, k = 1 .. floor(f_max T), with T
 * the output duration (samples / rate) and f_max = force_f_max_hz (default 100 Hz, the upper
 * band limit of the ISO 2631-1 weightings; the second-order band-pass falls off only as f^-2
 * above its centre), amplitudes sqrt(2 G_F(f_k) / T) and phases uniform from force_seed (an
 * independent stream per force). The force is periodic with period T, so the warm-up sees the
 * end of the record (faded in like the road); it is tabulated with its exact slope by one FFT
 * (8 points per shortest period) and read by cubic Hermite interpolation (amplitude error
 * below 1e-3 at f_max, less below). Its mean square over the output samples is exactly
 * sum_k G_F(f_k) / T (the lines are orthogonal over T; f_max < rate / 2): there is no
 * statistical error in the r.m.s. over the run, only the power outside the lines, about
 * (4 zeta / pi) (f_c / f_max) rms^2 above f_max and (4 zeta / 3 pi) (1 / (T f_c))^3 rms^2 below
 * the first line, plus a rectangle-rule error that is small once T >> 1 / (zeta f_c)
 * (lhd_simulate_get_force_info gives the exact value). The phases make the waveform random:
 * peaks, VDV and the r.m.s. over parts of the run vary with the seed. A linear response's mean
 * square over the run is likewise sum_k |H(f_k)|^2 G_F(f_k) / T once the start-up transient has
 * decayed; compared with a Gaussian process its scatter is far below 1 / (2 sqrt(B_e T)).
 * With operating forces the maximum step is at most 1 / f_max.
 *
 * Integrator: CVODE BDF with Newton iteration, dense direct linear solver (SUNLinSol_Dense; no
 * LAPACK-backed SUNDIALS solver is packaged on Debian) and an analytic Jacobian (the linear
 * part, the series branches' coupling and relaxation, plus the active element terms); maximum
 * step from the config (the simulate runner, studies/lhd_simulate_run.h, uses the road's
 * shortest wavelength / speed). The road is faded in over a warm-up before t = 0 (raised
 * cosine) so the run starts without a start-up shock;
 * outputs and metrics cover 0..duration.
 *
 * Outputs at the fixed rate: seat-pad acceleration x, y, z (kinematic, m/s^2: gravity NOT
 * included - add 9.80665 to z for what an accelerometer reads), the travel and stop force of
 * every end-stop, the vertical load of every road contact (total, static included), the series
 * springs' deflections and the operating forces.
 */
#ifndef LHD_SIMULATE_H
#define LHD_SIMULATE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "lhd_error.h"
#include "lhd_model.h"
#include "lhd_vehicle.h"
#include "lhd_wbv.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LHD_SIMULATE_RATE_DEFAULT 500.0   /* Hz, a seat-pad logger's rate */
#define LHD_SIMULATE_RTOL_DEFAULT 1e-6
#define LHD_SIMULATE_ATOL_DEFAULT 1e-9    /* m and rad (velocities: 10 times this per s) */
#define LHD_SIMULATE_MAX_STEPS_DEFAULT 20000 /* CVODE steps per output interval */
#define LHD_SIMULATE_MAX_EVENTS 10000     /* element switches per output interval (chatter) */
#define LHD_SIMULATE_FORCE_F_MAX_DEFAULT 100.0 /* Hz, highest operating-force line */
#define LHD_SIMULATE_FORCE_MAX_POINTS (1u << 24) /* force table limit (about 5.8 h at 100 Hz) */

/* Road displacement u_m[p] (m) and velocity udot_m_s[p] (m/s) at every road contact p (model
 * order) at time t_s. Return 0, or nonzero to stop the run (LHD_EINTERRUPTED).
 * lhd_profile_eval (lhd_profile.h) has this shape up to the return value. */
typedef int (*lhd_simulate_road_fn)(double t_s, double *u_m, double *udot_m_s, void *user);

typedef struct {
  int connection;              /* index into vehicle->connections */
  int axis;                    /* LHD_DOF_X, _Y or _Z (relative translation) */
  double compression_m;        /* free travel for delta > 0 from the static position, m, > 0 */
  double extension_m;          /* free travel for delta < 0, m, > 0 */
  double stiffness_N_per_m;    /* stop stiffness k_s, > 0 */
  double damping_N_s_per_m;    /* stop damping c_s, >= 0 */
} lhd_simulate_end_stop;

typedef struct {
  int connection;              /* index into vehicle->connections */
  int axis;                    /* LHD_DOF_X, _Y or _Z */
  double force_N;              /* Coulomb level F_c, >= 0 */
  double velocity_m_s;         /* smoothing velocity v_s, > 0 (F reaches 76 % of F_c at v_s) */
} lhd_simulate_friction;

typedef struct {
  int body;                    /* body carrying the bucket (index into vehicle->bodies) */
  double point_m[3];           /* where the payload lands, vehicle frame, m */
  double mass_kg;              /* payload per pass, > 0 */
  double drop_height_m;        /* free-fall height, > 0 */
  double contact_time_s;       /* duration t_c of the half-sine, > 0 */
  size_t passes;               /* number of loading passes (0: no impacts) */
  double first_s;              /* time of the first pass, s (>= 0) */
  double interval_s;           /* time between passes, s (> contact time when passes > 1) */
  bool add_weight;             /* add the settled payload weight m g after each pass */
} lhd_simulate_bucket;

/* Impulse J = m sqrt(2 g h) (N s) and peak F_pk = pi J / (2 t_c) (N) of one pass, for gravity
 * g_m_s2. Either output may be NULL. Errors: LHD_EINVAL (NULL bucket, non-positive values). */
int lhd_simulate_bucket_pulse(const lhd_simulate_bucket *bucket, double g_m_s2,
                              double *impulse_N_s, double *peak_N);

/* The bucket's total vertical force magnitude at time t_s (N, acting downward), including the
 * settled weight when add_weight. */
double lhd_simulate_bucket_force(const lhd_simulate_bucket *bucket, double g_m_s2, double t_s);

/* A declarative applied load: a trapezoid in time that rises linearly from 0 at start_s to its
 * peak over rise_s, holds, and falls back to 0 over rise_s, ending at start_s + duration_s
 * (rise_s = 0: a rectangle; its corners are integration breakpoints). Two kinds:
 *  - a force (body >= 0): peak N along `direction` at `point_m` of `body`, entering as the
 *    generalized force through lhd_model_point_map (premultiplied by M^-1 like the bucket);
 *  - the acceleration of the reference frame (body = LHD_SIMULATE_FRAME): peak m/s^2 along
 *    `direction`; q then describes the motion relative to a frame that accelerates with the
 *    machine (braking, a shuttle reversal), every body carries the d'Alembert force -m_b a_f at
 *    its centre of gravity, and the seat-pad output adds the frame's acceleration, so that it
 *    stays the absolute acceleration an accelerometer reads. */
#define LHD_SIMULATE_FRAME (-1)

typedef struct {
  int body;                    /* body the force acts on (index into vehicle->bodies), or
                                  LHD_SIMULATE_FRAME */
  double point_m[3];           /* point of application, vehicle frame, m (unused for a frame) */
  double direction[3];         /* direction, vehicle frame (normalised on use), non-zero */
  double peak;                 /* peak force N (a force) or acceleration m/s^2 (the frame) */
  double start_s;              /* start, s (any time of the run) */
  double duration_s;           /* > 0, s */
  double rise_s;               /* linear rise and fall time, s, 0 <= rise_s <= duration_s / 2 */
} lhd_simulate_pulse;

/* The pulse's time shape at t_s, 0..1. */
double lhd_simulate_pulse_shape(const lhd_simulate_pulse *pulse, double t_s);

/* One output sample (valid during the callback only). */
typedef struct {
  double t_s;
  double acc_m_s2[3];          /* seat-pad acceleration x, y, z, unweighted, no gravity */
  const double *q;             /* [n] DOFs about static equilibrium (m, rad) */
  const double *qdot;          /* [n] their velocities */
  const double *travel_m;      /* [n_end_stops] delta along the stop axis (m, + compression) */
  const double *stop_force_N;  /* [n_end_stops] stop force on body a (N, + compressive) */
  const double *tyre_load_N;   /* [n_contacts] vertical load, static included (N) */
  const double *series_deflection_m; /* [n_series] series springs' deflections s (m, rad) */
  const double *operating_force_N;   /* [n_forces] operating forces (N; 0 when off) */
  double bucket_force_N;       /* bucket force magnitude (downward), N */
} lhd_simulate_sample;

/* Return 0 to go on, nonzero to stop the run (LHD_EINTERRUPTED). */
typedef int (*lhd_simulate_sample_fn)(const lhd_simulate_sample *sample, void *user);

typedef struct {
  double duration_s;           /* > 0; samples at k / rate, k = 0 .. floor(duration rate) - 1 */
  double rate_hz;              /* output rate, 0 = 500 Hz (>= 250 Hz for the weightings) */
  double warmup_s;             /* >= 0: run-in before t = 0 with the road faded in */
  lhd_simulate_road_fn road;   /* NULL: flat road (u = 0) */
  void *road_user;
  double max_step_s;           /* CVODE maximum step, 0 = unbounded */
  const lhd_simulate_end_stop *end_stops; /* [n_end_stops] */
  size_t n_end_stops;
  const lhd_simulate_friction *friction;  /* [n_friction] */
  size_t n_friction;
  const lhd_simulate_bucket *bucket;      /* NULL: no impacts */
  bool tyre_lift_off;          /* unilateral road contacts */
  double speed_m_s;            /* scenario speed v, m/s, for the slip dampers c + c_speed / v:
                                  > 0 required when a series branch has c_speed > 0, else
                                  ignored (0 allowed) */
  bool operating_forces;       /* apply the vehicle's operating forces (synthesized, above) */
  uint64_t force_seed;         /* their phases */
  double force_f_max_hz;       /* highest line, Hz, 0 = 100 Hz; < rate / 2 */
  const double *force_scale;   /* [n_forces] multiplier of each force's r.m.s. (>= 0; NULL:
                                  1), e.g. a scenario's; read at lhd_simulate_create */
  double force_period_s;       /* period T of the synthesis, s; 0 = the output duration */
  double force_offset_s;       /* the forces are read at t + offset, s: runs that continue one
                                  another with the same period, seed and offsets advancing by
                                  their durations read one continuous record */
  const double *q0;            /* [n] initial DOFs at t = -warmup (NULL: static equilibrium) */
  const double *qdot0;         /* [n] initial velocities (NULL: 0) */
  const double *s0;            /* [n_series] initial series deflections, m or rad (NULL: 0, the
                                  relaxed branches of a run from rest); read at run */
  double *end_state;           /* [2 n + n_series] when non-NULL: q, q', s at t = samples / rate
                                  (one output interval after the last sample), where a
                                  following run continues; written by lhd_simulate_run */
  const lhd_simulate_pulse *pulses; /* [n_pulses] applied force and frame pulses (copied) */
  size_t n_pulses;
  const double *breakpoints_s; /* [n_breakpoints] extra integration breakpoints, s (copied): the
                                  integrator restarts there (kinks of the inputs, e.g. the edges
                                  of a road obstacle) */
  size_t n_breakpoints;
  bool standing;               /* speed_m_s = 0 is a standing machine: the slip dampers are
                                  rigid (relaxation rate 0, the exact limit v -> 0) instead of
                                  an error */
  double rtol;                 /* 0 = LHD_SIMULATE_RTOL_DEFAULT */
  double atol;                 /* 0 = LHD_SIMULATE_ATOL_DEFAULT */
  long max_steps;              /* 0 = LHD_SIMULATE_MAX_STEPS_DEFAULT */
  lhd_simulate_sample_fn on_sample;       /* may be NULL */
  void *sample_user;
  void (*on_progress)(double t_s, double duration_s, void *user); /* about 2 calls/s of
                                                                     simulated time; may be NULL */
  void *progress_user;
} lhd_simulate_config;

typedef struct {
  size_t samples;              /* output samples delivered */
  double rate_hz;
  double duration_s;           /* samples / rate */
  lhd_wbv_axis_metrics axis[LHD_WBV_AXES]; /* seat x, y (Wd) and z (Wk) metrics */
  size_t end_stop_impacts;     /* entries into contact of any stop during 0..duration */
  size_t *stop_impacts;        /* [n_end_stops] per stop (caller's array, may be NULL) */
  double max_stop_force_N;     /* largest |stop force| at the samples (0 without contact) */
  double max_travel_m;         /* largest |travel| of any end-stop at the samples (0 if none) */
  double min_tyre_load_N;      /* smallest contact load at the samples (NaN: no contacts) */
  int min_tyre_contact;        /* its contact index (-1: none) */
  double min_tyre_load_time_s; /* when */
  size_t lift_offs;            /* tyre lift-off events during 0..duration */
  long steps, rhs_evals, jac_evals, events; /* integrator statistics (events: switches) */
  double fail_time_s;          /* on LHD_EINTEGRATOR: the time CVODE stopped at; else NaN */
  int cvode_flag;              /* on LHD_EINTEGRATOR: the CVODE return flag; else 0 */
  lhd_diag diag;               /* on failure: "CVODE failed at t = ... s: CV_...: ..." */
} lhd_simulate_result;

typedef struct lhd_simulate lhd_simulate;

/* The synthesis of one operating force (lhd_simulate_get_force_info). */
typedef struct {
  size_t lines;                /* sinusoids (0 when the forces are off) */
  double f_min_hz, f_max_hz;   /* first and last line, Hz (1 / T and lines / T) */
  double period_s;             /* T, the output duration */
  size_t points;               /* table points per period (a power of two) */
  double target_rms_N;         /* the force's rms_N */
  double rms_N;                /* r.m.s. of the synthesis over the output samples:
                                  sqrt(sum_k G_F(f_k) / T) */
} lhd_simulate_force_info;

/* Prepare a run of `model` (assembled from `vehicle`, which must name a seat point). The
 * config and the arrays it points to are copied except the callbacks' user pointers, q0 and
 * qdot0 (read at lhd_simulate_run). On success *out owns the simulator.
 * The operating forces are synthesized here (memory: 16 bytes per table point and force, plus
 * 40 per point while synthesizing).
 * Errors: LHD_EINVAL (NULL, no seat, bad durations/rates/tolerances, an element on a bad
 * connection/axis or with bad values, a bucket body out of range, a missing, negative or
 * non-finite speed where a slip damper needs it, a series branch without damper, bad operating
 * forces or force band; `diag` gets the reason), LHD_ERANGE (rate outside the weighting
 * filters' range, a force table above LHD_SIMULATE_FORCE_MAX_POINTS), LHD_ENOMEM,
 * LHD_ELAPACK. */
int lhd_simulate_create(const lhd_vehicle *vehicle, const lhd_model *model,
                        const lhd_simulate_config *config, lhd_simulate **out, lhd_diag *diag);

/* Free; NULL is a no-op. */
void lhd_simulate_destroy(lhd_simulate *sim);

/* Describe the synthesis of operating force `force` (model order). Errors: LHD_EINVAL (NULL,
 * index out of range). */
int lhd_simulate_get_force_info(const lhd_simulate *sim, size_t force,
                                lhd_simulate_force_info *out);

/* Run from t = -warmup to duration, delivering samples to on_sample and filling *result (its
 * stop_impacts pointer is kept). May be called again for an identical rerun.
 * Errors: LHD_EINTEGRATOR (CVODE failure: result->fail_time_s, cvode_flag and diag say when
 * and why; the samples before it were delivered), LHD_ENUMERIC (a non-finite state),
 * LHD_EINTERRUPTED (a callback asked to stop), LHD_ENOMEM, LHD_EINVAL (NULL). */
int lhd_simulate_run(lhd_simulate *sim, lhd_simulate_result *result);

#ifdef __cplusplus
}
#endif

#endif
