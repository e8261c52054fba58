/* bench_response - full-ensemble evaluations per second, covariance and frequency paths, one
 * and two threads: the work of `lhdopt response STUDY` (the response runner, lhd_response_run.h,
 * without the PSD and body tables, which only --out and --bodies ask for).
 *
 *   build/bench/bench_response [SECONDS]     the seed 6-DOF and the default vehicle over the
 *                                            default study's ensemble, each case for about
 *                                            SECONDS (default 2)
 *   build/bench/bench_response --median N LABEL=STUDY...
 *                                            for bench/run: per study, path and thread count
 *                                            (1, 2) the median of N timed blocks (each at least
 *                                            3 ensembles and 0.2 s) of the ensemble evaluation
 *                                            (lhd_ensemble_evaluate, without the runner's
 *                                            reports), then a road.class_offset
 *                                            sweep of 9 levels by lhd_ensemble_evaluate_road_levels
 *                                            against 9 evaluations; one line per case:
 *                                            "ensemble LABEL METHOD THREADS WALL_MS CPU_MS A8" and
 *                                            "sweep LABEL LEVELS ONE_SOLVE_MS FULL_MS SOLVES
 *                                            FULL_SOLVES MAX_REL_DIFF" (CPU ms, one thread)
 *   build/bench/bench_response --export DIR [LABEL=STUDY...]
 *                                            for bench/response_numpy.py and
 *                                            bench/covariance_scipy.py: per study (default: the
 *                                            seed 6-DOF on the default ensemble and the default
 *                                            study) the models, the covariance path's state
 *                                            spaces, a fixed 4000-point grid, the C results on it
 *                                            and on the covariance path, and their CPU times
 */
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "bench_timing.h"
#include "cli_threads.h"
#include "lhd_ensemble.h"
#include "lhd_error.h"
#include "lhd_response.h"
#include "lhd_response_run.h"
#include "lhd_study_file.h"
#include "lhd_vehicle_file.h"

/* One timed call of a case (LHD_OK or its error). */
typedef int (*bench_call)(void *context);

/* The median over `blocks` blocks (each at least 3 calls and 0.2 s) of the wall and CPU time
 * per call, s. */
static int time_median(bench_call call, void *context, size_t blocks, double *wall,
                       double *cpu) {
  double w[BENCH_BLOCKS_MAX], c[BENCH_BLOCKS_MAX];
  if (blocks < 1 || blocks > BENCH_BLOCKS_MAX) return LHD_EINVAL;
  for (size_t b = 0; b < blocks; b++) {
    size_t count = 0;
    double t0 = bench_wall_s(), c0 = bench_cpu_s(), t = t0;
    while (count < 3 || t - t0 < 0.2) {
      int status = call(context);
      if (status) return status;
      count++;
      t = bench_wall_s();
    }
    w[b] = (t - t0) / (double)count;
    c[b] = (bench_cpu_s() - c0) / (double)count;
  }
  *wall = bench_median(w, blocks);
  *cpu = bench_median(c, blocks);
  return LHD_OK;
}

/* The default study's ensemble applied to another vehicle (its load cases by name, or the
 * first one when the vehicle has no such case). */
static int ensemble_for(const lhd_study *st, const lhd_vehicle *veh, lhd_ensemble *out) {
  out->n_scenarios = st->ensemble.n_scenarios;
  out->scenarios = malloc(out->n_scenarios * sizeof *out->scenarios);
  if (!out->scenarios) return LHD_ENOMEM;
  for (size_t s = 0; s < out->n_scenarios; s++) {
    out->scenarios[s] = st->ensemble.scenarios[s];
    const char *lc = st->vehicle.load_cases[st->ensemble.scenarios[s].load_case].name;
    int idx = lhd_vehicle_load_case_index(veh, lc);
    if (idx < 0 && !strncmp(lc, "loaded", 6)) idx = lhd_vehicle_load_case_index(veh, "loaded");
    out->scenarios[s].load_case = idx < 0 ? 0 : (size_t)idx;
  }
  return LHD_OK;
}

