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

/* The named dimensions, each defined once, in two spellings:
 *   RD_DIMI_X  a brace initialiser, for static tables (rd_param_spec.dim): ISO
 *              C (-Wpedantic) accepts no compound literal in a static
 *              initialiser;
 *   RD_X       the same as an rd_dim value (a compound literal), for code.
 * RD_DIMI()/RD_DIM2() spell any other dimension the same two ways. */
#define RD_DIMI(m2, kg2, s2, A2)                                                                   \
    {                                                                                              \
        (m2), (kg2), (s2), (A2)                                                                    \
    }
#define RD_DIM2(m2, kg2, s2, A2) ((rd_dim)RD_DIMI(m2, kg2, s2, A2))

#define RD_DIMI_DIMLESS RD_DIMI(0, 0, 0, 0)
#define RD_DIMI_LENGTH RD_DIMI(2, 0, 0, 0)      /* m */
#define RD_DIMI_MASS RD_DIMI(0, 2, 0, 0)        /* kg */
#define RD_DIMI_TIME RD_DIMI(0, 0, 2, 0)        /* s */
#define RD_DIMI_CURRENT RD_DIMI(0, 0, 0, 2)     /* A */
#define RD_DIMI_ANGLE RD_DIMI_DIMLESS           /* rad */
#define RD_DIMI_ANG_SPEED RD_DIMI(0, 0, -2, 0)  /* rad/s, 1/s, rpm, Hz */
#define RD_DIMI_ANG_ACCEL RD_DIMI(0, 0, -4, 0)  /* rad/s^2 */
#define RD_DIMI_VELOCITY RD_DIMI(2, 0, -2, 0)   /* m/s */
#define RD_DIMI_ACCEL RD_DIMI(2, 0, -4, 0)      /* m/s^2 */
#define RD_DIMI_FORCE RD_DIMI(2, 2, -4, 0)      /* N */
#define RD_DIMI_STIFFNESS RD_DIMI(0, 2, -4, 0)  /* N/m */
#define RD_DIMI_DAMPING RD_DIMI(0, 2, -2, 0)    /* N*s/m */
#define RD_DIMI_PRESSURE RD_DIMI(-2, 2, -4, 0)  /* Pa (also E, G) */
#define RD_DIMI_DENSITY RD_DIMI(-6, 2, 0, 0)    /* kg/m^3 */
#define RD_DIMI_VISCOSITY RD_DIMI(-2, 2, -2, 0) /* Pa*s */
#define RD_DIMI_HERTZ_K RD_DIMI(-1, 2, -4, 0)   /* N/m^1.5 */
#define RD_DIMI_INERTIA RD_DIMI(4, 2, 0, 0)     /* kg*m^2 */
#define RD_DIMI_FIELD RD_DIMI(-2, 0, 0, 2)      /* A/m */
#define RD_DIMI_FLUX RD_DIMI(0, 2, -4, -2)      /* T */
#define RD_DIMI_SHEAR_RATE RD_DIMI(0, 0, -2, 0) /* 1/s */

#define RD_DIMLESS ((rd_dim)RD_DIMI_DIMLESS)
#define RD_LENGTH ((rd_dim)RD_DIMI_LENGTH)
#define RD_MASS ((rd_dim)RD_DIMI_MASS)
#define RD_TIME ((rd_dim)RD_DIMI_TIME)
#define RD_CURRENT ((rd_dim)RD_DIMI_CURRENT)
#define RD_ANGLE ((rd_dim)RD_DIMI_ANGLE)
#define RD_ANG_SPEED ((rd_dim)RD_DIMI_ANG_SPEED)
#define RD_ANG_ACCEL ((rd_dim)RD_DIMI_ANG_ACCEL)
#define RD_VELOCITY ((rd_dim)RD_DIMI_VELOCITY)
#define RD_ACCEL ((rd_dim)RD_DIMI_ACCEL)
#define RD_FORCE ((rd_dim)RD_DIMI_FORCE)
#define RD_STIFFNESS ((rd_dim)RD_DIMI_STIFFNESS)
#define RD_DAMPING ((rd_dim)RD_DIMI_DAMPING)
#define RD_PRESSURE ((rd_dim)RD_DIMI_PRESSURE)
#define RD_DENSITY ((rd_dim)RD_DIMI_DENSITY)
#define RD_VISCOSITY ((rd_dim)RD_DIMI_VISCOSITY)
#define RD_HERTZ_K ((rd_dim)RD_DIMI_HERTZ_K)
#define RD_INERTIA ((rd_dim)RD_DIMI_INERTIA)
#define RD_FIELD ((rd_dim)RD_DIMI_FIELD)
#define RD_FLUX ((rd_dim)RD_DIMI_FLUX)
#define RD_SHEAR_RATE ((rd_dim)RD_DIMI_SHEAR_RATE)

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
