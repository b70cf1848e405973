/* ub_outputs.h - the columns of `unbalance_response` (netlist-schema §9): the
 * output DOFs, the probes (the response along a sensor direction) and the
 * orbit ellipse of every output node (semi-axes, attitude angle, whirl ratio
 * kappa), as solver outputs (rd_unbalance_output) and CSV columns. */
#ifndef RD_UB_OUTPUTS_H
#define RD_UB_OUTPUTS_H

#include <complex.h>
#include <stdio.h>

#include "analyses/analysis.h"
#include "model/signals.h"
#include "solvers/modal.h"

/* One amplitude/phase column pair: an output signal or a probe. */
typedef struct rd_ub_col {
    char name[96]; /* the signal as written, or the probe's name */
    char unit[24];
} rd_ub_col;

/* The orbit ellipse of one node: its x and y amplitudes are solver outputs
 * jx, jy of rd_ub_set.out. */
typedef struct rd_ub_orbit {
    char node[96];
    int jx, jy;
} rd_ub_orbit;

/* The outputs of one analysis: ncol columns (nsig signals, then the probes;
 * out[k] is column k's solver output), then hidden solver outputs up to nout
 * (the other translation of an orbit node, no peak search). */
typedef struct rd_ub_set {
    rd_ub_col *col;
    size_t ncol, nsig;
    rd_unbalance_output *out;
    size_t nout;
    rd_ub_orbit *orb;
    size_t norb;
} rd_ub_set;

/* rd_ub_set_build - the columns for the displacement signals sig[nsig]
 * (checked by the caller) and the `probes:` list of the analysis entry an
 * (may be absent): [{node: NODE, angle: ANGLE, name: NAME}], angle from +x
 * towards +y, name [probeK, K the probe's 1-based index]. Errors go to d at
 * the entry. Returns RD_OK, RD_EINVAL or RD_ENOMEM; free s with
 * rd_ub_set_free also after a failure. */
int rd_ub_set_build(const rd_an_env *env, const rd_node *an, const rd_signal *sig, size_t nsig,
                    rd_ub_set *s, rd_diag *d);

/* rd_ub_set_free - release s's arrays (NULL-safe). */
void rd_ub_set_free(rd_ub_set *s);

/* The 1x orbit of a node with complex amplitudes X, Y (x = Re(X e^{iwt}), y =
 * Re(Y e^{iwt})): semi-axes a >= b >= 0 [m], the attitude (major-axis) angle
 * from +x in (-pi/2, pi/2] [rad] (0 for a circle), and the whirl ratio kappa
 * = +-b/a (+ forward: the orbit turns from +x to +y, with the spin). */
typedef struct rd_ub_ellipse {
    double major, minor, attitude, kappa;
} rd_ub_ellipse;

/* rd_ub_ellipse_of - the ellipse of X, Y by the forward/backward split
 * x + i y = F e^{iwt} + B e^{-iwt}, F = (X + iY)/2, B = conj(X - iY)/2:
 * a = |F| + |B|, b = ||F| - |B||, kappa = (|F| - |B|)/a, attitude
 * (arg F + arg B)/2 (where the two circles align). */
rd_ub_ellipse rd_ub_ellipse_of(double complex X, double complex Y);

/* rd_ub_header - the CSV header after speed: the column pairs, then per orbit
 * node NODE.semi_major[m],NODE.semi_minor[m],NODE.attitude[rad],NODE.kappa. */
void rd_ub_header(const rd_ub_set *s, FILE *fp);

/* rd_ub_row - the values of speed row i of r (a sweep over s->out) in the
 * order of rd_ub_header, each with a leading comma. */
void rd_ub_row(const rd_ub_set *s, const rd_unbalance_result *r, int i, FILE *fp);

#endif
