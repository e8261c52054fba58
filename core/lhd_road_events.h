/* lhd_road_events.h - a road read along the path of a working cycle: the synthesized ISO 8608
 * profile (lhd_profile.h) scaled piecewise along the path (each phase's roughness), plus
 * discrete obstacles (potholes, rocks) on the left, right or both tracks, seen by every road
 * contact at its own path position (docs/simulation.md, "Cycles").
 *
 * Path coordinates: x is the distance travelled by the leading road contact since the start of
 * the cycle (m); a contact d metres behind it is at x - d. The machine moves at the phase's
 * speed v, so a contact's input is u(x(t)) and u' = v du/dx (v = 0: standing, u' = 0).
 *
 * Obstacles (height h, negative for a pothole, length L, leading edge at x0; xi = x - x0):
 *  - half_sine: z = h sin(pi xi / L) for 0 <= xi <= L (slope jumps at both edges);
 *  - ramp: straight flanks, z = 2 h xi / L up to the crest at L / 2, then down to 0 at L
 *    (an edge-on rock, or a pothole with straight walls).
 * A point contact follows the obstacle exactly; a real tyre envelops obstacles shorter than its
 * contact patch (about 0.5 m on a 26.5R25), so short obstacles are harsher here than on a tyre.
 * Roughness changes between phases ramp linearly over LHD_ROAD_SCALE_TRANSITION_M of path, so
 * the displacement stays continuous.
 */
#ifndef LHD_ROAD_EVENTS_H
#define LHD_ROAD_EVENTS_H

#include <stddef.h>
#include <stdint.h>

#include "lhd_model.h"
#include "lhd_profile.h"
#include "lhd_vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LHD_ROAD_SCALE_TRANSITION_M 2.0 /* m of path over which a roughness change ramps in */

enum lhd_road_obstacle_shape { LHD_OBSTACLE_HALF_SINE = 0, LHD_OBSTACLE_RAMP };
enum lhd_road_obstacle_track { LHD_OBSTACLE_BOTH = 0, LHD_OBSTACLE_LEFT, LHD_OBSTACLE_RIGHT };
enum lhd_road_spacing { LHD_SPACING_FIXED = 0, LHD_SPACING_UNIFORM, LHD_SPACING_EXPONENTIAL };

typedef struct {
  enum lhd_road_obstacle_shape shape;
  double height_m;             /* crest height, m (negative: a pothole), non-zero */
  double length_m;             /* length along the path, m, > 0 */
  enum lhd_road_obstacle_track track; /* both: every contact; left/right: that track's contacts
                                         (centre contacts see only `both`) */
  double x_m;                  /* path position of the leading edge, m */
} lhd_road_obstacle;

/* Height z (m) and slope dz/dx (1) of an obstacle at path position x_m (0 outside it). The
 * slope at an edge is the inside one. Either output may be NULL. */
void lhd_road_obstacle_eval(const lhd_road_obstacle *obstacle, double x_m, double *z_m,
                            double *slope);

#define LHD_ROAD_EVENTS_MAX 1000000u /* positions one event set may place */

/* Positions along [0, length_m) drawn with a spacing distribution of mean gap mean_m (fixed:
 * mean, 2 mean, ...; uniform: gaps uniform in (0, 2 mean); exponential: gaps -mean ln U, a
 * Poisson process) from `seed` and `stream` (independent streams per event set), the first at
 * one gap from 0; only positions below length_m - clear_m are kept (an obstacle ends on its
 * path). *out is malloc'd (NULL when none), *n its count. Errors: LHD_EINVAL (mean not > 0,
 * length or clear negative or not finite), LHD_ENOMEM, LHD_ERANGE (more than LHD_ROAD_EVENTS_MAX
 * positions). */
int lhd_road_spacing_place(enum lhd_road_spacing distribution, double mean_m, double length_m,
                           double clear_m, uint64_t seed, uint64_t stream, double **out,
                           size_t *n);

/* A segment of the path with its roughness factor (the amplitude of the shared profile). */
typedef struct {
  double x_begin_m;            /* where the segment starts, m (segments in order, contiguous) */
  double scale;                /* amplitude factor of the profile, >= 0 */
} lhd_road_segment;

typedef struct lhd_path_road lhd_path_road;

/* A road along the path for the road contacts of `model` (positions and tracks from `vehicle`):
 * `profile` (may be NULL: flat) scaled by segments[] (n_segments >= 1; the first applies before
 * x_begin of the second, each later one ramps in over LHD_ROAD_SCALE_TRANSITION_M from its
 * x_begin), plus obstacles[] (copied). Errors: LHD_EINVAL (NULL, no contacts or segments, bad
 * obstacle), LHD_ENOMEM. */
int lhd_path_road_create(const lhd_profile *profile, const lhd_vehicle *vehicle,
                         const lhd_model *model, const lhd_road_segment *segments,
                         size_t n_segments, const lhd_road_obstacle *obstacles,
                         size_t n_obstacles, lhd_path_road **out);

void lhd_path_road_destroy(lhd_path_road *road);

/* Displacement u_m[p] (m) and velocity udot_m_s[p] (m/s) of every contact when the leading
 * contact is at x_lead_m moving at speed_m_s (>= 0). udot_m_s may be NULL. */
void lhd_path_road_eval(const lhd_path_road *road, double x_lead_m, double speed_m_s,
                        double *u_m, double *udot_m_s);

/* The path positions of the leading contact in [x_from_m, x_to_m] at which some contact meets a
 * kink of its input (an obstacle's edges and crest, a roughness ramp's ends), sorted, into a
 * malloc'd *out (NULL when none) of *n entries. Errors: LHD_EINVAL, LHD_ENOMEM. */
int lhd_path_road_kinks(const lhd_path_road *road, double x_from_m, double x_to_m, double **out,
                        size_t *n);

/* Distance of contact p behind the leading contact, m (0 for p out of range). */
double lhd_path_road_offset(const lhd_path_road *road, size_t p);

#ifdef __cplusplus
}
#endif

#endif
