/* Study files (and the optimization sections read from them): the study name, the vehicle path,
 * scenario bounds, duplicate design variables, integer options range-checked before their cast,
 * and the regression corpus of inputs that hung or fooled the YAML reader (tests/data/fuzz). */
#include <dirent.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>
#include <time.h>

#include <cmocka.h>

#include "lhd_constants.h"
#include "lhd_error.h"
#include "lhd_optimization_file.h"
#include "lhd_study_file.h"
#include "lhd_vehicle_file.h"
#include "test_helpers.h"

/* A study of the bundled R1700G-class vehicle; `name` and `scenario` edit lines 1 and 5:
 *   1 name: NAME
 *   2 vehicle: .../r1700g.yaml
 *   3 ensemble:
 *   4   scenarios:
 *   5     - SCENARIO
 *   6.. extra */
static int load_study_text(const char *name, const char *vehicle, const char *scenario,
                           const char *extra, lhd_diag *msg, lhd_study *out) {
  char text[8192], vpath[1024];
  if (!vehicle) vehicle = bundled_vehicle("r1700g.yaml", vpath, sizeof vpath);
  snprintf(text, sizeof text, "name: %s\nvehicle: %s\nensemble:\n  scenarios:\n    - %s\n%s", name,
           vehicle, scenario, extra ? extra : "");
  write_text_file("study.yaml", text);
  lhd_study st;
  int status = lhd_study_file_load("study.yaml", &st, msg);
  if (!status && out) *out = st;
  else if (!status) lhd_study_free(&st);
  return status;
}

static const char scenario[] = "{name: a, load_case: empty, road: C, speed_kmh: 10, hours: 2}";

/* Expect status LHD_EPARSE and exactly `expect` as the message. */
#define assert_error(status, msg, expect)                                   \
  do {                                                                      \
    int s_ = (status);                                                      \
    if (s_ != LHD_EPARSE || strcmp((msg).text, (expect))) {                      \
      print_error("status %d, message\n  '%s'\nexpected\n  '%s'\n", s_, (msg).text, (expect)); \
      fail();                                                               \
    }                                                                       \
  } while (0)

static void test_study_name(void **state) {
  (void)state;
  lhd_diag msg;
  lhd_study st;
  assert_int_equal(load_study_text("Seat_study-2.v1", NULL, scenario, NULL, &msg, &st),
                   LHD_OK);
  assert_string_equal(st.name, "Seat_study-2.v1");
  lhd_study_free(&st);
  /* 63 characters is the longest */
  char longest[64];
  memset(longest, 'n', 63);
  longest[63] = '\0';
  assert_int_equal(load_study_text(longest, NULL, scenario, NULL, &msg, NULL), LHD_OK);

  assert_error(load_study_text("../../escaped", NULL, scenario, NULL, &msg, NULL), msg,
               "study.yaml:1:7: error: study name '../../escaped' starts with '.' (it names the "
               "output folder) (key name)");
  assert_error(load_study_text(".hidden", NULL, scenario, NULL, &msg, NULL), msg,
               "study.yaml:1:7: error: study name '.hidden' starts with '.' (it names the output "
               "folder) (key name)");
  assert_error(load_study_text("out/../../x", NULL, scenario, NULL, &msg, NULL), msg,
               "study.yaml:1:7: error: study name 'out/../../x' may hold only letters, digits, "
               "'.', '_' and '-' (it names the output folder) (key name)");
  assert_error(load_study_text("my study", NULL, scenario, NULL, &msg, NULL), msg,
               "study.yaml:1:7: error: study name 'my study' may hold only letters, digits, '.', "
               "'_' and '-' (it names the output folder) (key name)");
  assert_error(load_study_text("\"a\\\\b\"", NULL, scenario, NULL, &msg, NULL), msg,
               "study.yaml:1:8: error: study name 'a\\b' may hold only letters, digits, '.', '_' "
               "and '-' (it names the output folder) (key name)");
  assert_error(load_study_text("caf\xc3\xa9", NULL, scenario, NULL, &msg, NULL), msg,
               "study.yaml:1:7: error: study name 'caf\xc3\xa9' may hold only letters, digits, "
               "'.', '_' and '-' (it names the output folder) (key name)");
  char too_long[80], expect[512];
  memset(too_long, 'n', 64);
  too_long[64] = '\0';
  snprintf(expect, sizeof expect,
           "study.yaml:1:7: error: study name '%s' is longer than 63 characters (it names the "
           "output folder) (key name)", too_long);
  assert_error(load_study_text(too_long, NULL, scenario, NULL, &msg, NULL), msg, expect);
}

