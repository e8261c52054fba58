/* Vehicle-file parsing: a valid file round-trips into the structs, and every input error is
 * reported as FILE:LINE:COL: error: ... (key PATH), with the location checked. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include <cmocka.h>

#include "lhd_error.h"
#include "lhd_vehicle_file.h"
#include "test_helpers.h"

static const char base[] =
    "name: t\n"                                  /* 1 */
    "bodies:\n"                                  /* 2 */
    "  - name: frame\n"                          /* 3 */
    "    mass: 100\n"                            /* 4 */
    "    cg: [0, 0, 1]\n"                        /* 5 */
    "    inertia: [10, 20, 30]\n"                /* 6 */
    "    dofs: [z, ry]\n"                        /* 7 */
    "connections:\n"                             /* 8 */
    "  - name: tyre\n"                           /* 9 */
    "    a: frame\n"                             /* 10 */
    "    b: road\n"                              /* 11 */
    "    point: [0, 0, 0]\n"                     /* 12 */
    "    kz: {value: 1.0e5, source: a guess}\n"  /* 13 */
    "  - name: rear\n"                           /* 14 */
    "    a: frame\n"                             /* 15 */
    "    b: road\n"                              /* 16 */
    "    point: [-2, 0, 0]\n"                    /* 17 */
    "    axis: z\n"                              /* 18 */
    "    k: 1.0e5\n"                             /* 19 */
    "    c: 2000\n";                             /* 20 */

/* The newer keys: series branches (maxwell), a rolling tyre, the seat's yaw and operating
 * forces. Line numbers are those of the error messages below. */
static const char ext[] =
    "name: t2\n"                                                        /* 1 */
    "bodies:\n"                                                         /* 2 */
    "  - name: frame\n"                                                 /* 3 */
    "    mass: 100\n"                                                   /* 4 */
    "    cg: [0, 0, 1]\n"                                               /* 5 */
    "    inertia: [10, 20, 30]\n"                                       /* 6 */
    "    dofs: [x, y, z, rx, ry]\n"                                     /* 7 */
    "  - name: cab\n"                                                   /* 8 */
    "    mass: 20\n"                                                    /* 9 */
    "    cg: [0, 0, 2]\n"                                               /* 10 */
    "    dofs: [z]\n"                                                   /* 11 */
    "connections:\n"                                                    /* 12 */
    "  - name: tyre\n"                                                  /* 13 */
    "    a: frame\n"                                                    /* 14 */
    "    b: road\n"                                                     /* 15 */
    "    point: [0, 0, 0]\n"                                            /* 16 */
    "    kz: 1.0e6\n"                                                   /* 17 */
    "    rolling: {kx: 1.6e6, ky: {value: 1.4e6, source: carcass test}, c_kappa: 16, "
    "c_alpha: 6, source: TMeasy estimate}\n"                            /* 18 */
    "  - name: mount\n"                                                 /* 19 */
    "    a: cab\n"                                                      /* 20 */
    "    b: frame\n"                                                    /* 21 */
    "    point: [0, 0, 1.5]\n"                                          /* 22 */
    "    axis: z\n"                                                     /* 23 */
    "    k: 2.0e5\n"                                                    /* 24 */
    "    c: 1000\n"                                                     /* 25 */
    "    maxwell:\n"                                                    /* 26 */
    "      - {k: 8.0e5, c: 1.2e5, source: hydro mount}\n"               /* 27 */
    "      - {direction: rx, k: 3.0e4, c: {value: 500, source: guess}}\n" /* 28 */
    "  - name: hydro\n"                                                 /* 29 */
    "    a: frame\n"                                                    /* 30 */
    "    b: ground\n"                                                   /* 31 */
    "    point: [1, 0, 0]\n"                                            /* 32 */
    "    maxwell:\n"                                                    /* 33 */
    "      - {direction: x, k: 5.0e4, c: 2.0e3}\n"                      /* 34 */
    "seat: {body: cab, point: [0, 0, 2.5], yaw_deg: -90, source: sideways}\n" /* 35 */
    "operating_forces:\n"                                               /* 36 */
    "  - name: traction\n"                                              /* 37 */
    "    body: frame\n"                                                 /* 38 */
    "    point: [0, 0, 0.5]\n"                                          /* 39 */
    "    direction: x\n"                                                /* 40 */
    "    rms: {value: 4000, source: calibrated}\n"                      /* 41 */
    "    centre_hz: 1.5\n"                                              /* 42 */
    "    source: shuttle\n"                                             /* 43 */
    "  - name: bucket\n"                                                /* 44 */
    "    body: frame\n"                                                 /* 45 */
    "    point: [3, 0, 1]\n"                                            /* 46 */
    "    direction: z\n"                                                /* 47 */
    "    rms: 0\n"                                                      /* 48 */
    "    centre_hz: 4\n"                                                /* 49 */
    "    damping_ratio: 0.3\n";                                         /* 50 */

/* `text` with the first occurrence of `from` replaced by `to`, parsed; returns the status. */
static int load_edit(const char *text0, const char *from, const char *to, lhd_diag *msg) {
  char text[8192];
  const char *at = strstr(text0, from);
  if (!at) print_error("edit: '%s' not found\n", from);
  assert_non_null(at);
  size_t head = (size_t)(at - text0);
  snprintf(text, sizeof text, "%.*s%s%s", (int)head, text0, to, at + strlen(from));
  write_text_file("variant.yaml", text);
  lhd_vehicle veh;
  int status = lhd_vehicle_file_load("variant.yaml", &veh, msg);
  if (!status) lhd_vehicle_free(&veh);
  return status;
}

/* base with the first occurrence of `from` replaced by `to`, parsed; returns the status. */
static int load_variant(const char *from, const char *to, lhd_diag *msg) {
  return load_edit(base, from, to, msg);
}

static void test_valid_file(void **state) {
  (void)state;
  lhd_diag msg;
  write_text_file("valid.yaml", base);
  lhd_vehicle veh;
  int status = lhd_vehicle_file_load("valid.yaml", &veh, &msg);
  if (status) print_error("%s\n", msg.text);
  assert_int_equal(status, LHD_OK);
  assert_int_equal(veh.n_bodies, 1);
  assert_int_equal(veh.n_connections, 2);
  assert_int_equal(veh.n_load_cases, 1);
  assert_string_equal(veh.load_cases[0].name, "empty");
  assert_true(veh.bodies[0].dof_mask == ((1u << LHD_DOF_Z) | (1u << LHD_DOF_RY)));
  assert_true(veh.bodies[0].inertia_kg_m2[1][1] == 20.0);
  assert_true(veh.connections[0].body_b == LHD_ROAD);
  assert_true(veh.connections[0].k[LHD_DOF_Z] == 1.0e5);
  assert_true(veh.connections[1].c[LHD_DOF_Z] == 2000.0);
  assert_string_equal(veh.connections[1].param, "rear");
  assert_int_equal(veh.n_provenance, 1);
  assert_string_equal(veh.provenance[0].key, "connections[0].kz");
  assert_string_equal(veh.provenance[0].source, "a guess");
  /* the newer keys are optional */
  assert_int_equal(veh.connections[0].n_maxwell, 0);
  assert_int_equal(veh.connections[0].rolling.enabled, 0);
  assert_int_equal(veh.n_operating_forces, 0);
  assert_null(veh.operating_forces);
  assert_true(veh.seat_yaw_deg == 0.0);
  assert_int_equal(veh.seat_base_body, -1);
  assert_true(veh.seat_operator_mass_kg == 0.0);
  lhd_vehicle_free(&veh);
}