static void bench_case(const char *label, const lhd_study *st, enum lhd_response_method method,
                       int threads, double seconds) {
  const lhd_ensemble *ens = &st->ensemble;
  lhd_response_run_options opt = {.control = {.threads = threads}, .method = method};
  size_t count = 0;
  double t0 = bench_wall_s(), t = t0, a8 = 0.0;
  while (t - t0 < seconds) {
    lhd_response_run_result r;
    lhd_diag diag;
    if (lhd_response_run(st, &opt, &r, &diag)) {
      printf("%s: evaluation failed: %s\n", label, diag.text);
      return;
    }
    a8 = r.ensemble.exposure.a8_m_s2;
    lhd_response_run_result_free(&r);
    count++;
    t = bench_wall_s();
  }
  double per = (t - t0) / (double)count;
  printf("%-10s %-10s threads %d: %9.1f ensembles/s  (%.3f ms per ensemble of %zu scenarios, "
         "%.3f ms per scenario; A(8) %.6f)\n",
         label, method == LHD_RESPONSE_COVARIANCE ? "covariance" : "frequency", threads,
         1.0 / per, 1e3 * per, ens->n_scenarios, 1e3 * per / (double)ens->n_scenarios, a8);
}

/* A column-major matrix as CSV, one row a line. */
static void write_matrix(const char *dir, const char *name, const double *a, size_t rows,
                         size_t cols) {
  char path[4200];
  if (snprintf(path, sizeof path, "%s/%s", dir, name) >= (int)sizeof path) return;
  FILE *f = fopen(path, "w");
  if (!f) return;
  for (size_t i = 0; i < rows; i++)
    for (size_t j = 0; j < cols; j++)
      fprintf(f, "%.17g%c", a[i + rows * j], j + 1 < cols ? ',' : '\n');
  fclose(f);
}

/* A row-major matrix as CSV. */
static void write_matrix_rows(const char *dir, const char *name, const double *a, size_t rows,
                              size_t cols) {
  char path[4200];
  if (snprintf(path, sizeof path, "%s/%s", dir, name) >= (int)sizeof path) return;
  FILE *f = fopen(path, "w");
  if (!f) return;
  for (size_t i = 0; i < rows; i++)
    for (size_t j = 0; j < cols; j++)
      fprintf(f, "%.17g%c", a[i * cols + j], j + 1 < cols ? ',' : '\n');
  fclose(f);
}

/* The covariance path's state space of scenario s (lhd_response_system_build) and the C result
 * of lhd_response_evaluate on that path, for bench/covariance_scipy.py. */
static int export_system(const char *sub, size_t s, const lhd_vehicle *veh, const lhd_model *m,
                         const lhd_scenario *sc) {
  lhd_output *outs = NULL;
  size_t no = 0;
  int status = lhd_response_outputs(veh, m, &outs, &no);
  lhd_response_input in = {.speed_m_s = sc->speed_m_s, .road = &sc->road,
                           .force_scale = sc->force_scale};
  lhd_response_system sys;
  if (!status) status = lhd_response_system_build(veh, m, outs, no, &in, &sys);
  double *rms = malloc((no + 3) * sizeof *rms);
  if (!status && !rms) status = LHD_ENOMEM;
  lhd_response_result r = {.output_rms = rms ? rms + 3 : NULL};
  if (!status) status = lhd_response_evaluate(veh, m, outs, no, &in, LHD_RESPONSE_COVARIANCE, &r);
  if (!status) {
    char name[64];
    snprintf(name, sizeof name, "s%zu_cov_A.csv", s);
    write_matrix(sub, name, sys.A, sys.n_states, sys.n_states);
    snprintf(name, sizeof name, "s%zu_cov_B.csv", s);
    write_matrix(sub, name, sys.B, sys.n_states, sys.n_noises);
    snprintf(name, sizeof name, "s%zu_cov_C.csv", s);
    write_matrix(sub, name, sys.C, sys.n_rows, sys.n_states);
    snprintf(name, sizeof name, "s%zu_cov_delays.csv", s);
    write_matrix(sub, name, sys.group_delay_s, sys.n_groups, 1);
    /* aw x y z, then every output's r.m.s. */
    memcpy(rms, r.aw_m_s2, sizeof r.aw_m_s2);
    snprintf(name, sizeof name, "s%zu_cov_rms.csv", s);
    write_matrix(sub, name, rms, no + 3, 1);
    if (r.grid_points) fprintf(stderr, "%s scenario %zu: covariance path fell back\n", sub, s);
    lhd_response_system_free(&sys);
  }
  free(rms);
  free(outs);
  return status;
}

