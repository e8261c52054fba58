/* lhdopt modes - natural and damped modes, energy shares and static equilibrium of a vehicle;
 * optionally export the assembled model. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_report.h"
#include "cli_util.h"
#include "commands.h"
#include "lhd_atomic_file.h"
#include "lhd_error.h"
#include "lhd_freq_bands.h"
#include "lhd_json.h"
#include "lhd_model.h"
#include "lhd_modes.h"
#include "lhd_output_dir.h"
#include "lhd_state_space.h"
#include "lhd_table.h"
#include "lhd_vehicle_file.h"

enum format { FORMAT_TABLE, FORMAT_CSV, FORMAT_JSON };

static const char usage_text[] =
    "usage: lhdopt modes VEHICLE.yaml [--load-case NAME] [--speed KMH]\n"
    "                    [--format table|csv|json] [--export DIR [--report]]\n"
    "                    [--set NAME=VALUE ...]\n\n"
    "Undamped natural frequencies (K phi = w^2 M phi, series branches locked), damped\n"
    "frequencies and damping ratios (state-space eigenvalues at the speed), relaxation poles\n"
    "(real eigenvalues: time constants), kinetic-energy share per body, strain-energy share\n"
    "per connection and the static equilibrium (connection loads and deflections under "
    "gravity).\n\n"
    "  --load-case NAME  load case of the vehicle file (default: the first)\n"
    "  --set NAME=VALUE  set a named parameter first (seat.kz=6000; repeatable): one design of\n"
    "                    a Pareto front without editing the file\n"
    "  --speed KMH       speed for rolling tyres' slip dampers (default 10 km/h)\n"
    "  --format F        table (default), csv (mode,freq_hz,damped_freq_hz,damping_ratio,\n"
    "                    dominant_body, then ke_share_<body>, overdamped,\n"
    "                    series_strain_share) or json\n"
    "  --export DIR      also write M.csv K.csv C.csv (dense, DOF order), dofs.csv,\n"
    "                    point_maps.csv (seat and road contacts: DOFs -> x/y/z displacement),\n"
    "                    Bk.csv Bc.csv (road displacement/velocity -> generalized force),\n"
    "                    Bf.csv (operating forces), gravity.csv, series.csv and the\n"
    "                    first-order form at the speed: states.csv, A.csv, B_road.csv,\n"
    "                    B_rate.csv, B_force.csv, pos_basis.csv (docs/vehicle-format.md);\n"
    "                    DIR is replaced as a whole, or left as it was on an error\n"
    "  --report          with --export: also DIR/modes.json (as --format json prints it),\n"
    "                    DIR/report.html and DIR/figures/ (as lhdopt report DIR)\n\n"
    "VEHICLE may name a bundled file (quarter-car.yaml, seed-6dof.yaml, r1700g.yaml).\n";

#define MAX_BANDS 16

/* 1 when some element of the model depends on the speed (a rolling tyre's slip damper). */
static int speed_dependent(const lhd_model *model) {
  for (size_t m = 0; m < model->n_series; m++)
    if (model->series[m].c_speed > 0.0) return 1;
  return 0;
}

