/* Vehicle-file writer: every bundled vehicle written and read back is the same vehicle, bit for
 * bit, with the same assembled model and every source kept. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "lhd_error.h"
#include "lhd_model.h"
#include "lhd_vehicle.h"
#include "lhd_vehicle_file.h"
#include "lhd_vehicle_yaml.h"
#include "test_helpers.h"

static const char *const bundled[] = {"quarter-car.yaml", "seed-6dof.yaml", "r1700g.yaml",
                                      "r1700g-3d.yaml", "wheel-loader-23t.yaml"};

static void load(const char *path, lhd_vehicle *v) {
  lhd_diag msg;
  int status = lhd_vehicle_file_load(path, v, &msg);
  if (status) print_error("%s\n", msg.text);
  assert_int_equal(status, LHD_OK);
}

static void write_file(const char *path, const lhd_vehicle *v, const char *note) {
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  assert_int_equal(lhd_vehicle_yaml_write(f, v, note), LHD_OK);
  assert_int_equal(fclose(f), 0);
}

/* Field by field; memcmp is exact for the doubles (no NaN in a valid vehicle) and the structs
 * are zeroed before they are filled, padding included. */
static void assert_same_vehicle(const lhd_vehicle *a, const lhd_vehicle *b) {
  assert_string_equal(a->name, b->name);
  if (a->description || b->description) assert_string_equal(a->description, b->description);
  assert_true(a->gravity_m_per_s2 == b->gravity_m_per_s2);
  assert_int_equal(a->n_bodies, b->n_bodies);
  assert_memory_equal(a->bodies, b->bodies, a->n_bodies * sizeof *a->bodies);
  assert_int_equal(a->n_connections, b->n_connections);
  for (size_t i = 0; i < a->n_connections; i++) {
    const lhd_connection *x = &a->connections[i], *y = &b->connections[i];
    assert_string_equal(x->name, y->name);
    assert_string_equal(x->param, y->param);
    assert_int_equal(x->body_a, y->body_a);
    assert_int_equal(x->body_b, y->body_b);
    assert_memory_equal(x->point_a_m, y->point_a_m, sizeof x->point_a_m);
    assert_memory_equal(x->point_b_m, y->point_b_m, sizeof x->point_b_m);
    assert_memory_equal(x->k, y->k, sizeof x->k);
    assert_memory_equal(x->c, y->c, sizeof x->c);
    assert_int_equal(x->rigid_mask, y->rigid_mask);
    assert_int_equal(x->track, y->track);
    assert_true(x->stroke_m == y->stroke_m);
    assert_int_equal(x->n_maxwell, y->n_maxwell);
    assert_memory_equal(x->maxwell, y->maxwell, x->n_maxwell * sizeof *x->maxwell);
    assert_memory_equal(&x->rolling, &y->rolling, sizeof x->rolling);
  }
  assert_int_equal(a->n_load_cases, b->n_load_cases);
  assert_memory_equal(a->load_cases, b->load_cases, a->n_load_cases * sizeof *a->load_cases);
  assert_int_equal(a->seat_body, b->seat_body);
  assert_memory_equal(a->seat_point_m, b->seat_point_m, sizeof a->seat_point_m);
  assert_true(a->seat_yaw_deg == b->seat_yaw_deg);
  assert_int_equal(a->seat_base_body, b->seat_base_body);
  assert_memory_equal(a->seat_base_point_m, b->seat_base_point_m, sizeof a->seat_base_point_m);
  assert_true(a->seat_operator_mass_kg == b->seat_operator_mass_kg);
  assert_int_equal(a->n_operating_forces, b->n_operating_forces);
  assert_memory_equal(a->operating_forces, b->operating_forces,
                      a->n_operating_forces * sizeof *a->operating_forces);
}

/* Every source of `a` is in `b`: under its own key, or inside the file's source with its key. */
static void assert_sources_kept(const lhd_vehicle *a, const lhd_vehicle *b) {
  const char *file_source = "";
  for (size_t j = 0; j < b->n_provenance; j++)
    if (!b->provenance[j].key[0]) file_source = b->provenance[j].source;
  for (size_t i = 0; i < a->n_provenance; i++) {
    int found = 0;
    for (size_t j = 0; j < b->n_provenance && !found; j++)
      found = !strcmp(a->provenance[i].key, b->provenance[j].key) &&
              !strcmp(a->provenance[i].source, b->provenance[j].source);
    if (!found) found = strstr(file_source, a->provenance[i].source) != NULL;
    if (!found) fail_msg("source of %s lost: %s", a->provenance[i].key, a->provenance[i].source);
  }
}