/* The frequency-domain evaluation on a fixed grid, as the NumPy comparison does it: seat
 * weighted PSDs from lhd_response_psd, trapezoidal rule. aw: [n_scenarios][3]. */
#define NUMPY_GRID_POINTS 4000
static int grid_evaluation(const lhd_vehicle *veh, const lhd_ensemble *ens, const double *grid,
                           double (*aw)[3]) {
  double *psd = malloc(6 * NUMPY_GRID_POINTS * sizeof *psd);
  if (!psd) return LHD_ENOMEM;
  int status = LHD_OK;
  for (size_t s = 0; s < ens->n_scenarios && !status; s++) {
    const lhd_scenario *sc = &ens->scenarios[s];
    lhd_model m;
    status = lhd_model_assemble(veh, sc->load_case, &m, NULL);
    lhd_response_input in = {.speed_m_s = sc->speed_m_s, .road = &sc->road,
                             .force_scale = sc->force_scale};
    if (!status) status = lhd_response_psd(veh, &m, &in, grid, NUMPY_GRID_POINTS, psd);
    lhd_model_free(&m);
    for (size_t a = 0; a < 3 && !status; a++) {
      double sum = 0.0;
      for (size_t k = 1; k < NUMPY_GRID_POINTS; k++)
        sum += 0.5 * (psd[6 * k + 3 + a] + psd[6 * (k - 1) + 3 + a]) * (grid[k] - grid[k - 1]);
      aw[s][a] = sqrt(sum);
    }
  }
  free(psd);
  return status;
}

typedef struct {
  const lhd_vehicle *veh;
  const lhd_ensemble *ens;
  const double *grid;
  double (*aw)[3];
} grid_case;

static int grid_call(void *context) {
  grid_case *g = context;
  return grid_evaluation(g->veh, g->ens, g->grid, g->aw);
}

/* One ensemble evaluation (lhd_ensemble_evaluate). */
typedef struct {
  const lhd_vehicle *veh;
  const lhd_ensemble *ens;
  enum lhd_response_method method;
  int threads;
  double a8;
} ensemble_case;

static int ensemble_call(void *context) {
  ensemble_case *ec = context;
  lhd_ensemble_result r;
  int status = lhd_ensemble_evaluate(ec->veh, ec->ens, ec->method, ec->threads, &r);
  if (!status && !r.exposure_valid) status = LHD_ENUMERIC;
  if (!status) ec->a8 = r.exposure.a8_m_s2;
  lhd_ensemble_result_free(&r);
  return status;
}

/* For each scenario: the model (M K C Bk Bc seat map), the contacts (weights, delays), the road
 * and the frequency-path result of lhdopt, for the NumPy re-implementation. */
