/* lhd_report_page.h - the HTML page of a run's report: one self-contained file (styles inline,
 * figures embedded as data: URIs, no script, no network) that reads on a phone (the layout
 * follows the screen width, wide tables scroll sideways, images shrink to fit) and prints.
 *
 * All text given is HTML-escaped here. Numbers read from a run's files are printed rounded for
 * the eye (lhd_page_format_number) with the exact text of the file as the element's title (shown
 * on hover), and where the caller names the origin ("summary.json:/a8_m_per_s2") as its
 * data-src attribute, so that a reader or a test can trace each number to its file.
 *
 * The writers take a stream and return nothing: a failed write shows in ferror(out), which the
 * caller checks once at the end (lhd_atomic_file_finish does).
 */
#ifndef LHD_REPORT_PAGE_H
#define LHD_REPORT_PAGE_H

#include <stddef.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Write text with & < > " ' escaped (safe in element content and quoted attributes). NULL
 * writes nothing. */
void lhd_page_escape(FILE *out, const char *text);

/* The text of a number as the page shows it: an integer of up to 7 digits as written (7, 442150);
 * else 4 significant digits, fixed-point for magnitudes from 1e-3 to below 1e7 (the integer
 * part is never cut: 15476.3 is 15476), otherwise
 * scientific with 4 significant digits ("1.234e-05"); "0" for zero. Text that is not a finite
 * number (a name, "", "nan") is copied unchanged. buf is always terminated. Returns 1 when the
 * text was a number, else 0. */
int lhd_page_format_number(const char *text, char *buf, size_t size);

/* Start the page: doctype, head with title and styles, the first heading, a subtitle line. */
void lhd_page_begin(FILE *out, const char *title, const char *subtitle);

/* End the page with a footer line. */
void lhd_page_end(FILE *out, const char *footer);

/* A section heading (level 2) with an anchor id (letters, digits and '-' only are kept). */
void lhd_page_section(FILE *out, const char *id, const char *title);

/* A paragraph of escaped, printf-formatted text. */
void lhd_page_paragraph(FILE *out, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* A number inline: the rounded text with the exact one as title, data-src = src when given. */
void lhd_page_number(FILE *out, const char *text, const char *src);

/* A table: begin (caption may be NULL; n header cells), rows of cells, end. A cell that is a
 * number is right-aligned and rounded as lhd_page_number does (src may be NULL). */
void lhd_page_table_begin(FILE *out, const char *caption, const char *const *header, size_t n);
void lhd_page_row_begin(FILE *out);
void lhd_page_cell(FILE *out, const char *text, const char *src);
/* A cell of text never taken for a number (a label, a unit). */
void lhd_page_text_cell(FILE *out, const char *text);
void lhd_page_row_end(FILE *out);
void lhd_page_table_end(FILE *out);

/* A figure: the PNG bytes embedded as a data: URI, the caption below, alt text for readers
 * that show no images, and the names of the figure's files beside the page. */
void lhd_page_figure(FILE *out, const unsigned char *png, size_t size, const char *caption,
                     const char *alt, const char *files);

#ifdef __cplusplus
}
#endif

#endif