static void test_vehicle_path(void **state) {
  (void)state;
  lhd_diag msg;
  assert_error(load_study_text("s", "\"\"", scenario, NULL, &msg, NULL), msg,
               "study.yaml:2:11: error: vehicle: empty path (name the vehicle file) (key vehicle)");
  assert_error(load_study_text("s", ".", scenario, NULL, &msg, NULL), msg,
               "study.yaml:2:10: error: vehicle file './.' is a directory (key vehicle)");
  char dir[1024];
  snprintf(dir, sizeof dir, "%s/studies/vehicles/", LHD_SOURCE_DIR);
  char expect[2048];
  snprintf(expect, sizeof expect,
           "study.yaml:2:10: error: vehicle file '%s' is a directory (key vehicle)", dir);
  assert_error(load_study_text("s", dir, scenario, NULL, &msg, NULL), msg, expect);
  /* a missing file keeps its message */
  assert_int_equal(load_study_text("s", "no-such.yaml", scenario, NULL, &msg, NULL),
                   LHD_EPARSE);
  assert_string_equal(msg.text, "study.yaml:2:10: error: cannot read vehicle file './no-such.yaml' "
                           "(key vehicle)");
  /* the reader itself refuses a directory as unreadable */
  lhd_vehicle veh;
  assert_int_equal(lhd_vehicle_file_load(".", &veh, &msg), LHD_EIO);
  assert_string_equal(msg.text, ".: error: cannot read: Is a directory");
}

static void test_scenario_bounds(void **state) {
  (void)state;
  lhd_diag msg;
  lhd_study st;
  assert_int_equal(load_study_text("s", NULL,
                                   "{name: a, load_case: empty, road: C, speed_kmh: 200, hours: 2}",
                                   NULL, &msg, &st),
                   LHD_OK);
  assert_close(st.ensemble.scenarios[0].speed_m_s, 200 / 3.6, 1e-15);
  lhd_study_free(&st);
  assert_error(load_study_text("s", NULL,
                               "{name: a, load_case: empty, road: C, speed_kmh: 1e6, hours: 2}",
                               NULL, &msg, NULL),
               msg,
               "study.yaml:5:55: error: speed_kmh 1e+06 is above 200 km/h: no loader or truck on "
               "a rough road goes that fast (is it in m/s, or mistyped?) "
               "(key ensemble.scenarios[0].speed_kmh)");
  assert_error(load_study_text("s", NULL,
                               "{name: a, load_case: empty, road: C, speed_kmh: 0, hours: 2}",
                               NULL, &msg, NULL),
               msg,
               "study.yaml:5:55: error: must be positive, found 0 "
               "(key ensemble.scenarios[0].speed_kmh)");

  /* n_min: positive, in a road and in the road model */
  assert_int_equal(load_study_text("s", NULL,
                                   "{name: a, load_case: empty, road: {class: C, n_min: 0.02}, "
                                   "speed_kmh: 10, hours: 2}",
                                   NULL, &msg, &st),
                   LHD_OK);
  assert_close(st.ensemble.scenarios[0].road.n_min_cycles_per_m, 0.02, 1e-15);
  lhd_study_free(&st);
  assert_error(load_study_text("s", NULL,
                               "{name: a, load_case: empty, road: {class: C, n_min: 0}, "
                               "speed_kmh: 10, hours: 2}",
                               NULL, &msg, NULL),
               msg,
               "study.yaml:5:59: error: n_min (the lowest road wavenumber, cycles/m) must be "
               "positive, found 0 (key ensemble.scenarios[0].road.n_min)");
  assert_error(load_study_text("s", NULL, scenario, "  road_model: {n_min: -0.01}\n", &msg,
                               NULL),
               msg,
               "study.yaml:6:23: error: n_min (the lowest road wavenumber, cycles/m) must be "
               "positive, found -0.01 (key ensemble.road_model.n_min)");
}

/* Load the study (valid) and then its optimization, DOE or sensitivity sections. */
enum section { OPTIMIZATION, DOE };