static void print_table(const lhd_vehicle *veh, const lhd_model *model, const lhd_modes *modes) {
  printf("vehicle %s, load case %s: %zu DOFs", veh->name,
         veh->load_cases[model->load_case].name, model->n);
  if (speed_dependent(model)) printf(", damped modes at %.4g km/h", 3.6 * modes->speed_m_s);
  printf("\n\n");
  printf("%4s %10s %10s %8s  %-14s %6s %8s  %s\n", "mode", "freq_Hz", "damped_Hz", "zeta",
         "dominant_body", "KE_%", "series_%", "frequency bands");
  for (size_t j = 0; j < modes->n; j++) {
    const char *labels[MAX_BANDS];
    size_t nl = lhd_freq_bands_classify(modes->freq_hz[j], labels, MAX_BANDS);
    int b = modes->dominant_body[j];
    char damped[16];
    if (modes->overdamped[j]) snprintf(damped, sizeof damped, "overdamped");
    else snprintf(damped, sizeof damped, "%.4f", modes->damped_freq_hz[j]);
    printf("%4zu %10.4f %10s %8.4f  %-14s %6.1f %8.1f  ", j + 1, modes->freq_hz[j], damped,
           modes->damping_ratio[j], model->bodies[b].name,
           100.0 * modes->kinetic_share[j * modes->n_bodies + (size_t)b],
           100.0 * modes->series_share[j]);
    for (size_t l = 0; l < nl && l < MAX_BANDS; l++) printf("%s%s", l ? "; " : "", labels[l]);
    printf("\n");
  }
  if (modes->n_relax) {
    printf("\nrelaxation poles (real eigenvalues):\n");
    printf("  %4s %14s %12s  %-14s %s\n", "pole", "time_const_s", "rate_1_per_s", "moving_body",
           "series_spring");
    for (size_t r = 0; r < modes->n_relax; r++) {
      int b = modes->relax_body[r], c = modes->relax_connection[r];
      printf("  %4zu %14.6g %12.6g  %-14s %s\n", r + 1, modes->relax_time_s[r],
             1.0 / modes->relax_time_s[r], b >= 0 ? model->bodies[b].name : "-",
             c >= 0 ? veh->connections[c].name : "-");
    }
  }
  printf("\nstatic equilibrium (gravity %.5g m/s^2):\n", veh->gravity_m_per_s2);
  printf("  %-16s %14s %14s %14s\n", "connection", "Fz_N", "Fz_kg", "deflection_mm");
  for (size_t i = 0; i < veh->n_connections; i++) {
    double fz = model->static_force[i * 6 + 2], kz = model->conn_k[i * 6 + 2];
    if (kz <= 0.0) continue;
    printf("  %-16s %14.1f %14.1f %14.3f\n", veh->connections[i].name, fz,
           fz / veh->gravity_m_per_s2, 1e3 * fz / kz);
  }
}

static int print_csv(const lhd_model *model, const lhd_modes *modes) {
  static const lhd_table_column_spec head[] = {
      {"mode", NULL}, {"freq", "hz"}, {"damped_freq", "hz"}, {"damping_ratio", NULL},
      {"dominant_body", NULL}, {NULL, NULL}};
  lhd_table t;
  char name[LHD_NAME_MAX + 16];
  lhd_table_init(&t);
  lhd_table_columns(&t, head);
  for (size_t i = 0; i < model->n_bodies; i++) {
    snprintf(name, sizeof name, "ke_share_%s", model->bodies[i].name);
    lhd_table_column(&t, name, NULL);
  }
  lhd_table_column(&t, "overdamped", NULL);
  lhd_table_column(&t, "series_strain_share", NULL);
  for (size_t j = 0; j < modes->n; j++) {
    lhd_table_row(&t);
    lhd_table_integer(&t, (long long)j + 1);
    lhd_table_number(&t, modes->freq_hz[j]);
    lhd_table_number(&t, modes->damped_freq_hz[j]);
    lhd_table_number(&t, modes->damping_ratio[j]);
    lhd_table_text(&t, model->bodies[modes->dominant_body[j]].name);
    for (size_t i = 0; i < model->n_bodies; i++)
      lhd_table_number(&t, modes->kinetic_share[j * model->n_bodies + i]);
    lhd_table_bool(&t, modes->overdamped[j]);
    lhd_table_number(&t, modes->series_share[j]);
  }
  int status = lhd_table_write_csv(&t, stdout);
  lhd_table_free(&t);
  return status;
}

