/* modal_fast.c - the fast eigen-analysis of rd_eig_at (docs/modal.md, "Speed").
 *
 * dgeev with eigenvectors spends most of its time accumulating the Schur vectors and
 * back-substituting for all 2n eigenvectors, of which a Campbell run needs the
 * `modes + 4` lowest. Here: all eigenvalues without vectors (dgeev/dggev 'N', 'N':
 * balancing, Hessenberg reduction and the QR algorithm, the same eigenvalues as the
 * full path to rounding), then the wanted displacement vectors v directly from the
 * quadratic pencil (lambda^2 M + lambda C + K) v = 0 by inverse iteration with a
 * banded complex LU of the n x n pencil (modal_band.c): no 2n x 2n back-transformation.
 * In the standard form A(omega) = [[0, I], [-M^-1 K, -M^-1 C0 - omega M^-1 G]] is
 * assembled from products computed once per workspace.
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "solvers/modal_impl.h"
#include "base/rd_status.h"

/* Clusters: eigenvalues within this relative distance are treated as one degenerate
 * eigenvalue, the same threshold as rd_modal_split_degenerate (modal.c). */
#define RD_CLUSTER_TOL 1e-8

/* All 2n eigenvalues of A(omega) (column-major, no transposition in LAPACKE). */
static int eigvals_standard(const rd_modal_system *sys, double omega, rd_eig_ws *w, char **err)
{
    int n = sys->n, n2 = 2 * n;
    double *a = w->a;
    memset(a, 0, sizeof(double) * (size_t)n2 * (size_t)n2);
    for (int i = 0; i < n; ++i)
        a[(size_t)(n + i) * n2 + i] = 1.0; /* A(i, n + i) */
    for (int j = 0; j < n; ++j) {
        double *ck = a + (size_t)j * n2 + n, *cc = a + (size_t)(n + j) * n2 + n;
        for (int i = 0; i < n; ++i) {
            size_t ij = (size_t)i * n + j;
            ck[i] = -w->mk[ij];                       /* A(n + i, j) */
            cc[i] = -(w->mc[ij] + omega * w->mg[ij]); /* A(n + i, n + j) */
        }
    }
    lapack_int info = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'N', n2, a, n2, w->lr, w->li, NULL,
                                         1, NULL, 1, w->work, w->lwork);
    if (info != 0) {
        rd_modal_set_err(err, "modal: dgeev (eigenvalues) failed (info %d)", (int)info);
        return RD_ESOLVER;
    }
    for (int j = 0; j < n2; ++j)
        w->fin[j] = isfinite(w->lr[j]) && isfinite(w->li[j]);
    return RD_OK;
}

/* All finite eigenvalues of [[0, I], [-K, -C]] z = lambda [[I, 0], [0, M]] z (massless
 * DOFs: beta = 0, discarded exactly as in the full path). */
static int eigvals_generalised(const rd_modal_system *sys, double omega, rd_eig_ws *w, int *ninf,
                               char **err)
{
    int n = sys->n, n2 = 2 * n;
    double *a = w->a, *b = w->b;
    memset(a, 0, sizeof(double) * (size_t)n2 * (size_t)n2);
    memset(b, 0, sizeof(double) * (size_t)n2 * (size_t)n2);
    for (int i = 0; i < n; ++i) {
        a[(size_t)(n + i) * n2 + i] = 1.0;
        b[(size_t)i * n2 + i] = 1.0;
        for (int j = 0; j < n; ++j) {
            size_t ij = (size_t)i * n + j;
            double c = (sys->C0 ? sys->C0[ij] : 0.0) + (sys->G ? omega * sys->G[ij] : 0.0);
            a[(size_t)j * n2 + n + i] = -sys->K[ij];
            a[(size_t)(n + j) * n2 + n + i] = -c;
            b[(size_t)(n + j) * n2 + n + i] = sys->M[ij];
        }
    }
    double bnorm = LAPACKE_dlange(LAPACK_COL_MAJOR, 'F', n2, n2, b, n2);
    lapack_int info = LAPACKE_dggev_work(LAPACK_COL_MAJOR, 'N', 'N', n2, a, n2, b, n2, w->ar, w->ai,
                                         w->be, NULL, 1, NULL, 1, w->work, w->lwork);
    if (info != 0) {
        rd_modal_set_err(err, "modal: dggev (eigenvalues) failed (info %d)", (int)info);
        return RD_ESOLVER;
    }
    *ninf = 0;
    for (int j = 0; j < n2; ++j) {
        /* the infinite-eigenvalue test of the full path (modal.c, solve_generalised) */
        w->fin[j] = fabs(w->be[j]) > 100.0 * n2 * DBL_EPSILON * bnorm;
        w->lr[j] = w->fin[j] ? w->ar[j] / w->be[j] : 0.0;
        w->li[j] = w->fin[j] ? w->ai[j] / w->be[j] : 0.0;
        *ninf += !w->fin[j];
    }
    for (int j = 0; j + 1 < n2; ++j) { /* Im > 0 member of a pair first */
        if (w->ai[j] == 0.0)
            continue;
        if (w->li[j] < 0.0) {
            w->li[j] = -w->li[j];
            w->li[j + 1] = -w->li[j + 1];
        }
        ++j;
    }
    return RD_OK;
}

/* Vectors of the selected eigenvalues: members of a cluster (relative distance <=
 * RD_CLUSTER_TOL to the previous member) get their own start vector and are kept
 * orthogonal to the earlier members, so together they span the eigenspace. */
static int vectors(const rd_modal_system *sys, double omega, rd_eig_ws *w, rd_eig_set *s,
                   char **err)
{
    int n = sys->n, c0 = 0;
    for (int k = 0; k < s->count; ++k) {
        double complex lam = s->re[k] + I * s->im[k];
        bool joined =
            k > 0 && cabs(lam - (s->re[k - 1] + I * s->im[k - 1])) <= RD_CLUSTER_TOL * cabs(lam);
        if (!joined)
            c0 = k;
        double complex *v = s->vec + (size_t)k * n;
        int rc =
            rd_pencil_vector(&w->band, sys, omega, lam, s->vec + (size_t)c0 * n, k - c0, k - c0, v);
        if (rc != RD_OK) {
            rd_modal_set_err(err, "modal: inverse iteration failed at %.6g rad/s", omega);
            return rc;
        }
    }
    for (int k = 0; k < s->count; ++k)
        rd_modal_normalise(sys, s->vec + (size_t)k * n);
    rd_modal_split_degenerate(sys, s, w->tmp);
    return RD_OK;
}

int rd_eig_fast(const rd_modal_system *sys, const rd_modal_opts *o, double omega, bool standard,
                rd_eig_ws *w, rd_eig_set *s, char **err)
{
    int ninf = 0;
    int rc = standard ? eigvals_standard(sys, omega, w, err)
                      : eigvals_generalised(sys, omega, w, &ninf, err);
    if (rc != RD_OK)
        return rc;
    rd_eig_collect(sys, o, w, s, false);
    s->ninf = ninf;
    s->method = standard ? RD_MODAL_STANDARD : RD_MODAL_GENERALISED;
    return vectors(sys, omega, w, s, err);
}
