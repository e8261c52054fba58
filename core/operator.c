/* The operator population (lhd_operator.h). */
#include "lhd_operator.h"

#include <math.h>
#include <string.h>

#include "lhd_model.h"

const double lhd_operator_default_masses_kg[LHD_OPERATOR_DEFAULT_COUNT] = {55.0, 75.0, 98.0};

int lhd_operator_suspended_mass(const lhd_vehicle *v, const char *suspension, double *kg,
                                lhd_diag *diag) {
  if (!v || !suspension || !kg) return LHD_EINVAL;
  *kg = 0.0;
  lhd_model model;
  int status = lhd_model_assemble(v, 0, &model, diag);
  if (status) return status;
  double force = 0.0;
  for (size_t i = 0; i < v->n_connections; i++)
    if (!strcmp(v->connections[i].param, suspension))
      force += model.static_force[i * LHD_DOF_COUNT + LHD_DOF_Z];
  lhd_model_free(&model);
  *kg = force / v->gravity_m_per_s2;
  return LHD_OK;
}

int lhd_operator_fit(const lhd_vehicle *v, double mass_kg, const char *air_suspension,
                     lhd_vehicle *out, lhd_diag *diag) {
  if (out) memset(out, 0, sizeof *out);
  if (!v || !out) return LHD_EINVAL;
  if (!(mass_kg > 0) || !isfinite(mass_kg)) {
    lhd_diag_set(diag, "an operator's mass must be positive, found %g kg", mass_kg);
    return LHD_EINVAL;
  }
  if (v->seat_body < 0) {
    lhd_diag_set(diag, "the vehicle has no seat body to seat an operator on");
    return LHD_EINVAL;
  }
  if (!(v->seat_operator_mass_kg > 0)) {
    lhd_diag_set(diag, "the vehicle's seat does not say which operator mass its body '%s' "
                       "includes (seat: operator_mass_kg)", v->bodies[v->seat_body].name);
    return LHD_EINVAL;
  }
  const lhd_body *seat = &v->bodies[v->seat_body];
  double delta = mass_kg - v->seat_operator_mass_kg;
  if (!(seat->mass_kg + delta > 0)) {
    lhd_diag_set(diag, "an operator of %g kg leaves seat body '%s' (%g kg with a %g kg "
                       "operator) without mass", mass_kg, seat->name, seat->mass_kg,
                 v->seat_operator_mass_kg);
    return LHD_EINVAL;
  }
  double carried = 0.0;
  int air = air_suspension && air_suspension[0];
  int status = air ? lhd_operator_suspended_mass(v, air_suspension, &carried, diag) : LHD_OK;
  if (!status && air && !(carried > 0)) {
    lhd_diag_set(diag, "air suspension '%s' carries no load", air_suspension);
    status = LHD_EINVAL;
  }
  if (status) return status;
  if ((status = lhd_vehicle_copy(v, out))) return status;
  lhd_body *b = &out->bodies[out->seat_body];
  double scale = (b->mass_kg + delta) / b->mass_kg;
  b->mass_kg += delta;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) b->inertia_kg_m2[i][j] *= scale;
  out->seat_operator_mass_kg = mass_kg;
  if (air) {
    /* the whole change of the seat body's weight goes through the suspension under it */
    double relevel = (carried + delta) / carried;
    if (!(relevel > 0)) {
      lhd_vehicle_free(out);
      lhd_diag_set(diag, "air suspension '%s' (carrying %g kg) cannot carry a %g kg operator",
                   air_suspension, carried, mass_kg);
      return LHD_EINVAL;
    }
    for (size_t i = 0; i < out->n_connections; i++)
      if (!strcmp(out->connections[i].param, air_suspension))
        out->connections[i].k[LHD_DOF_Z] *= relevel;
  }
  return LHD_OK;
}
