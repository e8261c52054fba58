/* lhd_retrofit_run.h - the retrofit runner: a seat suspension for a machine already in service
 * (docs/studies.md). Every option - the current seat, each catalogue seat of the study's
 * `retrofit` section and, with `continuous` bounds, the optimal spring and damper - is fitted
 * to the machine and judged over the ensemble: A(8), VDV(8), the seat travel against its limit
 * (sigma x r.m.s. within a fraction of the stroke) and the EU 2002/44/EC verdict. The
 * recommendation is the feasible option with the lowest A(8). It prints nothing and writes no
 * files.
 */
#ifndef LHD_RETROFIT_RUN_H
#define LHD_RETROFIT_RUN_H

#include <stddef.h>

#include "lhd_error.h"
#include "lhd_optimization_file.h"
#include "lhd_run.h"
#include "lhd_study_file.h"
#include "lhd_wbv.h"

#ifdef __cplusplus
extern "C" {
#endif

/* How a seat does over the ensemble: for one operator, or for the operator population. */
typedef struct {
  double a8_m_s2;                /* EU daily exposure A(8), highest axis, m/s^2 */
  double a8_change_percent;      /* against the current seat's (same operator or population), % */
  double a8_vector_m_s2;         /* A(8) of the vector sum, m/s^2 */
  double a8_axis_m_s2[3];        /* A(8) per axis x, y, z with the seated-health factors
                                    (1.4 awx, 1.4 awy, awz), m/s^2 */
  size_t a8_axis;                /* the axis that sets a8_m_s2: 0 x, 1 y, 2 z */
  double vdv8_m_s175;            /* VDV(8) (Gaussian estimate), m/s^1.75 */
  double travel_m;               /* sigma x r.m.s. seat travel, worst scenario, m */
  int feasible;                  /* travel_m within the option's travel_limit_m (to the
                                    optimizer's feasibility tolerance 1e-6 of the limit) */
  lhd_wbv_eu_verdict eu;         /* EU action and limit values, hours to reach them */
} lhd_retrofit_outcome;

/* One operator of the population on a fitted seat. */
typedef struct {
  double mass_kg;                /* the operator's body mass, kg */
  double weight;                 /* share in the population (normalized), 1 */
  double kz_N_per_m;             /* the vertical rate under this operator (an air seat
                                    re-levels), N/m */
  double natural_frequency_hz;   /* of the seat suspension with this operator:
                                    sqrt(kz / m) / 2 pi, m the mass it carries, Hz */
  double damping_ratio;          /* cz / (2 sqrt(kz m)), 1 */
  lhd_retrofit_outcome outcome;
  double seat_value[3];          /* SEAT on the machine over the day (ISO 10326-1: weighted
                                    seat-pad over weighted base r.m.s.), x y z, 1; NaN where
                                    undefined or the vehicle's seat has no base point */
} lhd_retrofit_operator;

/* One seat suspension fitted to the machine, and how it does over the ensemble. */
typedef struct {
  char name[LHD_NAME_MAX + 16];  /* "current seat", the catalogue name, or "optimal (NLOPT
                                    CODE)" with ", vertical kept" when the current vertical
                                    spring and damper were kept (lhd_retrofit_run) */
  int air;                       /* 1: an air seat (its vertical spring re-levels to each
                                    operator), 0: mechanical (constant rate) */
  int lockable;                  /* 1: its fore-aft and lateral isolators are locked in the
                                    scenarios with seat_isolators: locked (rates back to the
                                    current seat's there) */
  double kz_N_per_m, cz_N_s_per_m; /* vertical spring and damper (under the vehicle file's
                                    operator), N/m, N s/m */
  double kx_N_per_m, cx_N_s_per_m; /* fore-aft isolator, N/m, N s/m (0: the seat has none) */
  double ky_N_per_m, cy_N_s_per_m; /* lateral isolator, N/m, N s/m (0: the seat has none) */
  double stroke_m;               /* free travel, m */
  double fit_rms_error;          /* a seat fitted to a measured transmissibility curve: the
                                    fit's r.m.s. and largest relative error of |T|, 1 (0: the
                                    seat was not fitted) */
  double fit_max_error;
  int status;                    /* 0, or why the option could not be evaluated */
  char reason[LHD_DIAG_TEXT_MAX];/* what failed (scenario, constraint, no stroke); "" if ok */
  double travel_limit_m;         /* fraction_of_stroke x stroke, m */
  lhd_retrofit_outcome outcome;  /* over the population as the study's operator_objective
                                    combines it (worst operator, or weighted mean); travel the
                                    worst operator's; eu: the verdict of the operator with the
                                    highest A(8) - the duty is to every worker. Without a
                                    population, the vehicle file's operator. */
  double seat_value[3];          /* SEAT on the machine over the day, x y z, 1 (the governing
                                    operator's; NaN where undefined or without a base point) */
  lhd_retrofit_operator operators[LHD_OPERATORS_MAX]; /* [n_operators] each operator alone */
  size_t n_operators;            /* the study's population (0: none) */
  size_t governing_operator;     /* the operator with the highest A(8) */
} lhd_retrofit_option;

typedef struct {
  lhd_retrofit_option *options;  /* [n_options]: the current seat, the catalogue in file order,
                                    then the continuous optimum when the study asks for it */
  size_t n_options;
  size_t recommended;            /* the feasible catalogue seat with the lowest A(8) - a seat
                                    that can be bought - or, when no catalogue seat is feasible,
                                    the continuous optimum if it is; n_options when none is */
  size_t best_overall;           /* the feasible option other than the current seat with the
                                    lowest A(8) (the continuous optimum may beat the catalogue:
                                    a specification to ask a vendor for); n_options when none */
  int interrupted;               /* the stop flag cut the continuous search short */
} lhd_retrofit_run_result;

/* Evaluate every option of `retrofit` (loaded for `study`) over the study's ensemble. The
 * continuous search (NLopt, multi-start) takes the study's optimizer settings
 * (retrofit->settings); it keeps the current seat's vertical spring and damper when, with the
 * optimum's other values, they meet the travel limit and give an A(8) within 1 % of the
 * optimum's. control may be NULL (default threads, no stop); the result does not depend on
 * the thread count. A catalogue seat that cannot be evaluated is an option with its status
 * and reason, not a failure.
 * Errors: LHD_EINVAL (NULL arguments), LHD_ENOMEM; the current seat's status when it cannot be
 * evaluated (diag "the current seat cannot be evaluated: ..."); the continuous search's
 * (diag "the continuous search failed: ..."). On failure *out holds nothing. */
int lhd_retrofit_run(const lhd_study *study, const lhd_retrofit_study *retrofit,
                     const lhd_run_control *control, lhd_retrofit_run_result *out,
                     lhd_diag *diag);

/* Free a result and zero it; NULL is a no-op. */
/* The study's machine with `option` fitted (its seat rates and stroke, their sources naming
 * the option), e.g. to write the recommendation as a vehicle file. *out is zeroed first; free
 * with lhd_vehicle_free. Errors: LHD_EINVAL, LHD_ENOMEM, LHD_ENOTFOUND (the seat suspension
 * has no such rate). */
int lhd_retrofit_fit(const lhd_study *study, const lhd_retrofit_study *retrofit,
                     const lhd_retrofit_option *option, lhd_vehicle *out);

void lhd_retrofit_run_result_free(lhd_retrofit_run_result *result);

#ifdef __cplusplus
}
#endif

#endif