static int print_json(FILE *out, const lhd_vehicle *veh, const lhd_model *model,
                      const lhd_modes *modes) {
  lhd_json json;
  char label[2 * LHD_NAME_MAX];
  lhd_json_init(&json, out);
  lhd_json_object_begin(&json);
  lhd_json_key(&json, "vehicle");
  lhd_json_string(&json, veh->name);
  lhd_json_key(&json, "load_case");
  lhd_json_string(&json, veh->load_cases[model->load_case].name);
  lhd_json_key(&json, "speed_kmh");
  lhd_json_number(&json, 3.6 * modes->speed_m_s);
  lhd_json_key(&json, "dofs");
  lhd_json_array_begin(&json);
  for (size_t j = 0; j < model->n; j++) {
    lhd_model_dof_label(model, j, label, sizeof label);
    lhd_json_string(&json, label);
  }
  lhd_json_array_end(&json);
  lhd_json_key(&json, "modes");
  lhd_json_array_begin(&json);
  for (size_t j = 0; j < modes->n; j++) {
    lhd_json_object_begin(&json);
    lhd_json_key(&json, "mode");
    lhd_json_integer(&json, (long long)j + 1);
    lhd_json_key(&json, "freq_hz");
    lhd_json_number(&json, modes->freq_hz[j]);
    lhd_json_key(&json, "damped_freq_hz");
    lhd_json_number(&json, modes->damped_freq_hz[j]);
    lhd_json_key(&json, "damping_ratio");
    lhd_json_number(&json, modes->damping_ratio[j]);
    lhd_json_key(&json, "overdamped");
    lhd_json_bool(&json, modes->overdamped[j]);
    lhd_json_key(&json, "series_strain_share");
    lhd_json_number(&json, modes->series_share[j]);
    lhd_json_key(&json, "dominant_body");
    lhd_json_string(&json, model->bodies[modes->dominant_body[j]].name);
    lhd_json_key(&json, "kinetic_energy_share");
    lhd_json_object_begin(&json);
    for (size_t i = 0; i < modes->n_bodies; i++) {
      lhd_json_key(&json, model->bodies[i].name);
      lhd_json_number(&json, modes->kinetic_share[j * modes->n_bodies + i]);
    }
    lhd_json_object_end(&json);
    lhd_json_key(&json, "strain_energy_share");
    lhd_json_object_begin(&json);
    for (size_t i = 0; i < modes->n_connections; i++) {
      lhd_json_key(&json, veh->connections[i].name);
      lhd_json_number(&json, modes->strain_share[j * modes->n_connections + i]);
    }
    lhd_json_object_end(&json);
    lhd_json_key(&json, "shape");
    lhd_json_object_begin(&json);
    for (size_t a = 0; a < model->n; a++) {
      lhd_model_dof_label(model, a, label, sizeof label);
      lhd_json_key(&json, label);
      lhd_json_number(&json, modes->shape[a + model->n * j]);
    }
    lhd_json_object_end(&json);
    const char *labels[MAX_BANDS];
    size_t nl = lhd_freq_bands_classify(modes->freq_hz[j], labels, MAX_BANDS);
    lhd_json_key(&json, "frequency_bands");
    lhd_json_array_begin(&json);
    for (size_t l = 0; l < nl && l < MAX_BANDS; l++) lhd_json_string(&json, labels[l]);
    lhd_json_array_end(&json);
    lhd_json_object_end(&json);
  }
  lhd_json_array_end(&json);
  /* the body that moves most, the series spring that stores most energy: null when none */
  static const lhd_table_column_spec relax_columns[] = {
      {"time_constant", "s"}, {"moving_body", NULL}, {"series_spring", NULL}, {NULL, NULL}};
  lhd_table relax;
  lhd_table_init(&relax);
  lhd_table_columns(&relax, relax_columns);
  for (size_t r = 0; r < modes->n_relax; r++) {
    int b = modes->relax_body[r], c = modes->relax_connection[r];
    lhd_table_row(&relax);
    lhd_table_number(&relax, modes->relax_time_s[r]);
    lhd_table_text(&relax, b >= 0 ? model->bodies[b].name : NULL);
    lhd_table_text(&relax, c >= 0 ? veh->connections[c].name : NULL);
  }
  lhd_json_key(&json, "relaxation_poles");
  int status = lhd_table_write_json(&relax, &json);
  lhd_table_free(&relax);
  lhd_json_key(&json, "static_connections");
  lhd_json_array_begin(&json);
  for (size_t i = 0; i < veh->n_connections; i++) {
    lhd_json_object_begin(&json);
    lhd_json_key(&json, "name");
    lhd_json_string(&json, veh->connections[i].name);
    lhd_json_key(&json, "force_N");
    lhd_json_array_begin(&json);
    for (int d = 0; d < 3; d++) lhd_json_number(&json, model->static_force[i * 6 + (size_t)d]);
    lhd_json_array_end(&json);
    lhd_json_key(&json, "deflection_m");
    lhd_json_array_begin(&json);
    for (size_t d = 0; d < 3; d++) {
      double k = model->conn_k[i * 6 + d];
      lhd_json_number(&json, k > 0.0 ? model->static_force[i * 6 + d] / k : 0.0);
    }
    lhd_json_array_end(&json);
    lhd_json_object_end(&json);
  }
  lhd_json_array_end(&json);
  lhd_json_object_end(&json);
  return status ? status : lhd_json_finish(&json);
}

