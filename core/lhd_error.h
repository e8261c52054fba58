/* lhd_error.h - status codes shared by every lhdopt module.
 *
 * Fallible functions return int: 0 on success, one of the negative LHD_E* codes below on
 * failure. Outputs go through trailing pointer arguments and are left untouched on failure.
 */
#ifndef LHD_ERROR_H
#define LHD_ERROR_H

#ifdef __cplusplus
extern "C" {
#endif

/* X-macro: symbol, value, message. Values are stable: scripts and bindings may depend on them. */
#define LHD_ERROR_TABLE(X)                                                              \
  X(LHD_OK, 0, "success")                                                               \
  X(LHD_ENOMEM, -1, "out of memory")                                                    \
  X(LHD_EINVAL, -2, "invalid argument")                                                 \
  X(LHD_EIO, -3, "input/output error")                                                  \
  X(LHD_EPARSE, -4, "malformed input file")                                             \
  X(LHD_ESINGULAR, -5, "singular model: a rigid-body motion has no restoring stiffness") \
  X(LHD_EUNSTABLE, -6, "unstable model: negative stiffness eigenvalue or growing mode") \
  X(LHD_ENOTPD, -7, "matrix is not symmetric positive definite")                        \
  X(LHD_ELAPACK, -8, "LAPACK routine failed")                                           \
  X(LHD_ENOTFOUND, -9, "name not found")                                                \
  X(LHD_ERANGE, -10, "value out of range")                                              \
  X(LHD_EINTEGRATOR, -11, "time integrator failed")                                     \
  X(LHD_EOPTIMIZER, -12, "optimizer failed")                                            \
  X(LHD_ENUMERIC, -13, "numerical result is not finite")                                \
  X(LHD_EINTERRUPTED, -14, "interrupted")

enum lhd_status {
#define LHD_ERROR_ENUM(sym, val, msg) sym = (val),
  LHD_ERROR_TABLE(LHD_ERROR_ENUM)
#undef LHD_ERROR_ENUM
};

/* Human-readable message for a status code; never NULL (unknown codes give "unknown error"). */
const char *lhd_strerror(int status);

/* Symbolic name ("LHD_ESINGULAR") of a status code; never NULL. */
const char *lhd_strerror_name(int status);

#ifdef __cplusplus
}
#endif

#endif