typedef struct {
  const char *from, *to; /* edit of the base file */
  int status;
  const char *expect;    /* substring of the message, including the location */
} error_case;

static void test_errors(void **state) {
  (void)state;
  static const error_case cases[] = {
      {"name: t\n", "nmae: t\n", LHD_EPARSE, "variant.yaml:1:1: error: unknown key 'nmae'"},
      {"    mass: 100\n", "", LHD_EPARSE, "variant.yaml:3:5: error: missing key 'mass' (key bodies[0])"},
      {"mass: 100", "mass: heavy", LHD_EPARSE,
       "variant.yaml:4:11: error: expected a number, found 'heavy' (key bodies[0].mass)"},
      {"mass: 100", "mass: [1, 2]", LHD_EPARSE, "expected a number, found a sequence (key bodies[0].mass)"},
      {"mass: 100", "mass: -5", LHD_EPARSE, "variant.yaml:4:11: error: must be positive, found -5 (key bodies[0].mass)"},
      {"mass: 100", "mass: 0", LHD_EPARSE, "must be positive, found 0 (key bodies[0].mass)"},
      {"mass: 100", "mass: .inf", LHD_EPARSE, "4:11: error: non-finite number '.inf' (key bodies[0].mass)"},
      {"mass: 100", "mass: nan", LHD_EPARSE, "non-finite number 'nan'"},
      {"    a: frame\n    b: road\n    point: [-2", "    a: frame\n    b: cabb\n    point: [-2",
       LHD_EPARSE, "variant.yaml:16:8: error: connection to unknown body 'cabb' (key connections[1].b)"},
      {"inertia: [10, 20, 30]", "inertia: [10, -20, 30]", LHD_EPARSE,
       "variant.yaml:6:5: error: inertia tensor is not positive definite (key bodies[0].inertia)"},
      {"inertia: [10, 20, 30]", "inertia: [[10, 0, 0], [0, 20, 25], [0, 25, 30]]", LHD_EPARSE,
       "inertia tensor is not positive definite"},
      {"inertia: [10, 20, 30]", "inertia: [[10, 1, 0], [0, 20, 0], [0, 0, 30]]", LHD_EPARSE,
       "inertia matrix is not symmetric"},
      {"    inertia: [10, 20, 30]\n", "", LHD_EPARSE, "missing key 'inertia' (key bodies[0])"},
      {"cg: [0, 0, 1]", "cg: [0, 1]", LHD_EPARSE, "5:5: error: expected 3 numbers [x, y, z], found 2 (key bodies[0].cg)"},
      {"dofs: [z, ry]", "dofs: [z, pitch]", LHD_EPARSE, "7:15: error: unknown DOF 'pitch'"},
      {"dofs: [z, ry]", "dofs: []", LHD_EPARSE, "a body needs at least one DOF"},
      {"kz: {value: 1.0e5, source: a guess}", "kz: {value: 1.0e5, sorce: a guess}", LHD_EPARSE,
       "13:24: error: unknown key 'sorce'"},
      {"kz: {value: 1.0e5, source: a guess}", "kz: -3", LHD_EPARSE,
       "13:9: error: must not be negative, found -3 (key connections[0].kz)"},
      {"    axis: z\n", "", LHD_EPARSE, "'k' and 'c' need an 'axis'"},
      {"axis: z", "axis: q", LHD_EPARSE, "18:11: error: axis must be x, y or z, found 'q'"},
      {"  - name: rear\n", "  - name: tyre\n", LHD_EPARSE, "14:11: error: duplicate name 'tyre' in connections"},
      {"    kz: {value: 1.0e5, source: a guess}\n", "    rigid: true\n", LHD_EPARSE,
       "a road contact cannot be rigid"},
      {"    kz: {value: 1.0e5, source: a guess}\n", "", LHD_EPARSE,
       "9:5: error: connection has no stiffness, damping, series branch or rigid direction "
       "(key connections[0])"},
      {"    a: frame\n    b: road\n    point: [0", "    a: frame\n    b: frame\n    point: [0",
       LHD_EPARSE, "a connection must join two different bodies"},
      {"point: [0, 0, 0]", "point: [0, 0, 0]\n    point_a: [0, 0, 0]", LHD_EPARSE,
       "give either 'point' or 'point_a' and 'point_b'"},
      {"cg: [0, 0, 1]", "cg: [0, 0, 1", LHD_EPARSE, "variant.yaml:"},
      {"name: t\n", "name: [t]\n", LHD_EPARSE, "1:1: error: expected a string, found a sequence (key name)"},
      {"connections:\n", "gravity: high\nconnections:\n", LHD_EPARSE,
       "8:10: error: expected a number, found 'high' (key gravity)"},
      /* syntax errors where libfyaml finds them (its locations are 1-based already) */
      {"mass: 100", "mass: @x", LHD_EPARSE,
       "variant.yaml:4:11: error: YAML syntax: plain scalar cannot start with '@'"},
      {"mass: 100", "mass: 1: 2", LHD_EPARSE,
       "variant.yaml:4:12: error: YAML syntax: invalid nested block mapping on the same line"},
      {"cg: [0, 0, 1]", "cg: [0, 0, 1", LHD_EPARSE,
       "variant.yaml:7:5: error: YAML syntax: wrongly indented flow sequence"},
      /* a repeated key is named, with its path */
      {"    mass: 100\n", "    mass: 100\n    mass: 200\n", LHD_EPARSE,
       "variant.yaml:5:5: error: duplicate key 'mass' (key bodies[0].mass)"},
      /* (a quoted scalar is located at its first character, after the quote) */
      {"point: [0, 0, 0]", "point_a: {x: 1, \"x\": 2}", LHD_EPARSE,
       "variant.yaml:12:22: error: duplicate key 'x' (key connections[0].point_a.x)"},
      /* one document per file */
      {"    c: 2000\n", "    c: 2000\n---\nname: other\n", LHD_EPARSE,
       "variant.yaml:21:1: error: a second YAML document (a file holds one: merge it into the "
       "first or remove it)"},
      {"    c: 2000\n", "    c: 2000\n...\nname: other\n", LHD_EPARSE,
       "variant.yaml:22:1: error: a second YAML document"},
      {"    c: 2000\n", "    c: 2000\n...\n# the end\n", LHD_OK, ""},
      /* the direction given twice, even as 0 */
      {"    axis: z\n", "    axis: z\n    kz: 0\n", LHD_EPARSE,
       "variant.yaml:18:11: error: axis z: stiffness or damping given twice (key connections[1].axis)"},
      {"    axis: z\n", "    cz: 0\n    axis: z\n", LHD_EPARSE,
       "variant.yaml:19:11: error: axis z: stiffness or damping given twice (key connections[1].axis)"},
      {"    axis: z\n", "    kx: 0\n    axis: z\n", LHD_OK, ""},
      /* numbers too small to be an input, or out of range (not "non-finite") */
      {"mass: 100", "mass: 1e-320", LHD_EPARSE,
       "variant.yaml:4:11: error: number '1e-320' is too small (magnitude below 1e-300; write 0 "
       "for zero) (key bodies[0].mass)"},
      {"mass: 100", "mass: 1e-301", LHD_EPARSE,
       "variant.yaml:4:11: error: number '1e-301' is too small"},
      {"mass: 100", "mass: 1e-400", LHD_EPARSE,
       "variant.yaml:4:11: error: number '1e-400' is too small"},
      {"cg: [0, 0, 1]", "cg: [0, -2e-310, 1]", LHD_EPARSE,
       "variant.yaml:5:13: error: number '-2e-310' is too small (magnitude below 1e-300; write 0 "
       "for zero) (key bodies[0].cg[1])"},
      {"mass: 100", "mass: 1e400", LHD_EPARSE,
       "variant.yaml:4:11: error: number '1e400' is too large (out of range) (key bodies[0].mass)"},
      {"mass: 100", "mass: .NaN", LHD_EPARSE, "4:11: error: non-finite number '.NaN'"},
      {"mass: 100", "mass: 1e-300", LHD_OK, ""},
      {"cg: [0, 0, 1]", "cg: [0, 0e-400, 1]", LHD_OK, ""},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    lhd_diag msg = {0};
    int status = load_variant(cases[i].from, cases[i].to, &msg);
    if (status != cases[i].status || !strstr(msg.text, cases[i].expect)) {
      print_error("case %zu: status %d, message '%s'\n  expected '%s'\n", i, status, msg.text,
                  cases[i].expect);
      fail();
    }
  }
  /* a syntax error carries the parser's location and says so */
  lhd_diag msg;
  assert_int_equal(load_variant("cg: [0, 0, 1]", "cg: [0, 0, 1", &msg), LHD_EPARSE);
  assert_non_null(strstr(msg.text, "YAML syntax"));
  /* an unreadable file, a directory */
  lhd_vehicle veh;
  assert_int_equal(lhd_vehicle_file_load("no-such-file.yaml", &veh, &msg), LHD_EIO);
  assert_non_null(strstr(msg.text, "no-such-file.yaml: error: cannot read"));
  assert_int_equal(lhd_vehicle_file_load(".", &veh, &msg), LHD_EIO);
  assert_string_equal(msg.text, ".: error: cannot read: Is a directory");
  /* an empty file */
  write_text_file("empty.yaml", "# nothing\n");
  assert_int_equal(lhd_vehicle_file_load("empty.yaml", &veh, &msg), LHD_EPARSE);
  assert_string_equal(msg.text, "empty.yaml:1:1: error: empty document");
}