/* Write the table to `path` atomically and free it; returns the write's status, errno kept. */
static int write_table(lhd_table *t, const char *path) {
  int status = lhd_table_write_csv_file(t, path);
  lhd_table_free(t);
  return status;
}

/* point_maps.csv: one row per point and axis, one column per DOF. */
static int write_point_maps(const char *path, const lhd_vehicle *veh, const lhd_model *model) {
  char label[2 * LHD_NAME_MAX];
  double *rows = malloc(3 * model->n * sizeof *rows);
  if (!rows) return LHD_ENOMEM;
  lhd_table t;
  lhd_table_init(&t);
  lhd_table_column(&t, "point", NULL);
  lhd_table_column(&t, "axis", NULL);
  for (size_t j = 0; j < model->n; j++) {
    lhd_model_dof_label(model, j, label, sizeof label);
    lhd_table_column(&t, label, NULL);
  }
  size_t n_points = model->n_contacts + (model->has_seat ? 1u : 0u);
  for (size_t p = 0; p < n_points; p++) {
    const char *name;
    if (p < model->n_contacts) {
      const lhd_connection *conn = &veh->connections[model->contact_connection[p]];
      name = conn->name;
      lhd_model_point_map(model, conn->body_a, conn->point_a_m, rows);
    } else {
      name = "seat";
      memcpy(rows, model->seat_map, 3 * model->n * sizeof *rows);
    }
    for (size_t axis = 0; axis < 3; axis++) {
      lhd_table_row(&t);
      lhd_table_text(&t, name);
      lhd_table_text(&t, lhd_dof_name((int)axis));
      for (size_t j = 0; j < model->n; j++) lhd_table_number(&t, rows[axis + 3 * j]);
    }
  }
  free(rows);
  return write_table(&t, path);
}

/* A row of dofs.csv or states.csv: index, then three texts. */
static void index_row(lhd_table *t, size_t index, const char *a, const char *b, const char *c) {
  lhd_table_row(t);
  lhd_table_integer(t, (long long)index);
  lhd_table_text(t, a);
  lhd_table_text(t, b);
  lhd_table_text(t, c);
}

static int write_dofs(const char *path, const lhd_model *model) {
  static const lhd_table_column_spec columns[] = {
      {"index", NULL}, {"body", NULL}, {"dof", NULL}, {"unit", NULL}, {NULL, NULL}};
  lhd_table t;
  lhd_table_init(&t);
  lhd_table_columns(&t, columns);
  for (size_t j = 0; j < model->n; j++)
    index_row(&t, j + 1, model->bodies[model->dof_body[j]].name,
              lhd_dof_name(model->dof_kind[j]), lhd_dof_unit(model->dof_kind[j]));
  return write_table(&t, path);
}

