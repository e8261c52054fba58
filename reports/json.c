#include "lhd_json.h"

#include <math.h>
#include <stdlib.h>

#include "lhd_error.h"

char *lhd_format_double(char *buf, double value) {
  if (!isfinite(value)) {
    buf[0] = '\0';
    return buf;
  }
  for (int precision = 15; precision <= 17; precision++) {
    snprintf(buf, 32, "%.*g", precision, value);
    if (strtod(buf, NULL) == value) break;
  }
  return buf;
}

void lhd_json_init(lhd_json *json, FILE *out) {
  json->out = out;
  json->depth = 0;
  json->first[0] = true;
  json->is_object[0] = false;
  json->after_key = false;
  json->misuse = false;
}

static void json_indent(lhd_json *json) {
  fputc('\n', json->out);
  for (int i = 0; i < json->depth; i++) fputs("  ", json->out);
}

/* Separator and indentation before a value (or a key). */
static void json_before_value(lhd_json *json) {
  if (json->after_key) {
    json->after_key = false;
    return;
  }
  if (json->depth > 0 && json->is_object[json->depth]) json->misuse = true;
  if (json->depth == 0 && !json->first[0]) json->misuse = true;
  if (!json->first[json->depth]) fputc(',', json->out);
  json->first[json->depth] = false;
  if (json->depth > 0) json_indent(json);
}

static void json_write_escaped(FILE *out, const char *s) {
  fputc('"', out);
  for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
    switch (*p) {
    case '"': fputs("\\\"", out); break;
    case '\\': fputs("\\\\", out); break;
    case '\n': fputs("\\n", out); break;
    case '\r': fputs("\\r", out); break;
    case '\t': fputs("\\t", out); break;
    default:
      if (*p < 0x20) fprintf(out, "\\u%04x", *p);
      else fputc(*p, out);
    }
  }
  fputc('"', out);
}

static void json_open(lhd_json *json, char bracket, bool is_object) {
  json_before_value(json);
  fputc(bracket, json->out);
  if (json->depth + 1 >= LHD_JSON_MAX_DEPTH) {
    json->misuse = true;
    return;
  }
  json->depth++;
  json->first[json->depth] = true;
  json->is_object[json->depth] = is_object;
}

static void json_close(lhd_json *json, char bracket, bool is_object) {
  if (json->depth == 0 || json->is_object[json->depth] != is_object || json->after_key) {
    json->misuse = true;
    return;
  }
  bool empty = json->first[json->depth];
  json->depth--;
  if (!empty) json_indent(json);
  fputc(bracket, json->out);
}

void lhd_json_object_begin(lhd_json *json) { json_open(json, '{', true); }
void lhd_json_object_end(lhd_json *json) { json_close(json, '}', true); }
void lhd_json_array_begin(lhd_json *json) { json_open(json, '[', false); }
void lhd_json_array_end(lhd_json *json) { json_close(json, ']', false); }

void lhd_json_key(lhd_json *json, const char *key) {
  if (json->depth == 0 || !json->is_object[json->depth] || json->after_key) {
    json->misuse = true;
    return;
  }
  if (!json->first[json->depth]) fputc(',', json->out);
  json->first[json->depth] = false;
  json_indent(json);
  json_write_escaped(json->out, key);
  fputs(": ", json->out);
  json->after_key = true;
}

void lhd_json_string(lhd_json *json, const char *value) {
  json_before_value(json);
  json_write_escaped(json->out, value ? value : "");
}

void lhd_json_number(lhd_json *json, double value) {
  char buf[32];
  json_before_value(json);
  if (!isfinite(value)) fputs("null", json->out);
  else fputs(lhd_format_double(buf, value), json->out);
}

void lhd_json_integer(lhd_json *json, long long value) {
  json_before_value(json);
  fprintf(json->out, "%lld", value);
}

void lhd_json_bool(lhd_json *json, bool value) {
  json_before_value(json);
  fputs(value ? "true" : "false", json->out);
}

void lhd_json_null(lhd_json *json) {
  json_before_value(json);
  fputs("null", json->out);
}

void lhd_json_member_string(lhd_json *json, const char *key, const char *value) {
  lhd_json_key(json, key);
  lhd_json_string(json, value);
}

void lhd_json_member_number(lhd_json *json, const char *key, double value) {
  lhd_json_key(json, key);
  lhd_json_number(json, value);
}

void lhd_json_member_integer(lhd_json *json, const char *key, long long value) {
  lhd_json_key(json, key);
  lhd_json_integer(json, value);
}

void lhd_json_member_bool(lhd_json *json, const char *key, bool value) {
  lhd_json_key(json, key);
  lhd_json_bool(json, value);
}

int lhd_json_finish(lhd_json *json) {
  if (json->depth != 0) json->misuse = true;
  fputc('\n', json->out);
  if (json->misuse) return LHD_EINVAL;
  return ferror(json->out) ? LHD_EIO : LHD_OK;
}
