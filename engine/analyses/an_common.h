/* an_common.h - pieces shared by the time-domain analyses: a streaming CSV
 * trace of signals, revolutions -> seconds, the `initial:` key, solver
 * statistics into the report. */
#ifndef RD_AN_COMMON_H
#define RD_AN_COMMON_H

#include "analyses/analysis.h"
#include "base/fileio.h"
#include "base/progress.h"
#include "analyses/steady.h"
#include "model/state_file.h"

/* rd_rev_to_time - time at which the phase of profile sp reaches nrev
 * revolutions from t = sp->t0 (constant speed: 2 pi nrev / w0). */
double rd_rev_to_time(const rd_speed *sp, double nrev);

/* rd_an_init_kind - `initial: rest|static` into *kind (0 rest, 1 static). */
int rd_an_init_kind(const rd_node *an, int *kind, rd_diag *d);

/* rd_an_init_state - `initial: rest|static|FILE` into *kind (0 rest, 1
 * static, 2 state file). FILE is a state file written by a transient
 * (relative to the netlist's folder), read into *state (owned by the caller,
 * rd_state_free) and checked against env->m now. RD_OK or RD_EINVAL with the
 * error at the key in d. */
int rd_an_init_state(const rd_an_env *env, const rd_node *an, int *kind, rd_state *state,
                     rd_diag *d);

/* rd_an_default_outputs - x, y of the default node (rd_an_default_node) into
 * *sig (malloc'ed; an earlier *sig is freed), *n = 2. A model without a node
 * to record is RD_EINVAL with an error at the analysis entry an in d. */
int rd_an_default_outputs(const rd_model *m, const rd_node *an, rd_signal **sig, size_t *n,
                          rd_diag *d);

/* A CSV of `time[s]` + signals, written row by row into an atomic file. */
typedef struct rd_trace {
    rd_afile f;
    rd_model *m;
    const rd_signal *sig;
    size_t nsig;
    double *val;
    double t_total; /* for progress */
    long rows;
    int eval_error;
    rd_progress prog; /* simulated time of t_total */
} rd_trace;

int rd_trace_open(rd_trace *tr, const rd_an_env *env, const char *path, const rd_signal *sig,
                  size_t nsig, double t_total, const char *label);
/* rd_trace_row - rd_rotor_out_fn writing one row; stops on interrupt. */
int rd_trace_row(void *user, const rd_ctx *c, const double *y, const double *yp);
/* rd_trace_close - commit the file (also after a failure or interrupt: the
 * rows so far are complete; the report says failed/partial). Returns rc, or
 * RD_EIO when the file could not be written. */
int rd_trace_close(rd_trace *tr, int rc, rd_an_report *rep);

/* rd_an_finish_sim - copy statistics into rep; on failure set the message. */
void rd_an_finish_sim(const rd_an_env *env, rd_rotor_sim *sim, int rc, rd_an_report *rep);

/* rd_an_node - `node: [XSIG, YSIG]` (default: the first unbalance's node). */
int rd_an_node(const rd_an_env *env, const rd_node *an, rd_signal **node, size_t *n, rd_diag *d);

/* rd_an_steady_parse - speed, settle and record (rev or time; defaults in
 * revolutions), samples_per_rev [64], initial into st. */
int rd_an_steady_parse(const rd_an_env *env, const rd_node *an, rd_steady_opts *st, double settle,
                       double record, rd_diag *d);

/* rd_an_settle_parse - `settle_max` (rev or time at speed w; default 10 x
 * st->settle_rev, which must be parsed first) and `settle_tol` (default
 * RD_STEADY_SETTLE_TOL) into st. RD_OK or RD_EINVAL (errors in d). */
int rd_an_settle_parse(const rd_an_env *env, const rd_node *an, double w, rd_steady_opts *st,
                       rd_diag *d);

/* rd_an_report_steady - the vibration statistics and the settling of a
 * steady run into rep, each key prefixed by prefix ("" or e.g. "peak_run_"):
 * vib_amplitude, semi_major, semi_minor, mean_x, mean_y [m], settled
 * ("true"/"false"), settle_revolutions [rev], settle_change. */
void rd_an_report_steady(rd_an_report *rep, const char *prefix, const rd_steady_result *r);

/* rd_an_warn_unsettled - a warning to env->sink when r did not settle
 * (analysis an, options st, at speed [rad/s]); nothing when it did. */
void rd_an_warn_unsettled(const rd_an_env *env, const rd_node *an, const rd_steady_opts *st,
                          const rd_steady_result *r, double speed);

/* rd_peak_parabola - the largest y of n samples (x ascending) refined by the
 * vertex of the parabola through it and its two neighbours (the sample
 * itself at either end, or when the three points are not concave). */
void rd_peak_parabola(const double *x, const double *y, size_t n, double *xp, double *yp);

/* Writers of steady records (an_section.c): spectrum CSV (of z minus its mean
 * when detrend; the dominant components, never f = 0, and static_offset_x/_y
 * into rep), orbit CSV `time[s],X[m],Y[m]` from t0, Poincare CSV (motion
 * class into rep under `key`; `unsettled` when r did not settle). RD_OK or an error code (the
 * reason to env->sink). */
int rd_an_write_spectrum(const rd_an_env *env, const char *path, const rd_steady_result *r,
                         double speed, int pad, int peaks, bool detrend, rd_an_report *rep);
int rd_an_write_orbit(const rd_an_env *env, const char *path, const rd_signal node[2],
                      const rd_steady_result *r, double t0);
int rd_an_write_poincare(const rd_an_env *env, const char *path, const rd_signal node[2],
                         const rd_steady_result *r, double settle_rev, rd_an_report *rep,
                         const char *key);

/* rd_wall_time - monotonic seconds. */
double rd_wall_time(void);

/* rd_csv_header - "time[s],name[unit],..." style header of signals. */
void rd_csv_signal_header(FILE *fp, const char *first, const rd_signal *sig, size_t n,
                          const char *suffix);

#endif
