/* units.h - physical quantities: "<number> <unit>" strings with dimension checks.
 *
 * A dimension is the vector of exponents of m, kg, s, A, stored doubled so
 * that half-integer exponents (N/m^1.5) are exact. Angles are dimensionless
 * (rad = 1, deg = pi/180, rev = 2 pi); Hz is a rotational frequency and means
 * rev/s = 2 pi rad/s (netlist-schema §2). Everything converts to SI.
 */
#ifndef RD_UNITS_H
#define RD_UNITS_H

#include <stdbool.h>
#include <stddef.h>

#include "base/diag.h"

typedef struct rd_dim {
    signed char m2, kg2, s2, A2; /* exponents times two */
} rd_dim;

#define RD_DIM2(m2, kg2, s2, A2) ((rd_dim){(m2), (kg2), (s2), (A2)})
#define RD_DIMLESS RD_DIM2(0, 0, 0, 0)
#define RD_LENGTH RD_DIM2(2, 0, 0, 0)
#define RD_MASS RD_DIM2(0, 2, 0, 0)
#define RD_TIME RD_DIM2(0, 0, 2, 0)
#define RD_CURRENT RD_DIM2(0, 0, 0, 2)
#define RD_ANGLE RD_DIMLESS
#define RD_ANG_SPEED RD_DIM2(0, 0, -2, 0)  /* rad/s, 1/s, rpm, Hz */
#define RD_ANG_ACCEL RD_DIM2(0, 0, -4, 0)  /* rad/s^2 */
#define RD_VELOCITY RD_DIM2(2, 0, -2, 0)   /* m/s */
#define RD_ACCEL RD_DIM2(2, 0, -4, 0)      /* m/s^2 */
#define RD_FORCE RD_DIM2(2, 2, -4, 0)      /* N */
#define RD_STIFFNESS RD_DIM2(0, 2, -4, 0)  /* N/m */
#define RD_DAMPING RD_DIM2(0, 2, -2, 0)    /* N*s/m */
#define RD_PRESSURE RD_DIM2(-2, 2, -4, 0)  /* Pa (also E, G) */
#define RD_DENSITY RD_DIM2(-6, 2, 0, 0)    /* kg/m^3 */
#define RD_VISCOSITY RD_DIM2(-2, 2, -2, 0) /* Pa*s */
#define RD_HERTZ_K RD_DIM2(-1, 2, -4, 0)   /* N/m^1.5 */
#define RD_INERTIA RD_DIM2(4, 2, 0, 0)     /* kg*m^2 */
#define RD_FIELD RD_DIM2(-2, 0, 0, 2)      /* A/m */
#define RD_FLUX RD_DIM2(0, 2, -4, -2)      /* T */
#define RD_SHEAR_RATE RD_DIM2(0, 0, -2, 0) /* 1/s */

/* rd_dim_eq - true when both dimensions are the same. */
bool rd_dim_eq(rd_dim a, rd_dim b);

/* rd_dim_name - a readable name of a dimension ("length", "stiffness [N/m]",
 * or "m^-0.5*kg*s^-2" when it has no name); writes into buf, returns buf. */
const char *rd_dim_name(rd_dim d, char *buf, size_t len);

/* The parsers below see only the text; on RD_EINVAL they add one error to d
 * at *at, the place the text was written (d NULL: no message; at NULL:
 * nowhere). */

/* rd_unit_parse - parse a unit expression ("N*s/m", "N/m^1.5", "kA/m", "rpm")
 * into its SI factor and dimension. Returns RD_OK or RD_EINVAL ("empty unit",
 * "unexpected ')' in unit", ...). */
int rd_unit_parse(const char *unit, double *factor, rd_dim *dim, rd_diag *d, const rd_diag_at *at);

/* rd_quantity_parse - parse "<number>" (SI, any dimension accepted as the
 * expected one) or "<number> <unit>" and convert to SI.
 *   text     the scalar as written
 *   expect   the expected dimension
 *   out      SI value on success
 *   is_rev   if not NULL and expect is RD_TIME, "N rev" is accepted and
 *            *is_rev is set true with *out = N revolutions (the caller turns
 *            revolutions into seconds at the analysis speed).
 * Returns RD_OK, or RD_EINVAL with the error "expected <dim>, got \"text\"
 * (why)". Rejects NaN and Inf. */
int rd_quantity_parse(const char *text, rd_dim expect, double *out, bool *is_rev, rd_diag *d,
                      const rd_diag_at *at);

/* rd_quantity_parse_any - parse a quantity of whatever dimension it has
 * (added for netlist parameters, whose dimension is known only where they are
 * used, and for parameter_sweep column headers).
 *   si    the value in SI (may be NULL)
 *   dim   its dimension (RD_DIMLESS for a bare number; may be NULL)
 *   bare  set true when no unit was written (may be NULL)
 * Returns RD_OK, or RD_EINVAL with the error "expected a quantity, got
 * \"text\" (why)". */
int rd_quantity_parse_any(const char *text, double *si, rd_dim *dim, bool *bare, rd_diag *d,
                          const rd_diag_at *at);

/* rd_unit_factor - SI factor of a unit string with a required dimension; used
 * by writers and fluid files (e.g. "kPa" -> 1000). RD_EINVAL on mismatch. */
int rd_unit_factor(const char *unit, rd_dim expect, double *factor);

#endif