static int load_section(enum section which, const char *extra, lhd_diag *msg) {
  lhd_study st;
  int status = load_study_text("s", NULL, scenario, extra, msg, &st);
  if (status) print_error("%s\n", msg->text);
  assert_int_equal(status, LHD_OK);
  if (which == OPTIMIZATION) {
    lhd_optimization o;
    status = lhd_optimization_file_load("study.yaml", &st, &o, msg);
  } else {
    lhd_doe d;
    status = lhd_doe_file_load("study.yaml", &st, &d, msg);
  }
  lhd_study_free(&st);
  return status;
}

static void test_design_variables(void **state) {
  (void)state;
  lhd_diag msg;
  static const char design[] =
      "design:\n"                                               /* 6 */
      "  - {param: seat.kz, lower: 4000, upper: 80000}\n"       /* 7 */
      "  - {param: seat.cz, lower: 100, upper: 8000}\n"         /* 8 */
      "objectives: [a8, a8_vector]\n";                          /* 9 */
  assert_int_equal(load_section(OPTIMIZATION, design, &msg), LHD_OK);
  assert_error(load_section(OPTIMIZATION,
                            "design:\n"
                            "  - {param: seat.kz, lower: 4000, upper: 80000}\n"
                            "  - {param: seat.cz, lower: 100, upper: 8000}\n"
                            "  - {param: seat.kz, lower: 5000, upper: 9000}\n"
                            "objectives: [a8, a8_vector]\n",
                            &msg),
               msg,
               "study.yaml:9:13: error: design variable 'seat.kz' given twice (also item 0) "
               "(key design[2].param)");
  /* the same check covers doe.variables */
  assert_error(load_section(DOE,
                            "doe:\n  variables:\n"
                            "    - {param: seat.cz, lower: 100, upper: 8000}\n"
                            "    - {param: seat.cz, lower: 200, upper: 900}\n",
                            &msg),
               msg,
               "study.yaml:9:15: error: design variable 'seat.cz' given twice (also item 0) "
               "(key doe.variables[1].param)");
}

/* Integer options are range-checked as doubles before the cast (1e30 used to pass, and its cast
 * to an integer is undefined behaviour). */
/* A damping_ratio constraint: connection, direction, lower and/or upper; each error located. */
static void test_damping_ratio_constraint(void **state) {
  (void)state;
  lhd_diag msg;
  static const char head[] =
      "design:\n"                                               /* 6 */
      "  - {param: seat.cz, lower: 100, upper: 8000}\n"         /* 7 */
      "objectives: [a8, a8_vector]\n"                           /* 8 */
      "constraints:\n";                                         /* 9 */
  char text[1024];
  snprintf(
      text, sizeof text, "%s%s", head,
      "  - {name: seat_zeta, type: damping_ratio, connection: seat, lower: 0.2, upper: 0.5}\n");
  assert_int_equal(load_section(OPTIMIZATION, text, &msg), LHD_OK);
  snprintf(text, sizeof text, "%s%s", head,
           "  - {name: seat_zeta, type: damping_ratio, connection: seat}\n");
  assert_error(load_section(OPTIMIZATION, text, &msg), msg,
               "study.yaml:10:6: error: a damping_ratio constraint needs 'lower', 'upper' or both "
               "(key constraints[0])");
  snprintf(text, sizeof text, "%s%s", head,
           "  - {name: z, type: damping_ratio, connection: seat, lower: 0.5, upper: 0.2}\n");
  assert_error(load_section(OPTIMIZATION, text, &msg), msg,
               "study.yaml:10:73: error: upper must be above lower (key constraints[0].upper)");
  snprintf(text, sizeof text, "%s%s", head,
           "  - {name: z, type: damping_ratio, connection: seat, upper: 0.5, limit: 1}\n");
  assert_int_equal(load_section(OPTIMIZATION, text, &msg), LHD_EPARSE);
  assert_non_null(strstr(msg.text, "limit"));
}

