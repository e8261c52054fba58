/* cli_timeseries.c - simulate's time-series columns (cli_timeseries.h). */
#include "cli_timeseries.h"

#include "lhd_csv.h"

void cli_timeseries_header(FILE *out, const lhd_vehicle *vehicle,
                           const lhd_simulate_end_stop *stops, size_t n_stops,
                           const lhd_model *model, bool bucket) {
  fputs("t_s,ax_m_per_s2,ay_m_per_s2,az_m_per_s2", out);
  for (size_t e = 0; e < n_stops; e++) {
    const char *name = vehicle->connections[stops[e].connection].name;
    const char *ax = lhd_dof_name(stops[e].axis);
    fprintf(out, ",%s_d%s_m,%s_d%s_stop_force_N", name, ax, name, ax);
  }
  for (size_t p = 0; p < model->n_contacts; p++)
    fprintf(out, ",%s_load_N", vehicle->connections[model->contact_connection[p]].name);
  if (bucket) fputs(",bucket_force_N", out);
}

void cli_timeseries_row(FILE *out, const lhd_simulate_sample *sample, size_t n_stops,
                        size_t n_contacts, bool bucket) {
  lhd_csv_number(out, sample->t_s, 1);
  for (int a = 0; a < 3; a++) lhd_csv_number(out, sample->acc_m_s2[a], 0);
  for (size_t e = 0; e < n_stops; e++) {
    lhd_csv_number(out, sample->travel_m[e], 0);
    lhd_csv_number(out, sample->stop_force_N[e], 0);
  }
  for (size_t p = 0; p < n_contacts; p++) lhd_csv_number(out, sample->tyre_load_N[p], 0);
  if (bucket) lhd_csv_number(out, sample->bucket_force_N, 0);
}

void cli_timeseries_json_units(lhd_json *json) {
  lhd_json_key(json, "units");
  lhd_json_object_begin(json);
  lhd_json_member_string(json, "acceleration", "m/s^2");
  lhd_json_member_string(json, "vdv", "m/s^1.75");
  lhd_json_member_string(json, "time", "s");
  lhd_json_member_string(json, "gravity", "excluded");
  lhd_json_object_end(json);
}