static int export_case(const char *dir, const char *label, const lhd_vehicle *veh,
                       const lhd_ensemble *ens) {
  char sub[4000];
  if (snprintf(sub, sizeof sub, "%s/%s", dir, label) >= (int)sizeof sub) return LHD_EINVAL;
  mkdir(dir, 0777);
  mkdir(sub, 0777);
  char path[4200];
  snprintf(path, sizeof path, "%s/scenarios.csv", sub);
  FILE *index = fopen(path, "w");
  if (!index) return LHD_EIO;
  fputs("scenario,speed_m_s,gd_n0_m3,n_min,coherence,n_c,awx,awy,awz\n", index);
  /* a log grid 1 mHz - 4 kHz; the C evaluation on it, timed over repeated runs */
  static double grid[NUMPY_GRID_POINTS];
  for (size_t k = 0; k < NUMPY_GRID_POINTS; k++)
    grid[k] = 1e-3 * pow(4e6, (double)k / (NUMPY_GRID_POINTS - 1));
  write_matrix(sub, "grid.csv", grid, NUMPY_GRID_POINTS, 1);
  double (*aw)[3] = malloc(ens->n_scenarios * sizeof *aw);
  if (!aw) {
    fclose(index);
    return LHD_ENOMEM;
  }
  /* CPU time on one thread, median of 5 blocks: the fixed-grid evaluation, then the ensemble on
     the covariance path (lhd_ensemble_evaluate, models assembled and systems built in it) */
  grid_case gc = {veh, ens, grid, aw};
  double wall, per_ensemble = 0.0, per_cov = 0.0;
  int status = time_median(grid_call, &gc, 5, &wall, &per_ensemble);
  ensemble_case ec = {veh, ens, LHD_RESPONSE_COVARIANCE, 1, 0.0};
  if (!status) status = time_median(ensemble_call, &ec, 5, &wall, &per_cov);
  snprintf(path, sizeof path, "%s/c_timing.csv", sub);
  FILE *timing = fopen(path, "w");
  if (timing) {
    fprintf(timing, "seconds_per_ensemble,covariance_seconds_per_ensemble\n%.9g,%.9g\n",
            per_ensemble, per_cov);
    fclose(timing);
  }
  for (size_t s = 0; s < ens->n_scenarios && !status; s++) {
    const lhd_scenario *sc = &ens->scenarios[s];
    lhd_model m;
    if ((status = lhd_model_assemble(veh, sc->load_case, &m, NULL))) break;
    char name[64];
    size_t n = m.n;
    snprintf(name, sizeof name, "s%zu_M.csv", s);
    write_matrix(sub, name, m.M, n, n);
    snprintf(name, sizeof name, "s%zu_K.csv", s);
    write_matrix(sub, name, m.K, n, n);
    snprintf(name, sizeof name, "s%zu_C.csv", s);
    write_matrix(sub, name, m.C, n, n);
    snprintf(name, sizeof name, "s%zu_Bk.csv", s);
    write_matrix(sub, name, m.Bk, n, m.n_contacts);
    snprintf(name, sizeof name, "s%zu_Bc.csv", s);
    write_matrix(sub, name, m.Bc, n, m.n_contacts);
    snprintf(name, sizeof name, "s%zu_seat.csv", s);
    write_matrix(sub, name, m.seat_map, 3, n);
    /* series branches: k, c, c_speed, contact (-1: none) and their deflection rows */
    snprintf(path, sizeof path, "%s/s%zu_series.csv", sub, s);
    FILE *fs = fopen(path, "w");
    if (fs) {
      for (size_t b = 0; b < m.n_series; b++)
        fprintf(fs, "%.17g,%.17g,%.17g,%d\n", m.series[b].k, m.series[b].c, m.series[b].c_speed,
                m.series[b].contact);
      fclose(fs);
    }
    snprintf(name, sizeof name, "s%zu_series_map.csv", s);
    if (m.n_series) write_matrix_rows(sub, name, m.series_map, m.n_series, n);
    /* operating forces: generalized force per N, and r.m.s. (scenario's scale in), centre,
       damping ratio */
    snprintf(name, sizeof name, "s%zu_Bf.csv", s);
    if (m.n_forces) write_matrix(sub, name, m.Bf, n, m.n_forces);
    snprintf(path, sizeof path, "%s/s%zu_forces.csv", sub, s);
    FILE *ff = fopen(path, "w");
    if (ff) {
      for (size_t fi = 0; fi < m.n_forces; fi++) {
        const lhd_operating_force *of = &veh->operating_forces[fi];
        fprintf(ff, "%.17g,%.17g,%.17g\n", sc->force_scale[fi] * of->rms_N, of->centre_hz,
                of->damping_ratio);
      }
      fclose(ff);
    }
    if (!status) status = export_system(sub, s, veh, &m, sc);
    /* contacts: track (-1 right, 0 centre, 1 left) and x position */
    snprintf(path, sizeof path, "%s/s%zu_contacts.csv", sub, s);
    FILE *f = fopen(path, "w");
    if (f) {
      for (size_t p = 0; p < m.n_contacts; p++) {
        const lhd_connection *c = &veh->connections[m.contact_connection[p]];
        int track = c->track == LHD_TRACK_LEFT ? 1 : c->track == LHD_TRACK_RIGHT ? -1 : 0;
        fprintf(f, "%d,%.17g\n", track, c->point_b_m[0]);
      }
      fclose(f);
    }
    lhd_model_free(&m);
    fprintf(index, "%zu,%.17g,%.17g,%.17g,%d,%.17g,%.17g,%.17g,%.17g\n", s, sc->speed_m_s,
            sc->road.gd_n0_m3, sc->road.n_min_cycles_per_m, (int)sc->road.coherence,
            sc->road.n_c_cycles_per_m, aw[s][0], aw[s][1], aw[s][2]);
  }
  free(aw);
  fclose(index);
  return status;
}