/* Study-level design variables: a scenario's speed, every speed's scale, a payload's mass. */
static void test_study_level_variables(void **state) {
  (void)state;
  lhd_diag msg;
  assert_int_equal(load_section(OPTIMIZATION,
                                "design:\n"
                                "  - {param: scenario.a.speed_kmh, lower: 5, upper: 20}\n"
                                "  - {param: speed.scale, lower: 0.5, upper: 1.5}\n"
                                "  - {param: loaded.payload_mass, lower: 5000, upper: 20000}\n"
                                "objectives: [a8, a8_vector]\n",
                                &msg),
                   LHD_OK);
  assert_error(load_section(OPTIMIZATION,
                            "design:\n"
                            "  - {param: scenario.b.speed_kmh, lower: 5, upper: 20}\n"
                            "objectives: [a8, a8_vector]\n",
                            &msg),
               msg,
               "study.yaml:7:13: error: the study has no scenario named in 'scenario.b.speed_kmh' "
               "(key design[0].param)");
  assert_error(load_section(OPTIMIZATION,
                            "design:\n"
                            "  - {param: speed.scale, lower: 0, upper: 2}\n"
                            "objectives: [a8, a8_vector]\n",
                            &msg),
               msg,
               "study.yaml:7:33: error: a speed or speed scale needs a positive lower bound "
               "(key design[0].lower)");
}

/* Catalogue seats as vendors give them: natural frequency and damping ratio at a mass. */
static void test_retrofit_vendor_data(void **state) {
  (void)state;
  lhd_diag msg;
  lhd_study st;
  const char *extra =
      "retrofit:\n"                                                                    /* 6 */
      "  catalogue:\n"                                                                 /* 7 */
      "    - {name: a, type: air, natural_frequency_hz: 1.2, damping_ratio: 0.3, mass_kg: 121}\n"
      "    - {name: m, kz: 23120, cz: 1003, ky: 5e4, cy: 800}\n";                       /* 9 */
  assert_int_equal(load_study_text("s", NULL, scenario, extra, &msg, &st), LHD_OK);
  lhd_retrofit_study rs;
  int status = lhd_retrofit_file_load("study.yaml", &st, &rs, &msg);
  if (status) print_error("%s\n", msg.text);
  assert_int_equal(status, LHD_OK);
  assert_int_equal(rs.n_catalogue, 2);
  double w = 2 * LHD_PI * 1.2;
  assert_int_equal(rs.catalogue[0].type, LHD_SEAT_AIR);
  assert_close(rs.catalogue[0].kz_N_per_m, 121 * w * w, 1e-15);      /* 6879 N/m */
  assert_close(rs.catalogue[0].cz_N_s_per_m, 2 * 0.3 * 121 * w, 1e-15); /* 547 N s/m */
  assert_true(rs.catalogue[0].rated_mass_kg == 121);
  assert_int_equal(rs.catalogue[1].type, LHD_SEAT_MECHANICAL);
  assert_true(rs.catalogue[1].ky_N_per_m == 5e4 && rs.catalogue[1].cy_N_s_per_m == 800);
  static const struct {
    const char *item, *expect;
  } bad[] = {
      {"{name: b, kz: 1e4, cz: 500, natural_frequency_hz: 1.2}",
       "give kz and cz, or natural_frequency_hz, damping_ratio and mass_kg"},
      {"{name: b, type: air, kz: 1e4, cz: 500}", "an air seat needs mass_kg"},
      {"{name: b, natural_frequency_hz: 1.2, damping_ratio: 0.3}", "missing key 'mass_kg'"},
      {"{name: b, type: hydraulic, kz: 1e4, cz: 500}", "type must be air or mechanical"},
      {"{name: b, kz: 1e4, cz: 500, damping_ratio: 0.3}", "damping_ratio goes with"},
  };
  for (size_t k = 0; k < sizeof bad / sizeof *bad; k++) {
    char text[512];
    snprintf(text, sizeof text, "retrofit:\n  catalogue:\n    - %s\n", bad[k].item);
    lhd_study_free(&st);
    assert_int_equal(load_study_text("s", NULL, scenario, text, &msg, &st), LHD_OK);
    assert_int_equal(lhd_retrofit_file_load("study.yaml", &st, &rs, &msg), LHD_EPARSE);
    if (!strstr(msg.text, bad[k].expect) || strncmp(msg.text, "study.yaml:8:", 13))
      fail_msg("%s: '%s', expected '%s' on line 8", bad[k].item, msg.text, bad[k].expect);
  }
  lhd_study_free(&st);
}