/* base with `from` replaced by the n bytes at `to` (which may hold NUL), parsed; the message
 * must be exactly `expect`. */
static void expect_bytes(const char *from, const char *to, size_t n, const char *expect) {
  const char *at = strstr(base, from);
  assert_non_null(at);
  FILE *f = fopen("bytes.yaml", "wb");
  assert_non_null(f);
  fwrite(base, 1, (size_t)(at - base), f);
  fwrite(to, 1, n, f);
  fputs(at + strlen(from), f);
  fclose(f);
  lhd_diag msg = {0};
  lhd_vehicle veh;
  int status = lhd_vehicle_file_load("bytes.yaml", &veh, &msg);
  if (!status) lhd_vehicle_free(&veh);
  if (status != LHD_EPARSE || strcmp(msg.text, expect)) {
    print_error("status %d, message '%s'\n  expected '%s'\n", status, msg.text, expect);
    fail();
  }
}

#define EXPECT_BYTES(from, to, expect) expect_bytes(from, to, sizeof to - 1, expect)

/* The whole file is checked as UTF-8 before libfyaml sees it (some invalid UTF-8 after a '%'
 * directive made it loop forever); the first bad byte is located in characters. */
static void test_encoding(void **state) {
  (void)state;
  EXPECT_BYTES("name: t\n", "name: t\ndescription: caf\xe9 au lait\n",
               "bytes.yaml:2:17: error: invalid UTF-8: incomplete sequence (byte 0xE9)");
  EXPECT_BYTES("name: t\n", "name: t\ndescription: \"M\xc3\xbcller \xe2\x80\x94 \xc0\xaf\"\n",
               "bytes.yaml:2:24: error: invalid UTF-8: overlong encoding (byte 0xC0)");
  EXPECT_BYTES("name: t\n", "name: t\ndescription: x\xe0\x80\xaf\n",
               "bytes.yaml:2:15: error: invalid UTF-8: overlong encoding (byte 0xE0)");
  EXPECT_BYTES("name: t\n", "name: t\ndescription: x\xf0\x82\x82\xac\n",
               "bytes.yaml:2:15: error: invalid UTF-8: overlong encoding (byte 0xF0)");
  EXPECT_BYTES("name: t\n", "name: t\ndescription: x\xed\xa0\x80\n",
               "bytes.yaml:2:15: error: invalid UTF-8: surrogate U+D800");
  EXPECT_BYTES("name: t\n", "name: t\ndescription: x\xf4\x90\x80\x80\n",
               "bytes.yaml:2:15: error: invalid UTF-8: code point above U+10FFFF");
  EXPECT_BYTES("name: t\n", "name: t\ndescription: x\x80\n",
               "bytes.yaml:2:15: error: invalid UTF-8: stray continuation byte 0x80");
  EXPECT_BYTES("name: t\n", "name: t\ndescription: x\xff\n",
               "bytes.yaml:2:15: error: invalid UTF-8: byte 0xFF");
  EXPECT_BYTES("    c: 2000\n", "    c: 2000\xc3",
               "bytes.yaml:20:12: error: invalid UTF-8: incomplete sequence (byte 0xC3)");
  /* libfyaml stops at a NUL without a word: the rest of the file would be ignored */
  EXPECT_BYTES("    c: 2000\n", "    c: 2000\n\0axis: x\n",
               "bytes.yaml:21:1: error: NUL byte (not a text file?)");
  EXPECT_BYTES("    c: 2000\n", "    c: 2000\x1b\n",
               "bytes.yaml:20:12: error: control character U+001B");
  /* CR LF and lone CR end lines; the largest code point and a byte order mark are fine */
  EXPECT_BYTES("name: t\n", "name: t\r\ndescription: \xef\xbb\xbf\xf4\x8f\xbf\xbf \xc0\n",
               "bytes.yaml:2:17: error: invalid UTF-8: overlong encoding (byte 0xC0)");
  EXPECT_BYTES("name: t\n", "name: t\rdescription: \xc1\n",
               "bytes.yaml:2:14: error: invalid UTF-8: overlong encoding (byte 0xC1)");
  EXPECT_BYTES("name: t\n", "\xef\xbb\xbfname: t\n\x7f: 1\n",
               "bytes.yaml:2:1: error: unknown key '\x7f' (expected one of: name, description, "
               "gravity, bodies, connections, load_cases, seat, operating_forces, source)");
}

