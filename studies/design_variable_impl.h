/* design_variable_impl.h - reading one design variable `{param, lower, upper, scale}` of a study
 * file, shared by the sections that vary named parameters (design, doe, sensitivity,
 * calibration). Internal to the studies library.
 */
#ifndef LHD_DESIGN_VARIABLE_IMPL_H
#define LHD_DESIGN_VARIABLE_IMPL_H

#include "lhd_design_problem.h"
#include "lhd_ensemble.h"
#include "lhd_vehicle.h"
#include "yaml_reader_impl.h"

/* Parse the mapping at c into *var (its column is not named): the parameter must exist on the
 * vehicle or be a study-level one of `ensemble`; lower < upper; a study-level speed or scale
 * needs a positive lower bound; the scale defaults to log for vehicle parameters (they span
 * decades) and linear for study-level ones; a log scale needs a positive lower bound.
 * Errors: LHD_EPARSE (located message through the reader). */
int lhd_yaml_design_variable(lhd_yaml_reader *r, const lhd_yaml_cursor *c,
                             const lhd_vehicle *vehicle, const lhd_ensemble *ensemble,
                             lhd_design_variable *var);

#endif