static void assert_same_model(const lhd_vehicle *a, const lhd_vehicle *b) {
  for (size_t lc = 0; lc < a->n_load_cases; lc++) {
    lhd_model ma, mb;
    assert_int_equal(lhd_model_assemble(a, lc, &ma, NULL), LHD_OK);
    assert_int_equal(lhd_model_assemble(b, lc, &mb, NULL), LHD_OK);
    assert_int_equal(ma.n, mb.n);
    assert_memory_equal(ma.M, mb.M, ma.n * ma.n * sizeof *ma.M);
    assert_memory_equal(ma.K, mb.K, ma.n * ma.n * sizeof *ma.K);
    assert_memory_equal(ma.C, mb.C, ma.n * ma.n * sizeof *ma.C);
    lhd_model_free(&ma);
    lhd_model_free(&mb);
  }
}

static void test_round_trip(void **state) {
  (void)state;
  int with_base = 0, with_operator = 0; /* the seat's base and operator mass are exercised */
  for (size_t f = 0; f < sizeof bundled / sizeof *bundled; f++) {
    char path[1024];
    lhd_vehicle a, b;
    load(bundled_vehicle(bundled[f], path, sizeof path), &a);
    with_base += a.seat_base_body >= 0;
    with_operator += a.seat_operator_mass_kg > 0.0;
    write_file("written.yaml", &a, NULL);
    load("written.yaml", &b);
    assert_same_vehicle(&a, &b);
    assert_sources_kept(&a, &b);
    assert_same_model(&a, &b);
    print_message("%s: %zu bodies, %zu connections, %zu sources: identical after a round trip\n",
                  bundled[f], a.n_bodies, a.n_connections, a.n_provenance);
    lhd_vehicle_free(&a);
    lhd_vehicle_free(&b);
  }
  assert_true(with_base > 0 && with_operator > 0);
}

/* A design applied: the new value and the note come back; a text with quotes, a backslash and
 * a newline survives the escaping. */
static void test_design_and_note(void **state) {
  (void)state;
  char path[1024];
  lhd_vehicle a, b;
  load(bundled_vehicle("r1700g.yaml", path, sizeof path), &a);
  assert_int_equal(lhd_vehicle_param_set(&a, "seat.kz", 12345.678901234567), LHD_OK);
  free(a.description);
  a.description = strdup("a \"quoted\" name, a back\\slash\nand a second line");
  const char *note = "seat.kz set by lhdopt optimize, study \"default\"";
  write_file("design.yaml", &a, note);
  load("design.yaml", &b);
  double kz;
  assert_int_equal(lhd_vehicle_param_get(&b, "seat.kz", &kz), LHD_OK);
  assert_true(kz == 12345.678901234567);
  assert_string_equal(b.description, a.description);
  const char *file_source = NULL;
  for (size_t j = 0; j < b.n_provenance; j++)
    if (!b.provenance[j].key[0]) file_source = b.provenance[j].source;
  assert_non_null(file_source);
  assert_memory_equal(file_source, note, strlen(note));
  assert_same_vehicle(&a, &b);
  lhd_vehicle_free(&a);
  lhd_vehicle_free(&b);
}

static void test_errors(void **state) {
  (void)state;
  char path[1024];
  lhd_vehicle a;
  load(bundled_vehicle("quarter-car.yaml", path, sizeof path), &a);
  assert_int_equal(lhd_vehicle_yaml_write(NULL, &a, NULL), LHD_EINVAL);
  FILE *full = fopen("/dev/full", "w");
  if (full) {
    setvbuf(full, NULL, _IONBF, 0); /* every write reaches the device and fails */
    assert_int_equal(lhd_vehicle_yaml_write(full, &a, NULL), LHD_EIO);
    fclose(full);
  }
  a.connections[0].body_a = 99;
  FILE *sink = fopen("/dev/null", "w");
  assert_non_null(sink);
  assert_int_equal(lhd_vehicle_yaml_write(sink, &a, NULL), LHD_EINVAL);
  fclose(sink);
  a.connections[0].body_a = 0;
  lhd_vehicle_free(&a);
}

int main(void) {
  if (enter_scratch_dir()) return 1;
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_round_trip),
      cmocka_unit_test(test_design_and_note),
      cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