static void test_payload_and_seat(void **state) {
  (void)state;
  lhd_diag msg;
  assert_int_equal(load_variant("connections:\n",
                                "load_cases:\n  - name: empty\n  - name: full\n"
                                "    payload: {body: frame, mass: 50, cg: [1, 0, 1]}\n"
                                "seat: {body: frame, point: [0, 0, 2]}\nconnections:\n",
                                &msg),
                   LHD_OK);
  assert_int_equal(load_variant("connections:\n",
                                "load_cases:\n  - name: full\n"
                                "    payload: {body: bucket, mass: 50, cg: [1, 0, 1]}\nconnections:\n",
                                &msg),
                   LHD_EPARSE);
  assert_non_null(strstr(msg.text, "payload on unknown body 'bucket' (key load_cases[0].payload.body)"));
  assert_int_equal(load_variant("connections:\n", "seat: {body: chair, point: [0, 0, 2]}\nconnections:\n",
                                &msg),
                   LHD_EPARSE);
  assert_non_null(strstr(msg.text, "seat on unknown body 'chair' (key seat.body)"));
}



/* Provenance note recorded for key path `key`, or NULL. */
static const char *source_of(const lhd_vehicle *veh, const char *key) {
  for (size_t i = 0; i < veh->n_provenance; i++)
    if (!strcmp(veh->provenance[i].key, key)) return veh->provenance[i].source;
  return NULL;
}

/* The seat's base point and operator mass: values, sources, the point's {value, source} form. */
static void test_seat_base(void **state) {
  (void)state;
  lhd_diag msg;
  assert_int_equal(load_edit(ext, "yaw_deg: -90",
                             "yaw_deg: -90, base: {body: frame, point: {value: [0.5, 0.25, 1.2], "
                             "source: floor plate}, source: base accelerometer}, "
                             "operator_mass_kg: {value: 98, source: heavy operator}",
                             &msg),
                   LHD_OK);
  lhd_vehicle veh;
  assert_int_equal(lhd_vehicle_file_load("variant.yaml", &veh, &msg), LHD_OK);
  assert_int_equal(veh.seat_body, 1);
  assert_int_equal(veh.seat_base_body, 0);
  assert_true(veh.seat_base_point_m[0] == 0.5 && veh.seat_base_point_m[1] == 0.25 &&
              veh.seat_base_point_m[2] == 1.2);
  assert_true(veh.seat_operator_mass_kg == 98.0);
  assert_string_equal(source_of(&veh, "seat.base.point"), "floor plate");
  assert_string_equal(source_of(&veh, "seat.base"), "base accelerometer");
  assert_string_equal(source_of(&veh, "seat.operator_mass_kg"), "heavy operator");
  lhd_vehicle copy;
  assert_int_equal(lhd_vehicle_copy(&veh, &copy), LHD_OK);
  assert_int_equal(copy.seat_base_body, 0);
  assert_memory_equal(copy.seat_base_point_m, veh.seat_base_point_m, sizeof copy.seat_base_point_m);
  assert_true(copy.seat_operator_mass_kg == 98.0);
  lhd_vehicle_free(&copy);
  lhd_vehicle_free(&veh);
}

static void test_extended_file(void **state) {
  (void)state;
  lhd_diag msg;
  write_text_file("extended.yaml", ext);
  lhd_vehicle veh;
  int status = lhd_vehicle_file_load("extended.yaml", &veh, &msg);
  if (status) print_error("%s\n", msg.text);
  assert_int_equal(status, LHD_OK);
  assert_int_equal(veh.n_connections, 3);

  /* rolling tyre */
  const lhd_connection *tyre = &veh.connections[0];
  assert_int_equal(tyre->rolling.enabled, 1);
  assert_true(tyre->rolling.carcass_k[0] == 1.6e6);
  assert_true(tyre->rolling.carcass_k[1] == 1.4e6);
  assert_true(tyre->rolling.slip_per_load[0] == 16.0);
  assert_true(tyre->rolling.slip_per_load[1] == 6.0);
  assert_true(tyre->k[LHD_DOF_X] == 0.0 && tyre->k[LHD_DOF_Y] == 0.0);
  assert_true(tyre->k[LHD_DOF_Z] == 1.0e6);
  assert_int_equal(tyre->n_maxwell, 0);
  assert_string_equal(source_of(&veh, "connections[0].rolling.ky"), "carcass test");
  assert_string_equal(source_of(&veh, "connections[0].rolling"), "TMeasy estimate");

  /* series branches: the first defaults to the connection's axis (z) */
  const lhd_connection *mount = &veh.connections[1];
  assert_int_equal(mount->n_maxwell, 2);
  assert_int_equal(mount->maxwell[0].direction, LHD_DOF_Z);
  assert_true(mount->maxwell[0].k == 8.0e5);
  assert_true(mount->maxwell[0].c == 1.2e5);
  assert_int_equal(mount->maxwell[1].direction, LHD_DOF_RX);
  assert_true(mount->maxwell[1].k == 3.0e4);
  assert_true(mount->maxwell[1].c == 500.0);
  assert_true(mount->k[LHD_DOF_Z] == 2.0e5 && mount->c[LHD_DOF_Z] == 1000.0);
  assert_int_equal(mount->rolling.enabled, 0);
  assert_string_equal(source_of(&veh, "connections[1].maxwell[0]"), "hydro mount");
  assert_string_equal(source_of(&veh, "connections[1].maxwell[1].c"), "guess");

  /* a connection made of a series branch only */
  const lhd_connection *hydro = &veh.connections[2];
  assert_int_equal(hydro->body_b, LHD_GROUND);
  assert_int_equal(hydro->n_maxwell, 1);
  assert_int_equal(hydro->maxwell[0].direction, LHD_DOF_X);
  assert_true(hydro->maxwell[0].k == 5.0e4 && hydro->maxwell[0].c == 2.0e3);
  for (int d = 0; d < LHD_DOF_COUNT; d++)
    assert_true(hydro->k[d] == 0.0 && hydro->c[d] == 0.0);

  /* seat */
  assert_int_equal(veh.seat_body, 1);
  assert_true(veh.seat_point_m[2] == 2.5);
  assert_true(veh.seat_yaw_deg == -90.0);
  assert_string_equal(source_of(&veh, "seat"), "sideways");

  /* operating forces */
  assert_int_equal(veh.n_operating_forces, 2);
  const lhd_operating_force *f = &veh.operating_forces[0];
  assert_string_equal(f->name, "traction");
  assert_int_equal(f->body, 0);
  assert_true(f->point_m[0] == 0.0 && f->point_m[1] == 0.0 && f->point_m[2] == 0.5);
  assert_int_equal(f->direction, LHD_DOF_X);
  assert_true(f->rms_N == 4000.0);
  assert_true(f->centre_hz == 1.5);
  assert_true(f->damping_ratio == 0.5); /* default */
  assert_string_equal(source_of(&veh, "operating_forces[0].rms"), "calibrated");
  assert_string_equal(source_of(&veh, "operating_forces[0]"), "shuttle");
  f = &veh.operating_forces[1];
  assert_string_equal(f->name, "bucket");
  assert_int_equal(f->direction, LHD_DOF_Z);
  assert_true(f->point_m[0] == 3.0 && f->point_m[2] == 1.0);
  assert_true(f->rms_N == 0.0);
  assert_true(f->centre_hz == 4.0);
  assert_true(f->damping_ratio == 0.3);

  /* what was read is what the named parameters address */
  double value;
  assert_int_equal(lhd_vehicle_param_get(&veh, "mount.series_kz", &value), LHD_OK);
  assert_true(value == 8.0e5);
  assert_int_equal(lhd_vehicle_param_get(&veh, "mount.series_crx", &value), LHD_OK);
  assert_true(value == 500.0);
  assert_int_equal(lhd_vehicle_param_get(&veh, "hydro.series_kx", &value), LHD_OK);
  assert_true(value == 5.0e4);
  assert_int_equal(lhd_vehicle_param_get(&veh, "tyre.carcass_ky", &value), LHD_OK);
  assert_true(value == 1.4e6);
  assert_int_equal(lhd_vehicle_param_get(&veh, "tyre.c_kappa_per_load", &value), LHD_OK);
  assert_true(value == 16.0);
  assert_int_equal(lhd_vehicle_param_get(&veh, "tyre.c_alpha_per_load", &value), LHD_OK);
  assert_true(value == 6.0);
  assert_int_equal(lhd_vehicle_param_get(&veh, "traction.rms_force", &value), LHD_OK);
  assert_true(value == 4000.0);
  lhd_vehicle_free(&veh);
}

