/* shooting.h - the shooting core of the periodic-orbit analyses (`periodic`,
 * `continuation`, `stability_map`; docs/periodic.md §1-2). Analyses-internal:
 * not installed, not part of librotordyn's public API.
 *
 * A shooting object fixes a model (built from its parameter values), a
 * constant speed omega with the phase (t0, phi0) at which the orbit starts,
 * and the period T = k 2 pi / omega. Its shooting unknowns are the indices
 * idx[0..ns) into the model's y (2N) of the differential components outside
 * the free subsystems. All matrices and residuals are in the scaled
 * coordinates u_i = y_idx[i] / s_idx[i], s the size of each component over
 * the last orbit (rd_shoot_update_scale), so that one tolerance fits
 * displacements and velocities alike.
 *
 * Lifecycle: rd_shoot_create -> rd_shoot_unknowns -> rd_shoot_newton /
 * rd_shoot_flow / rd_shoot_monodromy / rd_shoot_multipliers (any number of
 * times; rd_shoot_set_speed and a new sh->m of the same size in between) ->
 * rd_shoot_free(&sh). The object borrows the model.
 */
#ifndef RD_SHOOTING_H
#define RD_SHOOTING_H

#include <stdbool.h>
#include <stddef.h>

#include "analyses/analysis.h"
#include "model/rotor_sim.h"

typedef struct rd_shoot rd_shoot;

/* The monodromy provider: how dPhi_T/dy0 is obtained.
 *
 * Gets: sh (its m, sp, T, n, ns, idx and the scale s as they are at the
 * call), user (sh->mono_user), y0 (n values: the full start state, SI, at
 * time sh->sp.t0 and spin angle sh->sp.phi0) and yT = Phi_T(y0) (n values,
 * from rd_shoot_flow of the same sh, model and speed).
 * Returns in Mo (ns x ns, row-major) the scaled reduced monodromy
 *     Mo[r ns + c] = dPhi_T,idx[r] / dy0_idx[c] * s[idx[c]] / s[idx[r]],
 * the derivative taken with the components of y0 outside idx held fixed and
 * the algebraic ones made consistent at the start, as rd_shoot_flow does
 * (IDACalcIC); the eigenvalues of Mo are the Floquet multipliers.
 * err: NULL for a Newton matrix (an approximation good to O(sqrt(rtol)) is
 * enough); otherwise the provider returns its most accurate matrix and
 * writes into *err a bound on its error, max over columns of the Euclidean
 * norm of the column's error (scaled), which by Bauer-Fike bounds the
 * multiplier error times the eigenvector condition number. The BDF error of
 * the flow itself (RD_SHOOT_BDF_TOL rtol, docs/periodic.md §2) is added by the caller.
 * Returns RD_OK or an error code (set sh->err, owned by sh, when it is NULL,
 * to say why). The provider may call rd_shoot_flow (which counts runs and
 * solver statistics in sh) and must not change sh's fields. */
typedef int (*rd_shoot_monodromy_fn)(rd_shoot *sh, void *user, const double *y0, const double *yT,
                                     double *Mo, double *err);

/* Called at each output sample of a flow with the spin state and y, yp (n
 * values each, valid during the call); the last sample, at t0 + T, repeats
 * the start. Return non-zero to stop the run. */
typedef int (*rd_shoot_sample_fn)(void *user, const rd_ctx *cx, const double *y, const double *yp);

typedef struct rd_shoot_opts {
    int k;           /* period in revolutions (>= 1) */
    int samples;     /* output samples per revolution (peaks, orbit) */
    double tol;      /* Newton: max norm of the scaled residual */
    int max_iter;    /* Newton iterations */
    double pert;     /* relative finite-difference step h of the default provider */
    bool atol_floor; /* scale at least atol/rtol of each component's kind, so that the
                        difference step h s_j stays far above the integration noise of a
                        component that hardly moves (continuation; `periodic` without) */
} rd_shoot_opts;

