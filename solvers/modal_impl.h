/* modal_impl.h - internals shared by modal.c, campbell.c and unbalance.c (not an
 * installed interface: the public API is modal.h). */
#ifndef RD_MODAL_IMPL_H
#define RD_MODAL_IMPL_H

#include <lapacke.h>

#include "modal.h"

/* One eigenvalue with its displacement eigenvector (n entries). */
typedef struct rd_eig_set {
    int n, cap, count;
    double *re, *im;
    double complex *vec; /* cap x n */
    int method, ninf;
} rd_eig_set;

/* Workspace of one eigen-analysis, allocated once per call or per Campbell run.
 */
typedef struct rd_eig_ws {
    double *a, *b, *vr, *rhs;       /* 2n x 2n, 2n x 2n, 2n x 2n, n x 2n */
    double *lr, *li, *ar, *ai, *be; /* 2n each */
    double *c, *lu;                 /* n x n */
    lapack_int *ipiv;               /* n */
    bool *fin;                      /* 2n */
    double complex *tmp;            /* n */
    double rcond;                   /* of M (standard form), 0 if not factored */
    bool factored;
} rd_eig_ws;

/* rd_modal_set_err - printf into err (len bytes; NULL or 0 is a no-op). */
void rd_modal_set_err(char *err, size_t len, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* rd_modal_check_system - RD_OK, or RD_EINVAL with err set (sizes, NULLs, non-finite
 * entries, unknown DOF kinds). */
int rd_modal_check_system(const rd_modal_system *sys, char *err, size_t len);

/* rd_modal_resolve_opts - opts (NULL = defaults) with the automatic values filled in. */
rd_modal_opts rd_modal_resolve_opts(const rd_modal_opts *opts);

/* rd_eig_ws_alloc / rd_eig_ws_free - workspace for systems of n DOFs. RD_OK or RD_ENOMEM. */
int rd_eig_ws_alloc(rd_eig_ws *w, int n);
void rd_eig_ws_free(rd_eig_ws *w);

/* rd_eig_set_alloc / rd_eig_set_free - room for cap eigenpairs of n DOFs. */
int rd_eig_set_alloc(rd_eig_set *s, int n, int cap);
void rd_eig_set_free(rd_eig_set *s);

/* rd_eig_at - the s->cap lowest modes at spin speed omega [rad/s] into s (sorted by
 * frequency, vectors normalised). RD_OK or a negative RD_E code with err set. */
int rd_eig_at(const rd_modal_system *sys, const rd_modal_opts *o, double omega, rd_eig_ws *w,
              rd_eig_set *s, char *err, size_t len);

/* rd_modal_fill_mode - frequency, damping, log. decrement and whirl of one eigenpair. */
void rd_modal_fill_mode(const rd_modal_system *sys, double tol, double re, double im,
                        const double complex *v, rd_modal_mode *m);

#endif