static void test_extended_errors(void **state) {
  (void)state;
  static const char seven[] =
      "      - {direction: x, k: 1, c: 1}\n      - {direction: y, k: 1, c: 1}\n"
      "      - {direction: z, k: 1, c: 1}\n      - {direction: rx, k: 1, c: 1}\n"
      "      - {direction: ry, k: 1, c: 1}\n      - {direction: rz, k: 1, c: 1}\n"
      "      - {direction: x, k: 1, c: 1}\n";
  static const error_case cases[] = {
      /* maxwell */
      {"{direction: x, k: 5.0e4", "{k: 5.0e4", LHD_EPARSE,
       "variant.yaml:34:10: error: missing key 'direction' (the connection has no 'axis' to "
       "default to) (key connections[2].maxwell[0])"},
      {"direction: x, k: 5.0e4", "direction: w, k: 5.0e4", LHD_EPARSE,
       "variant.yaml:34:21: error: unknown direction 'w' (expected x, y, z, rx, ry or rz) "
       "(key connections[2].maxwell[0].direction)"},
      {"direction: rx, k: 3.0e4", "direction: z, k: 3.0e4", LHD_EPARSE,
       "variant.yaml:28:21: error: a second maxwell branch in direction z (at most one per "
       "direction) (key connections[1].maxwell[1].direction)"},
      {"{k: 8.0e5, c: 1.2e5, source: hydro mount}", "{direction: rx, k: 8.0e5, c: 1.2e5}",
       LHD_EPARSE,
       "variant.yaml:28:21: error: a second maxwell branch in direction rx (at most one per "
       "direction) (key connections[1].maxwell[1].direction)"},
      {"    point: [1, 0, 0]\n", "    point: [1, 0, 0]\n    rigid: [x]\n", LHD_EPARSE,
       "variant.yaml:35:21: error: direction x is rigid and cannot have a maxwell branch "
       "(key connections[2].maxwell[0].direction)"},
      {"    c: 1000\n", "    c: 1000\n    rigid: [x, y, rx]\n", LHD_EPARSE,
       "variant.yaml:29:21: error: direction rx is rigid and cannot have a maxwell branch "
       "(key connections[1].maxwell[1].direction)"},
      {"k: 5.0e4, c: 2.0e3", "k: 0, c: 2.0e3", LHD_EPARSE,
       "variant.yaml:34:27: error: must be positive, found 0 (key connections[2].maxwell[0].k)"},
      {"k: 5.0e4, c: 2.0e3}", "k: 5.0e4}", LHD_EPARSE,
       "variant.yaml:34:10: error: missing key 'c' (key connections[2].maxwell[0])"},
      {"{k: 8.0e5, c: 1.2e5,", "{c: 1.2e5,", LHD_EPARSE,
       "variant.yaml:27:10: error: missing key 'k' (key connections[1].maxwell[0])"},
      {"c: {value: 500, source: guess}", "c: {value: -500, source: guess}", LHD_EPARSE,
       "variant.yaml:28:35: error: must be positive, found -500 (key connections[1].maxwell[1].c)"},
      {"k: 8.0e5, c: 1.2e5", "k: 8.0e5, c: .nan", LHD_EPARSE,
       "variant.yaml:27:23: error: non-finite number '.nan' (key connections[1].maxwell[0].c)"},
      {"{direction: x, k: 5.0e4", "{dir: x, k: 5.0e4", LHD_EPARSE,
       "variant.yaml:34:10: error: unknown key 'dir' (expected one of: direction, k, c, source) "
       "(key connections[2].maxwell[0])"},
      {"      - {direction: x, k: 5.0e4, c: 2.0e3}\n", seven, LHD_EPARSE,
       "variant.yaml:33:5: error: 7 maxwell branches, at most 6 (one per direction) "
       "(key connections[2].maxwell)"},
      {"    maxwell:\n      - {direction: x, k: 5.0e4, c: 2.0e3}\n", "    maxwell: []\n",
       LHD_EPARSE, "variant.yaml:33:5: error: 'maxwell' is empty (key connections[2].maxwell)"},
      {"    maxwell:\n      - {direction: x, k: 5.0e4, c: 2.0e3}\n",
       "    maxwell: {direction: x, k: 5.0e4, c: 2.0e3}\n", LHD_EPARSE,
       "variant.yaml:33:5: error: expected a sequence, found a mapping (key connections[2].maxwell)"},
      {"      - {direction: x, k: 5.0e4, c: 2.0e3}\n", "      - x\n", LHD_EPARSE,
       "variant.yaml:34:9: error: expected a mapping, found a scalar (key connections[2].maxwell[0])"},
      /* rolling */
      {"    c: 1000\n", "    c: 1000\n    rolling: {kx: 1, ky: 1, c_kappa: 1, c_alpha: 1}\n",
       LHD_EPARSE,
       "variant.yaml:26:5: error: 'rolling' applies to road contacts only (b: road) "
       "(key connections[1].rolling)"},
      {", c_alpha: 6", "", LHD_EPARSE,
       "variant.yaml:18:5: error: missing key 'c_alpha' (key connections[0].rolling)"},
      {"{kx: 1.6e6, ", "{", LHD_EPARSE,
       "variant.yaml:18:5: error: missing key 'kx' (key connections[0].rolling)"},
      {"rolling: {kx: 1.6e6", "rolling: {kx: -1.6e6", LHD_EPARSE,
       "variant.yaml:18:19: error: must be positive, found -1.6e+06 (key connections[0].rolling.kx)"},
      {"value: 1.4e6, source: carcass", "value: 0, source: carcass", LHD_EPARSE,
       "variant.yaml:18:26: error: must be positive, found 0 (key connections[0].rolling.ky)"},
      {"c_kappa: 16", "c_kappa: 0", LHD_EPARSE,
       "variant.yaml:18:77: error: must be positive, found 0 (key connections[0].rolling.c_kappa)"},
      {"c_alpha: 6", "c_alpha: -6", LHD_EPARSE,
       "variant.yaml:18:90: error: must be positive, found -6 (key connections[0].rolling.c_alpha)"},
      {"c_kappa: 16", "ckappa: 16", LHD_EPARSE,
       "variant.yaml:18:68: error: unknown key 'ckappa' (expected one of: kx, ky, c_kappa, "
       "c_alpha, source) (key connections[0].rolling)"},
      {"    kz: 1.0e6\n", "    kz: 1.0e6\n    kx: 5.0e5\n", LHD_EPARSE,
       "variant.yaml:19:5: error: a rolling tyre replaces the x spring-damper: remove kx and cx "
       "(key connections[0].rolling)"},
      {"    kz: 1.0e6\n", "    kz: 1.0e6\n    cy: 100\n", LHD_EPARSE,
       "variant.yaml:19:5: error: a rolling tyre replaces the y spring-damper: remove ky and cy "
       "(key connections[0].rolling)"},
      {"    kz: 1.0e6\n", "    kz: 1.0e6\n    axis: x\n    k: 5.0e5\n", LHD_EPARSE,
       "variant.yaml:20:5: error: a rolling tyre replaces the x spring-damper: remove kx and cx "
       "(key connections[0].rolling)"},
      {"    kz: 1.0e6\n", "    kz: 1.0e6\n    maxwell: [{direction: y, k: 1.0e5, c: 1.0e3}]\n",
       LHD_EPARSE,
       "variant.yaml:19:5: error: a rolling tyre replaces the y spring-damper: remove the "
       "maxwell branch in y (key connections[0].rolling)"},
      {"rolling: {kx: 1.6e6, ky: {value: 1.4e6, source: carcass test}, c_kappa: 16, "
       "c_alpha: 6, source: TMeasy estimate}",
       "rolling: true", LHD_EPARSE,
       "variant.yaml:18:14: error: expected a mapping, found a scalar (key connections[0].rolling)"},
      /* seat */
      {"yaw_deg: -90", "yaw_deg: left", LHD_EPARSE,
       "variant.yaml:35:48: error: expected a number, found 'left' (key seat.yaw_deg)"},
      {"yaw_deg: -90", "yaw_deg: -.inf", LHD_EPARSE,
       "variant.yaml:35:48: error: non-finite number '-.inf' (key seat.yaw_deg)"},
      {"yaw_deg: -90", "yaw: -90", LHD_EPARSE,
       "variant.yaml:35:39: error: unknown key 'yaw' (expected one of: body, point, yaw_deg, "
       "base, operator_mass_kg, source) (key seat)"},
      {"yaw_deg: -90", "yaw_deg: -90, base: {body: deck, point: [0, 0, 1.5]}", LHD_EPARSE,
       "variant.yaml:35:66: error: seat base on unknown body 'deck' (key seat.base.body)"},
      {"yaw_deg: -90", "yaw_deg: -90, base: {body: frame}", LHD_EPARSE,
       "variant.yaml:35:53: error: missing key 'point' (key seat.base)"},
      {"yaw_deg: -90", "yaw_deg: -90, operator_mass_kg: 0", LHD_EPARSE,
       "variant.yaml:35:71: error: must be positive, found 0 (key seat.operator_mass_kg)"},
      /* operating forces */
      {"  - name: bucket\n", "  - name: traction\n", LHD_EPARSE,
       "variant.yaml:44:11: error: duplicate name 'traction' in operating_forces "
       "(key operating_forces[1].name)"},
      {"    body: frame\n    point: [3", "    body: road\n    point: [3", LHD_EPARSE,
       "variant.yaml:45:11: error: an operating force acts on a body, not on 'road' "
       "(key operating_forces[1].body)"},
      {"    body: frame\n    point: [0", "    body: ground\n    point: [0", LHD_EPARSE,
       "variant.yaml:38:11: error: an operating force acts on a body, not on 'ground' "
       "(key operating_forces[0].body)"},
      {"    body: frame\n    point: [3", "    body: chassis\n    point: [3", LHD_EPARSE,
       "variant.yaml:45:11: error: operating force on unknown body 'chassis' "
       "(key operating_forces[1].body)"},
      {"direction: z\n    rms", "direction: rx\n    rms", LHD_EPARSE,
       "variant.yaml:47:16: error: direction must be x, y or z, found 'rx' "
       "(key operating_forces[1].direction)"},
      {"direction: z\n    rms", "direction: up\n    rms", LHD_EPARSE,
       "variant.yaml:47:16: error: direction must be x, y or z, found 'up'"},
      {"    direction: x\n", "", LHD_EPARSE,
       "variant.yaml:37:5: error: missing key 'direction' (key operating_forces[0])"},
      {"    point: [0, 0, 0.5]\n", "", LHD_EPARSE,
       "variant.yaml:37:5: error: missing key 'point' (key operating_forces[0])"},
      {"    rms: {value: 4000, source: calibrated}\n", "", LHD_EPARSE,
       "variant.yaml:37:5: error: missing key 'rms' (key operating_forces[0])"},
      {"rms: 0\n", "rms: -1\n", LHD_EPARSE,
       "variant.yaml:48:10: error: must not be negative, found -1 (key operating_forces[1].rms)"},
      {"    centre_hz: 1.5\n", "", LHD_EPARSE,
       "variant.yaml:37:5: error: missing key 'centre_hz' (key operating_forces[0])"},
      {"centre_hz: 4\n", "centre_hz: 0\n", LHD_EPARSE,
       "variant.yaml:49:16: error: must be positive, found 0 (key operating_forces[1].centre_hz)"},
      {"damping_ratio: 0.3", "damping_ratio: 0", LHD_EPARSE,
       "variant.yaml:50:20: error: must be positive, found 0 (key operating_forces[1].damping_ratio)"},
      {"damping_ratio: 0.3", "damping_ratio: {value: -0.3, source: x}", LHD_EPARSE,
       "variant.yaml:50:5: error: must be positive, found -0.3 (key operating_forces[1].damping_ratio)"},
      {"rms: 0\n", "rsm: 0\n", LHD_EPARSE,
       "variant.yaml:48:5: error: unknown key 'rsm' (expected one of: name, body, point, "
       "direction, rms, centre_hz, damping_ratio, source) (key operating_forces[1])"},
      {"name: t2\n", "name: t2\n", LHD_OK, ""}, /* sanity: the unedited file is valid */
  };
  int failures = 0;
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    lhd_diag msg = {0};
    int status = load_edit(ext, cases[i].from, cases[i].to, &msg);
    if (status != cases[i].status || !strstr(msg.text, cases[i].expect)) {
      print_error("case %zu: status %d, message '%s'\n  expected '%s'\n", i, status, msg.text,
                  cases[i].expect);
      failures++;
    }
  }
  assert_int_equal(failures, 0);
  /* an empty list and a list of the wrong type at the top level */
  lhd_diag msg;
  assert_int_equal(load_variant("connections:\n", "operating_forces: []\nconnections:\n", &msg),
                   LHD_EPARSE);
  assert_non_null(strstr(msg.text, "variant.yaml:8:1: error: 'operating_forces' is empty "
                              "(key operating_forces)"));
  assert_int_equal(load_variant("connections:\n", "operating_forces: {name: a}\nconnections:\n",
                                &msg),
                   LHD_EPARSE);
  assert_non_null(strstr(msg.text, "variant.yaml:8:1: error: expected a sequence, found a mapping "
                              "(key operating_forces)"));
  /* the scalar k/c form still needs its axis when a maxwell branch defaults to it */
  assert_int_equal(load_variant("    axis: z\n    k: 1.0e5\n    c: 2000\n",
                                "    maxwell: [{k: 1.0e5, c: 2000}]\n", &msg),
                   LHD_EPARSE);
  assert_non_null(strstr(msg.text, "variant.yaml:18:16: error: missing key 'direction' (the "
                              "connection has no 'axis' to default to) "
                              "(key connections[1].maxwell[0])"));
}

