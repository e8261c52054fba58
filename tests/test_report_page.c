/* The report page writer (reports/lhd_report_page.h): HTML escaping of text and attributes, the
 * rounding of numbers with the exact text kept as title and origin, tables and embedded
 * figures (base64 checked against RFC 4648's examples). Expected texts are written by hand. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "lhd_report_page.h"

typedef struct {
  char *text;
  size_t size;
  FILE *out;
} capture;

static FILE *begin(capture *c) {
  c->text = NULL;
  c->size = 0;
  c->out = open_memstream(&c->text, &c->size);
  assert_non_null(c->out);
  return c->out;
}

static const char *end(capture *c) {
  fclose(c->out);
  return c->text;
}

static void test_escape(void **state) {
  (void)state;
  capture c;
  lhd_page_escape(begin(&c), "a<b & \"c\" > 'd' </script>");
  assert_string_equal(end(&c), "a&lt;b &amp; &quot;c&quot; &gt; &#39;d&#39; &lt;/script&gt;");
  free(c.text);
  lhd_page_escape(begin(&c), NULL);
  lhd_page_escape(c.out, "m/s² ✓");
  assert_string_equal(end(&c), "m/s² ✓"); /* UTF-8 passes through */
  free(c.text);
}

static void check_format(const char *text, const char *expected, int is_number) {
  char buf[64];
  assert_int_equal(lhd_page_format_number(text, buf, sizeof buf), is_number);
  assert_string_equal(buf, expected);
}

static void test_format_number(void **state) {
  (void)state;
  check_format("0.8745166825617237", "0.8745", 1);
  check_format("15476", "15476", 1);             /* an integer as written */
  check_format("7", "7", 1);
  check_format("-442150", "-442150", 1);
  check_format("15476.3", "15476", 1);           /* the integer part is never cut */
  check_format("820.0", "820.0", 1);
  check_format("2999999.999999964", "3000000", 1);
  check_format("12.104797357397791", "12.10", 1);
  check_format("-0.01940754594272325", "-0.01941", 1);
  check_format("0.001", "0.001000", 1);
  check_format("1.6709897354694192e-13", "1.671e-13", 1);
  check_format("12345678", "1.235e+07", 1);
  check_format("0", "0", 1);
  check_format("-0.0", "0", 1);
  check_format("x", "x", 0);
  check_format("", "", 0);
  check_format("nan", "nan", 0);
  check_format("inf", "inf", 0);
  check_format("12abc", "12abc", 0);
  char small[4];
  assert_int_equal(lhd_page_format_number("0.8745166825617237", small, sizeof small), 1);
  assert_string_equal(small, "0.8"); /* truncated, terminated */
}

static void test_number_and_cells(void **state) {
  (void)state;
  capture c;
  FILE *out = begin(&c);
  lhd_page_number(out, "0.8745166825617237", "summary.json:/a8_m_per_s2");
  lhd_page_number(out, "x & y", NULL);
  assert_string_equal(end(&c),
                      "<span class=\"num\" data-src=\"summary.json:/a8_m_per_s2\" "
                      "title=\"0.8745166825617237\">0.8745</span>x &amp; y");
  free(c.text);
  static const char *const header[] = {"name", "value <unit>"};
  out = begin(&c);
  lhd_page_table_begin(out, "t & u", header, 2);
  lhd_page_row_begin(out);
  lhd_page_cell(out, "seat \"kz\"", NULL);
  lhd_page_cell(out, "1e-05", "a.csv:1:v");
  lhd_page_row_end(out);
  lhd_page_table_end(out);
  assert_string_equal(end(&c),
                      "<div class=\"tw\"><table><caption>t &amp; u</caption>\n"
                      "<thead><tr><th>name</th><th>value &lt;unit&gt;</th></tr></thead>\n"
                      "<tbody>\n"
                      "<tr><td>seat &quot;kz&quot;</td><td class=\"n\"><span class=\"num\" "
                      "data-src=\"a.csv:1:v\" title=\"1e-05\">1.000e-05</span></td></tr>\n"
                      "</tbody></table></div>\n");
  free(c.text);
}

static void test_figure_base64(void **state) {
  (void)state;
  /* RFC 4648 section 10: "foob" -> Zm9vYg==, "fooba" -> Zm9vYmE=, "foobar" -> Zm9vYmFy */
  static const char *const plain[] = {"f", "foob", "fooba", "foobar"};
  static const char *const coded[] = {"Zg==", "Zm9vYg==", "Zm9vYmE=", "Zm9vYmFy"};
  for (int i = 0; i < 4; i++) {
    capture c;
    lhd_page_figure(begin(&c), (const unsigned char *)plain[i], strlen(plain[i]), "A <b>",
                    "alt \"x\"", NULL);
    char expected[256];
    snprintf(expected, sizeof expected,
             "<figure><img alt=\"alt &quot;x&quot;\" src=\"data:image/png;base64,%s\">"
             "<figcaption>A &lt;b&gt;</figcaption></figure>\n",
             coded[i]);
    assert_string_equal(end(&c), expected);
    free(c.text);
  }
}

static void test_page_frame(void **state) {
  (void)state;
  capture c;
  FILE *out = begin(&c);
  lhd_page_begin(out, "R & D", "sub <1>");
  lhd_page_section(out, "a b<c>-1", "S");
  lhd_page_paragraph(out, "%d < %s", 3, "4");
  lhd_page_end(out, "end");
  const char *page = end(&c);
  assert_non_null(strstr(page, "<!DOCTYPE html>"));
  assert_non_null(strstr(page, "<title>R &amp; D</title>"));
  assert_non_null(strstr(page, "name=\"viewport\""));
  assert_non_null(strstr(page, "max-width:100%"));   /* images shrink to the screen */
  assert_non_null(strstr(page, "@media print"));
  assert_non_null(strstr(page, "<p class=\"sub\">sub &lt;1&gt;</p>"));
  assert_non_null(strstr(page, "<h2 id=\"abc-1\">S</h2>"));
  assert_non_null(strstr(page, "<p>3 &lt; 4</p>"));
  assert_non_null(strstr(page, "<footer>end</footer>\n</body>\n</html>\n"));
  assert_null(strstr(page, "<script"));
  assert_null(strstr(page, "http"));
  free(c.text);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_escape),          cmocka_unit_test(test_format_number),
      cmocka_unit_test(test_number_and_cells), cmocka_unit_test(test_figure_base64),
      cmocka_unit_test(test_page_frame),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
