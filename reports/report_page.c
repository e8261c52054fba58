/* The HTML page of a run's report; see lhd_report_page.h. */
#include "lhd_report_page.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

void lhd_page_escape(FILE *out, const char *text) {
  if (!text) return;
  for (const char *s = text; *s; s++) {
    switch (*s) {
    case '&': fputs("&amp;", out); break;
    case '<': fputs("&lt;", out); break;
    case '>': fputs("&gt;", out); break;
    case '"': fputs("&quot;", out); break;
    case '\'': fputs("&#39;", out); break;
    default: fputc(*s, out); break;
    }
  }
}

int lhd_page_format_number(const char *text, char *buf, size_t size) {
  if (!buf || !size) return 0;
  buf[0] = '\0';
  if (!text) return 0;
  char *end;
  double v = *text ? strtod(text, &end) : NAN;
  if (!*text || *end != '\0' || !isfinite(v)) {
    snprintf(buf, size, "%s", text);
    return 0;
  }
  if (v == 0) {
    snprintf(buf, size, "0");
    return 1;
  }
  /* a count or a whole value as written stays as it is */
  size_t digits = strspn(text + (*text == '-'), "0123456789");
  if (digits && digits <= 7 && text[(*text == '-') + digits] == '\0') {
    snprintf(buf, size, "%s", text);
    return 1;
  }
  int e = (int)floor(log10(fabs(v)));
  if (e >= -3 && e < 7) snprintf(buf, size, "%.*f", e < 3 ? 3 - e : 0, v);
  else snprintf(buf, size, "%.3e", v);
  return 1;
}

static const char style[] =
    "body{font-family:system-ui,-apple-system,'Segoe UI',Roboto,'DejaVu Sans',sans-serif;"
    "margin:0 auto;max-width:1100px;padding:0 1rem 2rem;line-height:1.45;color:#1a1a1a;"
    "background:#fff}"
    "h1{font-size:1.6rem;margin:1.2rem 0 .2rem}h2{font-size:1.25rem;margin:2rem 0 .5rem;"
    "border-bottom:1px solid #ccc;padding-bottom:.2rem}"
    ".sub{color:#555;margin:0 0 1rem}"
    ".tw{overflow-x:auto;-webkit-overflow-scrolling:touch;margin:.5rem 0 1rem}"
    "table{border-collapse:collapse;font-size:.9rem}"
    "caption{text-align:left;font-weight:600;padding:.3rem 0}"
    "th,td{border:1px solid #ddd;padding:.25rem .5rem;vertical-align:top}"
    "th{background:#f3f3f3;text-align:left}"
    "td.n{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}"
    "tbody tr:nth-child(even){background:#fafafa}"
    "figure{margin:1rem 0 1.5rem}figure img{max-width:100%;height:auto;display:block;"
    "border:1px solid #eee}"
    "figcaption{font-size:.9rem;color:#333;margin-top:.3rem}"
    "figcaption .files{color:#777;font-size:.8rem}"
    "footer{margin-top:2rem;color:#666;font-size:.85rem}"
    "@media (max-width:600px){body{padding:0 .6rem 1rem}h1{font-size:1.3rem}"
    "table{font-size:.8rem}}"
    "@media print{body{max-width:none}.tw{overflow:visible}"
    "figure,table{break-inside:avoid}h2{break-after:avoid}a{color:inherit;"
    "text-decoration:none}}";

void lhd_page_begin(FILE *out, const char *title, const char *subtitle) {
  fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
        "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>",
        out);
  lhd_page_escape(out, title);
  fprintf(out, "</title>\n<style>%s</style>\n</head>\n<body>\n<h1>", style);
  lhd_page_escape(out, title);
  fputs("</h1>\n", out);
  if (subtitle) {
    fputs("<p class=\"sub\">", out);
    lhd_page_escape(out, subtitle);
    fputs("</p>\n", out);
  }
}

void lhd_page_end(FILE *out, const char *footer) {
  fputs("<footer>", out);
  lhd_page_escape(out, footer);
  fputs("</footer>\n</body>\n</html>\n", out);
}