/* Anchors, aliases and merge keys: one tyre block, written once in the first tyre's merge key,
 * serves all four tyres; a mount is repeated with an alias merge; a vector is an alias. */
static const char anchored[] =
    "name: anchored\n"                                                  /* 1 */
    "bodies:\n"                                                         /* 2 */
    "  - name: frame\n"                                                 /* 3 */
    "    mass: 1000\n"                                                  /* 4 */
    "    cg: [0, 0, 1]\n"                                               /* 5 */
    "    inertia: [100, 200, 300]\n"                                    /* 6 */
    "    dofs: [z, rx, ry]\n"                                           /* 7 */
    "  - name: cab\n"                                                   /* 8 */
    "    mass: 200\n"                                                   /* 9 */
    "    cg: &cab_cg [0, 0, 2]\n"                                       /* 10 */
    "    dofs: [z]\n"                                                   /* 11 */
    "connections:\n"                                                    /* 12 */
    "  - name: tyre_fl\n"                                               /* 13 */
    "    <<: &tyre\n"                                                   /* 14 */
    "      a: frame\n"                                                  /* 15 */
    "      b: road\n"                                                   /* 16 */
    "      kz: {value: 1.0e6, source: tyre data sheet}\n"               /* 17 */
    "      cz: 3000\n"                                                  /* 18 */
    "      rolling: {kx: 1.6e6, ky: 1.4e6, c_kappa: 16, c_alpha: 6}\n"  /* 19 */
    "    point: [1.5, 1, 0]\n"                                          /* 20 */
    "  - {name: tyre_fr, <<: *tyre, point: [1.5, -1, 0]}\n"             /* 21 */
    "  - name: tyre_rl\n"                                               /* 22 */
    "    <<: *tyre\n"                                                   /* 23 */
    "    point: [-1.5, 1, 0]\n"                                         /* 24 */
    "  - name: tyre_rr\n"                                               /* 25 */
    "    <<: *tyre\n"                                                   /* 26 */
    "    point: [-1.5, -1, 0]\n"                                        /* 27 */
    "    cz: 3500\n"                                                    /* 28 */
    "  - &mount\n"                                                      /* 29 */
    "    name: mount_front\n"                                           /* 30 */
    "    a: cab\n"                                                      /* 31 */
    "    b: frame\n"                                                    /* 32 */
    "    point: [0.5, 0, 1.5]\n"                                        /* 33 */
    "    axis: z\n"                                                     /* 34 */
    "    k: 2.0e5\n"                                                    /* 35 */
    "    c: 1000\n"                                                     /* 36 */
    "  - <<: *mount\n"                                                  /* 37 */
    "    name: mount_rear\n"                                            /* 38 */
    "    point: [-0.5, 0, 1.5]\n"                                       /* 39 */
    "seat: {body: cab, point: *cab_cg}\n";                              /* 40 */

