/* Shock-aware optimization on the quarter car with a suspended seat
 * (studies/vehicles/quarter-car-seat.yaml):
 *  - the frequency-domain end-stop impact rate (Rice's formula on the covariance path's r.m.s.
 *    travel and travel rate) against the impact count of long time-domain runs of the linear
 *    model (stops of negligible stiffness, so every impact is a crossing of the free travel),
 *    within the count's statistical error;
 *  - its analytic gradient against central differences of the evaluation;
 *  - a tighter end-stop limit moves the time-domain optimum to a stiffer and/or more damped
 *    seat, and each polished optimum is the best feasible cell of a brute-force grid over
 *    (k, c) evaluated with the same time-domain evaluation (common random numbers), within one
 *    grid step;
 *  - a VDV(8) limit holds with the simulated VDV(8) after the polish;
 *  - Dzd and MTVV limits, which the search does not see, are enforced by the polish with the
 *    simulated values: a tight Dzd limit gives a more damped seat than a loose one, and each
 *    polished optimum is the best feasible cell of a grid within one step, as above;
 *  - the time-domain metrics do not depend on the thread count.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "lhd_design_problem.h"
#include "lhd_error.h"
#include "lhd_optimization_file.h"
#include "lhd_optimize_run.h"
#include "lhd_shock_eval.h"
#include "lhd_study_file.h"
#include "test_helpers.h"

typedef struct {
  lhd_study study;
  lhd_optimization opt;
} shock_study;

/* Write NAME (the seated quarter car on a rough road, seat kz and cz as the variables of
 * `design`, minimize A(8) with at most `limit` end-stop impacts a day; `tail` appended: more
 * constraints, then other sections) and load it. */
static void load_box(const char *name, const char *design, double limit, const char *tail,
                     shock_study *s) {
  char vehicle[1024], text[4096];
  lhd_diag diag = {0};
  assert_int_equal(enter_scratch_dir(), 0);
  snprintf(text, sizeof text,
           "name: shock\n"
           "vehicle: %s\n"
           "ensemble:\n"
           "  scenarios:\n"
           "    - {name: site_road, load_case: empty, road: D, speed_kmh: 30, hours: 4}\n"
           "design:\n"
           "%s"
           "objectives: [a8]\n"
           "optimizer: {algorithm: slsqp, starts: 2, seed: 1, max_evaluations: 100}\n"
           "constraints:\n"
           "  - {name: stops, type: end_stop_impacts, connection: seat, limit: %g}\n"
           "%s",
           bundled_vehicle("quarter-car-seat.yaml", vehicle, sizeof vehicle), design, limit, tail);
  assert_non_null(write_text_file(name, text));
  int rc = lhd_study_file_load(name, &s->study, &diag);
  if (!rc) rc = lhd_optimization_file_load(name, &s->study, &s->opt, &diag);
  if (rc) print_error("%s\n", diag.text);
  assert_int_equal(rc, LHD_OK);
}

/* The box of every test but the dose limits'. */
static const char full_box[] = "  - {param: seat.kz, lower: 2000, upper: 40000}\n"
                               "  - {param: seat.cz, lower: 100, upper: 4000}\n";

static void load(const char *name, double limit, const char *tail, shock_study *s) {
  load_box(name, full_box, limit, tail, s);
}

static void unload(shock_study *s) {
  lhd_optimization_free(&s->opt);
  lhd_study_free(&s->study);
}

/* Rice against the linear time domain: stops of 1e-6 N/m take no force, so each entry into
 * contact is an up-crossing of the free travel (either side) by the linear model's travel. */