/* A road.class_offset sweep of n levels -1 .. 1: one lhd_ensemble_evaluate_road_levels call
 * against n evaluations with the roads scaled (CPU ms, one thread, median of `blocks`), the
 * solves of each and the largest relative difference of the A(8)s. */
#define SWEEP_LEVELS 9
typedef struct {
  const lhd_study *study;
  double scale[SWEEP_LEVELS];
  double a8[SWEEP_LEVELS];
  int one_solve;
} sweep_case;

static int sweep_call(void *context) {
  sweep_case *sw = context;
  const lhd_ensemble *ens = &sw->study->ensemble;
  const lhd_vehicle *veh = &sw->study->vehicle;
  lhd_ensemble_result r[SWEEP_LEVELS];
  int status = LHD_OK;
  if (sw->one_solve) {
    status = lhd_ensemble_evaluate_road_levels(veh, ens, LHD_RESPONSE_COVARIANCE, 1, sw->scale,
                                               SWEEP_LEVELS, r);
    for (size_t k = 0; k < SWEEP_LEVELS && !status; k++) {
      sw->a8[k] = r[k].exposure.a8_m_s2;
      lhd_ensemble_result_free(&r[k]);
    }
    return status;
  }
  lhd_scenario *sc = malloc(ens->n_scenarios * sizeof *sc);
  if (!sc) return LHD_ENOMEM;
  for (size_t k = 0; k < SWEEP_LEVELS && !status; k++) {
    memcpy(sc, ens->scenarios, ens->n_scenarios * sizeof *sc);
    for (size_t s = 0; s < ens->n_scenarios; s++) sc[s].road.gd_n0_m3 *= sw->scale[k];
    lhd_ensemble scaled = *ens;
    scaled.scenarios = sc;
    status = lhd_ensemble_evaluate(veh, &scaled, LHD_RESPONSE_COVARIANCE, 1, &r[k]);
    if (!status) sw->a8[k] = r[k].exposure.a8_m_s2;
    lhd_ensemble_result_free(&r[k]);
  }
  free(sc);
  return status;
}

/* --median: the machine-readable lines of bench/run for one study: the ensemble evaluation
 * itself (what a design evaluation runs per operator; `lhdopt response` adds its reports). */
static int median_cases(const char *label, const lhd_study *st, size_t blocks) {
  for (int method = 0; method < 2; method++)
    for (int threads = 1; threads <= 2; threads++) {
      ensemble_case ec = {&st->vehicle, &st->ensemble, (enum lhd_response_method)method, threads,
                          0.0};
      double wall, cpu;
      int status = time_median(ensemble_call, &ec, blocks, &wall, &cpu);
      if (status) return status;
      printf("ensemble %s %s %d %.6f %.6f %.9g\n", label,
             method == LHD_RESPONSE_COVARIANCE ? "covariance" : "frequency", threads, 1e3 * wall,
             1e3 * cpu, ec.a8);
      fflush(stdout);
    }
  sweep_case one = {.study = st, .one_solve = 1}, full = {.study = st};
  for (size_t k = 0; k < SWEEP_LEVELS; k++)
    one.scale[k] = full.scale[k] = pow(4.0, -1.0 + 2.0 * (double)k / (SWEEP_LEVELS - 1));
  double wall, cpu_one, cpu_full;
  unsigned long long n0 = lhd_response_solves();
  int status = sweep_call(&one);
  unsigned long long n1 = lhd_response_solves();
  if (!status) status = sweep_call(&full);
  unsigned long long n2 = lhd_response_solves();
  if (!status) status = time_median(sweep_call, &one, blocks, &wall, &cpu_one);
  if (!status) status = time_median(sweep_call, &full, blocks, &wall, &cpu_full);
  if (status) return status;
  double worst = 0.0;
  for (size_t k = 0; k < SWEEP_LEVELS; k++)
    worst = fmax(worst, fabs(one.a8[k] - full.a8[k]) / full.a8[k]);
  printf("sweep %s %d %.6f %.6f %llu %llu %.3g\n", label, SWEEP_LEVELS, 1e3 * cpu_one,
         1e3 * cpu_full, n1 - n0, n2 - n1, worst);
  return LHD_OK;
}

