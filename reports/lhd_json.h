/* lhd_json.h - a small streaming JSON writer with pretty indentation.
 *
 * Numbers are written with full precision ("%.17g" trimmed to the shortest string that reads
 * back to the same double); a non-finite number is written as null, never as NaN or inf.
 * Nesting errors (a value without a key inside an object, unbalanced end) are programming
 * errors and are reported by lhd_json_finish().
 */
#ifndef LHD_JSON_H
#define LHD_JSON_H

#include <stdbool.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

#define LHD_JSON_MAX_DEPTH 32

typedef struct {
  FILE *out;                       /* destination stream, not owned */
  int depth;                       /* current nesting depth */
  bool first[LHD_JSON_MAX_DEPTH];  /* no element written yet at this depth */
  bool is_object[LHD_JSON_MAX_DEPTH];
  bool after_key;                  /* a key was written, its value comes next */
  bool misuse;                     /* a nesting error happened */
} lhd_json;

void lhd_json_init(lhd_json *json, FILE *out);
void lhd_json_object_begin(lhd_json *json);
void lhd_json_object_end(lhd_json *json);
void lhd_json_array_begin(lhd_json *json);
void lhd_json_array_end(lhd_json *json);
/* Key of the next value inside an object. */
void lhd_json_key(lhd_json *json, const char *key);
void lhd_json_string(lhd_json *json, const char *value);
void lhd_json_number(lhd_json *json, double value);
void lhd_json_integer(lhd_json *json, long long value);
void lhd_json_bool(lhd_json *json, bool value);
void lhd_json_null(lhd_json *json);
/* A key and its value inside an object, in one call. */
void lhd_json_member_string(lhd_json *json, const char *key, const char *value);
void lhd_json_member_number(lhd_json *json, const char *key, double value);
void lhd_json_member_integer(lhd_json *json, const char *key, long long value);
void lhd_json_member_bool(lhd_json *json, const char *key, bool value);
/* Writes the final newline. Returns 0, or LHD_EINVAL after misuse, LHD_EIO on a stream error. */
int lhd_json_finish(lhd_json *json);

/* Format a double with the shortest "%.{15,16,17}g" that round-trips; "" for non-finite.
 * buf must hold at least 32 bytes. Returns buf. Used by the CSV and JSON writers. */
char *lhd_format_double(char *buf, double value);

#ifdef __cplusplus
}
#endif

#endif