static void test_rice_against_linear_time_domain(void **state) {
  (void)state;
  shock_study s;
  load("rice.yaml", 0,
       "simulation:\n"
       "  road: {amplitudes: gaussian}\n"
       "  end_stops: [{connection: seat, axis: z, stiffness: 1.0e-6, damping: 0, "
       "compression: 0.04, extension: 0.03}]\n"
       "time_domain: {duration: 400, seeds: [1, 2, 3], polish: {max_evaluations: 0}}\n",
       &s);
  const lhd_design_problem *p = &s.opt.problem;
  /* the free travels come from the simulation's end-stop */
  assert_true(p->constraints[0].compression_m == 0.04 && p->constraints[0].extension_m == 0.03);
  const double designs[3][2] = {{6000, 400}, {2500, 300}, {3000, 600}};
  const double *xs[3] = {designs[0], designs[1], designs[2]};
  lhd_shock_metrics td[3];
  lhd_run_control control = {0};
  assert_int_equal(lhd_shock_evaluate(&s.study, &s.opt.time_domain, p, xs, 3, &control, td),
                   LHD_OK);
  for (int d = 0; d < 3; d++) {
    lhd_design_eval e;
    assert_int_equal(lhd_design_evaluate(p, designs[d], &e, NULL, NULL), LHD_OK);
    assert_int_equal(td[d].status, LHD_OK);
    double rice = e.g[0] + p->constraints[0].impacts_per_day;
    /* the count over 3 x 400 s, scaled to 4 h: Poisson standard error sqrt(count) */
    double count = td[d].constraint_per_day[0] * 3.0 * 400.0 / (4.0 * 3600.0);
    double sigma = sqrt(fmax(count, 1.0)) * 4.0 * 3600.0 / (3.0 * 400.0);
    print_message("kz %g cz %g: Rice %.1f, time domain %.1f (%.0f crossings) per day, "
                  "%+.2f sigma\n", designs[d][0], designs[d][1], rice,
                  td[d].constraint_per_day[0], count, (td[d].constraint_per_day[0] - rice) / sigma);
    assert_true(count > 30); /* enough crossings for the comparison to mean something */
    assert_true(fabs(td[d].constraint_per_day[0] - rice) <= 3.0 * sigma);
  }
  unload(&s);
}

/* d g / d u of the Rice constraint, analytic against central differences in the scaled
 * variables (log10 kz, log10 cz). */
static void test_rice_gradient(void **state) {
  (void)state;
  shock_study s;
  load("gradient.yaml", 100, "  - {name: vdv, type: vdv8, limit: 9.1}\n", &s);
  const lhd_design_problem *p = &s.opt.problem;
  assert_int_equal(p->n_constraints, 2);
  const double x[2] = {5000, 350};
  double df[4], dg[4], u[2];
  lhd_design_eval e;
  assert_int_equal(lhd_design_gradient(p, x, 1e-5, &e, df, dg, NULL), LHD_OK);
  lhd_design_to_scaled(p, x, u);
  for (int i = 0; i < 2; i++) {
    double h = 1e-4, up[2] = {u[0], u[1]}, um[2] = {u[0], u[1]}, xp[2], xm[2];
    up[i] += h;
    um[i] -= h;
    lhd_design_from_scaled(p, up, xp);
    lhd_design_from_scaled(p, um, xm);
    lhd_design_eval ep, em;
    assert_int_equal(lhd_design_evaluate(p, xp, &ep, NULL, NULL), LHD_OK);
    assert_int_equal(lhd_design_evaluate(p, xm, &em, NULL, NULL), LHD_OK);
    for (int j = 0; j < 2; j++) {
      double fd = (ep.g[j] - em.g[j]) / (2 * h);
      print_message("d g%d / d u%d: analytic %.8g, central difference %.8g\n", j, i,
                    dg[j * 2 + i], fd);
      assert_close(dg[j * 2 + i], fd, 2e-5);
    }
  }
  unload(&s);
}

/* The study's time-domain problem, the grid and the polish (docs/optimization.md). */
#define GRID 9

typedef struct {
  double x[2];
  double a8, impacts, dzd, mtvv;
} cell;

/* The sections of the end-stop grid and polish: the seat's end-stops, 2 seeds x 30 s. */
static const char grid_sections[] =
    "simulation:\n"
    "  end_stops: [{connection: seat, axis: z, stiffness: 1.2e5, damping: 1500, "
    "compression: 0.04, extension: 0.04}]\n"
    "time_domain: {duration: 30, seeds: [1, 2], verify: best, polish: {max_evaluations: 60, "
    "step: 0.125, min_step: 0.0625}}\n";

