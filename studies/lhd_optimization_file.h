/* lhd_optimization_file.h - the `design`, `objectives`, `constraints` and `optimizer` sections
 * of a study file (docs/optimization.md) as a design problem and optimizer settings.
 */
#ifndef LHD_OPTIMIZATION_FILE_H
#define LHD_OPTIMIZATION_FILE_H

#include <stddef.h>

#include "lhd_design_problem.h"
#include "lhd_error.h"
#include "lhd_optimizer.h"
#include "lhd_shock_eval.h"
#include "lhd_study_file.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  lhd_design_problem problem;   /* refers to the study's vehicle and ensemble */
  lhd_opt_settings settings;
  size_t pareto_points;         /* epsilon-constraint points including both ends, >= 2 */
  lhd_time_domain time_domain;  /* the `time_domain` section (present false without one) with
                                   the study's simulation section; owned */
} lhd_optimization;

/* Parse the optimization sections of the study file `path` (already loaded as `study`), with
 * the `time_domain` section and, when that or an end_stop_impacts constraint needs it, the
 * `simulation` section (an end_stop_impacts constraint without its own free travels takes those
 * of the simulation's end-stop on its connection and axis). Free with lhd_optimization_free.
 * Errors: LHD_EIO, LHD_EPARSE (diag "FILE:LINE:COL: error: ... (key PATH)"), LHD_ENOMEM. */
int lhd_optimization_file_load(const char *path, const lhd_study *study, lhd_optimization *out,
                               lhd_diag *diag);

/* Free what an optimization owns (its time-domain section) and zero it; NULL is a no-op. */
void lhd_optimization_free(lhd_optimization *optimization);

enum lhd_doe_method { LHD_DOE_LHS, LHD_DOE_SOBOL, LHD_DOE_FACTORIAL };

typedef struct {
  lhd_design_problem problem;   /* variables: doe.variables or the design section; objectives
                                   a8 and a8_vector; constraints: the constraints section */
  enum lhd_doe_method method;
  size_t points;                /* lhs / sobol */
  size_t levels[LHD_OPT_MAX_VARIABLES]; /* factorial levels per variable */
  unsigned long seed;           /* lhs */
} lhd_doe;

/* Parse the `doe` section (with `design` / `constraints` as above) of the study file `path`.
 * Errors as lhd_optimization_file_load. */
int lhd_doe_file_load(const char *path, const lhd_study *study, lhd_doe *out, lhd_diag *diag);

typedef struct {
  lhd_design_problem problem;   /* variables: sensitivity.variables or the design section */
  char output[LHD_NAME_MAX];    /* the analysed quantity: a metric (a8, a8_vector, a8_x, a8_y,
                                   a8_z, vdv8, worst_av) or a constraint's name */
  int run_oat, run_morris, run_sobol;
  size_t oat_points;            /* values per one-at-a-time sweep, >= 2 */
  size_t morris_trajectories, morris_levels;
  unsigned long morris_seed;
  size_t sobol_samples, sobol_bootstrap;
  unsigned long sobol_seed;
} lhd_sensitivity_study;

/* Parse the `sensitivity` section of the study file `path`. Errors as above. */
int lhd_sensitivity_file_load(const char *path, const lhd_study *study,
                              lhd_sensitivity_study *out, lhd_diag *diag);

#define LHD_RETROFIT_MAX_SEATS 32
#define LHD_RETROFIT_MAX_TEST_MASSES 8
/* Longest path of a catalogue seat's transmissibility curve as written, with its NUL. */
#define LHD_RETROFIT_PATH_MAX 512

/* How a seat suspension's vertical spring follows the suspended mass: a mechanical spring keeps
 * its rate; an air spring re-levels (its pressure follows the load), so its rate scales with the
 * mass and the natural frequency stays. The damper keeps its coefficient in both. */
enum lhd_seat_type { LHD_SEAT_MECHANICAL, LHD_SEAT_AIR };

/* A catalogue seat. Its vertical suspension is given as kz and cz, as a natural frequency and
 * damping ratio at a mass, or as a measured transmissibility curve (`transmissibility`, a CSV
 * `freq_hz,transmissibility`, with the test mass `mass_kg`) to which kz and cz are fitted by
 * lhd_seat_fit (core/lhd_seat_fit.h); a fit with a large error is kept, with its error. */
typedef struct {
  char name[LHD_NAME_MAX];
  enum lhd_seat_type type;
  double kz_N_per_m, cz_N_s_per_m; /* vertical spring and damper of the seat suspension, at
                                      rated_mass_kg for an air seat */
  double rated_mass_kg;            /* the suspended mass the vendor's data refer to (a curve's
                                      test mass), kg (0: not given; required for an air seat) */
  double natural_frequency_hz;     /* as the vendor gave it or as fitted to the curve, Hz (0: kz,
                                      cz were given) */
  double damping_ratio;            /* as the vendor gave it or as fitted, 1 (0: kz, cz were
                                      given) */
  double kx_N_per_m, cx_N_s_per_m; /* fore-aft isolator (0: keep the vehicle's) */
  double ky_N_per_m, cy_N_s_per_m; /* lateral isolator (0: keep the vehicle's) */
  double stroke_m;                 /* its free travel (0: keep the vehicle's) */
  char transmissibility_path[LHD_RETROFIT_PATH_MAX]; /* the fitted curve's file as written
                                      (relative to the study file), "" when none */
  double fit_rms_error;            /* r.m.s. relative error of the fitted |T|, 1 (0: no fit) */
  double fit_max_error;            /* largest relative error, 1 */
  size_t fit_points;               /* points of the curve */
  int lockable;                    /* 1: the fore-aft and lateral isolators can be locked */
} lhd_retrofit_seat;

typedef struct {
  char seat[LHD_NAME_MAX];       /* seat suspension connection (parameter group), default seat */
  lhd_retrofit_seat catalogue[LHD_RETROFIT_MAX_SEATS];
  size_t n_catalogue;
  int continuous;                /* also search kz, cz (and kx, cx) within the bounds below */
  int fore_aft;                  /* the continuous search includes kx, cx */
  double kz_bounds[2], cz_bounds[2], kx_bounds[2], cx_bounds[2];
  double sigma, fraction_of_stroke; /* travel constraint: sigma x r.m.s. <= fraction x stroke */
  lhd_opt_settings settings;     /* the continuous search: the study's `optimizer` section, else
                                    the optimizer's defaults with 3 starts */
  enum lhd_response_method method; /* evaluation path (`optimizer.method`, default covariance) */
  double test_masses_kg[LHD_RETROFIT_MAX_TEST_MASSES]; /* laboratory test masses (seattest),
                                    default the light and heavy operator 55 and 98 kg */
  size_t n_test_masses;
  unsigned input_classes;        /* ISO 7096 classes of the laboratory test: bit i = EM(i+1),
                                    default all nine */
} lhd_retrofit_study;

/* Parse the `retrofit` section of the study file `path`. Errors as above. */
int lhd_retrofit_file_load(const char *path, const lhd_study *study, lhd_retrofit_study *out,
                           lhd_diag *diag);

#ifdef __cplusplus
}
#endif

#endif
