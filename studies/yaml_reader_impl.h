/* yaml_reader_impl.h - typed, located access to a YAML document (libfyaml) for the input-file
 * parsers of studies/. Every accessor reports the first problem as
 *   "FILE:LINE:COL: error: MESSAGE (key PATH)"
 * into the reader's message buffer and returns LHD_EPARSE; later calls after a failure are
 * harmless. Internal to studies/: not installed.
 */
#ifndef LHD_YAML_READER_IMPL_H
#define LHD_YAML_READER_IMPL_H

#include <stdbool.h>
#include <stddef.h>

#include "lhd_error.h"
#include "lhd_vehicle.h"

struct fy_document;
struct fy_node;
struct fy_parser;

#define YAML_PATH_MAX 256

/* Limits on what a file may make the reader do (lhd_yaml_reader_open). */
#define YAML_FILE_MAX_BYTES (64u << 20)  /* larger files are refused */
#define YAML_EXPANDED_NODES_MAX 100000   /* nodes after expanding aliases (billion laughs) */
#define YAML_ALIAS_DEPTH_MAX 128         /* nesting of a document with its aliases expanded */
#define YAML_ANCHORS_MAX 1000            /* anchors (&name) in a file */
#define YAML_ALIASES_MAX 1000            /* aliases (*name) in a file */

typedef struct {
  const char *file;          /* file name used in messages */
  struct fy_document *doc;   /* owned; resolved: aliases and merge keys (<<) expanded */
  struct fy_parser *parser;  /* owned; the document's tokens point into text */
  char *text;                /* [text_size] the file's bytes, owned */
  size_t text_size;
  lhd_diag *diag;            /* caller's detail of the first error, may be NULL */
  bool failed;
  lhd_provenance *provenance; /* [n_provenance] sources collected by lhd_yaml_number, owned */
  size_t n_provenance;
  size_t provenance_cap;
} lhd_yaml_reader;

typedef struct {
  struct fy_node *node;      /* NULL when an optional key is absent */
  int line, col;             /* 1-based location of the node, or of the key that introduced it */
  char path[YAML_PATH_MAX];  /* dotted key path, e.g. connections[3].kz */
} lhd_yaml_cursor;

/* Parse `path`, which must hold one YAML document in valid UTF-8 (no NUL or other control
 * characters but tab, CR and LF); anchors, aliases and merge keys (<<) are resolved, and a
 * repeated key is an error. *root is the document root. Errors: LHD_EIO (unreadable, a
 * directory), LHD_EPARSE (encoding, syntax, a second document, duplicate key, alias problems),
 * LHD_ENOMEM. */
int lhd_yaml_reader_open(lhd_yaml_reader *r, const char *path, lhd_diag *diag,
                     lhd_yaml_cursor *root);
/* Free the document and any provenance not taken; safe on a failed open. */
void lhd_yaml_reader_close(lhd_yaml_reader *r);

/* Report an error at cursor c (printf format); returns LHD_EPARSE. */
int lhd_yaml_error(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

bool lhd_yaml_is_mapping(const lhd_yaml_cursor *c);
bool lhd_yaml_is_sequence(const lhd_yaml_cursor *c);
bool lhd_yaml_is_scalar(const lhd_yaml_cursor *c);

/* Require c to be a mapping whose keys are all in `allowed` (NULL-terminated). */
int lhd_yaml_expect_mapping(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const char *const *allowed);
/* Require c to be a sequence; *count = its length. */
int lhd_yaml_expect_sequence(lhd_yaml_reader *r, const lhd_yaml_cursor *c, size_t *count);

/* Child `key` of mapping c; when absent: out->node = NULL (and an error if required). */
int lhd_yaml_child(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const char *key, bool required,
               lhd_yaml_cursor *out);
/* Item i of sequence c. */
int lhd_yaml_item(lhd_yaml_reader *r, const lhd_yaml_cursor *c, size_t i, lhd_yaml_cursor *out);

/* Any value may be written as {value: VALUE, source: TEXT}: *value is then the cursor of VALUE
 * (with c's path) and the source is kept in r->provenance under c's path; otherwise *value = *c. */
int lhd_yaml_unwrap(lhd_yaml_reader *r, const lhd_yaml_cursor *c, lhd_yaml_cursor *value);

/* A finite number, given as a scalar or as {value: NUMBER, source: TEXT}; a source is kept in
 * r->provenance under the cursor's path. */
int lhd_yaml_number(lhd_yaml_reader *r, const lhd_yaml_cursor *c, double *out);
/* lhd_yaml_number constrained: > 0 (positive) or >= 0 (nonnegative). */
int lhd_yaml_positive(lhd_yaml_reader *r, const lhd_yaml_cursor *c, double *out);
int lhd_yaml_nonnegative(lhd_yaml_reader *r, const lhd_yaml_cursor *c, double *out);
/* A scalar string copied into buf (error if longer than size - 1). */
int lhd_yaml_string(lhd_yaml_reader *r, const lhd_yaml_cursor *c, char *buf, size_t size);
/* A newly allocated copy of a scalar string. */
int lhd_yaml_string_dup(lhd_yaml_reader *r, const lhd_yaml_cursor *c, char **out);
int lhd_yaml_bool(lhd_yaml_reader *r, const lhd_yaml_cursor *c, bool *out);
/* A sequence of exactly 3 numbers. */
int lhd_yaml_vector3(lhd_yaml_reader *r, const lhd_yaml_cursor *c, double out[3]);

/* Optional child helpers: leave *out unchanged when the key is absent. */
int lhd_yaml_opt_number(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const char *key, double *out);
int lhd_yaml_opt_nonnegative(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const char *key, double *out);
/* An optional whole number in [min, max], `range` as the message writes it ("1 to 1e7"), left
 * unchanged when absent; checked as a double so that a caller's cast to an integer is defined. */
int lhd_yaml_opt_integer(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const char *key,
                         double min, double max, const char *range, double *out);
int lhd_yaml_opt_string(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const char *key, char *buf,
                    size_t size);

/* Record a provenance note (copied) for key path `key`. Errors: LHD_ENOMEM. */
int lhd_yaml_add_provenance(lhd_yaml_reader *r, const char *key, const char *source);

#endif