static void test_anchors(void **state) {
  (void)state;
  lhd_diag msg;
  write_text_file("anchored.yaml", anchored);
  lhd_vehicle veh;
  int status = lhd_vehicle_file_load("anchored.yaml", &veh, &msg);
  if (status) print_error("%s\n", msg.text);
  assert_int_equal(status, LHD_OK);
  assert_int_equal(veh.n_connections, 6);
  static const double x[4] = {1.5, 1.5, -1.5, -1.5}, y[4] = {1, -1, 1, -1};
  static const char *const names[4] = {"tyre_fl", "tyre_fr", "tyre_rl", "tyre_rr"};
  for (size_t i = 0; i < 4; i++) {
    const lhd_connection *t = &veh.connections[i];
    char key[64];
    assert_string_equal(t->name, names[i]);
    assert_int_equal(t->body_a, 0);
    assert_int_equal(t->body_b, LHD_ROAD);
    assert_true(t->k[LHD_DOF_Z] == 1.0e6);
    assert_true(t->c[LHD_DOF_Z] == (i == 3 ? 3500.0 : 3000.0)); /* tyre_rr's own cz wins */
    assert_int_equal(t->rolling.enabled, 1);
    assert_true(t->rolling.carcass_k[0] == 1.6e6 && t->rolling.carcass_k[1] == 1.4e6);
    assert_true(t->rolling.slip_per_load[0] == 16.0 && t->rolling.slip_per_load[1] == 6.0);
    assert_true(t->point_a_m[0] == x[i] && t->point_a_m[1] == y[i] && t->point_a_m[2] == 0.0);
    assert_int_equal(t->track, y[i] > 0 ? LHD_TRACK_LEFT : LHD_TRACK_RIGHT);
    snprintf(key, sizeof key, "connections[%zu].kz", i);
    assert_string_equal(source_of(&veh, key), "tyre data sheet");
  }
  const lhd_connection *front = &veh.connections[4], *rear = &veh.connections[5];
  assert_string_equal(front->name, "mount_front");
  assert_string_equal(rear->name, "mount_rear");
  assert_string_equal(rear->param, "mount_rear");
  assert_int_equal(rear->body_a, 1);
  assert_int_equal(rear->body_b, 0);
  assert_true(rear->k[LHD_DOF_Z] == 2.0e5 && rear->c[LHD_DOF_Z] == 1000.0);
  assert_true(rear->point_a_m[0] == -0.5 && front->point_a_m[0] == 0.5);
  assert_int_equal(veh.seat_body, 1);
  assert_true(veh.seat_point_m[0] == 0.0 && veh.seat_point_m[2] == 2.0);
  lhd_vehicle_free(&veh);

  /* a sequence of merged mappings: the earlier one wins */
  assert_int_equal(load_edit(anchored, "    <<: *tyre\n    point: [-1.5, 1, 0]\n",
                             "    <<: [{cz: 1234}, *tyre]\n    point: [-1.5, 1, 0]\n", &msg),
                   LHD_OK);
  write_text_file("anchored2.yaml", "name: a2\nbodies:\n  - &b {name: frame, mass: 10, cg: [0, 0, 1], "
                                    "dofs: [z]}\nconnections:\n  - {name: c, a: frame, b: road, "
                                    "point: [0, 0, 0], <<: [{kz: 7}, {kz: 8, cz: 9}]}\n");
  assert_int_equal(lhd_vehicle_file_load("anchored2.yaml", &veh, &msg), LHD_OK);
  assert_true(veh.connections[0].k[LHD_DOF_Z] == 7.0 && veh.connections[0].c[LHD_DOF_Z] == 9.0);
  lhd_vehicle_free(&veh);
}