/* series.csv: one row per series branch. */
static int write_series(const char *path, const lhd_vehicle *veh, const lhd_model *model) {
  static const lhd_table_column_spec columns[] = {
      {"state", NULL}, {"connection", NULL}, {"direction", NULL}, {"road_contact", NULL},
      {"k", "N_per_m"}, {"c", "N_s_per_m"}, {"c_speed", "N"}, {NULL, NULL}};
  lhd_table t;
  lhd_table_init(&t);
  lhd_table_columns(&t, columns);
  for (size_t m = 0; m < model->n_series; m++) {
    const lhd_model_series *br = &model->series[m];
    lhd_table_row(&t);
    lhd_table_integer(&t, (long long)(model->n_pos + model->n + m + 1));
    lhd_table_text(&t, veh->connections[br->connection].name);
    lhd_table_text(&t, lhd_dof_name(br->direction));
    lhd_table_integer(&t, br->contact >= 0 ? br->contact + 1 : 0);
    lhd_table_number(&t, br->k);
    lhd_table_number(&t, br->c);
    lhd_table_number(&t, br->c_speed);
  }
  return write_table(&t, path);
}

/* states.csv: the first-order form's state order. */
static int write_states(const char *path, const lhd_vehicle *veh, const lhd_model *model) {
  static const lhd_table_column_spec columns[] = {
      {"index", NULL}, {"kind", NULL}, {"name", NULL}, {"unit", NULL}, {NULL, NULL}};
  char name[2 * LHD_NAME_MAX + 16], unit[32];
  lhd_table t;
  lhd_table_init(&t);
  lhd_table_columns(&t, columns);
  size_t k = 1;
  for (size_t i = 0; i < model->n_pos; i++, k++) {
    snprintf(name, sizeof name, "p%zu (pos_basis column %zu)", i + 1, i + 1);
    index_row(&t, k, "position", name, "m or rad");
  }
  for (size_t j = 0; j < model->n; j++, k++) {
    lhd_model_dof_label(model, j, name, sizeof name);
    snprintf(unit, sizeof unit, "%s/s", lhd_dof_unit(model->dof_kind[j]));
    index_row(&t, k, "velocity", name, unit);
  }
  for (size_t m = 0; m < model->n_series; m++, k++) {
    const lhd_model_series *br = &model->series[m];
    snprintf(name, sizeof name, "%s.%s", veh->connections[br->connection].name,
             lhd_dof_name(br->direction));
    index_row(&t, k, "series_deflection", name, lhd_dof_unit(br->direction));
  }
  return write_table(&t, path);
}

/* Where the export writes: the staged path of each file, and which one failed. */
typedef struct {
  const char *dir; /* the staging directory of the transaction */
  const char *name;
  char path[4096];
  int err;         /* errno right after the failing call */
} export_files;

static const char *staged(export_files *x, const char *name) {
  x->name = name;
  return cli_join_path(x->path, sizeof x->path, x->dir, name);
}

/* The first-order form at `speed` (lhd_state_space.h). */
static int export_state_space(export_files *x, const lhd_vehicle *veh, const lhd_model *model,
                              double speed) {
  lhd_state_space ss;
  x->name = "A.csv";
  int status = lhd_state_space_build(model, speed, &ss);
  size_t N = ss.n_state;
  if (status) return status;
  status = cli_write_matrix_csv(staged(x, "A.csv"), ss.A, N, N);
  if (!status && model->n_contacts)
    status = cli_write_matrix_csv(staged(x, "B_road.csv"), ss.B_road, N, model->n_contacts);
  if (!status && model->n_contacts)
    status = cli_write_matrix_csv(staged(x, "B_rate.csv"), ss.B_rate, N, model->n_contacts);
  if (!status && model->n_forces)
    status = cli_write_matrix_csv(staged(x, "B_force.csv"), ss.B_force, N, model->n_forces);
  if (!status)
    status = cli_write_matrix_csv(staged(x, "pos_basis.csv"), model->pos_basis, model->n,
                                  model->n_pos);
  if (!status) status = write_states(staged(x, "states.csv"), veh, model);
  if (!status && model->n_series) status = write_series(staged(x, "series.csv"), veh, model);
  x->err = errno;
  lhd_state_space_free(&ss);
  return status;
}

