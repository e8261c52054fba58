/* lhd_csv.h - CSV cells as every lhdopt CSV has them: '.' decimal, round-trip precision, and an
 * empty cell (never "nan") for a value that could not be computed.
 */
#ifndef LHD_CSV_H
#define LHD_CSV_H

#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Write one numeric cell, preceded by a comma unless it is the first cell of the row. */
void lhd_csv_number(FILE *out, double value, int first_in_row);

/* Write one text cell, quoted only when it contains a comma, quote or newline. */
void lhd_csv_text(FILE *out, const char *value, int first_in_row);

#ifdef __cplusplus
}
#endif

#endif
