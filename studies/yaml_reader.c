#define _POSIX_C_SOURCE 200809L
#include "yaml_reader_impl.h"

#include <errno.h>
#include <libfyaml.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include "lhd_error.h"

/* The start mark of the first token of a node (its first key or item for a collection). */
static const struct fy_mark *node_mark(struct fy_node *node) {
  for (int depth = 0; node && depth < 256; depth++) {
    if (fy_node_is_scalar(node)) {
      struct fy_token *tok = fy_node_get_scalar_token(node);
      return tok ? fy_token_start_mark(tok) : NULL;
    }
    void *iter = NULL;
    if (fy_node_is_mapping(node)) {
      struct fy_node_pair *pair = fy_node_mapping_iterate(node, &iter);
      node = pair ? fy_node_pair_key(pair) : NULL;
    } else {
      node = fy_node_sequence_iterate(node, &iter);
    }
  }
  return NULL;
}

/* 1-based location of the first token of a node. */
static bool node_location(struct fy_node *node, int *line, int *col) {
  const struct fy_mark *mark = node_mark(node);
  if (!mark) return false;
  *line = mark->line + 1;
  *col = mark->column + 1;
  return true;
}

static void append_path(char *dst, const char *base, const char *fmt, const char *key, size_t i) {
  char part[128];
  if (key) snprintf(part, sizeof part, fmt, key);
  else snprintf(part, sizeof part, fmt, i);
  if (snprintf(dst, YAML_PATH_MAX, "%s%s", base, part) >= YAML_PATH_MAX)
    dst[YAML_PATH_MAX - 1] = '\0'; /* a truncated path still locates the key */
}

