/* Working cycles in the time domain (lhd_road_events.h, lhd_cycle_file.h, lhd_cycle_run.h)
 * against independent answers: obstacles against their closed form at every contact with its
 * wheelbase delay; the spacing distributions' sample mean; a half-sine bump under the quarter car
 * against an RK4 integration of the same linear equations; a cycle of identical phases against
 * one uninterrupted run of the scenario path (state, filters and road carried over); a load-case
 * switch without input; braking and bucket-entry pulses against momentum; the per-phase and
 * per-cycle metrics against the same metrics of the whole recorded seat signal; bad input. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "lhd_constants.h"
#include "lhd_cycle_file.h"
#include "lhd_cycle_run.h"
#include "lhd_error.h"
#include "lhd_iso2631_5.h"
#include "lhd_model.h"
#include "lhd_road_events.h"
#include "lhd_simulate.h"
#include "lhd_simulate_run.h"
#include "lhd_simulation_file.h"
#include "lhd_study_file.h"
#include "lhd_vehicle_file.h"
#include "lhd_wbv.h"
#include "test_helpers.h"

/* ---- helpers */

typedef struct {
  size_t n, cap, dofs;
  double *t, *acc, *qd; /* acc: 3 per sample; qd: dofs per sample */
  size_t *phase;
} recorder;

static void record_one(recorder *r, const lhd_simulate_sample *s, size_t phase) {
  if (r->n == r->cap) {
    r->cap = r->cap ? 2 * r->cap : 8192;
    r->t = realloc(r->t, r->cap * sizeof *r->t);
    r->acc = realloc(r->acc, 3 * r->cap * sizeof *r->acc);
    r->qd = realloc(r->qd, (r->dofs + 1) * r->cap * sizeof *r->qd);
    r->phase = realloc(r->phase, r->cap * sizeof *r->phase);
    assert_non_null(r->t);
    assert_non_null(r->acc);
    assert_non_null(r->qd);
    assert_non_null(r->phase);
  }
  r->t[r->n] = s->t_s;
  memcpy(r->acc + 3 * r->n, s->acc_m_s2, 3 * sizeof(double));
  memcpy(r->qd + r->dofs * r->n, s->qdot, r->dofs * sizeof(double));
  r->phase[r->n] = phase;
  r->n++;
}

static int record_cycle(size_t phase, const lhd_simulate_sample *s, void *user) {
  record_one(user, s, phase);
  return 0;
}

static int record_run(const lhd_simulate_sample *s, void *user) {
  record_one(user, s, 0);
  return 0;
}

static void recorder_free(recorder *r) {
  free(r->t);
  free(r->acc);
  free(r->qd);
  free(r->phase);
  memset(r, 0, sizeof *r);
}

typedef struct {
  lhd_study study;
  lhd_simulation_spec spec;
  lhd_cycle_set cycles;
  char path[512];
} loaded;

static int load_study(const char *name, const char *text, loaded *l, lhd_diag *why) {
  memset(l, 0, sizeof *l);
  assert_int_equal(enter_scratch_dir(), 0);
  snprintf(l->path, sizeof l->path, "%s", name);
  assert_non_null(write_text_file(l->path, text));
  int rc = lhd_study_file_load(l->path, &l->study, why);
  if (!rc) rc = lhd_simulation_file_load(l->path, &l->study.vehicle, &l->spec, why);
  if (!rc) rc = lhd_cycle_file_load(l->path, &l->study, &l->cycles, why);
  return rc;
}

static void loaded_free(loaded *l) {
  lhd_cycle_set_free(&l->cycles);
  lhd_simulation_file_free(&l->spec);
  lhd_study_free(&l->study);
}

/* ---- road events */

/* Obstacle shapes against their closed forms, and the slope against a central difference. */
static void test_obstacle_shapes(void **state) {
  (void)state;
  lhd_road_obstacle hs = {LHD_OBSTACLE_HALF_SINE, 0.05, 0.8, LHD_OBSTACLE_BOTH, 10.0};
  lhd_road_obstacle rp = {LHD_OBSTACLE_RAMP, -0.04, 0.6, LHD_OBSTACLE_BOTH, 2.0};
  for (int i = -10; i <= 90; i++) {
    double xi = 0.01 * i, z, dz;
    lhd_road_obstacle_eval(&hs, 10.0 + xi, &z, &dz);
    double want = xi >= 0.0 && xi <= 0.8 ? 0.05 * sin(LHD_PI * xi / 0.8) : 0.0;
    assert_close_abs(z, want, 1e-15);
    if (xi > 0.005 && xi < 0.795) {
      double zp, zm, h = 1e-6;
      lhd_road_obstacle_eval(&hs, 10.0 + xi + h, &zp, NULL);
      lhd_road_obstacle_eval(&hs, 10.0 + xi - h, &zm, NULL);
      assert_close_abs(dz, (zp - zm) / (2 * h), 1e-7);
    }
    lhd_road_obstacle_eval(&rp, 2.0 + xi, &z, &dz);
    want = xi < 0.0 || xi > 0.6 ? 0.0 : xi <= 0.3 ? -0.04 * xi / 0.3 : -0.04 * (0.6 - xi) / 0.3;
    assert_close_abs(z, want, 1e-15);
  }
}