struct rd_shoot {
    rd_model *m; /* borrowed; may be replaced by a model of the same size */
    rd_shoot_opts o;
    rd_speed sp;                     /* constant speed sp.w0 from (t0, phi0) */
    double T;                        /* k 2 pi / omega [s] */
    size_t n;                        /* 2N unknowns of the model */
    size_t ns;                       /* shooting unknowns */
    size_t *idx;                     /* ns indices into y */
    double *s;                       /* n: size of each component over the orbit */
    double *peak;                    /* n: peaks of |y_j| over the last flow (end point excluded) */
    long runs;                       /* flows so far */
    rd_sim_stats st;                 /* their solver statistics, summed */
    char *err;                       /* the first failure's reason, or NULL */
    rd_shoot_monodromy_fn monodromy; /* [rd_shoot_monodromy_fd] */
    void *mono_user;
};

/* Newton's record. */
typedef struct rd_shoot_iter {
    double hist[64]; /* scaled residual norm per iteration (initial first) */
    int nhist;
    bool converged;
} rd_shoot_iter;

/* The BDF error of the flow's multipliers over one period, in units of rtol
 * (docs/periodic.md §2: measured up to 1070). */
#define RD_SHOOT_BDF_TOL 3000

/* Floquet multipliers: re, im (ns each, owned, sorted by |mu| descending,
 * for a complex pair the positive imaginary part first), the provider's
 * error estimate err and tol = err + RD_SHOOT_BDF_TOL rtol_m, rtol_m the
 * tolerance of the run the matrix came from (rtol; RD_SHOOT_SENS_ACCURATE
 * rtol for the sensitivity provider; docs/periodic.md §2). */
typedef struct rd_shoot_floquet {
    double *re, *im;
    size_t n;
    double err, tol;
} rd_shoot_floquet;

/* rd_shoot_create - a shooting object for model m at the constant speed
 * sp->w0 [rad/s] from (sp->t0 [s], sp->phi0 [rad]) with options o (copied).
 * The scale starts at 1 (call rd_shoot_update_scale after a first flow); no
 * shooting unknowns yet (rd_shoot_unknowns). RD_OK, RD_EINVAL (w0 <= 0,
 * k < 1) or RD_ENOMEM; *out NULL on failure. */
int rd_shoot_create(rd_shoot **out, rd_model *m, const rd_speed *sp, const rd_shoot_opts *o);

/* rd_shoot_set_speed - change the speed to w [rad/s] (> 0) and with it T;
 * t0 and phi0 stay, so the forcing phase at the start is kept. */
void rd_shoot_set_speed(rd_shoot *sh, double w);

/* rd_shoot_free - free *p and set it NULL; NULL and *p NULL are no-ops. */
void rd_shoot_free(rd_shoot **p);

/* rd_shoot_settle - the first guess: `settle_rev` revolutions at speed w
 * [rad/s] from rest (initial 0), the static equilibrium (1) or the state st
 * (2: from st->t, st->phi; st unused otherwise). y0, yp0 (2N each) get the
 * end state; *sp the constant speed w from its time and spin angle. RD_OK, or
 * an error code with the reason in *why (malloc'd, the caller frees). */
int rd_shoot_settle(rd_model *m, double w, int initial, const double *st_y, double st_t,
                    double st_phi, double settle_rev, double *y0, double *yp0, rd_speed *sp,
                    char **why);

/* rd_shoot_unknowns - choose sh->idx / sh->ns: the differential components
 * of the DOFs outside free subsystems, from the linearisation at (y, yp) (n
 * values each, at sh->sp.t0); *nfree gets the DOFs left out. RD_OK, RD_EINVAL
 * (no shooting unknowns: nothing with stiffness or damping) or an error of
 * the linearisation. */
int rd_shoot_unknowns(rd_shoot *sh, const double *y, const double *yp, size_t *nfree);

/* rd_shoot_flow - yT = Phi_T(y0): one run of one period from sh->sp.t0 (n
 * values each, SI); sh->peak gets the peaks of |y_j| (the end sample
 * excluded); cb (may be NULL) sees every output sample. RD_OK, RD_EINTR (cb
 * stopped it) or the run's error code with the reason in sh->err. */
int rd_shoot_flow(rd_shoot *sh, const double *y0, double *yT, rd_shoot_sample_fn cb, void *user);

/* rd_shoot_add_stats - add a run's solver statistics st to the sum (counts
 * summed; the linear solver and the matrix shape are the last run's). */