static void test_integer_options(void **state) {
  (void)state;
  lhd_diag msg;
  char text[1024];
  static const char vars[] = "  variables: [{param: seat.kz, lower: 4000, upper: 80000}]\n";
  snprintf(text, sizeof text, "doe:\n  seed: 7\n  points: 12\n  levels: 4\n%s", vars);
  assert_int_equal(load_section(DOE, text, &msg), LHD_OK);
  snprintf(text, sizeof text, "doe:\n  seed: 9007199254740992\n%s", vars);
  assert_int_equal(load_section(DOE, text, &msg), LHD_OK);
  snprintf(text, sizeof text, "doe:\n  seed: 1e30\n%s", vars);
  assert_error(load_section(DOE, text, &msg), msg,
               "study.yaml:7:9: error: seed must be an integer from 0 to 2^53 (key doe.seed)");
  snprintf(text, sizeof text, "doe:\n  seed: -1\n%s", vars);
  assert_error(load_section(DOE, text, &msg), msg,
               "study.yaml:7:9: error: seed must be an integer from 0 to 2^53 (key doe.seed)");
  snprintf(text, sizeof text, "doe:\n  points: 1e30\n%s", vars);
  assert_error(load_section(DOE, text, &msg), msg,
               "study.yaml:7:11: error: points must be an integer from 1 to 1e7 (key doe.points)");
  snprintf(text, sizeof text, "doe:\n  levels: 2.5\n%s", vars);
  assert_error(load_section(DOE, text, &msg), msg,
               "study.yaml:7:11: error: levels must be an integer from 1 to 1000 (key doe.levels)");

  static const char opt[] = "design: [{param: seat.kz, lower: 4000, upper: 80000}]\n"
                            "objectives: [a8, a8_vector]\n";
  snprintf(text, sizeof text, "%soptimizer: {seed: 1e30}\n", opt);
  assert_error(load_section(OPTIMIZATION, text, &msg), msg,
               "study.yaml:8:19: error: seed must be an integer >= 0 (key optimizer.seed)");
  snprintf(text, sizeof text, "%soptimizer: {starts: 1e300}\n", opt);
  assert_error(load_section(OPTIMIZATION, text, &msg), msg,
               "study.yaml:8:21: error: starts must be an integer >= 1 (key optimizer.starts)");
  snprintf(text, sizeof text, "%soptimizer: {starts: 2, seed: 5, max_evaluations: 50}\n", opt);
  assert_int_equal(load_section(OPTIMIZATION, text, &msg), LHD_OK);
}

/* Every file of tests/data/fuzz once hung libfyaml (invalid UTF-8 after a '%' directive line,
 * nested aliases expanding exponentially) or was misread (a NUL ending the input early, a second
 * document ignored): each must now be refused, quickly, by both loaders. */
static void test_fuzz_corpus(void **state) {
  (void)state;
  char dir[1024];
  snprintf(dir, sizeof dir, "%s/fuzz", LHD_TEST_DATA);
  DIR *d = opendir(dir);
  assert_non_null(d);
  struct dirent *e;
  size_t n = 0;
  clock_t start = clock();
  while ((e = readdir(d))) {
    if (e->d_name[0] == '.') continue;
    lhd_diag msg = {0};
    char path[2048];
    snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    lhd_vehicle veh;
    int status = lhd_vehicle_file_load(path, &veh, &msg);
    if (status != LHD_EPARSE || strncmp(msg.text, path, strlen(path)) ||
        !strstr(msg.text, ": error: ")) {
      print_error("vehicle loader, %s: status %d, message '%s'\n", e->d_name, status, msg.text);
      fail();
    }
    lhd_study st;
    lhd_diag_clear(&msg);
    status = lhd_study_file_load(path, &st, &msg);
    if (status != LHD_EPARSE || strncmp(msg.text, path, strlen(path)) ||
        !strstr(msg.text, ": error: ")) {
      print_error("study loader, %s: status %d, message '%s'\n", e->d_name, status, msg.text);
      fail();
    }
    n++;
  }
  closedir(d);
  assert_true(n >= 20);
  assert_true((double)(clock() - start) / CLOCKS_PER_SEC < 5.0);

  /* the two reported inputs, with the location of the first bad byte */
  lhd_diag msg = {0};
  char path[2048], expect[2200];
  lhd_vehicle veh;
  snprintf(path, sizeof path, "%s/directive-truncated-utf8.yaml", dir);
  assert_int_equal(lhd_vehicle_file_load(path, &veh, &msg), LHD_EPARSE);
  snprintf(expect, sizeof expect, "%s:1:2: error: invalid UTF-8: incomplete sequence (byte 0xD1)",
           path);
  assert_string_equal(msg.text, expect);
  snprintf(path, sizeof path, "%s/directive-overlong-utf8.yaml", dir);
  assert_int_equal(lhd_vehicle_file_load(path, &veh, &msg), LHD_EPARSE);
  snprintf(expect, sizeof expect, "%s:1:2: error: invalid UTF-8: overlong encoding (byte 0xC0)",
           path);
  assert_string_equal(msg.text, expect);
  snprintf(path, sizeof path, "%s/billion-laughs.yaml", dir);
  assert_int_equal(lhd_vehicle_file_load(path, &veh, &msg), LHD_EPARSE);
  snprintf(expect, sizeof expect,
           "%s:7:46: error: aliases expand the document to more than 100000 nodes "
           "(key bodies[4][7])", path);
  assert_string_equal(msg.text, expect);
}