/* A brute-force grid: log-spaced over the variables' box of study g, each cell simulated with
 * the same lhd_shock_evaluate as the polish (common random numbers); step: log10 of the ratio
 * between neighbours, per variable. */
static void fill_grid(const shock_study *g, cell *cells, double step[2]) {
  const double *xs[GRID * GRID];
  for (int i = 0; i < 2; i++)
    step[i] = log10(g->opt.problem.vars[i].upper / g->opt.problem.vars[i].lower) / (GRID - 1);
  for (size_t a = 0; a < GRID; a++)
    for (size_t b = 0; b < GRID; b++) {
      cell *c = &cells[a * GRID + b];
      c->x[0] = g->opt.problem.vars[0].lower * pow(10.0, step[0] * (double)a);
      c->x[1] = g->opt.problem.vars[1].lower * pow(10.0, step[1] * (double)b);
      xs[a * GRID + b] = c->x;
    }
  lhd_shock_metrics *m = calloc(GRID * GRID, sizeof *m);
  assert_non_null(m);
  lhd_run_control control = {0};
  assert_int_equal(lhd_shock_evaluate(&g->study, &g->opt.time_domain, &g->opt.problem, xs,
                                      GRID * GRID, &control, m),
                   LHD_OK);
  for (size_t i = 0; i < GRID * GRID; i++) {
    assert_int_equal(m[i].status, LHD_OK);
    cells[i].a8 = m[i].a8_m_s2;
    cells[i].impacts = m[i].constraint_per_day[0];
    cells[i].dzd = m[i].dzd_m_s2;
    cells[i].mtvv = m[i].mtvv_m_s2;
  }
  free(m);
}

/* The grid's lowest A(8) among the cells whose `field` (offset of a double in cell) is at most
 * `limit`. */
static const cell *best_cell(const cell *cells, size_t field, double limit) {
  const cell *best = NULL;
  for (size_t i = 0; i < GRID * GRID; i++) {
    double v;
    memcpy(&v, (const char *)&cells[i] + field, sizeof v);
    if (v <= limit && (!best || cells[i].a8 < best->a8)) best = &cells[i];
  }
  return best;
}

/* The polished optimum within one grid step of the grid's best feasible cell, and no worse than
 * it by more than the A(8) change of one step there. */
static void assert_near_best(const double polished[2], double a8, const cell *best,
                             const double step[2]) {
  assert_non_null(best);
  for (int i = 0; i < 2; i++)
    assert_true(fabs(log10(polished[i] / best->x[i])) <= step[i] * 1.0001);
  assert_true(a8 <= best->a8 * 1.02);
}

static void test_tight_limit_moves_optimum(void **state) {
  (void)state;
  const double limits[2] = {1500, 480};
  shock_study g;
  load("grid.yaml", limits[0], grid_sections, &g);
  cell *grid = calloc(GRID * GRID, sizeof *grid);
  assert_non_null(grid);
  double grid_step[2];
  fill_grid(&g, grid, grid_step);
  unload(&g);
  double polished[2][2];
  for (int l = 0; l < 2; l++) {
    shock_study s;
    load("limit.yaml", limits[l], grid_sections, &s);
    lhd_optimize_run_result r;
    lhd_diag diag = {0};
    assert_int_equal(lhd_optimize_run(&s.study, &s.opt, NULL, &r, &diag), LHD_OK);
    assert_true(r.td.polished);
    assert_true(r.td.polish_feasible);
    const lhd_shock_metrics *pm = &r.td.polish_result_td;
    assert_true(pm->constraint_per_day[0] <= limits[l]);
    const cell *best = best_cell(grid, offsetof(cell, impacts), limits[l]);
    assert_non_null(best);
    memcpy(polished[l], r.td.polish_result.x, sizeof polished[l]);
    print_message("limit %g a day: polished kz %.0f cz %.0f, td A(8) %.4f, %.0f impacts; grid "
                  "best kz %.0f cz %.0f, A(8) %.4f, %.0f impacts (%zu designs simulated)\n",
                  limits[l], polished[l][0], polished[l][1], pm->a8_m_s2,
                  pm->constraint_per_day[0], best->x[0], best->x[1], best->a8, best->impacts,
                  r.td.polish_evaluations);
    assert_near_best(polished[l], pm->a8_m_s2, best, grid_step);
    lhd_optimize_run_result_free(&r);
    unload(&s);
  }
  free(grid);
  /* the tight limit: stiffer and/or more damped, never softer and less damped */
  assert_true(polished[1][0] >= polished[0][0] * 0.999 && polished[1][1] >= polished[0][1] * 0.999);
  assert_true(polished[1][0] > polished[0][0] * 1.01 || polished[1][1] > polished[0][1] * 1.01);
}

