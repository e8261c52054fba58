/* cli_timeseries.h - the columns of simulate's timeseries.csv, shared by a scenario run and a
 * cycle run (docs/simulation.md): t_s, the seat-pad accelerations, each end-stop's travel and
 * force, each road contact's load and, with bucket impacts, the bucket force. A cycle adds its
 * phase column after them. */
#ifndef LHD_CLI_TIMESERIES_H
#define LHD_CLI_TIMESERIES_H

#include <stdbool.h>
#include <stdio.h>

#include "lhd_json.h"
#include "lhd_model.h"
#include "lhd_simulate.h"
#include "lhd_vehicle.h"

/* The header's columns, without the line end. */
void cli_timeseries_header(FILE *out, const lhd_vehicle *vehicle,
                           const lhd_simulate_end_stop *stops, size_t n_stops,
                           const lhd_model *model, bool bucket);

/* One sample's cells in the header's order, without the line end. */
void cli_timeseries_row(FILE *out, const lhd_simulate_sample *sample, size_t n_stops,
                        size_t n_contacts, bool bucket);

/* The "units" member of simulate's metrics.json (the time series' units; gravity excluded). */
void cli_timeseries_json_units(lhd_json *json);

#endif
