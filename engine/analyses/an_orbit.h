/* an_orbit.h - `about: orbit` of the linear analyses (docs/modal.md,
 * netlist-schema §9): at each speed the settled steady orbit by time marching
 * (steady.h), then the describing-function linearisation about it
 * (model/linearise.h: rd_linearise_orbit). */
#ifndef RD_AN_ORBIT_H
#define RD_AN_ORBIT_H

#include "analyses/analysis.h"
#include "analyses/steady.h"
#include "model/linearise.h"

/* The keys `about: orbit` adds (node, settle, record, settle_max, settle_tol,
 * samples_per_rev), for the analyses' key lists. */
#define RD_AN_ORBIT_KEYS "node", "settle", "record", "settle_max", "settle_tol", "samples_per_rev"

typedef struct rd_an_orbit {
    rd_steady_opts st; /* settle/record [rev], settle_max/_tol, samples, node */
    rd_signal *node;   /* the settling criterion's x, y signals (owned) */
    size_t nnode;
} rd_an_orbit;

/* rd_an_orbit_parse - the keys above with w0 the first speed [rad/s] (settle
 * and record in revolutions or seconds, defaults 150 and 10 rev; settle_max,
 * settle_tol as the sweep). Errors into d; RD_OK or RD_EINVAL. */
int rd_an_orbit_parse(const rd_an_env *env, const rd_node *an, double w0, rd_an_orbit *o,
                      rd_diag *d);

/* rd_an_orbit_linearise - lins[i] (nspeeds, caller-allocated, zeroed) = the
 * linear system about the settled orbit at speeds[i] (> 0, ascending; each
 * run continues from the previous speed's end state), the run record in
 * csv (speed, settled, settle_revolutions, settle_change, amplitude,
 * vib_amplitude, mean_x, mean_y, df_blocks, df_fallback) and in rep
 * (about = orbit, unsettled_points, settled, a warning per unsettled speed
 * list). An unsettled orbit is used but flagged. RD_OK or an error code with
 * the reason in rep. */
int rd_an_orbit_linearise(const rd_an_env *env, const rd_node *an, const rd_an_orbit *o,
                          const double *speeds, size_t nspeeds, rd_linear *lins, const char *csv,
                          rd_an_report *rep);

/* rd_an_orbit_free - release o's signals (NULL-safe). */
void rd_an_orbit_free(rd_an_orbit *o);

#endif