/* The export folder, all files or none (lhd_output_dir.h); reports its own error. */
static int export_model(const char *dir, const lhd_vehicle *veh, const lhd_model *model,
                        double speed) {
  size_t n = model->n;
  lhd_output_dir *od;
  int status = lhd_output_dir_begin(dir, &od);
  if (status) {
    cli_error("modes: cannot create directory %s: %s", dir,
              lhd_atomic_file_strerror(status, errno));
    return status;
  }
  export_files x = {.dir = lhd_output_dir_staging(od), .name = "", .err = 0};
  status = cli_write_matrix_csv(staged(&x, "M.csv"), model->M, n, n);
  if (!status) status = cli_write_matrix_csv(staged(&x, "K.csv"), model->K, n, n);
  if (!status) status = cli_write_matrix_csv(staged(&x, "C.csv"), model->C, n, n);
  if (!status && model->n_contacts) {
    status = cli_write_matrix_csv(staged(&x, "Bk.csv"), model->Bk, n, model->n_contacts);
    if (!status)
      status = cli_write_matrix_csv(staged(&x, "Bc.csv"), model->Bc, n, model->n_contacts);
  }
  if (!status)
    status = cli_write_matrix_csv(staged(&x, "gravity.csv"), model->gravity_force, n, 1);
  if (!status) status = write_dofs(staged(&x, "dofs.csv"), model);
  if (!status) status = write_point_maps(staged(&x, "point_maps.csv"), veh, model);
  if (!status && model->n_forces)
    status = cli_write_matrix_csv(staged(&x, "Bf.csv"), model->Bf, n, model->n_forces);
  x.err = errno;
  if (!status) status = export_state_space(&x, veh, model, speed);
  if (status) {
    cli_error("modes: cannot write %s/%s: %s", dir, x.name,
              lhd_atomic_file_strerror(status, x.err));
    lhd_output_dir_abort(od);
    return status;
  }
  if ((status = lhd_output_dir_commit(od)))
    cli_error("modes: cannot replace %s: %s", dir, lhd_atomic_file_strerror(status, errno));
  return status;
}

/* --report: the modes as DIR/modes.json (what --format json prints) beside the export, for the
 * report; reports its own error. */
static int write_modes_json(const char *dir, const lhd_vehicle *veh, const lhd_model *model,
                            const lhd_modes *modes) {
  char path[4096];
  lhd_atomic_file *f;
  cli_join_path(path, sizeof path, dir, "modes.json");
  int status = lhd_atomic_file_open(path, &f);
  if (!status)
    status = lhd_atomic_file_finish(f, print_json(lhd_atomic_file_stream(f), veh, model, modes));
  if (status)
    cli_error("modes: cannot write %s: %s", path, lhd_atomic_file_strerror(status, errno));
  return status;
}