/* Every contact of the 4-wheel R1700G meets an obstacle on its track at its own path position:
 * u_p(x_lead) = z(x_lead - d_p), u'_p = v z'(...), d_p from the vehicle's contact points. */
static void test_contacts_see_obstacles_delayed(void **state) {
  (void)state;
  char path[512];
  lhd_vehicle veh;
  lhd_model m;
  lhd_diag why;
  assert_int_equal(lhd_vehicle_file_load(bundled_vehicle("r1700g.yaml", path, sizeof path), &veh,
                                         &why), LHD_OK);
  assert_int_equal(lhd_model_assemble(&veh, 0, &m, &why), LHD_OK);
  lhd_road_obstacle obs[2] = {{LHD_OBSTACLE_HALF_SINE, 0.05, 0.8, LHD_OBSTACLE_LEFT, 5.0},
                              {LHD_OBSTACLE_RAMP, -0.03, 1.0, LHD_OBSTACLE_BOTH, 12.0}};
  lhd_road_segment seg = {0.0, 1.0};
  lhd_path_road *road;
  assert_int_equal(lhd_path_road_create(NULL, &veh, &m, &seg, 1, obs, 2, &road), LHD_OK);
  double lead = -INFINITY;
  for (size_t p = 0; p < m.n_contacts; p++)
    lead = fmax(lead, veh.connections[m.contact_connection[p]].point_b_m[0]);
  double v = 2.5, u[8], ud[8];
  size_t hits = 0;
  for (double x = 0.0; x < 25.0; x += 0.013) {
    lhd_path_road_eval(road, x, v, u, ud);
    for (size_t p = 0; p < m.n_contacts; p++) {
      const lhd_connection *c = &veh.connections[m.contact_connection[p]];
      double xp = x - (lead - c->point_b_m[0]), z = 0.0, dz = 0.0;
      double xi = xp - 5.0;
      if (c->track == LHD_TRACK_LEFT && xi >= 0.0 && xi <= 0.8) {
        z += 0.05 * sin(LHD_PI * xi / 0.8);
        dz += 0.05 * LHD_PI / 0.8 * cos(LHD_PI * xi / 0.8);
      }
      xi = xp - 12.0;
      if (xi >= 0.0 && xi <= 1.0) {
        z += xi <= 0.5 ? -0.06 * xi : -0.06 * (1.0 - xi);
        dz += xi <= 0.5 ? -0.06 : 0.06;
      }
      assert_close_abs(u[p], z, 1e-15);
      assert_close_abs(ud[p], v * dz, 1e-13);
      hits += z != 0.0;
    }
  }
  assert_true(hits > 100);
  /* the kinks: each contact meets each edge (and the ramp's crest) of its obstacles once */
  double *k;
  size_t nk;
  assert_int_equal(lhd_path_road_kinks(road, 0.0, 100.0, &k, &nk), LHD_OK);
  size_t left = 0;
  for (size_t p = 0; p < m.n_contacts; p++)
    left += veh.connections[m.contact_connection[p]].track == LHD_TRACK_LEFT;
  assert_int_equal(nk, 2 * left + 3 * m.n_contacts);
  for (size_t i = 1; i < nk; i++) assert_true(k[i] >= k[i - 1]);
  free(k);
  lhd_path_road_destroy(road);
  lhd_model_free(&m);
  lhd_vehicle_free(&veh);
}

/* Sample means of the spacings against `mean` (exponential: sd of the mean mean / sqrt(n),
 * uniform: mean / sqrt(3 n); 4 sigma), fixed exactly; reproducible per seed, other per stream. */