/* Inputs on which libfyaml's own checks take quadratic time (minutes for a few MB): duplicate
 * keys in a large mapping, many aliases each looked up among many anchors, merges. They are
 * generated here (too large for the corpus) and must be refused in well under a second. */
static void test_quadratic_inputs(void **state) {
  (void)state;
  size_t size = 4u << 20, len = 0;
  char *text = malloc(size);
  assert_non_null(text);
  lhd_diag msg;
  lhd_vehicle veh;
  clock_t start = clock();

  /* 60000 keys, the last one repeating the first: libfyaml alone takes about 80 s */
  len = (size_t)snprintf(text, size, "name: big\nbodies:\n");
  for (int i = 0; i < 60000; i++) len += (size_t)snprintf(text + len, size - len, "k%d: 1\n", i);
  len += (size_t)snprintf(text + len, size - len, "k0: 2\n");
  write_text_file("dups.yaml", text);
  assert_int_equal(lhd_vehicle_file_load("dups.yaml", &veh, &msg), LHD_EPARSE);
  assert_string_equal(msg.text, "dups.yaml:60003:1: error: duplicate key 'k0' (key k0)");

  /* more anchors than the reader looks aliases up among */
  len = (size_t)snprintf(text, size, "name: anchors\nbodies: [");
  for (int i = 0; i < 1001; i++) len += (size_t)snprintf(text + len, size - len, "&a%d 1, ", i);
  snprintf(text + len, size - len, "*a0]\n");
  write_text_file("anchors.yaml", text);
  assert_int_equal(lhd_vehicle_file_load("anchors.yaml", &veh, &msg), LHD_EPARSE);
  assert_non_null(strstr(msg.text, "error: more than 1000 anchors (key bodies[1000])"));
  len = (size_t)snprintf(text, size, "name: aliases\nbodies: [&a 1");
  for (int i = 0; i < 1001; i++) len += (size_t)snprintf(text + len, size - len, ", *a");
  snprintf(text + len, size - len, "]\n");
  write_text_file("aliases.yaml", text);
  assert_int_equal(lhd_vehicle_file_load("aliases.yaml", &veh, &msg), LHD_EPARSE);
  assert_non_null(strstr(msg.text, "error: more than 1000 aliases (key bodies[1001])"));

  /* a merge of 20000 keys into a mapping that overrides half of them, then a duplicate */
  len = (size_t)snprintf(text, size, "name: merge\ndescription: x\nsource: &b {");
  for (int i = 0; i < 20000; i++) len += (size_t)snprintf(text + len, size - len, "k%d: 1, ", i);
  len += (size_t)snprintf(text + len, size - len, "z: 1}\nbodies: {<<: *b");
  for (int i = 0; i < 20000; i += 2) len += (size_t)snprintf(text + len, size - len, ", k%d: 2", i);
  snprintf(text + len, size - len, ", k0: 3}\n");
  write_text_file("merge.yaml", text);
  assert_int_equal(lhd_vehicle_file_load("merge.yaml", &veh, &msg), LHD_EPARSE);
  assert_non_null(strstr(msg.text, "error: duplicate key 'k0' (key bodies.k0)"));
  free(text);
  assert_true((double)(clock() - start) / CLOCKS_PER_SEC < 5.0);
}

