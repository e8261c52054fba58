/* lhd_weighting.h - ISO 2631-1 / ISO 8041 frequency weightings Wk, Wd, Wf, Wc, We, Wj and the
 * BS 6841 / ISO 2631-4 weighting Wb: analog transfer functions (for frequency-domain and
 * state-space evaluation) and streaming digital filters (for sampled signals).
 *
 * Analog definition (ISO 2631-1 Annex A, ISO 8041 Table 3.1; docs/architecture.md), s in rad/s:
 *   H = Hh Hl Ht Hs
 *   Hh = 1 / (1 + sqrt2 w1/s + (w1/s)^2)                 high pass, band limit f1
 *   Hl = 1 / (1 + sqrt2 s/w2 + (s/w2)^2)                 low pass, band limit f2
 *   Ht = K (1 + s/w3) / (1 + s/(Q4 w4) + (s/w4)^2)       acceleration-velocity transition
 *   Hs = (w5/w6)^2 (1 + s/(Q5 w5) + (s/w5)^2) / (1 + s/(Q6 w6) + (s/w6)^2)   upward step
 * with wi = 2 pi fi; an infinite parameter drops its factor (f3 = inf: numerator 1; f4 = inf: no
 * Ht at all; f5 = inf: no Hs).
 *
 * Digital filters (see lhd_weighting_filter_create): one biquad per analog section; poles by the
 * matched-z transform (z = exp(s T), exact pole positions), numerator by a magnitude fit of each
 * section over [f2/1000, f2] (DC gain exact, relative least squares on |B|^2 in Vicanek's
 * parametrisation, then a real spectral factor). Plain bilinear at 500 Hz is 7 % low at 63 Hz
 * (frequency warping), prewarped bilinear 3 %; this design is within 0.07 % over 0.5-80 Hz at
 * 500 Hz for the whole-body weightings, within 1.5 % at the minimum rate 2.5 f2 (250 Hz) and
 * 2.2 % for Wf at its own minimum (1.575 Hz). Phase: the analog phase plus a constant lead of
 * 0.6-1.7 samples (a pure time shift, which changes no metric), residual < 1 degree at 500 Hz.
 * Above f2 the digital magnitude falls off more slowly than the analog one (up to 1.75 times the
 * analog value near the Nyquist frequency, where |W| < 0.01 for Wk).
 */
#ifndef LHD_WEIGHTING_H
#define LHD_WEIGHTING_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

enum lhd_weighting {
  LHD_WEIGHTING_WK = 0, /* z, seated/standing/recumbent: health, comfort, perception */
  LHD_WEIGHTING_WD,     /* x and y (horizontal), seated/standing/recumbent */
  LHD_WEIGHTING_WF,     /* vertical, motion sickness (0.1-0.5 Hz) */
  LHD_WEIGHTING_WC,     /* x, seat back */
  LHD_WEIGHTING_WE,     /* rotational (roll, pitch, yaw) */
  LHD_WEIGHTING_WJ,     /* x, under the head of a recumbent person */
  LHD_WEIGHTING_WB,     /* z, BS 6841 / ISO 2631-4 (rail) */
  LHD_WEIGHTING_COUNT
};

/* Parameters of ISO 8041 Table 3.1 (docs/architecture.md). Frequencies in Hz; INFINITY drops a factor. */
typedef struct {
  double f1_hz;  /* high-pass band limit */
  double f2_hz;  /* low-pass band limit */
  double f3_hz;  /* a-v transition zero */
  double f4_hz;  /* a-v transition pole pair */
  double q4;     /* its quality factor */
  double f5_hz;  /* upward-step zero pair */
  double q5;
  double f6_hz;  /* upward-step pole pair */
  double q6;
  double gain;   /* K, dimensionless */
} lhd_weighting_params;

/* One analog second-order section H(s) = (b[0] s^2 + b[1] s + b[2]) / (a[0] s^2 + a[1] s + a[2]),
 * s in rad/s, a[0] = 1 (monic denominator), real coefficients. */
typedef struct {
  double b[3];
  double a[3];
} lhd_sbiquad;

/* One digital second-order section H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2). */
typedef struct {
  double b0, b1, b2, a1, a2;
} lhd_zbiquad;

/* The most sections any weighting has (Hh, Hl, Ht, Hs). */
#define LHD_WEIGHTING_MAX_SECTIONS 4

/* Short name "Wk", "Wd", ...; "?" for a value outside the enum. Static storage, never NULL. */
const char *lhd_weighting_name(enum lhd_weighting w);

/* Parse a name: "Wk" or "k" (case-insensitive). Errors: LHD_EINVAL (NULL or unknown name). */
int lhd_weighting_parse(const char *name, enum lhd_weighting *out);

/* Copy the parameters of weighting w into *out. Errors: LHD_EINVAL (w out of range, out NULL). */
int lhd_weighting_get_params(enum lhd_weighting w, lhd_weighting_params *out);