int lhd_cmd_modes(int argc, char **argv) {
  int report = cli_report_take_flag(&argc, argv);
  const char *vehicle_path = NULL, *load_case = NULL, *export_dir = NULL;
  cli_settings settings = {0};
  enum format format = FORMAT_TABLE;
  double speed = LHD_MODES_DEFAULT_SPEED_M_S;
  for (int i = 1; i < argc; i++) {
    int missing = 0;
    const char *value;
    if (cli_is_help(argv[i])) {
      fputs(usage_text, stdout);
      return LHD_EXIT_OK;
    } else if ((value = cli_option(argc, argv, &i, "--load-case", &missing))) {
      load_case = value;
    } else if ((value = cli_option(argc, argv, &i, "--speed", &missing))) {
      char *end;
      double kmh = strtod(value, &end);
      if (*end || !(kmh > 0.0) || kmh > 1000.0) {
        cli_error("modes: --speed must be a positive speed in km/h, found '%s'", value);
        return LHD_EXIT_USAGE;
      }
      speed = kmh / 3.6;
    } else if ((value = cli_option(argc, argv, &i, "--export", &missing))) {
      export_dir = value;
    } else if ((value = cli_option(argc, argv, &i, "--set", &missing))) {
      if (cli_settings_add(&settings, "modes", value)) return LHD_EXIT_USAGE;
    } else if ((value = cli_option(argc, argv, &i, "--format", &missing))) {
      if (!strcmp(value, "table")) format = FORMAT_TABLE;
      else if (!strcmp(value, "csv")) format = FORMAT_CSV;
      else if (!strcmp(value, "json")) format = FORMAT_JSON;
      else {
        cli_error("modes: unknown format '%s' (table, csv or json)", value);
        return LHD_EXIT_USAGE;
      }
    } else if (cli_other_argument("modes", argv[i], missing, usage_text, &vehicle_path)) {
      return LHD_EXIT_USAGE;
    }
  }
  if (!vehicle_path) {
    fputs(usage_text, stderr);
    return LHD_EXIT_USAGE;
  }
  if (report && !export_dir) {
    cli_error("modes: --report needs --export DIR\nsee 'lhdopt modes --help'");
    return LHD_EXIT_USAGE;
  }
  lhd_diag message;
  char resolved[4096];
  lhd_vehicle veh;
  int status = lhd_vehicle_file_load(cli_resolve_input(vehicle_path, resolved, sizeof resolved),
                                     &veh, &message);
  if (status) {
    cli_error("%s", message.text);
    return LHD_EXIT_FAILURE;
  }
  if (cli_settings_apply(&settings, "modes", &veh)) {
    lhd_vehicle_free(&veh);
    return LHD_EXIT_FAILURE;
  }
  int lc = 0;
  if (load_case && (lc = lhd_vehicle_load_case_index(&veh, load_case)) < 0) {
    cli_error("modes: vehicle %s has no load case '%s'", veh.name, load_case);
    lhd_vehicle_free(&veh);
    return LHD_EXIT_FAILURE;
  }
  lhd_model model;
  lhd_modes modes;
  status = lhd_model_assemble(&veh, (size_t)lc, &model, &message);
  if (status) {
    cli_error("modes: %s: %s", vehicle_path, message.text);
    lhd_vehicle_free(&veh);
    return LHD_EXIT_FAILURE;
  }
  status = lhd_modes_compute_at(&model, speed, &modes, &message);
  if (status) {
    cli_error("modes: %s: %s", vehicle_path, message.text);
    lhd_model_free(&model);
    lhd_vehicle_free(&veh);
    return LHD_EXIT_FAILURE;
  }
  if (export_dir) status = export_model(export_dir, &veh, &model, speed);
  if (!status && report) status = write_modes_json(export_dir, &veh, &model, &modes);
  if (!status && report) status = cli_report_after("modes", export_dir);
  if (!status) {
    if (format == FORMAT_TABLE) print_table(&veh, &model, &modes);
    else if (format == FORMAT_CSV) status = print_csv(&model, &modes);
    else status = print_json(stdout, &veh, &model, &modes);
    /* main reports a stream error (LHD_EIO) on standard output */
    if (status && status != LHD_EIO) cli_error("modes: cannot write the output: %s",
                                               lhd_strerror(status));
  }
  lhd_modes_free(&modes);
  lhd_model_free(&model);
  lhd_vehicle_free(&veh);
  return status ? LHD_EXIT_FAILURE : LHD_EXIT_OK;
}