void rd_shoot_add_stats(rd_sim_stats *sum, const rd_sim_stats *st);

/* rd_shoot_update_scale - sh->s from the last flow's peaks: each
 * component's peak, at least 1e-3 of the largest of its kind (q or v), and
 * with o.atol_floor at least the netlist's atol / rtol of its quantity. */
void rd_shoot_update_scale(rd_shoot *sh);

/* rd_shoot_residual - r_i = (yT - y0)_idx[i] / s_idx[i] (ns values); returns
 * its max norm. */
double rd_shoot_residual(const rd_shoot *sh, const double *y0, const double *yT, double *r);

/* rd_shoot_monodromy - the scaled monodromy Mo (ns x ns) through the
 * provider sh->monodromy (contract above). */
int rd_shoot_monodromy(rd_shoot *sh, const double *y0, const double *yT, double *Mo, double *err);

/* rd_shoot_monodromy_fd - the default provider: finite differences of the
 * flow map, one run per shooting unknown, step h s_j (h = sh->o.pert);
 * forward when err is NULL, else central with *err = max scaled column norm
 * of half the forward-backward difference (2 ns runs). */
int rd_shoot_monodromy_fd(rd_shoot *sh, void *user, const double *y0, const double *yT, double *Mo,
                          double *err);

/* rd_shoot_newton - Newton from y0 (n, updated in place) until the scaled
 * residual <= o.tol or o.max_iter iterations; yT gets Phi_T(y0) and the
 * scale follows each iterate. Each step is the minimum-norm least-squares
 * solution (SVD, rcond 1e-10), halved up to 4 times while the residual
 * grows. RD_OK (converged or not: it->converged) or a run's error code. */
int rd_shoot_newton(rd_shoot *sh, double *y0, double *yT, rd_shoot_iter *it);

/* rd_shoot_multipliers - the Floquet multipliers at the orbit y0 (yT its
 * image) from the provider's accurate matrix into fl (fl->re, fl->im
 * allocated; free with rd_shoot_floquet_clear). RD_OK or an error code. */
int rd_shoot_multipliers(rd_shoot *sh, const double *y0, const double *yT, rd_shoot_floquet *fl);

/* rd_shoot_floquet_of - the multipliers of the scaled monodromy Mo (ns x ns,
 * not changed) whose error estimate is err, into fl as rd_shoot_multipliers. */
int rd_shoot_floquet_of(const rd_shoot *sh, const double *Mo, double err, rd_shoot_floquet *fl);

/* rd_shoot_floquet_clear - free fl's arrays and zero it. */
void rd_shoot_floquet_clear(rd_shoot_floquet *fl);

/* rd_shoot_critical_kind - the bifurcation a multiplier (re, im) would mark
 * on the unit circle: "Neimark-Sacker (complex pair)" when |im| > tol, else
 * "fold or cyclic fold (+1)" or "period doubling (-1)" by the sign of re.
 * Static strings. */
const char *rd_shoot_critical_kind(double re, double im, double tol);

/* rd_shoot_spin_models - every block with a spin_model hook: an error at an
 * (the analysis entry, named what) for each whose forcing is not periodic in
 * phi (the rotating cage); *bearing (malloc'd) names the models used. RD_OK,
 * RD_EINVAL (errors in d) or RD_ENOMEM. */
int rd_shoot_spin_models(const rd_model *m, const rd_node *an, const char *what, char **bearing,
                         rd_diag *d);

/* Amplitudes of a node's orbit as `sweep` reports them (steady.h). */
typedef struct rd_shoot_amp {
    double peak;       /* max radius [m] */
    double vib;        /* max distance from the mean (vib_amplitude) [m] */
    double semi_major; /* 1X ellipse semi-axes [m] */
    double semi_minor;
    double mean_x, mean_y;
} rd_shoot_amp;

/* rd_shoot_amplitudes - from ns samples (x, y pairs) of one period at
 * spacing dt [s] of a motion at speed w [rad/s]: peak radius, vibration
 * about the mean, 1X ellipse (forward F and backward B: F + B, |F - B|). */
rd_shoot_amp rd_shoot_amplitudes(const double *xy, size_t ns, double w, double dt);

#endif