/* LABEL=STUDY: the label and the loaded study. */
static int load_labelled(const char *arg, char *label, size_t size, lhd_study *st) {
  const char *eq = strchr(arg, '=');
  if (!eq || (size_t)(eq - arg) >= size) {
    fprintf(stderr, "want LABEL=STUDY, not '%s'\n", arg);
    return LHD_EINVAL;
  }
  memcpy(label, arg, (size_t)(eq - arg));
  label[eq - arg] = '\0';
  lhd_diag msg;
  int status = lhd_study_file_load(eq + 1, st, &msg);
  if (status) fprintf(stderr, "%s\n", msg.text);
  return status;
}

int main(int argc, char **argv) {
  cli_threads_single_blas(argv); /* as the lhdopt CLI runs */
  double seconds = 2.0;
  const char *export_dir = NULL;
  if (argc > 2 && !strcmp(argv[1], "--median")) {
    long blocks = atol(argv[2]);
    if (blocks < 1 || blocks > BENCH_BLOCKS_MAX) {
      fprintf(stderr, "--median wants 1 .. %d blocks\n", BENCH_BLOCKS_MAX);
      return 1;
    }
    for (int i = 3; i < argc; i++) {
      char label[64];
      lhd_study st;
      if (load_labelled(argv[i], label, sizeof label, &st)) return 1;
      int status = median_cases(label, &st, (size_t)blocks);
      lhd_study_free(&st);
      if (status) {
        fprintf(stderr, "%s: %s\n", label, lhd_strerror(status));
        return 1;
      }
    }
    return 0;
  }
  if (argc > 2 && !strcmp(argv[1], "--export")) {
    export_dir = argv[2];
  } else if (argc > 1) {
    char *end;
    seconds = strtod(argv[1], &end);
    if (end == argv[1] || *end || !(seconds > 0.0)) { /* --help, or not a time */
      fprintf(stderr, "usage: bench_response [SECONDS] | --median N LABEL=STUDY... | "
                      "--export DIR [LABEL=STUDY...] (bench/bench_response.c says more)\n");
      return strcmp(argv[1], "--help") ? 2 : 0;
    }
  }
  lhd_diag msg;
  lhd_study st;
  if (export_dir && argc > 3) {
    for (int i = 3; i < argc; i++) {
      char label[64];
      if (load_labelled(argv[i], label, sizeof label, &st)) return 1;
      int status = export_case(export_dir, label, &st.vehicle, &st.ensemble);
      lhd_study_free(&st);
      if (status) {
        fprintf(stderr, "export failed: %s\n", lhd_strerror(status));
        return 1;
      }
    }
    return 0;
  }
  if (lhd_study_file_load(LHD_SOURCE_DIR "/studies/default.yaml", &st, &msg)) {
    fprintf(stderr, "%s\n", msg.text);
    return 1;
  }
  lhd_vehicle seed;
  if (lhd_vehicle_file_load(LHD_SOURCE_DIR "/studies/vehicles/seed-6dof.yaml", &seed, &msg)) {
    fprintf(stderr, "%s\n", msg.text);
    return 1;
  }
  lhd_ensemble seed_ens;
  if (ensemble_for(&st, &seed, &seed_ens)) return 1;
  if (export_dir) {
    int status = export_case(export_dir, "seed-6dof", &seed, &seed_ens);
    if (!status) status = export_case(export_dir, "r1700g", &st.vehicle, &st.ensemble);
    if (status) fprintf(stderr, "export failed: %s\n", lhd_strerror(status));
    return status ? 1 : 0;
  }
  printf("ensemble: default study, %zu scenarios; %d OpenMP threads available\n",
         st.ensemble.n_scenarios, omp_get_max_threads());
  /* the default study with the seed vehicle and its ensemble (a view: not freed as a study) */
  lhd_study seed_study = st;
  seed_study.vehicle = seed;
  seed_study.ensemble = seed_ens;
  for (int threads = 1; threads <= 2; threads++) {
    bench_case("seed-6dof", &seed_study, LHD_RESPONSE_COVARIANCE, threads, seconds);
    bench_case("r1700g", &st, LHD_RESPONSE_COVARIANCE, threads, seconds);
    bench_case("seed-6dof", &seed_study, LHD_RESPONSE_FREQUENCY, threads, seconds);
    bench_case("r1700g", &st, LHD_RESPONSE_FREQUENCY, threads, seconds);
  }
  lhd_ensemble_free(&seed_ens);
  lhd_vehicle_free(&seed);
  lhd_study_free(&st);
  return 0;
}
