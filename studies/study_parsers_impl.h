/* study_parsers_impl.h - the parsers of study-file pieces that more than one section reads (a
 * cycle's phases write roads, operating-force multipliers and bucket impacts the way scenarios
 * and the simulation section do). Internal to studies/: not installed. Errors as the YAML
 * reader reports them (yaml_reader_impl.h). */
#ifndef LHD_STUDY_PARSERS_IMPL_H
#define LHD_STUDY_PARSERS_IMPL_H

#include "lhd_road.h"
#include "lhd_simulation_file.h"
#include "lhd_vehicle.h"
#include "yaml_reader_impl.h"

/* The road-model keys n_min, coherence, coherence_cutoff of mapping c into *road (absent keys
 * keep its values). */
int lhd_study_parse_road_model(lhd_yaml_reader *r, const lhd_yaml_cursor *c, lhd_road *road);

/* A road as a scenario writes it (an ISO 8608 class letter, {class: X, ...} or {gd_n0: ...}),
 * the road-model defaults from *defaults; label gets "C" or "custom". */
int lhd_study_parse_road(lhd_yaml_reader *r, const lhd_yaml_cursor *c, const lhd_road *defaults,
                         lhd_road *road, char label[32]);

/* The optional `operating_forces: {NAME: multiplier}` child of c into scale[vehicle order]
 * (1 for forces not named). */
int lhd_study_parse_force_scales(lhd_yaml_reader *r, const lhd_yaml_cursor *c,
                                 const lhd_vehicle *veh, double *scale);

/* A `bucket:` mapping of loading impacts into sp->bucket (and has_bucket, the given flags). */
int lhd_simulation_parse_bucket(lhd_yaml_reader *r, const lhd_yaml_cursor *c,
                                const lhd_vehicle *veh, lhd_simulation_spec *sp);

#endif