static void on_alarm(int sig) {
  (void)sig;
  static const char text[] = "test_study_file: timed out (a loader hangs)\n";
  if (write(2, text, sizeof text - 1) < 0) _exit(2);
  _exit(1);
}

/* The operator population: the default one for a vehicle whose seat names its operator's mass,
 * a given one with weights and the weighted objective, and the errors. */
static void test_operators(void **state) {
  (void)state;
  lhd_diag msg;
  lhd_study st;
  assert_int_equal(load_study_text("ops", NULL, scenario, NULL, &msg, &st), LHD_OK);
  const lhd_operator_population *pop = &st.ensemble.operators;
  assert_int_equal(pop->n, 3);
  assert_true(pop->operators[0].mass_kg == 55 && pop->operators[1].mass_kg == 75 &&
              pop->operators[2].mass_kg == 98 && pop->operators[1].weight == 1);
  assert_int_equal(pop->objective, LHD_OPERATORS_WORST);
  lhd_study_free(&st);
  assert_int_equal(load_study_text("ops", NULL, scenario,
                                   "operators: [{mass_kg: 60, weight: 0.2}, {mass_kg: 110}]\n"
                                   "operator_objective: weighted\n",
                                   &msg, &st),
                   LHD_OK);
  pop = &st.ensemble.operators;
  assert_int_equal(pop->n, 2);
  assert_true(pop->operators[0].mass_kg == 60 && pop->operators[0].weight == 0.2);
  assert_true(pop->operators[1].mass_kg == 110 && pop->operators[1].weight == 1);
  assert_int_equal(pop->objective, LHD_OPERATORS_WEIGHTED);
  lhd_study_free(&st);
  /* the quarter car's seat names no operator: no default population, a given one refused */
  char vpath[1024];
  const char *qc = bundled_vehicle("quarter-car.yaml", vpath, sizeof vpath);
  const char qc_scenario[] = "{name: a, load_case: empty, road: C, speed_kmh: 10, hours: 2}";
  assert_int_equal(load_study_text("qc", qc, qc_scenario, NULL, &msg, &st), LHD_OK);
  assert_int_equal(st.ensemble.operators.n, 0);
  lhd_study_free(&st);
  assert_error(load_study_text("qc", qc, qc_scenario, "operators: [{mass_kg: 70}]\n", &msg, NULL),
               msg,
               "study.yaml:6:1: error: operators: vehicle quarter-car does not say which "
               "operator mass its seat body includes (seat: operator_mass_kg) (key operators)");
  assert_error(load_study_text("ops", NULL, scenario, "operators: []\n", &msg, NULL), msg,
               "study.yaml:6:1: error: operators: give 1 to 8 operators, found 0 (key operators)");
  assert_error(load_study_text("ops", NULL, scenario, "operators: [{mass_kg: -5}]\n", &msg, NULL),
               msg,
               "study.yaml:6:23: error: must be positive, found -5 (key operators[0].mass_kg)");
  assert_error(load_study_text("ops", NULL, scenario, "operators: [{mass: 70}]\n", &msg, NULL),
               msg,
               "study.yaml:6:14: error: unknown key 'mass' (expected one of: mass_kg, weight, "
               "source) (key operators[0])");
  assert_error(load_study_text("ops", NULL, scenario, "operator_objective: mean\n", &msg, NULL),
               msg,
               "study.yaml:6:21: error: operator_objective must be worst or weighted (key "
               "operator_objective)");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_study_name),
      cmocka_unit_test(test_vehicle_path),
      cmocka_unit_test(test_scenario_bounds),
      cmocka_unit_test(test_design_variables),
      cmocka_unit_test(test_damping_ratio_constraint),
      cmocka_unit_test(test_study_level_variables),
      cmocka_unit_test(test_retrofit_vendor_data),
      cmocka_unit_test(test_integer_options),
      cmocka_unit_test(test_fuzz_corpus),
      cmocka_unit_test(test_quadratic_inputs),
      cmocka_unit_test(test_operators),
  };
  /* a hang in a loader fails the test instead of stalling ctest */
  signal(SIGALRM, on_alarm);
  alarm(60);
  if (enter_scratch_dir()) return 1;
  return cmocka_run_group_tests(tests, NULL, NULL);
}