static void test_spacing_distributions(void **state) {
  (void)state;
  const double mean = 10.0, length = 2.0e5;
  for (int d = 0; d < 3; d++) {
    double *x, *y;
    size_t n, m;
    assert_int_equal(lhd_road_spacing_place((enum lhd_road_spacing)d, mean, length, 1.0, 7, 3,
                                            &x, &n), LHD_OK);
    assert_true(n > 1000);
    double gaps = x[n - 1] / (double)n; /* the first is one gap from 0 */
    double sd = d == LHD_SPACING_FIXED ? 1e-12 : d == LHD_SPACING_UNIFORM
                                                     ? mean / sqrt(3.0 * (double)n)
                                                     : mean / sqrt((double)n);
    assert_close_abs(gaps, mean, 4.0 * sd + 1e-9);
    for (size_t i = 1; i < n; i++) assert_true(x[i] > x[i - 1]);
    assert_true(x[n - 1] < length - 1.0);
    assert_int_equal(lhd_road_spacing_place((enum lhd_road_spacing)d, mean, length, 1.0, 7, 3,
                                            &y, &m), LHD_OK);
    assert_int_equal(m, n);
    assert_memory_equal(x, y, n * sizeof *x);
    free(y);
    if (d != LHD_SPACING_FIXED) {
      assert_int_equal(lhd_road_spacing_place((enum lhd_road_spacing)d, mean, length, 1.0, 7, 4,
                                              &y, &m), LHD_OK);
      assert_true(m != n || memcmp(x, y, n * sizeof *x));
      free(y);
    }
    free(x);
  }
  double *x;
  size_t n;
  assert_int_equal(lhd_road_spacing_place(LHD_SPACING_FIXED, 0.0, 10.0, 0.0, 1, 1, &x, &n),
                   LHD_EINVAL);
}

/* ---- a half-sine bump under the quarter car vs RK4 on the same linear equations */

typedef struct {
  const lhd_path_road *road;
  double v;
} bump_road;

static int bump_input(double t, double *u, double *ud, void *user) {
  const bump_road *b = user;
  lhd_path_road_eval(b->road, b->v * t, b->v, u, ud);
  return 0;
}

/* q'' of M q'' + C q' + K q = Bk u + Bc u' (2 DOFs, one contact; M diagonal). */
static void qc_rhs(const lhd_model *m, const lhd_path_road *road, double v, double t,
                   const double y[4], double dy[4]) {
  double u, ud;
  lhd_path_road_eval(road, v * t, v, &u, &ud);
  for (size_t i = 0; i < 2; i++) {
    double f = m->Bk[i] * u + m->Bc[i] * ud;
    for (size_t j = 0; j < 2; j++) f -= m->K[i + 2 * j] * y[j] + m->C[i + 2 * j] * y[2 + j];
    dy[i] = y[2 + i];
    dy[2 + i] = f / m->M[i + 2 * i];
  }
}

