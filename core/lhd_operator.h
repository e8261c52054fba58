/* lhd_operator.h - the operator population: who sits on the seat. The seat body of a vehicle
 * file lumps the seat's suspended parts with one operator (lhd_vehicle.seat_operator_mass_kg);
 * a population is a set of operator body masses with their shares of the work, and every seat
 * design is judged for each of them, because a seat tuned for one seated mass is detuned for the
 * others: a mechanical spring keeps its rate (a lighter operator rides a stiffer, less damped
 * seat), an air spring re-levels (its rate follows the mass, its natural frequency stays).
 *
 * The seated mass follows the operator's body mass one to one: the share the feet carry (about a
 * quarter, ISO 5982) is left in the seat body, so the spread of seated masses is overstated by
 * about that much - on the safe side for a travel or tuning check.
 */
#ifndef LHD_OPERATOR_H
#define LHD_OPERATOR_H

#include <stddef.h>

#include "lhd_error.h"
#include "lhd_vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Most operators in a population. */
#define LHD_OPERATORS_MAX 8

/* The default population: the light and heavy operators of ISO 7096's seat test (55 and 98 kg)
 * and a 75 kg operator between them, equal shares. */
#define LHD_OPERATOR_DEFAULT_COUNT 3
extern const double lhd_operator_default_masses_kg[LHD_OPERATOR_DEFAULT_COUNT];

typedef struct {
  double mass_kg;               /* the operator's body mass, kg (> 0) */
  double weight;                /* share of the population (or of the shifts) this operator
                                   stands for, > 0; normalized over the population */
} lhd_operator;

/* How a design's objectives combine over the population: the worst operator's value (every
 * operator protected: the default), or the weighted mean. Constraints always hold for every
 * operator. */
enum lhd_operator_objective { LHD_OPERATORS_WORST, LHD_OPERATORS_WEIGHTED };

typedef struct {
  lhd_operator operators[LHD_OPERATORS_MAX];
  size_t n;                     /* 0: no population - the vehicle as written (its own operator) */
  enum lhd_operator_objective objective;
} lhd_operator_population;

/* The mass that the connections with parameter prefix `suspension` carry in load case 0: their
 * static vertical load over g, kg. Errors: those of lhd_model_assemble (diag says why). */
int lhd_operator_suspended_mass(const lhd_vehicle *vehicle, const char *suspension, double *kg,
                                lhd_diag *diag);

/* The vehicle (a deep copy in *out, zeroed first) carrying an operator of body mass `mass_kg`
 * instead of the one its seat body includes: the seat body's mass changes by the difference
 * (its inertia, if it has rotations, scales with the mass). When `air_suspension` names a
 * connection parameter prefix (NULL or "": none), that suspension is an air spring that
 * re-levels: its vertical rate scales with the mass it carries (same natural frequency); its
 * damper is passive and stays. Free with lhd_vehicle_free.
 * Errors: LHD_EINVAL (no seat body, the vehicle's seat gives no operator mass, a mass that
 * leaves the seat body without mass, an air suspension that carries no load; diag says which),
 * LHD_ENOMEM, and those of lhd_operator_suspended_mass. */
int lhd_operator_fit(const lhd_vehicle *vehicle, double mass_kg, const char *air_suspension,
                     lhd_vehicle *out, lhd_diag *diag);

#ifdef __cplusplus
}
#endif

#endif
