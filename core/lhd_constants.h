/* lhd_constants.h - mathematical and physical constants shared by the modules (C11 has no M_PI). */
#ifndef LHD_CONSTANTS_H
#define LHD_CONSTANTS_H

#ifdef __cplusplus
extern "C" {
#endif

#define LHD_PI 3.14159265358979323846
#define LHD_STANDARD_GRAVITY_M_PER_S2 9.80665 /* CGPM 1901 standard acceleration of gravity */

#ifdef __cplusplus
}
#endif

#endif
