/* motion_class.h - classify a Poincaré section as period-N, quasi-periodic or chaotic
 * (netlist-schema §7 `poincare` and `sweep` class column, physics-spec §6 items 4-5).
 *
 * Pure numerics: the caller passes the once-per-revolution samples (x_k, y_k), k = 0..K-1,
 * taken after the settle window, and the orbit size of the continuous signal. Every length
 * criterion is RELATIVE to that size: with a rotating cage the ball-pass frequency (~3.64 omega)
 * is incommensurate with omega, so a "period-1" section is a tiny closed loop (~1 um on a
 * 0.5 mm orbit), never a point; it classifies as period-1 while its spread is below
 * tol * orbit size. The criteria are derived in docs/postprocessing.md §2:
 *
 *   period-N        smallest N <= max_period whose residue classes k mod N each stay within
 *                   tol * size of their centroid (the spread);
 *   quasi-periodic  not periodic, and the section is a closed curve traversed by a rotation:
 *                   points ordered by angle about their centroid form a smooth polygon
 *                   (roughness L1/L4 <= max_roughness) and the rank along that curve advances
 *                   by a nearly constant step at lags 1..4 (rotation coherence
 *                   R >= min_rotation);
 *   chaotic         otherwise (a cloud, a fractal set, or a curve visited erratically).
 */
#ifndef RD_MOTION_CLASS_H
#define RD_MOTION_CLASS_H

#include <stddef.h>

#define RD_MOTION_MIN_SAMPLES 16 /* below this a period or a curve cannot be told from chance */

/* The class of a steady state that did not meet the settling criterion
 * (analyses/steady.h): its section is a transient's, so no class above is given
 * to it (netlist-schema §9). */
#define RD_MOTION_UNSETTLED "unsettled"

typedef enum { RD_MOTION_PERIODIC, RD_MOTION_QUASI_PERIODIC, RD_MOTION_CHAOTIC } rd_motion_kind;

typedef struct rd_motion_opts {
    double tol;           /* spread tolerance relative to the orbit size, (0, 1) [0.02] */
    unsigned max_period;  /* largest N tried; also limited to K/3 [16] */
    double min_rotation;  /* quasi-periodic needs R >= this, (0, 1) [0.5] */
    double max_roughness; /* quasi-periodic needs L1/L4 <= this, > 1 [2] */
} rd_motion_opts;

typedef struct rd_motion_class {
    rd_motion_kind kind;
    unsigned period;   /* N when periodic (1 = period-1), 0 otherwise */
    char label[24];    /* "period-1", "period-N", "quasi-periodic" or "chaotic" */
    double scale;      /* orbit size used [m] */
    double tolerance;  /* tol * scale [m] */
    double spread;     /* periodic: spread for N; else the whole section's spread (N = 1) [m] */
    double rel_spread; /* spread / scale (0 when scale = 0) */
    double rotation;   /* rotation coherence R in [0, 1] (0 when periodic: not computed) */
    double roughness;  /* polygon decimation ratio L1/L4, ~1 curve, ~4 cloud (0 when periodic) */
    double confidence; /* margin to the deciding threshold(s), in [0, 1], for the log */
    char why[128];     /* reason of an RD_EINVAL / RD_ENOMEM, "" on success */
} rd_motion_class;

/* rd_motion_classify - class of the Poincaré section (x[k], y[k]), k < K.
 *
 * x, y: K >= RD_MOTION_MIN_SAMPLES once-per-revolution samples [m], in revolution order.
 * orbit_size: size of the continuous orbit [m] (e.g. its peak radius over the record window);
 * 0 derives it from the samples as the larger of their largest distance from the origin and
 * half their bounding-box diagonal (fine for an orbit about the bearing centre, too small for a
 * section far from the origin's scale: prefer passing the continuous orbit's size).
 * opts: NULL or zero fields for the defaults. out: filled on success.
 *
 * Returns RD_OK; RD_EINVAL for K too small, a non-finite sample, a negative or non-finite
 * orbit_size, or an option out of range (out->why says which); RD_ENOMEM. An all-zero section
 * (rotor at rest) is period-1 with spread 0. */
int rd_motion_classify(const double *x, const double *y, size_t K, double orbit_size,
                       const rd_motion_opts *opts, rd_motion_class *out);

#endif