/* A daily-dose limit (ISO 2631-5 Dzd) has no frequency-domain estimate: the search leaves it
 * out, the polish enforces it with the simulated Dzd. The dose falls steeply where the seat
 * stops bottoming out on its end-stops (whose shocks the sixth-power dose weighs), right beside
 * the time-domain A(8) optimum, and has a shallow minimum just above it; a box around there
 * (kz 2-8 kN/m, cz 400-1600 N s/m) and a fine polish resolve it. A tight limit moves the
 * polished optimum to a more damped seat than a loose one, each the best feasible cell of a
 * 9 x 9 grid over that box within one step; the same for an MTVV limit. */
static void test_dose_limits_move_optimum(void **state) {
  (void)state;
  static const char box[] = "  - {param: seat.kz, lower: 2000, upper: 8000}\n"
                            "  - {param: seat.cz, lower: 400, upper: 1600}\n";
  static const struct {
    const char *type;
    size_t field;
    double limit;
  } cases[3] = {{"dzd", offsetof(cell, dzd), 30.0},
                {"dzd", offsetof(cell, dzd), 8.5},
                {"mtvv", offsetof(cell, mtvv), 1.0}};
  static const char sections[] =
      "simulation:\n"
      "  end_stops: [{connection: seat, axis: z, stiffness: 1.2e5, damping: 1500, "
      "compression: 0.04, extension: 0.04}]\n"
      "time_domain: {duration: 30, seeds: [1, 2], verify: best, polish: "
      "{max_evaluations: 60, step: 0.125, min_step: 0.03125}}\n";
  cell *near = calloc(GRID * GRID, sizeof *near);
  assert_non_null(near);
  double step[2], polished[3][2];
  for (int l = 0; l < 3; l++) {
    char tail[1024];
    snprintf(tail, sizeof tail, "  - {name: dose, type: %s, limit: %g}\n%s", cases[l].type,
             cases[l].limit, sections);
    shock_study s;
    load_box("dose.yaml", box, 1e7, tail, &s); /* an end-stop limit that never binds */
    assert_int_equal(s.opt.time_domain.polish_max_evaluations, 60);
    if (l == 0) fill_grid(&s, near, step);
    lhd_optimize_run_result r;
    lhd_diag diag = {0};
    assert_int_equal(lhd_optimize_run(&s.study, &s.opt, NULL, &r, &diag), LHD_OK);
    assert_true(r.td.polished);
    assert_true(r.td.polish_feasible);
    const lhd_shock_metrics *pm = &r.td.polish_result_td;
    double value;
    assert_int_equal(lhd_shock_constraint_value(&s.opt.problem, 1, pm, &value), LHD_OK);
    assert_true(value == (l < 2 ? pm->dzd_m_s2 : pm->mtvv_m_s2));
    assert_true(value <= cases[l].limit);
    const cell *best = best_cell(near, cases[l].field, cases[l].limit);
    assert_non_null(best);
    double best_value;
    memcpy(&best_value, (const char *)best + cases[l].field, sizeof best_value);
    memcpy(polished[l], r.td.polish_result.x, sizeof polished[l]);
    print_message("%s <= %g: start kz %.0f cz %.0f (%s %.3g); polished kz %.0f cz %.0f, td A(8) "
                  "%.4f, %s %.3g; grid best kz %.0f cz %.0f, A(8) %.4f, %s %.3g (%zu designs "
                  "simulated)\n",
                  cases[l].type, cases[l].limit, r.td.polish_start.x[0],
                  r.td.polish_start.x[1], cases[l].type,
                  l < 2 ? r.td.polish_start_td.dzd_m_s2 : r.td.polish_start_td.mtvv_m_s2,
                  polished[l][0], polished[l][1], pm->a8_m_s2, cases[l].type, value, best->x[0],
                  best->x[1], best->a8, cases[l].type, best_value, r.td.polish_evaluations);
    assert_near_best(polished[l], pm->a8_m_s2, best, step);
    lhd_optimize_run_result_free(&r);
    unload(&s);
  }
  free(near);
  /* the tight dose: more damped */
  assert_true(polished[1][1] > polished[0][1] * 1.01);
}