/* The analog transfer function as second-order sections in s (rad/s), in the order Hh, Hl, Ht,
 * Hs (absent factors omitted; the gain K is folded into the Hl numerator). The product of the
 * sections is exactly H(s). sections must hold LHD_WEIGHTING_MAX_SECTIONS; *count receives the
 * number written (3 or 4). Denominators are monic and Hurwitz, so the sections can be appended as
 * states of a state-space model (controllable canonical form of each biquad).
 * Errors: LHD_EINVAL (w out of range, NULL pointers). */
int lhd_weighting_analog_sections(enum lhd_weighting w, lhd_sbiquad *sections, size_t *count);

/* Complex analog response H(j 2 pi f) at frequency f_hz (Hz, any finite value; H(-f) is the
 * conjugate of H(f)). Magnitude = hypot(re, im), phase = atan2(im, re). Cheap: a few dozen
 * floating-point operations, no allocation. Errors: LHD_EINVAL (w out of range, f_hz not finite,
 * NULL outputs); outputs untouched on failure. */
int lhd_weighting_response(enum lhd_weighting w, double f_hz, double *re, double *im);

/* |H(j 2 pi f)|; NaN on invalid arguments. */
double lhd_weighting_magnitude(enum lhd_weighting w, double f_hz);

/* Minimum sample rate (Hz) the digital filter accepts: 2.5 f2, i.e. the upper band limit f2 stays
 * below 0.4 times the rate (250 Hz for Wk, Wd, Wc, We, Wj, Wb; 1.575 Hz for Wf). Below it the
 * band-limiting low pass cannot be represented. NaN for w out of range. */
double lhd_weighting_min_rate(enum lhd_weighting w);

/* Maximum sample rate (Hz): 1e4 f2 (1 MHz for Wk, Wd, Wc, We, Wj, Wb; 6.3 kHz for Wf). Up to it
 * the magnitude error stays below 2e-5 above the design's own error; beyond it the poles crowd
 * z = 1 and rounding in the coefficients grows (0.25 % at 1e5 f2 for Wk). Decimate faster data. */
double lhd_weighting_max_rate(enum lhd_weighting w);

/* Streaming digital weighting filter for a signal sampled at a fixed rate. Opaque; owns its
 * coefficients and state (no other memory). */
typedef struct lhd_weighting_filter lhd_weighting_filter;

/* Create a filter for weighting w at rate_hz samples/s. On success *out owns a new filter (free
 * with lhd_weighting_filter_destroy). The filter starts "unprimed": the first sample it sees sets
 * the state to the steady state of a constant input equal to that sample, so a DC offset (gravity
 * on a z accelerometer) causes no start-up transient.
 * Errors: LHD_EINVAL (w out of range, rate not finite and > 0, out NULL), LHD_ERANGE (rate below
 * lhd_weighting_min_rate or above lhd_weighting_max_rate), LHD_ENOMEM, LHD_ENUMERIC (the
 * design found no real numerator; does not happen for the built-in weightings within the rate
 * range, which the tests sweep). *out untouched on error. */
int lhd_weighting_filter_create(enum lhd_weighting w, double rate_hz, lhd_weighting_filter **out);

/* Free a filter; NULL is a no-op. */
void lhd_weighting_filter_destroy(lhd_weighting_filter *filter);

/* Forget the signal history: the next sample primes the state again. */
void lhd_weighting_filter_reset(lhd_weighting_filter *filter);

/* Filter n samples (m/s^2 or any unit; the output has the same unit). in and out may be the same
 * array (in place) but must not otherwise overlap. Blocks may have any length, including 0; the
 * output does not depend on how the signal is split into blocks.
 * Errors: LHD_EINVAL (NULL filter or arrays with n > 0, a non-finite input sample; then neither
 * the state nor out is changed). */
int lhd_weighting_filter_process(lhd_weighting_filter *filter, const double *in, double *out,
                                 size_t n);

/* Sample rate of the filter, Hz. */
double lhd_weighting_filter_rate(const lhd_weighting_filter *filter);

/* Complex response of the digital filter at f_hz (|f| < rate/2), i.e. the product of its sections
 * at z = exp(j 2 pi f / rate). Errors: LHD_EINVAL (NULL, non-finite f); outputs untouched. */
int lhd_weighting_filter_response(const lhd_weighting_filter *filter, double f_hz, double *re,
                                  double *im);

/* Copy the digital sections (at most LHD_WEIGHTING_MAX_SECTIONS) and their count.
 * Errors: LHD_EINVAL (NULL pointers). */
int lhd_weighting_filter_sections(const lhd_weighting_filter *filter, lhd_zbiquad *sections,
                                  size_t *count);

#ifdef __cplusplus
}
#endif

#endif