static void test_anchor_errors(void **state) {
  (void)state;
  static const error_case cases[] = {
      /* an error inside the block is located in the block, with the path of the use */
      {"kz: {value: 1.0e6", "kz: {value: -1.0e6", LHD_EPARSE,
       "variant.yaml:17:7: error: must not be negative, found -1e+06 (key connections[0].kz)"},
      {"      cz: 3000\n", "      cz: 3000\n      kq: 1\n", LHD_EPARSE,
       "variant.yaml:19:7: error: unknown key 'kq' (expected one of: name, param, a, b, point, "
       "point_a, point_b, kx, ky, kz, krx, kry, krz, cx, cy, cz, crx, cry, crz, axis, k, c, "
       "rigid, maxwell, rolling, track, stroke, source) (key connections[0])"},
      /* ... and through an alias, still in the block where the copied key was written */
      {"    name: mount_rear\n", "    name: mount_rear\n    kz: 5\n", LHD_EPARSE,
       "variant.yaml:34:11: error: axis z: stiffness or damping given twice (key connections[5].axis)"},
      {"    point: [-1.5, -1, 0]\n", "    point: [-1.5, -1, 0]\n    a: cab\n", LHD_OK, ""},
      {"    point: [-1.5, -1, 0]\n", "    point: [-1.5, -1, 0]\n    b: tarmac\n", LHD_EPARSE,
       "variant.yaml:28:8: error: connection to unknown body 'tarmac' (key connections[3].b)"},
      /* alias problems (libfyaml locates an alias at its name, after the '*') */
      {"    <<: *tyre\n    point: [-1.5, 1", "    <<: *tyres\n    point: [-1.5, 1", LHD_EPARSE,
       "variant.yaml:23:10: error: alias '*tyres' has no anchor '&tyres' before it "
       "(key connections[2].<<)"},
      {"cg: [0, 0, 1]", "cg: *cab_cg", LHD_EPARSE,
       "variant.yaml:5:10: error: alias '*cab_cg' comes before its anchor '&cab_cg' "
       "(key bodies[0].cg)"},
      {"    point: [0.5, 0, 1.5]\n", "    point: [0.5, 0, 1.5]\n    maxwell: [*mount]\n",
       LHD_EPARSE,
       "variant.yaml:34:16: error: alias '*mount' refers to a node that contains it "
       "(key connections[4].maxwell[0])"},
      {"    <<: *tyre\n    point: [-1.5, 1", "    <<: 5\n    point: [-1.5, 1", LHD_EPARSE,
       "variant.yaml:23:9: error: a merge key (<<) takes a mapping or a sequence of mappings"},
      {"    <<: *tyre\n    point: [-1.5, 1", "    <<: [*tyre, 5]\n    point: [-1.5, 1",
       LHD_EPARSE,
       "variant.yaml:23:17: error: a merge key (<<) takes a mapping or a sequence of mappings"},
      {"    <<: *tyre\n    point: [-1.5, 1", "    <<: *tyre\n    <<: *mount\n    point: [-1.5, 1",
       LHD_EPARSE, "variant.yaml:24:5: error: duplicate key '<<' (key connections[2].<<)"},
  };
  int failures = 0;
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    lhd_diag msg = {0};
    int status = load_edit(anchored, cases[i].from, cases[i].to, &msg);
    if (status != cases[i].status || !strstr(msg.text, cases[i].expect)) {
      print_error("case %zu: status %d, message '%s'\n  expected '%s'\n", i, status, msg.text,
                  cases[i].expect);
      failures++;
    }
  }
  assert_int_equal(failures, 0);
  /* nested aliases that would expand to 10^6 nodes are refused before libfyaml expands them */
  char text[4096];
  int len = snprintf(text, sizeof text, "name: laughs\ndescription: &l0 [a, a, a, a, a, a, a, a, a, a]\n"
                                        "bodies:\n");
  for (int i = 1; i <= 6; i++)
    len += snprintf(text + len, sizeof text - (size_t)len,
                    "  - &l%d [*l%d, *l%d, *l%d, *l%d, *l%d, *l%d, *l%d, *l%d, *l%d, *l%d]\n", i,
                    i - 1, i - 1, i - 1, i - 1, i - 1, i - 1, i - 1, i - 1, i - 1, i - 1);
  write_text_file("laughs.yaml", text);
  lhd_diag msg;
  lhd_vehicle veh;
  assert_int_equal(lhd_vehicle_file_load("laughs.yaml", &veh, &msg), LHD_EPARSE);
  assert_string_equal(msg.text, "laughs.yaml:7:46: error: aliases expand the document to more than "
                           "100000 nodes (key bodies[3][7])");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_valid_file),
      cmocka_unit_test(test_errors),
      cmocka_unit_test(test_encoding),
      cmocka_unit_test(test_anchors),
      cmocka_unit_test(test_anchor_errors),
      cmocka_unit_test(test_payload_and_seat),
      cmocka_unit_test(test_seat_base),
      cmocka_unit_test(test_extended_file),
      cmocka_unit_test(test_extended_errors),
  };
  if (enter_scratch_dir()) return 1;
  return cmocka_run_group_tests(tests, NULL, NULL);
}