/* A VDV(8) limit (the EU action value) judged in the time domain: the polished design holds it
 * with the simulated VDV(8), whatever the Gaussian estimate said. */
static void test_vdv_limit_polish(void **state) {
  (void)state;
  shock_study s;
  load("vdv.yaml", 1e6,
       "  - {name: vdv, type: vdv8, limit: 9.1}\n"
       "simulation:\n"
       "  end_stops: [{connection: seat, axis: z, stiffness: 1.2e5, damping: 1500, "
       "compression: 0.04, extension: 0.04}]\n"
       "time_domain: {duration: 30, seeds: [1, 2], verify: best}\n",
       &s);
  assert_int_equal(s.opt.time_domain.polish_max_evaluations, 30); /* the default: judged */
  lhd_optimize_run_result r;
  lhd_diag diag = {0};
  assert_int_equal(lhd_optimize_run(&s.study, &s.opt, NULL, &r, &diag), LHD_OK);
  assert_true(r.td.polished);
  const lhd_shock_metrics *start = &r.td.polish_start_td, *end = &r.td.polish_result_td;
  print_message("VDV(8) %.2f -> %.2f m/s^1.75 (Gaussian estimate at the start %.2f), A(8) "
                "%.4f -> %.4f, %zu designs simulated\n", start->vdv8_m_s175, end->vdv8_m_s175,
                r.td.polish_start.eval.g[1] + 9.1, start->a8_m_s2, end->a8_m_s2,
                r.td.polish_evaluations);
  assert_true(r.td.polish_feasible);
  assert_true(end->vdv8_m_s175 <= 9.1);
  if (start->vdv8_m_s175 <= 9.1) assert_true(end->a8_m_s2 <= start->a8_m_s2);
  lhd_optimize_run_result_free(&r);
  unload(&s);
}

/* The same designs with one and with two threads: bit-identical metrics. */
static void test_thread_invariance(void **state) {
  (void)state;
  shock_study s;
  load("threads.yaml", 500,
       "simulation:\n"
       "  end_stops: [{connection: seat, axis: z, stiffness: 1.2e5, damping: 1500, "
       "compression: 0.04, extension: 0.04}]\n"
       "time_domain: {duration: 10, seeds: [3, 4, 5]}\n",
       &s);
  const double designs[3][2] = {{6000, 400}, {2500, 300}, {12000, 900}};
  const double *xs[3] = {designs[0], designs[1], designs[2]};
  lhd_shock_metrics one[3], two[3];
  lhd_run_control c1 = {.threads = 1}, c2 = {.threads = 2};
  assert_int_equal(lhd_shock_evaluate(&s.study, &s.opt.time_domain, &s.opt.problem, xs, 3, &c1,
                                      one),
                   LHD_OK);
  assert_int_equal(lhd_shock_evaluate(&s.study, &s.opt.time_domain, &s.opt.problem, xs, 3, &c2,
                                      two),
                   LHD_OK);
  for (int d = 0; d < 3; d++) {
    assert_int_equal(one[d].status, LHD_OK);
    assert_int_equal(one[d].runs, 3);
    assert_memory_equal(&one[d].a8_m_s2, &two[d].a8_m_s2,
                        offsetof(lhd_shock_metrics, runs) - offsetof(lhd_shock_metrics, a8_m_s2));
  }
  unload(&s);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rice_gradient),
      cmocka_unit_test(test_thread_invariance),
      cmocka_unit_test(test_vdv_limit_polish),
      cmocka_unit_test(test_rice_against_linear_time_domain),
      cmocka_unit_test(test_tight_limit_moves_optimum),
      cmocka_unit_test(test_dose_limits_move_optimum),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
