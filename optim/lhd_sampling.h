/* lhd_sampling.h - design-of-experiments point sets on the unit hypercube [0, 1)^d:
 * full factorial grids, Latin hypercube samples (seeded) and Sobol sequences (Joe & Kuo 2008
 * direction numbers, "new-joe-kuo-6.21201", unscrambled, first point 0).
 */
#ifndef LHD_SAMPLING_H
#define LHD_SAMPLING_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define LHD_SOBOL_MAX_DIM 16

/* Full factorial: levels[j] >= 1 equally spaced levels per dimension (1 level: 0.5; L levels:
 * 0, 1/(L-1), ..., 1), the last dimension varying fastest. points: [count x d] row-major,
 * count = prod levels (check with lhd_sampling_factorial_count first). Errors: LHD_EINVAL. */
size_t lhd_sampling_factorial_count(const size_t *levels, size_t d);
int lhd_sampling_factorial(const size_t *levels, size_t d, double *points);

/* Latin hypercube: n points, each 1-D projection has exactly one point in each of the n strata
 * [k/n, (k+1)/n), placed uniformly inside its stratum; seeded (splitmix64). points: [n x d]. */
int lhd_sampling_lhs(size_t n, size_t d, uint64_t seed, double *points);

/* Sobol sequence: points i = skip .. skip + n - 1, d <= LHD_SOBOL_MAX_DIM. points: [n x d].
 * Errors: LHD_EINVAL (d out of range, n + skip >= 2^31). */
int lhd_sampling_sobol(size_t n, size_t d, size_t skip, double *points);

/* Uniform double in [0, 1) from a splitmix64 state (deterministic across platforms). */
double lhd_sampling_uniform(uint64_t *state);

#ifdef __cplusplus
}
#endif

#endif