static void test_bump_quarter_car(void **state) {
  (void)state;
  char path[512];
  lhd_vehicle veh;
  lhd_model m;
  lhd_diag why;
  assert_int_equal(lhd_vehicle_file_load(bundled_vehicle("quarter-car.yaml", path, sizeof path),
                                         &veh, &why), LHD_OK);
  assert_int_equal(lhd_model_assemble(&veh, 0, &m, &why), LHD_OK);
  assert_int_equal(m.n, 2);
  assert_true(m.M[1] == 0.0 && m.M[2] == 0.0);
  /* 2 km/h over a 40 mm, 0.5 m bump whose edges fall on the RK4 grid */
  const double v = 0.5, dt = 1e-4, T = 3.0;
  lhd_road_obstacle bump = {LHD_OBSTACLE_HALF_SINE, 0.04, 0.5, LHD_OBSTACLE_BOTH, 0.25};
  lhd_road_segment seg = {0.0, 1.0};
  lhd_path_road *road;
  assert_int_equal(lhd_path_road_create(NULL, &veh, &m, &seg, 1, &bump, 1, &road), LHD_OK);
  double *kinks;
  size_t nk;
  assert_int_equal(lhd_path_road_kinks(road, 0.0, v * T, &kinks, &nk), LHD_OK);
  assert_int_equal(nk, 2);
  for (size_t k = 0; k < nk; k++) kinks[k] /= v;
  bump_road br = {road, v};
  recorder rec = {.dofs = m.n};
  lhd_simulate_config c = {.duration_s = T,
                           .road = bump_input,
                           .road_user = &br,
                           .max_step_s = 0.01,
                           .speed_m_s = v,
                           .breakpoints_s = kinks,
                           .n_breakpoints = nk,
                           .on_sample = record_run,
                           .sample_user = &rec};
  lhd_simulate *sim;
  lhd_simulate_result res;
  memset(&res, 0, sizeof res);
  assert_int_equal(lhd_simulate_create(&veh, &m, &c, &sim, &why), LHD_OK);
  assert_int_equal(lhd_simulate_run(sim, &res), LHD_OK);
  assert_int_equal(rec.n, 1500);
  /* RK4 (classical, fixed step) from rest; seat = sprung mass: acceleration of DOF 0 */
  double y[4] = {0}, k1[4], k2[4], k3[4], k4[4], tmp[4], peak = 0.0, worst = 0.0;
  size_t steps_per_sample = (size_t)llround(1.0 / (500.0 * dt));
  for (size_t s = 0; s < rec.n; s++) {
    double t = (double)s / 500.0, dy[4];
    qc_rhs(&m, road, v, t, y, dy);
    double seat = m.seat_map[2] * dy[2] + m.seat_map[2 + 3] * dy[3];
    peak = fmax(peak, fabs(seat));
    worst = fmax(worst, fabs(seat - rec.acc[3 * s + 2]));
    for (size_t j = 0; j < steps_per_sample; j++) {
      double tj = t + (double)j * dt;
      qc_rhs(&m, road, v, tj, y, k1);
      for (int i = 0; i < 4; i++) tmp[i] = y[i] + 0.5 * dt * k1[i];
      qc_rhs(&m, road, v, tj + 0.5 * dt, tmp, k2);
      for (int i = 0; i < 4; i++) tmp[i] = y[i] + 0.5 * dt * k2[i];
      qc_rhs(&m, road, v, tj + 0.5 * dt, tmp, k3);
      for (int i = 0; i < 4; i++) tmp[i] = y[i] + dt * k3[i];
      qc_rhs(&m, road, v, tj + dt, tmp, k4);
      for (int i = 0; i < 4; i++) y[i] += dt / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
  }
  assert_true(peak > 0.1); /* a real response */
  assert_true(worst <= 1e-3 * peak);
  lhd_simulate_destroy(sim);
  free(kinks);
  recorder_free(&rec);
  lhd_path_road_destroy(road);
  lhd_model_free(&m);
  lhd_vehicle_free(&veh);
}

/* ---- cycles */

static const char *const continuity_study =
    "name: continuity\n"
    "vehicle: " LHD_SOURCE_DIR "/studies/vehicles/r1700g.yaml\n"
    "ensemble:\n"
    "  scenarios:\n"
    "    - {name: haul, load_case: loaded_tramming, road: C, speed_kmh: 10, hours: 2}\n"
    "simulation: {warmup: 1.0, rtol: 1.0e-9, atol: 1.0e-12}\n"
    "cycles:\n"
    "  - name: split\n"
    "    hours: 2\n"
    "    road: C\n"
    "    phases:\n"
    "      - {name: a, duration: 2.5, load_case: loaded_tramming, speed_kmh: 10}\n"
    "      - {name: b, duration: 1.5, load_case: loaded_tramming, speed_kmh: 10}\n"
    "      - {name: c, duration: 2.0, load_case: loaded_tramming, speed_kmh: 10}\n";

/* Identical phases = one uninterrupted run, road and operating forces (one record over the
 * cycle) included: the same samples (to the integrator's tolerance),
 * and the cycle's metrics those of the scenario run; the per-phase metrics are the metrics of
 * their stretch of one continuous filter output (lhd_wbv on the recorded whole, restarted). */
static void test_identical_phases_equal_one_run(void **state) {
  (void)state;
  loaded l;
  lhd_diag why = {0};
  if (load_study("continuity.yaml", continuity_study, &l, &why)) print_error("%s\n", why.text);
  assert_int_equal(l.cycles.n_cycles, 1);
  const lhd_cycle *cy = lhd_cycle_find(&l.cycles, "split");
  assert_non_null(cy);
  lhd_simulate_run_options ro = {.scenario = 0, .duration_s = 6.0};
  lhd_simulate_run_setup su;
  lhd_simulate_run_result one;
  assert_int_equal(lhd_simulate_run_prepare(&l.study, &l.spec, &ro, &su, &why), LHD_OK);
  recorder a = {.dofs = su.model.n}, b = {.dofs = su.model.n};
  assert_int_equal(lhd_simulate_run_execute(&su, NULL, record_run, &a, &one, &why), LHD_OK);
  lhd_cycle_run_options co = {0};
  lhd_cycle_run_result cr;
  int rc = lhd_cycle_run(&l.study, &l.spec, cy, &co, NULL, record_cycle, &b, &cr, &why);
  if (rc) print_error("%s\n", why.text);
  assert_int_equal(rc, LHD_OK);
  assert_int_equal(a.n, 3000);
  assert_int_equal(b.n, 3000);
  double rms = one.sim.axis[2].rms_m_s2, worst = 0.0;
  for (size_t i = 0; i < a.n; i++) {
    assert_close_abs(b.t[i], a.t[i], 1e-12);
    for (size_t k = 0; k < 3; k++) worst = fmax(worst, fabs(a.acc[3 * i + k] - b.acc[3 * i + k]));
  }
  assert_true(rms > 0.1);
  print_message("identical phases vs one run: largest seat difference %.3g of the z rms\n",
                worst / rms);
  assert_true(worst <= 1e-5 * rms);
  for (int k = 0; k < LHD_WBV_AXES; k++) {
    assert_close(cr.cycle.axis[k].weighted_rms_m_s2, one.sim.axis[k].weighted_rms_m_s2, 1e-6);
    assert_close(cr.cycle.axis[k].vdv_m_s175, one.sim.axis[k].vdv_m_s175, 1e-6);
    assert_close(cr.cycle.axis[k].mtvv_m_s2, one.sim.axis[k].mtvv_m_s2, 1e-6);
    assert_close(cr.cycle.axis[k].peak_m_s2, one.sim.axis[k].peak_m_s2, 1e-5);
  }
  assert_close(cr.cycle.dz_m_s2, one.dose_z.dz_m_s2, 1e-6);
  assert_close(cr.exposure.a8_m_s2, one.exposure.a8_m_s2, 1e-6);
  assert_close(cr.iso2631_5.dzd_m_s2, one.iso2631_5.dzd_m_s2, 1e-6);
  /* per phase: one weighting filter over the whole recorded record, its metrics restarted at
   * the phase boundaries, against the phases' (the same numbers, independently streamed) */
  lhd_wbv_axis *ax[3];
  for (int k = 0; k < 3; k++) {
    lhd_wbv_axis_config wc = {(enum lhd_weighting)lhd_wbv_health_weighting[k], true, 500.0, 1.0};
    assert_int_equal(lhd_wbv_axis_create(&wc, &ax[k]), LHD_OK);
  }
  size_t i = 0;
  for (size_t p = 0; p < cr.n_phases; p++) {
    size_t first = i;
    for (; i < b.n && b.phase[i] == p; i++)
      for (size_t k = 0; k < 3; k++)
        assert_int_equal(lhd_wbv_axis_feed(ax[k], &b.acc[3 * i + k], 1), 0);
    assert_int_equal(i - first, cr.phases[p].samples);
    for (int k = 0; k < 3; k++) {
      lhd_wbv_axis_metrics mm;
      assert_int_equal(lhd_wbv_axis_metrics_get(ax[k], &mm), LHD_OK);
      assert_close(cr.phases[p].axis[k].weighted_rms_m_s2, mm.weighted_rms_m_s2, 1e-12);
      assert_close(cr.phases[p].axis[k].vdv_m_s175, mm.vdv_m_s175, 1e-12);
      assert_close(cr.phases[p].axis[k].mtvv_m_s2, mm.mtvv_m_s2, 1e-12);
      lhd_wbv_axis_restart_metrics(ax[k]);
    }
  }
  /* the cycle's ISO 2631-5 dose is that of the whole record at once */
  double *z = malloc(b.n * sizeof *z);
  for (size_t s = 0; s < b.n; s++) z[s] = b.acc[3 * s + 2];
  lhd_iso2631_5_dose whole;
  assert_int_equal(lhd_iso2631_5_dose_of(z, b.n, 500.0, false, &whole), LHD_OK);
  assert_close(cr.cycle.dz_m_s2, whole.dz_m_s2, 1e-12);
  assert_int_equal(cr.cycle.peaks, whole.peaks);
  free(z);
  for (int k = 0; k < 3; k++) lhd_wbv_axis_destroy(ax[k]);
  lhd_cycle_run_result_free(&cr);
  lhd_simulate_run_result_free(&one);
  lhd_simulate_run_setup_free(&su);
  recorder_free(&a);
  recorder_free(&b);
  loaded_free(&l);
}

/* The cycle's combination and daily values against a hand recomputation from its phases. */
static void test_cycle_combination(void **state) {
  (void)state;
  loaded l;
  lhd_diag why = {0};
  if (load_study("continuity.yaml", continuity_study, &l, &why)) print_error("%s\n", why.text);
  lhd_cycle_run_options co = {0};
  lhd_cycle_run_result cr;
  assert_int_equal(lhd_cycle_run(&l.study, &l.spec, &l.cycles.cycles[0], &co, NULL, NULL, NULL,
                                 &cr, &why), LHD_OK);
  double T = 0.0, e2[3] = {0}, v4[3] = {0}, mtvv[3] = {0}, s6 = 0.0;
  for (size_t p = 0; p < cr.n_phases; p++) {
    const lhd_cycle_part *ph = &cr.phases[p];
    T += ph->duration_s;
    for (int k = 0; k < 3; k++) {
      e2[k] += pow(ph->axis[k].weighted_rms_m_s2, 2) * ph->duration_s;
      v4[k] += pow(ph->axis[k].vdv_m_s175, 4);
      mtvv[k] = fmax(mtvv[k], ph->axis[k].mtvv_m_s2);
    }
    s6 += ph->sum_peak6;
    assert_close(ph->dz_m_s2, 1.07 * pow(ph->sum_peak6, 1.0 / 6.0), 1e-12);
  }
  assert_close(cr.cycle.duration_s, 6.0, 1e-12);
  assert_close(cr.cycle.dz_m_s2, 1.07 * pow(s6, 1.0 / 6.0), 1e-12);
  double td = 2.0 * 3600.0, a8max = 0.0;
  for (int k = 0; k < 3; k++) {
    double aw = sqrt(e2[k] / T), kk = lhd_wbv_health_k[k];
    assert_close(cr.cycle.axis[k].weighted_rms_m_s2, aw, 1e-12);
    assert_close(cr.cycle.axis[k].vdv_m_s175, pow(v4[k], 0.25), 1e-12);
    assert_close(cr.cycle.axis[k].mtvv_m_s2, mtvv[k], 1e-15);
    assert_close(cr.exposure.a8_axis_m_s2[k], kk * aw * sqrt(td / 28800.0), 1e-12);
    assert_close(cr.exposure.vdv_axis_m_s175[k], kk * pow(v4[k], 0.25) * pow(td / T, 0.25),
                 1e-12);
    a8max = fmax(a8max, kk * aw * sqrt(td / 28800.0));
  }
  assert_close(cr.exposure.a8_m_s2, a8max, 1e-12);
  assert_close(cr.iso2631_5.dzd_m_s2, cr.cycle.dz_m_s2 * pow(td / T, 1.0 / 6.0), 1e-12);
  assert_close(cr.impacts_per_day, (double)cr.cycle.end_stop_impacts * td / T, 1e-12);
  lhd_cycle_run_result_free(&cr);
  loaded_free(&l);
}

/* A rigid-ish machine: one body on two vertical road springs, all but free fore-aft (0.01 N/m:
 * the model needs a non-singular stiffness; its force stays below 1e-5 of the pulses'). */
static const char *const block_study =
    "name: block\n"
    "vehicle: block.yaml\n"
    "ensemble:\n"
    "  scenarios:\n"
    "    - {name: s, load_case: empty, road: C, speed_kmh: 5, hours: 1}\n"
    "cycles:\n"
    "  - name: switch\n"
    "    hours: 1\n"
    "    phases:\n"
    "      - {name: empty, duration: 1.0, load_case: empty, speed_kmh: 0}\n"
    "      - {name: loaded, duration: 1.0, load_case: loaded, speed_kmh: 0}\n"
    "      - {name: empty_again, duration: 1.0, load_case: empty, speed_kmh: 0}\n"
    "  - name: brake\n"
    "    hours: 1\n"
    "    phases:\n"
    "      - {name: b, duration: 4.0, load_case: loaded, speed_kmh: 0,\n"
    "         braking: {deceleration: 2.0, start: 0.5, duration: 3.0, rise: 0.5}}\n"
    "  - name: entry\n"
    "    hours: 1\n"
    "    phases:\n"
    "      - {name: e, duration: 4.0, load_case: loaded, speed_kmh: 0,\n"
    "         bucket_entry: {force: 20000, start: 0.5, duration: 2.0, rise: 0.3}}\n";

static const char *const block_vehicle =
    "name: block\n"
    "bodies:\n"
    "  - {name: frame, mass: 2000, cg: [0, 0, 1.0], inertia: [800, 1500, 1500], dofs: [x, z, ry]}\n"
    "connections:\n"
    "  - {name: front, a: frame, b: road, point: [1.5, 0, 0], kx: 0.01, kz: 4.0e5, cz: 6000}\n"
    "  - {name: rear, a: frame, b: road, point: [-1.5, 0, 0], kx: 0.01, kz: 4.0e5, cz: 6000}\n"
    "seat: {body: frame, point: [-0.5, 0, 1.8]}\n"
    "load_cases:\n"
    "  - name: empty\n"
    "  - name: loaded\n"
    "    payload: {body: frame, mass: 500, cg: [1.8, 0, 1.2], inertia: [50, 50, 50]}\n";

static void load_block(loaded *l) {
  lhd_diag why = {0};
  assert_int_equal(enter_scratch_dir(), 0);
  assert_non_null(write_text_file("block.yaml", block_vehicle));
  int rc = load_study("block-study.yaml", block_study, l, &why);
  if (rc) print_error("%s\n", why.text);
  assert_int_equal(rc, LHD_OK);
}

/* A load-case switch with no input anywhere leaves the seat at rest: no spurious transient. */
static void test_load_case_switch_is_quiet(void **state) {
  (void)state;
  loaded l;
  load_block(&l);
  lhd_diag why = {0};
  lhd_cycle_run_options co = {0};
  lhd_cycle_run_result cr;
  recorder rec = {.dofs = 3};
  assert_int_equal(lhd_cycle_run(&l.study, &l.spec, lhd_cycle_find(&l.cycles, "switch"), &co,
                                 NULL, record_cycle, &rec, &cr, &why), LHD_OK);
  assert_int_equal(rec.n, 1500);
  for (size_t i = 0; i < 3 * rec.n; i++) assert_true(rec.acc[i] == 0.0);
  assert_true(cr.cycle.axis[2].peak_m_s2 == 0.0);
  lhd_cycle_run_result_free(&cr);
  recorder_free(&rec);
  loaded_free(&l);
}

/* Fore-aft velocity of the loaded block's centre of gravity (relative to the frame) at sample
 * i: its momentum / M, the payload riding on the one body. */
static double cg_velocity(const loaded *l, const recorder *r, size_t i) {
  lhd_model m;
  lhd_diag why;
  double rows[3 * 3];
  assert_int_equal(lhd_model_assemble(&l->study.vehicle, 1, &m, &why), LHD_OK);
  assert_int_equal(m.n, 3);
  assert_int_equal(lhd_model_point_map(&m, 0, m.bodies[0].cg_m, rows), LHD_OK);
  double v = 0.0;
  for (size_t j = 0; j < 3; j++) v += rows[3 * j] * r->qd[3 * i + j];
  lhd_model_free(&m);
  return v;
}

/* Braking: during the hold the machine's mean absolute fore-aft acceleration is -d (the contact
 * forces sum to -M d; the frame carries the rest); the seat pad reads it. The bucket-entry pair
 * has zero net impulse: the machine's momentum is unchanged while it pitches. */
static void test_braking_and_bucket_entry_momentum(void **state) {
  (void)state;
  loaded l;
  load_block(&l);
  lhd_diag why = {0};
  lhd_cycle_run_options co = {0};
  lhd_cycle_run_result cr;
  recorder rec = {.dofs = 3};
  assert_int_equal(lhd_cycle_run(&l.study, &l.spec, lhd_cycle_find(&l.cycles, "brake"), &co,
                                 NULL, record_cycle, &rec, &cr, &why), LHD_OK);
  /* hold 1.0 .. 3.0 s (samples 500 .. 1500): relative momentum unchanged, frame -2 m/s^2 */
  double rel = (cg_velocity(&l, &rec, 1500) - cg_velocity(&l, &rec, 500)) / 2.0;
  assert_close_abs(rel, 0.0, 1e-6);
  double seat = 0.0;
  for (size_t i = 500; i < 1500; i++) seat += rec.acc[3 * i];
  seat /= 1000.0;
  assert_close_abs(seat, -2.0, 0.02); /* plus the pitch's small mean at the seat */
  lhd_cycle_run_result_free(&cr);
  recorder_free(&rec);
  rec = (recorder){.dofs = 3};
  assert_int_equal(lhd_cycle_run(&l.study, &l.spec, lhd_cycle_find(&l.cycles, "entry"), &co,
                                 NULL, record_cycle, &rec, &cr, &why), LHD_OK);
  double pitch = 0.0;
  for (size_t i = 0; i < rec.n; i += 50) {
    /* no net force: the CG stays (1e-6 of one of the pair's impulses / M, 16 m/s) */
    assert_close_abs(cg_velocity(&l, &rec, i), 0.0, 1.6e-5);
    pitch = fmax(pitch, fabs(rec.qd[3 * i + 2]));
  }
  assert_true(pitch > 1e-4); /* but the couple pitches the machine */
  lhd_cycle_run_result_free(&cr);
  recorder_free(&rec);
  loaded_free(&l);
}

/* A force pulse on a free mass: its velocity change is the trapezoid's impulse / m. */
static void test_force_pulse_impulse(void **state) {
  (void)state;
  lhd_vehicle veh;
  lhd_model m;
  lhd_diag why;
  assert_int_equal(enter_scratch_dir(), 0);
  assert_non_null(write_text_file("block.yaml", block_vehicle));
  assert_int_equal(lhd_vehicle_file_load("block.yaml", &veh, &why), LHD_OK);
  assert_int_equal(lhd_model_assemble(&veh, 0, &m, &why), LHD_OK);
  lhd_simulate_pulse p = {0, {0, 0, 1.0}, {1, 0, 0}, 1000.0, 0.2, 1.0, 0.25};
  recorder rec = {.dofs = m.n};
  lhd_simulate_config c = {.duration_s = 1.5, .pulses = &p, .n_pulses = 1,
                           .on_sample = record_run, .sample_user = &rec};
  lhd_simulate *sim;
  lhd_simulate_result res;
  memset(&res, 0, sizeof res);
  assert_int_equal(lhd_simulate_create(&veh, &m, &c, &sim, &why), LHD_OK);
  assert_int_equal(lhd_simulate_run(sim, &res), LHD_OK);
  /* impulse = peak (duration - rise); x' after the pulse (t >= 1.2 s, sample 700); the 0.01 N/m
   * fore-aft springs take back about 7e-6 of it by then */
  assert_close(rec.qd[m.n * 700], 1000.0 * 0.75 / 2000.0, 2e-5);
  assert_close(lhd_simulate_pulse_shape(&p, 0.2 + 0.125), 0.5, 1e-12);
  assert_close(lhd_simulate_pulse_shape(&p, 1.2 - 0.05), 0.2, 1e-12);
  assert_true(lhd_simulate_pulse_shape(&p, 1.3) == 0.0);
  lhd_simulate_destroy(sim);
  recorder_free(&rec);
  lhd_model_free(&m);
  lhd_vehicle_free(&veh);
}

/* Bad cycle input: FILE:LINE:COL messages naming the key. */
static void test_bad_cycles(void **state) {
  (void)state;
  struct {
    const char *cycle, *expect;
  } cases[] = {
      {"  - {name: s, hours: 1, phases: [{name: a, duration: 1, load_case: empty,\n"
       "      speed_kmh: 0}]}\n",
       "also a scenario's"},
      {"  - {name: c, hours: 1, phases: [{name: a, duration: 1, load_case: empty,\n"
       "      speed_kmh: 5}]}\n",
       "neither it nor the cycle gives a road"},
      {"  - {name: c, hours: 1, phases: [{name: a, duration: 1, load_case: none, speed_kmh: 0}]}\n",
       "no load case 'none'"},
      {"  - {name: c, hours: 1, phases: [{name: a, duration: 1, load_case: empty, speed_kmh: 0,\n"
       "      bogus: 1}]}\n",
       "bogus"},
      {"  - {name: c, hours: 1, road: C, phases: [{name: a, duration: 1, load_case: empty,\n"
       "      speed_kmh: 5, events: [{shape: cube, height: 0.1, length: 1, at: [1]}]}]}\n",
       "half_sine or ramp"},
      {"  - {name: c, hours: 1, phases: [{name: a, duration: 1, load_case: empty, speed_kmh: 0,\n"
       "      braking: {deceleration: 1, start: 0.5, duration: 1}}]}\n",
       "after the phase"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char text[2048];
    snprintf(text, sizeof text,
             "name: bad\nvehicle: block.yaml\nensemble:\n  scenarios:\n"
             "    - {name: s, load_case: empty, road: C, speed_kmh: 5, hours: 1}\ncycles:\n%s",
             cases[i].cycle);
    assert_int_equal(enter_scratch_dir(), 0);
    assert_non_null(write_text_file("block.yaml", block_vehicle));
    loaded l;
    lhd_diag why = {0};
    int rc = load_study("bad.yaml", text, &l, &why);
    assert_int_equal(rc, LHD_EPARSE);
    if (!strstr(why.text, cases[i].expect) || !strstr(why.text, "bad.yaml:")) {
      print_error("case %zu: '%s'\n", i, why.text);
      fail();
    }
    loaded_free(&l);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_obstacle_shapes),
      cmocka_unit_test(test_contacts_see_obstacles_delayed),
      cmocka_unit_test(test_spacing_distributions),
      cmocka_unit_test(test_bump_quarter_car),
      cmocka_unit_test(test_identical_phases_equal_one_run),
      cmocka_unit_test(test_cycle_combination),
      cmocka_unit_test(test_load_case_switch_is_quiet),
      cmocka_unit_test(test_braking_and_bucket_entry_momentum),
      cmocka_unit_test(test_force_pulse_impulse),
      cmocka_unit_test(test_bad_cycles),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