int lhd_yaml_error(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const char *fmt, ...) {
  if (r->failed) return LHD_EPARSE;
  r->failed = true;
  char msg[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  size_t line = c && c->line > 0 ? (size_t)c->line : 1, col = c && c->col > 0 ? (size_t)c->col : 1;
  if (c && c->path[0]) lhd_diag_set_at(r->diag, r->file, line, col, "%s (key %s)", msg, c->path);
  else lhd_diag_set_at(r->diag, r->file, line, col, "%s", msg);
  return LHD_EPARSE;
}

/* Read the whole file into a new NUL-terminated buffer. Errors: LHD_EIO (message set),
 * LHD_ENOMEM. */
static int read_file(lhd_yaml_reader *r, const char *path) {
  struct stat sb;
  int failed = stat(path, &sb);
  if (failed || S_ISDIR(sb.st_mode)) {
    int err = failed ? errno : EISDIR;
    lhd_diag_set(r->diag, "%s: error: cannot read: %s", path, strerror(err));
    return LHD_EIO;
  }
  FILE *f = fopen(path, "rb");
  if (!f) {
    lhd_diag_set(r->diag, "%s: error: cannot read: %s", path, strerror(errno));
    return LHD_EIO;
  }
  size_t cap = 4096, n = 0;
  char *buf = malloc(cap);
  int status = buf ? LHD_OK : LHD_ENOMEM;
  while (!status) {
    if (n + 1 >= cap) {
      if (cap > YAML_FILE_MAX_BYTES) break;
      char *grown = realloc(buf, 2 * cap);
      if (!grown) {
        status = LHD_ENOMEM;
        break;
      }
      buf = grown;
      cap *= 2;
    }
    size_t got = fread(buf + n, 1, cap - 1 - n, f);
    n += got;
    if (!got) break;
  }
  if (!status && ferror(f)) {
    lhd_diag_set(r->diag, "%s: error: cannot read: %s", path, strerror(errno));
    status = LHD_EIO;
  } else if (!status && n > YAML_FILE_MAX_BYTES) {
    lhd_diag_set(r->diag, "%s: error: cannot read: larger than %u MiB", path,
               YAML_FILE_MAX_BYTES >> 20);
    status = LHD_EIO;
  }
  fclose(f);
  if (status) {
    free(buf);
    return status;
  }
  buf[n] = '\0';
  r->text = buf;
  r->text_size = n;
  return LHD_OK;
}

/* Check that text[0..n) is UTF-8 without overlong forms, surrogates or code points above
 * U+10FFFF, and holds no NUL or control character but tab, LF and CR (libfyaml loops forever on
 * some invalid UTF-8 and stops silently at a NUL). On the first bad byte: report it at its
 * 1-based line and column (columns count characters, as libfyaml's do) and return LHD_EPARSE. */
static int check_encoding(lhd_yaml_reader *r, const unsigned char *s, size_t n) {
  lhd_yaml_cursor at = {.node = NULL, .line = 1, .col = 1, .path = ""};
  size_t i = 0;
  if (n >= 3 && s[0] == 0xEF && s[1] == 0xBB && s[2] == 0xBF) i = 3; /* byte order mark */
  while (i < n) {
    unsigned b = s[i];
    size_t len = 1;
    unsigned long cp = b;
    if (b >= 0x80) {
      if (b < 0xC0)
        return lhd_yaml_error(r, &at, "invalid UTF-8: stray continuation byte 0x%02X", b);
      if (b < 0xC2)
        return lhd_yaml_error(r, &at, "invalid UTF-8: overlong encoding (byte 0x%02X)", b);
      if (b > 0xF4) return lhd_yaml_error(r, &at, "invalid UTF-8: byte 0x%02X", b);
      len = b < 0xE0 ? 2 : b < 0xF0 ? 3 : 4;
      cp = b & (0x7Fu >> len);
      for (size_t k = 1; k < len; k++) {
        if (i + k >= n || (s[i + k] & 0xC0) != 0x80)
          return lhd_yaml_error(r, &at, "invalid UTF-8: incomplete sequence (byte 0x%02X)", b);
        cp = cp << 6 | (s[i + k] & 0x3Fu);
      }
      if ((len == 3 && cp < 0x800) || (len == 4 && cp < 0x10000))
        return lhd_yaml_error(r, &at, "invalid UTF-8: overlong encoding (byte 0x%02X)", b);
      if (cp >= 0xD800 && cp <= 0xDFFF)
        return lhd_yaml_error(r, &at, "invalid UTF-8: surrogate U+%04lX", cp);
      if (cp > 0x10FFFF) return lhd_yaml_error(r, &at, "invalid UTF-8: code point above U+10FFFF");
    } else if (b == 0) {
      return lhd_yaml_error(r, &at, "NUL byte (not a text file?)");
    } else if (b < 0x20 && b != '\t' && b != '\n' && b != '\r') {
      return lhd_yaml_error(r, &at, "control character U+%04X", b);
    }
    /* LF, CR LF and a lone CR end a line */
    if (b == '\n' || (b == '\r' && !(i + 1 < n && s[i + 1] == '\n'))) {
      at.line++;
      at.col = 1;
    } else if (b != '\r') {
      at.col++;
    }
    i += len;
  }
  return LHD_OK;
}

/* Report the first error libfyaml collected (its locations are already 1-based). */
static int syntax_error(lhd_yaml_reader *r, struct fy_diag *diag, const char *fallback) {
  void *iter = NULL;
  struct fy_diag_error *err = fy_diag_errors_iterate(diag, &iter);
  lhd_yaml_cursor where = {.node = NULL, .line = err && err->line > 0 ? err->line : 1,
                       .col = err && err->column > 0 ? err->column : 1, .path = ""};
  return lhd_yaml_error(r, &where, "YAML syntax: %s", err && err->msg ? err->msg : fallback);
}

/* A scalar key of a mapping, for sorting: its text, then its rank (0 for the mapping's own
 * keys, 1 + i for those of the i-th merged mapping), then its place in the file. */
typedef struct {
  const char *text;
  size_t len;
  size_t rank, pos;
  struct fy_node_pair *pair;
} key_ref;

static int compare_key_refs(const void *pa, const void *pb) {
  const key_ref *a = pa, *b = pb;
  size_t n = a->len < b->len ? a->len : b->len;
  int c = memcmp(a->text, b->text, n);
  if (c) return c;
  if (a->len != b->len) return a->len < b->len ? -1 : 1;
  if (a->rank != b->rank) return a->rank < b->rank ? -1 : 1;
  return a->pos < b->pos ? -1 : a->pos > b->pos;
}

/* Append the plain-string keys of mapping m to refs[*n] with rank `rank`. */
static void collect_keys(struct fy_node *m, size_t rank, key_ref *refs, size_t *n) {
  void *iter = NULL;
  struct fy_node_pair *pair;
  for (size_t i = 0; (pair = fy_node_mapping_iterate(m, &iter)); i++) {
    struct fy_node *key = fy_node_pair_key(pair);
    if (!key || !fy_node_is_scalar(key) || fy_node_is_alias(key)) continue;
    key_ref *k = &refs[(*n)++];
    k->text = fy_node_get_scalar(key, &k->len);
    if (!k->text) k->text = "", k->len = 0;
    const struct fy_mark *mark = node_mark(key);
    k->rank = rank;
    k->pos = mark ? mark->input_pos : i;
    k->pair = pair;
  }
}

/* A repeated key of mapping m (libfyaml's own check is quadratic in the mapping's size, so it
 * is off): reported at the first repetition in the file, with its path. */
static int check_duplicates(lhd_yaml_reader *r, struct fy_node *m, const char *path) {
  size_t count = (size_t)fy_node_mapping_item_count(m), n = 0;
  if (count < 2) return LHD_OK;
  key_ref *refs = malloc(count * sizeof *refs);
  if (!refs) return LHD_ENOMEM;
  collect_keys(m, 0, refs, &n);
  qsort(refs, n, sizeof *refs, compare_key_refs);
  const key_ref *dup = NULL;
  for (size_t i = 1; i < n; i++)
    if (refs[i].len == refs[i - 1].len && !memcmp(refs[i].text, refs[i - 1].text, refs[i].len) &&
        (!dup || refs[i].pos < dup->pos))
      dup = &refs[i];
  int status = LHD_OK;
  if (dup) {
    char text[128];
    snprintf(text, sizeof text, "%.*s", (int)(dup->len < 100 ? dup->len : 100), dup->text);
    lhd_yaml_cursor at = {.node = NULL, .line = 1, .col = 1, .path = ""};
    node_location(fy_node_pair_key(dup->pair), &at.line, &at.col);
    append_path(at.path, path, path[0] ? ".%s" : "%s", text, 0);
    status = lhd_yaml_error(r, &at, "duplicate key '%s'", text);
  }
  free(refs);
  return status;
}

/* Merge keys (<<) are renamed MERGE_KEY before libfyaml resolves the aliases (libfyaml 0.7
 * merges only `<<: *alias`, not a mapping written in place, and its merge is quadratic) and
 * merged by merge_keys after. The text cannot occur in a file: control characters are refused. */
#define MERGE_KEY "\001merge"

/* Merge the mapping, or the sequence of mappings, of pair `merge` into mapping m: keys of m
 * itself win, then those of earlier mappings in the sequence (YAML merge key semantics). */
static int merge_pair(lhd_yaml_reader *r, struct fy_node *m, struct fy_node_pair *merge) {
  struct fy_node *value = fy_node_pair_value(merge);
  bool single = value && fy_node_is_mapping(value);
  size_t n_sources = single ? 1 : value && fy_node_is_sequence(value)
                                      ? (size_t)fy_node_sequence_item_count(value)
                                      : 0;
  size_t count = (size_t)fy_node_mapping_item_count(m);
  for (size_t i = 0; i < n_sources || (!n_sources && i == 0); i++) {
    struct fy_node *src = single ? value
                          : n_sources ? fy_node_sequence_get_by_index(value, (int)i)
                                      : NULL;
    if (!src || !fy_node_is_mapping(src)) {
      lhd_yaml_cursor at = {.node = NULL, .line = 1, .col = 1, .path = ""};
      if (!node_location(src ? src : value, &at.line, &at.col))
        node_location(m, &at.line, &at.col);
      return lhd_yaml_error(r, &at, "a merge key (<<) takes a mapping or a sequence of mappings");
    }
    count += (size_t)fy_node_mapping_item_count(src);
  }
  key_ref *refs = malloc((count ? count : 1) * sizeof *refs);
  if (!refs) return LHD_ENOMEM;
  size_t n = 0;
  collect_keys(m, 0, refs, &n);
  for (size_t i = 0; i < n_sources; i++)
    collect_keys(single ? value : fy_node_sequence_get_by_index(value, (int)i), i + 1, refs, &n);
  qsort(refs, n, sizeof *refs, compare_key_refs);
  int status = LHD_OK;
  for (size_t i = 0; i < n && !status; i++) {
    bool first = i == 0 || refs[i].len != refs[i - 1].len ||
                 memcmp(refs[i].text, refs[i - 1].text, refs[i].len);
    if (!first || refs[i].rank == 0) continue;
    /* copies keep the tokens, so errors in merged keys point at where they were written */
    struct fy_node *k = fy_node_copy(r->doc, fy_node_pair_key(refs[i].pair));
    struct fy_node *v = fy_node_copy(r->doc, fy_node_pair_value(refs[i].pair));
    if (!k || !v || fy_node_mapping_append(m, k, v)) {
      fy_node_free(k);
      fy_node_free(v);
      status = LHD_ENOMEM;
    }
  }
  free(refs);
  if (!status) { /* unlinks and frees the pair and its key, returns the value */
    struct fy_node *removed = fy_node_mapping_remove_by_key(m, fy_node_pair_key(merge));
    if (!removed) return LHD_ENOMEM;
    fy_node_free(removed);
  }
  return status;
}

/* Perform every merge below n, innermost first. */
static int merge_keys(lhd_yaml_reader *r, struct fy_node *n, int depth) {
  if (!n || depth > YAML_ALIAS_DEPTH_MAX) return LHD_OK;
  void *iter = NULL;
  int status = LHD_OK;
  if (fy_node_is_sequence(n)) {
    struct fy_node *item;
    while (!status && (item = fy_node_sequence_iterate(n, &iter)))
      status = merge_keys(r, item, depth + 1);
    return status;
  }
  if (!fy_node_is_mapping(n)) return LHD_OK;
  struct fy_node_pair *pair, *merge = NULL;
  while (!status && (pair = fy_node_mapping_iterate(n, &iter))) {
    struct fy_node *key = fy_node_pair_key(pair);
    const char *text = key && fy_node_is_scalar(key) ? fy_node_get_scalar0(key) : NULL;
    if (text && !strcmp(text, MERGE_KEY)) merge = pair;
    status = merge_keys(r, fy_node_pair_value(pair), depth + 1);
  }
  return status || !merge ? status : merge_pair(r, n, merge);
}

typedef struct {
  lhd_yaml_reader *r;
  size_t nodes;                                /* nodes with aliases expanded, so far */
  size_t anchors, aliases;                     /* in the file */
  bool resolve;                                /* an alias was seen */
  bool merges;                                 /* a merge key was renamed */
  bool in_alias;                               /* walking the expansion of an alias: */
  lhd_yaml_cursor alias;                           /* the outermost alias being expanded */
  struct fy_node *stack[YAML_ALIAS_DEPTH_MAX]; /* the ancestors of the node walked */
} alias_walk;

/* Walk the unresolved document, following aliases, before libfyaml expands them: an alias
 * must name an earlier anchor that does not contain it, and the expanded document must stay
 * small (nested aliases grow exponentially) and shallow; no mapping may repeat a key; merge
 * keys are renamed. `path` is NULL inside an alias (its nodes were checked where written). */
static int walk_aliases(alias_walk *w, struct fy_node *n, int depth, const char *path) {
  if (!n) return LHD_OK;
  lhd_yaml_cursor here = {.node = n, .line = 1, .col = 1, .path = ""};
  if (path) {
    snprintf(here.path, sizeof here.path, "%s", path);
    node_location(n, &here.line, &here.col);
  }
  const lhd_yaml_cursor *at = w->in_alias ? &w->alias : &here;
  if (++w->nodes > YAML_EXPANDED_NODES_MAX)
    return lhd_yaml_error(w->r, at,
                          w->in_alias ? "aliases expand the document to more than %d nodes"
                                      : "the document has more than %d nodes",
                          YAML_EXPANDED_NODES_MAX);
  if (depth >= YAML_ALIAS_DEPTH_MAX)
    return lhd_yaml_error(w->r, at, "nested deeper than %d levels with aliases expanded",
                      YAML_ALIAS_DEPTH_MAX);
  w->stack[depth] = n;
  /* libfyaml looks anchors up one by one: bound anchors x aliases */
  if (path && !fy_node_is_alias(n) && fy_node_get_anchor(n) && ++w->anchors > YAML_ANCHORS_MAX)
    return lhd_yaml_error(w->r, at, "more than %d anchors", YAML_ANCHORS_MAX);
  if (fy_node_is_alias(n)) {
    w->resolve = true;
    const char *name = fy_node_get_scalar0(n);
    if (path && ++w->aliases > YAML_ALIASES_MAX)
      return lhd_yaml_error(w->r, at, "more than %d aliases", YAML_ALIASES_MAX);
    struct fy_node *target = fy_node_resolve_alias(n);
    if (!target)
      return lhd_yaml_error(w->r, at, "alias '*%s' has no anchor '&%s' before it", name ? name : "",
                        name ? name : "");
    const struct fy_mark *use = node_mark(n), *def = node_mark(target);
    if (use && def && def->input_pos > use->input_pos)
      return lhd_yaml_error(w->r, at, "alias '*%s' comes before its anchor '&%s'", name ? name : "",
                        name ? name : "");
    for (int k = 0; k < depth; k++)
      if (w->stack[k] == target)
        return lhd_yaml_error(w->r, at, "alias '*%s' refers to a node that contains it",
                          name ? name : "");
    bool outer = !w->in_alias;
    if (outer) {
      w->alias = here;
      w->in_alias = true;
    }
    int status = walk_aliases(w, target, depth + 1, NULL);
    if (outer) w->in_alias = false;
    return status;
  }
  char child[YAML_PATH_MAX];
  void *iter = NULL;
  int status = LHD_OK;
  if (fy_node_is_mapping(n)) {
    if (path) status = check_duplicates(w->r, n, path);
    struct fy_node_pair *pair;
    while (!status && (pair = fy_node_mapping_iterate(n, &iter))) {
      struct fy_node *key = fy_node_pair_key(pair);
      const char *text = key && fy_node_is_scalar(key) && !fy_node_is_alias(key)
                             ? fy_node_get_scalar0(key)
                             : NULL;
      if (path && text && !strcmp(text, "<<") && fy_node_get_style(key) == FYNS_PLAIN) {
        struct fy_node *mark = fy_node_create_scalar(w->r->doc, MERGE_KEY, FY_NT);
        if (!mark || fy_node_pair_set_key(pair, mark)) return LHD_ENOMEM;
        key = mark;
        text = "<<"; /* the old key, and its text, are freed */
        w->merges = true;
      }
      if (path) append_path(child, path, path[0] ? ".%s" : "%s", text ? text : "?", 0);
      status = walk_aliases(w, key, depth + 1, path ? child : NULL);
      if (!status)
        status = walk_aliases(w, fy_node_pair_value(pair), depth + 1, path ? child : NULL);
    }
  } else if (fy_node_is_sequence(n)) {
    struct fy_node *item;
    for (size_t i = 0; !status && (item = fy_node_sequence_iterate(n, &iter)); i++) {
      if (path) append_path(child, path, "[%zu]", NULL, i);
      status = walk_aliases(w, item, depth + 1, path ? child : NULL);
    }
  }
  return status;
}

int lhd_yaml_reader_open(lhd_yaml_reader *r, const char *path, lhd_diag *diag,
                     lhd_yaml_cursor *root) {
  memset(r, 0, sizeof *r);
  memset(root, 0, sizeof *root);
  r->file = path;
  r->diag = diag;
  lhd_diag_clear(diag);
  int status = read_file(r, path);
  if (!status) status = check_encoding(r, (const unsigned char *)r->text, r->text_size);
  if (status) {
    r->failed = true;
    return status;
  }
  struct fy_diag_cfg dcfg;
  fy_diag_cfg_default(&dcfg);
  dcfg.fp = NULL;
  dcfg.output_fn = NULL;
  struct fy_diag *fyd = fy_diag_create(&dcfg);
  if (!fyd) return LHD_ENOMEM;
  fy_diag_set_collect_errors(fyd, true);
  /* duplicate keys are found by check_duplicates in linear time */
  struct fy_parse_cfg cfg = {.search_path = NULL,
                             .flags = FYPCF_QUIET | FYPCF_ALLOW_DUPLICATE_KEYS,
                             .userdata = NULL, .diag = fyd};
  r->parser = fy_parser_create(&cfg);
  if (!r->parser || fy_parser_set_string(r->parser, r->text, r->text_size)) {
    fy_diag_destroy(fyd);
    return LHD_ENOMEM;
  }
  r->doc = fy_parse_load_document(r->parser);
  if (!r->doc) {
    if (fy_parser_get_stream_error(r->parser)) {
      status = syntax_error(r, fyd, "cannot parse");
    } else {
      lhd_yaml_cursor where = {.node = NULL, .line = 1, .col = 1, .path = ""};
      status = lhd_yaml_error(r, &where, "empty document");
    }
    fy_diag_destroy(fyd);
    return status;
  }
  /* exactly one document: the next event must end the stream */
  struct fy_event *ev = fy_parser_parse(r->parser);
  if (ev && ev->type == FYET_DOCUMENT_START) {
    /* located at its '---', or else (after '...') at its first node */
    const struct fy_mark *mark = fy_event_start_mark(ev);
    struct fy_event *next = NULL;
    if (!mark) {
      next = fy_parser_parse(r->parser);
      mark = next ? fy_event_start_mark(next) : NULL;
    }
    lhd_yaml_cursor where = {.node = NULL, .line = mark ? mark->line + 1 : 1,
                         .col = mark ? mark->column + 1 : 1, .path = ""};
    if (!mark && fy_parser_get_stream_error(r->parser))
      status = syntax_error(r, fyd, "cannot parse");
    else
      status = lhd_yaml_error(r, &where,
                              "a second YAML document (a file holds one: merge it into the "
                              "first or remove it)");
    if (next) fy_parser_event_free(r->parser, next);
  } else if (!ev && fy_parser_get_stream_error(r->parser)) {
    status = syntax_error(r, fyd, "cannot parse");
  }
  if (ev) fy_parser_event_free(r->parser, ev);
  if (!status) {
    alias_walk *w = calloc(1, sizeof *w);
    if (!w) status = LHD_ENOMEM;
    else {
      w->r = r;
      status = walk_aliases(w, fy_document_root(r->doc), 0, "");
      if (!status && w->resolve && fy_document_resolve(r->doc))
        status = syntax_error(r, fyd, "cannot resolve the aliases");
      if (!status && w->merges) status = merge_keys(r, fy_document_root(r->doc), 0);
      free(w);
    }
  }
  fy_diag_destroy(fyd);
  if (status) return status;
  root->node = fy_document_root(r->doc);
  root->line = 1;
  root->col = 1;
  node_location(root->node, &root->line, &root->col);
  if (!root->node) return lhd_yaml_error(r, root, "empty document");
  return LHD_OK;
}

void lhd_yaml_reader_close(lhd_yaml_reader *r) {
  if (r->doc && r->parser) fy_parse_document_destroy(r->parser, r->doc);
  else if (r->doc) fy_document_destroy(r->doc);
  r->doc = NULL;
  if (r->parser) fy_parser_destroy(r->parser);
  r->parser = NULL;
  free(r->text);
  r->text = NULL;
  r->text_size = 0;
  for (size_t i = 0; i < r->n_provenance; i++) {
    free(r->provenance[i].key);
    free(r->provenance[i].source);
  }
  free(r->provenance);
  r->provenance = NULL;
  r->n_provenance = r->provenance_cap = 0;
}

bool lhd_yaml_is_mapping(const lhd_yaml_cursor *c) {
  return c->node && fy_node_is_mapping(c->node);
}
bool lhd_yaml_is_sequence(const lhd_yaml_cursor *c) {
  return c->node && fy_node_is_sequence(c->node);
}
bool lhd_yaml_is_scalar(const lhd_yaml_cursor *c) { return c->node && fy_node_is_scalar(c->node); }

static const char *type_name(const lhd_yaml_cursor *c) {
  if (lhd_yaml_is_mapping(c)) return "a mapping";
  if (lhd_yaml_is_sequence(c)) return "a sequence";
  return "a scalar";
}

int lhd_yaml_expect_mapping(lhd_yaml_reader *r, const lhd_yaml_cursor *c,
                            const char *const *allowed) {
  if (r->failed) return LHD_EPARSE;
  if (!lhd_yaml_is_mapping(c))
    return lhd_yaml_error(r, c, "expected a mapping, found %s", type_name(c));
  void *iter = NULL;
  struct fy_node_pair *pair;
  while ((pair = fy_node_mapping_iterate(c->node, &iter))) {
    struct fy_node *key = fy_node_pair_key(pair);
    lhd_yaml_cursor kc = *c;
    node_location(key, &kc.line, &kc.col);
    const char *text = key && fy_node_is_scalar(key) ? fy_node_get_scalar0(key) : NULL;
    if (!text) return lhd_yaml_error(r, &kc, "mapping keys must be plain strings");
    bool known = false;
    for (const char *const *a = allowed; *a && !known; a++) known = !strcmp(*a, text);
    if (!known) {
      char list[256] = "";
      for (const char *const *a = allowed; *a; a++) {
        if (strlen(list) + strlen(*a) + 3 >= sizeof list) break;
        if (list[0]) strcat(list, ", ");
        strcat(list, *a);
      }
      return lhd_yaml_error(r, &kc, "unknown key '%s' (expected one of: %s)", text, list);
    }
  }
  return LHD_OK;
}

int lhd_yaml_expect_sequence(lhd_yaml_reader *r, const lhd_yaml_cursor *c, size_t *count) {
  if (r->failed) return LHD_EPARSE;
  if (!lhd_yaml_is_sequence(c))
    return lhd_yaml_error(r, c, "expected a sequence, found %s", type_name(c));
  *count = (size_t)fy_node_sequence_item_count(c->node);
  return LHD_OK;
}

int lhd_yaml_child(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const char *key, bool required,
               lhd_yaml_cursor *out) {
  if (r->failed) return LHD_EPARSE;
  if (!lhd_yaml_is_mapping(c))
    return lhd_yaml_error(r, c, "expected a mapping, found %s", type_name(c));
  lhd_yaml_cursor child = *c;
  append_path(child.path, c->path, c->path[0] ? ".%s" : "%s", key, 0);
  struct fy_node_pair *pair = fy_node_mapping_lookup_pair_by_string(c->node, key, FY_NT);
  if (!pair) {
    child.node = NULL;
    *out = child;
    if (required) return lhd_yaml_error(r, c, "missing key '%s'", key);
    return LHD_OK;
  }
  node_location(fy_node_pair_key(pair), &child.line, &child.col);
  child.node = fy_node_pair_value(pair);
  /* Report values at their own location when they have one (a scalar on the key's line). */
  if (child.node && fy_node_is_scalar(child.node))
    node_location(child.node, &child.line, &child.col);
  if (!child.node) {
    *out = child;
    return lhd_yaml_error(r, &child, "key '%s' has no value", key);
  }
  *out = child;
  return LHD_OK;
}

int lhd_yaml_item(lhd_yaml_reader *r, const lhd_yaml_cursor *c, size_t i, lhd_yaml_cursor *out) {
  if (r->failed) return LHD_EPARSE;
  if (!lhd_yaml_is_sequence(c))
    return lhd_yaml_error(r, c, "expected a sequence, found %s", type_name(c));
  lhd_yaml_cursor item = *c;
  append_path(item.path, c->path, "[%zu]", NULL, i);
  item.node = fy_node_sequence_get_by_index(c->node, (int)i);
  if (!item.node) return lhd_yaml_error(r, c, "sequence has no item %zu", i);
  node_location(item.node, &item.line, &item.col);
  *out = item;
  return LHD_OK;
}

int lhd_yaml_add_provenance(lhd_yaml_reader *r, const char *key, const char *source) {
  if (r->n_provenance == r->provenance_cap) {
    size_t cap = r->provenance_cap ? 2 * r->provenance_cap : 32;
    lhd_provenance *grown = realloc(r->provenance, cap * sizeof *grown);
    if (!grown) return LHD_ENOMEM;
    r->provenance = grown;
    r->provenance_cap = cap;
  }
  char *k = strdup(key), *s = strdup(source);
  if (!k || !s) {
    free(k);
    free(s);
    return LHD_ENOMEM;
  }
  r->provenance[r->n_provenance].key = k;
  r->provenance[r->n_provenance++].source = s;
  return LHD_OK;
}

static int scalar_number(lhd_yaml_reader *r, const lhd_yaml_cursor *c, double *out) {
  if (!lhd_yaml_is_scalar(c))
    return lhd_yaml_error(r, c, "expected a number, found %s", type_name(c));
  const char *text = fy_node_get_scalar0(c->node);
  if (!text || !*text) return lhd_yaml_error(r, c, "expected a number, found an empty value");
  /* YAML 1.2 spells infinity and NaN .inf, -.inf, .nan (any case) */
  const char *t = text + (text[0] == '-' || text[0] == '+');
  if (!strcasecmp(t, ".inf") || !strcasecmp(t, ".nan"))
    return lhd_yaml_error(r, c, "non-finite number '%s'", text);
  char *end;
  errno = 0;
  double v = strtod(text, &end);
  if (end == text || *end) return lhd_yaml_error(r, c, "expected a number, found '%s'", text);
  /* strtod also accepts inf and nan: refuse them too */
  if (!isfinite(v) && errno != ERANGE) return lhd_yaml_error(r, c, "non-finite number '%s'", text);
  if (!isfinite(v)) return lhd_yaml_error(r, c, "number '%s' is too large (out of range)", text);
  /* an underflow (to 0 or to a subnormal) or a value too small to be a physical input */
  if ((errno == ERANGE || v != 0.0) && fabs(v) < 1e-300)
    return lhd_yaml_error(
        r, c, "number '%s' is too small (magnitude below 1e-300; write 0 for zero)", text);
  *out = v;
  return LHD_OK;
}

int lhd_yaml_unwrap(lhd_yaml_reader *r, const lhd_yaml_cursor *c, lhd_yaml_cursor *value) {
  if (r->failed) return LHD_EPARSE;
  if (!lhd_yaml_is_mapping(c) || !fy_node_mapping_lookup_pair_by_string(c->node, "value", FY_NT)) {
    *value = *c;
    return LHD_OK;
  }
  static const char *const keys[] = {"value", "source", NULL};
  lhd_yaml_cursor source, v;
  int status = lhd_yaml_expect_mapping(r, c, keys);
  if (!status) status = lhd_yaml_child(r, c, "value", true, &v);
  if (!status) status = lhd_yaml_child(r, c, "source", false, &source);
  if (!status && source.node) {
    char *text = NULL;
    status = lhd_yaml_string_dup(r, &source, &text);
    if (!status) status = lhd_yaml_add_provenance(r, c->path, text);
    free(text);
  }
  if (!status) {
    memcpy(v.path, c->path, sizeof v.path); /* the value answers to its key's path */
    *value = v;
  }
  return status;
}

int lhd_yaml_number(lhd_yaml_reader *r, const lhd_yaml_cursor *c, double *out) {
  lhd_yaml_cursor v;
  int status = lhd_yaml_unwrap(r, c, &v);
  return status ? status : scalar_number(r, &v, out);
}

int lhd_yaml_positive(lhd_yaml_reader *r, const lhd_yaml_cursor *c, double *out) {
  double v;
  int status = lhd_yaml_number(r, c, &v);
  if (status) return status;
  if (v <= 0.0) return lhd_yaml_error(r, c, "must be positive, found %g", v);
  *out = v;
  return LHD_OK;
}

int lhd_yaml_nonnegative(lhd_yaml_reader *r, const lhd_yaml_cursor *c, double *out) {
  double v;
  int status = lhd_yaml_number(r, c, &v);
  if (status) return status;
  if (v < 0.0) return lhd_yaml_error(r, c, "must not be negative, found %g", v);
  *out = v;
  return LHD_OK;
}

int lhd_yaml_string(lhd_yaml_reader *r, const lhd_yaml_cursor *c, char *buf, size_t size) {
  if (r->failed) return LHD_EPARSE;
  if (!lhd_yaml_is_scalar(c))
    return lhd_yaml_error(r, c, "expected a string, found %s", type_name(c));
  const char *text = fy_node_get_scalar0(c->node);
  if (!text || !*text) return lhd_yaml_error(r, c, "expected a non-empty string");
  if (strlen(text) >= size)
    return lhd_yaml_error(r, c, "string '%s' is longer than %zu characters", text, size - 1);
  memcpy(buf, text, strlen(text) + 1);
  return LHD_OK;
}

int lhd_yaml_string_dup(lhd_yaml_reader *r, const lhd_yaml_cursor *c, char **out) {
  if (r->failed) return LHD_EPARSE;
  if (!lhd_yaml_is_scalar(c))
    return lhd_yaml_error(r, c, "expected a string, found %s", type_name(c));
  const char *text = fy_node_get_scalar0(c->node);
  char *copy = strdup(text ? text : "");
  if (!copy) return LHD_ENOMEM;
  *out = copy;
  return LHD_OK;
}

int lhd_yaml_bool(lhd_yaml_reader *r, const lhd_yaml_cursor *c, bool *out) {
  if (r->failed) return LHD_EPARSE;
  const char *text = lhd_yaml_is_scalar(c) ? fy_node_get_scalar0(c->node) : NULL;
  if (text && (!strcmp(text, "true") || !strcmp(text, "yes"))) *out = true;
  else if (text && (!strcmp(text, "false") || !strcmp(text, "no"))) *out = false;
  else return lhd_yaml_error(r, c, "expected true or false");
  return LHD_OK;
}

int lhd_yaml_vector3(lhd_yaml_reader *r, const lhd_yaml_cursor *c_in, double out[3]) {
  size_t count = 0;
  lhd_yaml_cursor unwrapped, *c = &unwrapped;
  int status = lhd_yaml_unwrap(r, c_in, &unwrapped);
  if (!status) status = lhd_yaml_expect_sequence(r, c, &count);
  if (status) return status;
  if (count != 3) return lhd_yaml_error(r, c, "expected 3 numbers [x, y, z], found %zu", count);
  double v[3];
  for (size_t i = 0; i < 3 && !status; i++) {
    lhd_yaml_cursor item;
    status = lhd_yaml_item(r, c, i, &item);
    if (!status) status = lhd_yaml_number(r, &item, &v[i]);
  }
  if (!status) memcpy(out, v, sizeof v);
  return status;
}

int lhd_yaml_opt_number(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const char *key,
                        double *out) {
  lhd_yaml_cursor child;
  int status = lhd_yaml_child(r, c, key, false, &child);
  if (status || !child.node) return status;
  return lhd_yaml_number(r, &child, out);
}

int lhd_yaml_opt_nonnegative(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const char *key,
                             double *out) {
  lhd_yaml_cursor child;
  int status = lhd_yaml_child(r, c, key, false, &child);
  if (status || !child.node) return status;
  return lhd_yaml_nonnegative(r, &child, out);
}

int lhd_yaml_opt_integer(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const char *key,
                         double min, double max, const char *range, double *out) {
  lhd_yaml_cursor child;
  double x;
  int status = lhd_yaml_child(r, c, key, false, &child);
  if (status || !child.node) return status;
  status = lhd_yaml_number(r, &child, &x);
  if (!status && !(x >= min && x <= max && x == floor(x)))
    status = lhd_yaml_error(r, &child, "%s must be an integer from %s", key, range);
  if (!status) *out = x;
  return status;
}

int lhd_yaml_opt_string(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const char *key, char *buf,
                    size_t size) {
  lhd_yaml_cursor child;
  int status = lhd_yaml_child(r, c, key, false, &child);
  if (status || !child.node) return status;
  return lhd_yaml_string(r, &child, buf, size);
}