void lhd_page_section(FILE *out, const char *id, const char *title) {
  fputs("<h2 id=\"", out);
  for (const char *s = id ? id : ""; *s; s++)
    if ((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') || (*s >= '0' && *s <= '9') ||
        *s == '-')
      fputc(*s, out);
  fputs("\">", out);
  lhd_page_escape(out, title);
  fputs("</h2>\n", out);
}

void lhd_page_paragraph(FILE *out, const char *fmt, ...) {
  char text[4096];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(text, sizeof text, fmt, ap);
  va_end(ap);
  fputs("<p>", out);
  lhd_page_escape(out, text);
  fputs("</p>\n", out);
}

/* The rounded number with its exact text as title and its origin; plain text otherwise. */
static void number(FILE *out, const char *text, const char *src) {
  char shown[64];
  if (!lhd_page_format_number(text, shown, sizeof shown)) {
    lhd_page_escape(out, text);
    return;
  }
  fputs("<span class=\"num\"", out);
  if (src) {
    fputs(" data-src=\"", out);
    lhd_page_escape(out, src);
    fputc('"', out);
  }
  fputs(" title=\"", out);
  lhd_page_escape(out, text);
  fputs("\">", out);
  lhd_page_escape(out, shown);
  fputs("</span>", out);
}

void lhd_page_number(FILE *out, const char *text, const char *src) { number(out, text, src); }

void lhd_page_table_begin(FILE *out, const char *caption, const char *const *header, size_t n) {
  fputs("<div class=\"tw\"><table>", out);
  if (caption) {
    fputs("<caption>", out);
    lhd_page_escape(out, caption);
    fputs("</caption>", out);
  }
  fputs("\n<thead><tr>", out);
  for (size_t i = 0; i < n; i++) {
    fputs("<th>", out);
    lhd_page_escape(out, header[i]);
    fputs("</th>", out);
  }
  fputs("</tr></thead>\n<tbody>\n", out);
}

void lhd_page_row_begin(FILE *out) { fputs("<tr>", out); }

void lhd_page_cell(FILE *out, const char *text, const char *src) {
  char shown[64];
  int is_number = lhd_page_format_number(text, shown, sizeof shown);
  fputs(is_number ? "<td class=\"n\">" : "<td>", out);
  number(out, text ? text : "", src);
  fputs("</td>", out);
}

void lhd_page_text_cell(FILE *out, const char *text) {
  fputs("<td>", out);
  lhd_page_escape(out, text);
  fputs("</td>", out);
}

void lhd_page_row_end(FILE *out) { fputs("</tr>\n", out); }

void lhd_page_table_end(FILE *out) { fputs("</tbody></table></div>\n", out); }

static void base64(FILE *out, const unsigned char *data, size_t size) {
  static const char digits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  for (size_t i = 0; i < size; i += 3) {
    unsigned v = (unsigned)data[i] << 16;
    if (i + 1 < size) v |= (unsigned)data[i + 1] << 8;
    if (i + 2 < size) v |= data[i + 2];
    fputc(digits[(v >> 18) & 63], out);
    fputc(digits[(v >> 12) & 63], out);
    fputc(i + 1 < size ? digits[(v >> 6) & 63] : '=', out);
    fputc(i + 2 < size ? digits[v & 63] : '=', out);
  }
}

void lhd_page_figure(FILE *out, const unsigned char *png, size_t size, const char *caption,
                     const char *alt, const char *files) {
  fputs("<figure><img alt=\"", out);
  lhd_page_escape(out, alt);
  fputs("\" src=\"data:image/png;base64,", out);
  base64(out, png, size);
  fputs("\"><figcaption>", out);
  lhd_page_escape(out, caption);
  if (files) {
    fputs(" <span class=\"files\">(", out);
    lhd_page_escape(out, files);
    fputs(")</span>", out);
  }
  fputs("</figcaption></figure>\n", out);
}
