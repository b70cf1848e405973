/* shooting.c - the shooting core of the periodic-orbit analyses (shooting.h,
 * docs/periodic.md §1-2).
 *
 * The flow map Phi_T is one IDA run of the model over one period from
 * (t0, phi0) (IDACalcIC makes the algebraic velocities consistent, so they
 * follow from y0). Newton solves P(y0) = Phi_T(y0) - y0 = 0 over the shooting
 * unknowns. The default monodromy provider takes finite differences of the
 * flow map, column j = (Phi_T(y0 + h s_j e_j) - Phi_T(y0)) / (h s_j), h =
 * `perturbation` [sqrt(rtol)]. Why finite differences: they need no second
 * derivatives of the blocks and no variational DAE next to the model's
 * (IDAS would move the whole driver); their cost is n_s + 1 runs of one
 * period per Newton step, fine for small and medium models (a faster
 * provider plugs in through sh->monodromy). Their error: truncation
 * O(h |Phi''|) plus the integration error e of the two runs divided by h,
 * where e ~ rtol x the orbit size when the two runs take different steps
 * (less when they take the same: then the difference is the derivative of
 * the discrete map, which carries BDF's O(rtol) error). h = sqrt(rtol)
 * balances the two at O(sqrt(rtol)). The accurate matrix (err != NULL) is the
 * central difference (truncation O(h^2)); half the difference of the forward
 * and backward matrices (its largest scaled column norm) is its error
 * estimate: by Bauer-Fike it bounds the multiplier error times the
 * eigenvector condition number.
 *
 * Free subsystems: a connected set of DOFs of the linearisation (K, C, M at
 * the start) with no stiffness and only gyroscopic (skew) damping, e.g. the
 * tilts of a disc.rigid on ring2 springs, is a rigid-body motion decoupled
 * from everything else: its multipliers lie on the unit circle whatever the
 * forcing (exactly 1 for the angles), which would make the Newton matrix
 * singular and the stability verdict meaningless. Such DOFs keep their
 * settled values and are left out.
 *
 * Newton converges quadratically for smooth models down to the integration
 * noise; contacts, the pi-film and the yield law are at most C1, so there
 * superlinearly at best. Each step is solved in the least-squares sense
 * (SVD, rcond 1e-10: a fold's singular Newton matrix gives the shortest step)
 * and halved up to 4 times while the residual grows.
 */
#define _POSIX_C_SOURCE 200809L
#define _DEFAULT_SOURCE /* M_PI */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/shooting.h"
#include "analyses/shooting_sens.h"
#include "base/rd_status.h"
#include "base/rd_string.h"
#include "model/linearise.h"
#include "solvers/linalg.h"

int rd_shoot_create(rd_shoot **out, rd_model *m, const rd_speed *sp, const rd_shoot_opts *o)
{
    *out = NULL;
    if (!(sp->w0 > 0) || o->k < 1 || o->samples < 1)
        return RD_EINVAL;
    rd_shoot *sh = calloc(1, sizeof(*sh));
    if (!sh)
        return RD_ENOMEM;
    sh->m = m;
    sh->o = *o;
    sh->sp = (rd_speed){.w0 = sp->w0, .t0 = sp->t0, .phi0 = sp->phi0};
    sh->T = 2 * M_PI * o->k / sp->w0;
    sh->n = 2 * m->ndof;
    sh->s = malloc(sh->n * sizeof(double));
    sh->peak = calloc(sh->n, sizeof(double));
    sh->idx = malloc(sh->n * sizeof(size_t));
    sh->monodromy = rd_shoot_monodromy_sens; /* shooting_sens.h; _fd the alternative */
    if (!sh->s || !sh->peak || !sh->idx) {
        rd_shoot_free(&sh);
        return RD_ENOMEM;
    }
    for (size_t j = 0; j < sh->n; j++)
        sh->s[j] = 1.0;
    *out = sh;
    return RD_OK;
}

void rd_shoot_set_speed(rd_shoot *sh, double w)
{
    sh->sp.w0 = w;
    sh->T = 2 * M_PI * sh->o.k / w;
}

void rd_shoot_free(rd_shoot **p)
{
    if (!p || !*p)
        return;
    rd_shoot *sh = *p;
    free(sh->s);
    free(sh->peak);
    free(sh->idx);
    free(sh->err);
    free(sh);
    *p = NULL;
}

int rd_shoot_settle(rd_model *m, double w, int initial, const double *st_y, double st_t,
                    double st_phi, double settle_rev, double *y0, double *yp0, rd_speed *sp,
                    char **why)
{
    rd_speed s = {.w0 = w};
    rd_rotor_sim *sim = NULL;
    int rc;
    *why = NULL;
    if (initial == 2) {
        s.t0 = st_t;
        s.phi0 = st_phi;
        rc = rd_rotor_sim_create(&sim, m, &s, s.t0, RD_INIT_STATE, st_y, NULL, false);
    } else {
        rc = rd_rotor_sim_create(&sim, m, &s, 0.0, initial ? RD_INIT_STATIC : RD_INIT_REST, NULL,
                                 NULL, false);
    }
    if (rc == RD_OK && settle_rev > 0)
        rc = rd_rotor_sim_run(sim, s.t0 + 2 * M_PI * settle_rev / w, 0, false, NULL, NULL, NULL);
    if (rc == RD_OK) {
        const double *y, *yp;
        rd_ctx cx;
        rd_rotor_sim_ctx(sim, rd_rotor_sim_state(sim, &y, &yp), &cx);
        memcpy(y0, y, 2 * m->ndof * sizeof(double));
        memcpy(yp0, yp, 2 * m->ndof * sizeof(double));
        *sp = (rd_speed){.w0 = w, .t0 = cx.t, .phi0 = cx.phi};
    } else {
        *why = rd_asprintf("%s", sim ? rd_rotor_sim_errmsg(sim) : "cannot set up the run");
    }
    rd_rotor_sim_free(&sim);
    return rc;
}

/* ---- the flow map ---- */

typedef struct flow_rec {
    rd_shoot *sh;
    rd_shoot_sample_fn cb;
    void *user;
} flow_rec;

static int on_sample(void *user, const rd_ctx *cx, const double *y, const double *yp)
{
    flow_rec *o = user;
    rd_shoot *sh = o->sh;
    if (cx->t < sh->sp.t0 + sh->T * (1 - 1e-9)) /* the end point repeats the start */
        for (size_t j = 0; j < sh->n; j++)
            sh->peak[j] = fmax(sh->peak[j], fabs(y[j]));
    return o->cb ? o->cb(o->user, cx, y, yp) : 0;
}

void rd_shoot_add_stats(rd_sim_stats *sum, const rd_sim_stats *st)
{
    sum->steps += st->steps;
    sum->res_evals += st->res_evals;
    sum->jac_evals += st->jac_evals;
    sum->err_fails += st->err_fails;
    sum->nl_fails += st->nl_fails;
    sum->nl_iters += st->nl_iters;
    sum->sens_res_evals += st->sens_res_evals;
    sum->sens_jac_pairs += st->sens_jac_pairs;
    sum->linear = st->linear;
    sum->unknowns = st->unknowns;
    sum->nnz = st->nnz;
    sum->bandwidth = st->bandwidth;
}

int rd_shoot_flow(rd_shoot *sh, const double *y0, double *yT, rd_shoot_sample_fn cb, void *user)
{
    rd_rotor_sim *sim = NULL;
    flow_rec o = {sh, cb, user};
    memset(sh->peak, 0, sh->n * sizeof(double));
    int rc = rd_rotor_sim_create(&sim, sh->m, &sh->sp, sh->sp.t0, RD_INIT_STATE, y0, NULL, false);
    if (rc == RD_OK)
        rc = rd_rotor_sim_run(sim, sh->sp.t0 + sh->T, sh->T / (sh->o.samples * sh->o.k), true,
                              on_sample, NULL, &o);
    if (rc == RD_OK) {
        const double *y;
        rd_rotor_sim_state(sim, &y, NULL);
        memcpy(yT, y, sh->n * sizeof(double));
    } else if (sim && !sh->err) {
        sh->err = rd_asprintf("the run from t = %.6g s: %s", sh->sp.t0, rd_rotor_sim_errmsg(sim));
    }
    if (sim) {
        rd_sim_stats st;
        rd_rotor_sim_stats(sim, &st);
        rd_shoot_add_stats(&sh->st, &st);
    }
    rd_rotor_sim_free(&sim);
    sh->runs++;
    return rc;
}

void rd_shoot_update_scale(rd_shoot *sh)
{
    double big[2] = {1e-12, 1e-12 * sh->sp.w0};
    for (size_t j = 0; j < sh->n; j++)
        big[j & 1] = fmax(big[j & 1], sh->peak[j]);
    for (size_t j = 0; j < sh->n; j++)
        sh->s[j] = fmax(sh->peak[j], 1e-3 * big[j & 1]);
    if (!sh->o.atol_floor)
        return;
    const rd_solver_opts *so = &sh->m->nl->solver;
    for (size_t i = 0; i < sh->m->ndof; i++) {
        bool rot = sh->m->dof_kind[i] == RD_DOF_TX || sh->m->dof_kind[i] == RD_DOF_TY;
        sh->s[2 * i] = fmax(sh->s[2 * i], (rot ? so->atol_rot : so->atol_disp) / so->rtol);
        sh->s[2 * i + 1] =
            fmax(sh->s[2 * i + 1], (rot ? so->atol_angvel : so->atol_vel) / so->rtol);
    }
}

double rd_shoot_residual(const rd_shoot *sh, const double *y0, const double *yT, double *r)
{
    double nrm = 0;
    for (size_t i = 0; i < sh->ns; i++) {
        size_t j = sh->idx[i];
        r[i] = (yT[j] - y0[j]) / sh->s[j];
        nrm = fmax(nrm, fabs(r[i]));
    }
    return nrm;
}

/* Differences at y0 with the step sign x h (sign +1 forward, -1 backward). */
static int fd_matrix(rd_shoot *sh, const double *y0, const double *yT, double sign, double *Mo,
                     double *work)
{
    double *yp = work, *yq = work + sh->n;
    for (size_t col = 0; col < sh->ns; col++) {
        size_t j = sh->idx[col];
        memcpy(yp, y0, sh->n * sizeof(double));
        double h = sign * sh->o.pert * sh->s[j];
        yp[j] += h;
        int rc = rd_shoot_flow(sh, yp, yq, NULL, NULL);
        if (rc != RD_OK)
            return rc;
        for (size_t row = 0; row < sh->ns; row++) {
            size_t i = sh->idx[row];
            Mo[row * sh->ns + col] = (yq[i] - yT[i]) / sh->s[i] * (sh->s[j] / h);
        }
    }
    return RD_OK;
}

int rd_shoot_monodromy_fd(rd_shoot *sh, void *user, const double *y0, const double *yT, double *Mo,
                          double *err)
{
    (void)user;
    const size_t ns = sh->ns;
    double *work = malloc(2 * sh->n * sizeof(double));
    double *Mb = err ? malloc(ns * ns * sizeof(double)) : NULL;
    int rc = RD_ENOMEM;
    if (!work || (err && !Mb))
        goto out;
    if ((rc = fd_matrix(sh, y0, yT, 1.0, Mo, work)) != RD_OK || !err)
        goto out;
    if ((rc = fd_matrix(sh, y0, yT, -1.0, Mb, work)) != RD_OK)
        goto out;
    *err = 0;
    for (size_t j = 0; j < ns; j++) {
        double s2 = 0;
        for (size_t i = 0; i < ns; i++) {
            double d = 0.5 * (Mo[i * ns + j] - Mb[i * ns + j]);
            s2 += d * d;
            Mo[i * ns + j] = 0.5 * (Mo[i * ns + j] + Mb[i * ns + j]);
        }
        *err = fmax(*err, sqrt(s2));
    }
out:
    free(work);
    free(Mb);
    return rc;
}

int rd_shoot_monodromy(rd_shoot *sh, const double *y0, const double *yT, double *Mo, double *err)
{
    return sh->monodromy(sh, sh->mono_user, y0, yT, Mo, err);
}

/* ---- free subsystems and the shooting unknowns ---- */

static size_t uf_find(size_t *p, size_t i)
{
    while (p[i] != i)
        i = p[i] = p[p[i]];
    return i;
}

int rd_shoot_unknowns(rd_shoot *sh, const double *y, const double *yp, size_t *nfree)
{
    rd_model *m = sh->m;
    size_t N = m->ndof;
    rd_ctx cx;
    rd_speed_eval(&sh->sp, sh->sp.t0, &cx.omega, &cx.omega_dot, &cx.phi);
    cx.t = sh->sp.t0;
    memcpy(cx.gravity, m->gravity, sizeof cx.gravity);
    int rc = RD_ENOMEM;
    double *K = malloc(3 * N * N * sizeof(double)), *q = malloc(3 * N * sizeof(double));
    size_t *par = malloc(N * sizeof(size_t));
    bool *bad = calloc(N, sizeof(bool)); /* component root has stiffness or dissipation */
    if (!K || !q || !par || !bad)
        goto out;
    double *C = K + N * N, *M = C + N * N, *v = q + N, *a = v + N;
    for (size_t i = 0; i < N; i++) {
        q[i] = y[2 * i], v[i] = y[2 * i + 1], a[i] = yp[2 * i + 1];
        par[i] = i;
    }
    if ((rc = rd_model_linearise(m, &cx, q, v, a, K, C, M)) != RD_OK)
        goto out;
    double cmax = 0;
    for (size_t i = 0; i < N * N; i++)
        cmax = fmax(cmax, fabs(C[i]));
    for (size_t i = 0; i < N; i++)
        for (size_t j = 0; j < N; j++)
            if (K[i * N + j] != 0 || C[i * N + j] != 0 || M[i * N + j] != 0)
                par[uf_find(par, i)] = uf_find(par, j);
    for (size_t i = 0; i < N; i++)
        for (size_t j = 0; j < N; j++)
            if (K[i * N + j] != 0 || fabs(C[i * N + j] + C[j * N + i]) > 1e-12 * cmax)
                bad[uf_find(par, i)] = true;
    sh->ns = 0;
    *nfree = 0;
    for (size_t i = 0; i < N; i++) {
        if (!bad[uf_find(par, i)]) {
            (*nfree)++;
            continue;
        }
        sh->idx[sh->ns++] = 2 * i;
        if (!m->dof_massless[i])
            sh->idx[sh->ns++] = 2 * i + 1;
    }
    rc = sh->ns ? RD_OK : RD_EINVAL;
out:
    free(K);
    free(q);
    free(par);
    free(bad);
    return rc;
}

/* ---- Newton ---- */

int rd_shoot_newton(rd_shoot *sh, double *y0, double *yT, rd_shoot_iter *it)
{
    const size_t n = sh->n, ns = sh->ns;
    int rc = RD_ENOMEM;
    double *A = malloc(ns * ns * sizeof(double)), *r = malloc(2 * ns * sizeof(double));
    double *work = malloc(2 * n * sizeof(double));
    it->nhist = 0;
    it->converged = false;
    if (!A || !r || !work)
        goto out;
    double *dx = r + ns, *ytry = work, *yTt = work + n;
    if ((rc = rd_shoot_flow(sh, y0, yT, NULL, NULL)) != RD_OK)
        goto out;
    rd_shoot_update_scale(sh);
    double nrm = rd_shoot_residual(sh, y0, yT, r);
    it->hist[it->nhist++] = nrm;
    for (int k = 0; k < sh->o.max_iter && nrm > sh->o.tol; k++) {
        if ((rc = rd_shoot_monodromy(sh, y0, yT, A, NULL)) != RD_OK)
            goto out;
        for (size_t i = 0; i < ns; i++) {
            A[i * ns + i] -= 1.0; /* (M - I) dx = -r */
            dx[i] = -r[i];
        }
        if ((rc = rd_dense_lstsq(ns, A, dx, 1e-10, NULL)) != RD_OK)
            goto out;
        double lam = 1.0, ntry = INFINITY;
        for (int half = 0; half <= 4; half++, lam *= 0.5) {
            memcpy(ytry, y0, n * sizeof(double));
            for (size_t i = 0; i < ns; i++)
                ytry[sh->idx[i]] += lam * dx[i] * sh->s[sh->idx[i]];
            if ((rc = rd_shoot_flow(sh, ytry, yTt, NULL, NULL)) != RD_OK)
                goto out;
            ntry = rd_shoot_residual(sh, ytry, yTt, r);
            if (ntry < nrm)
                break;
        }
        /* take the last try even when it did not decrease: the next
         * iteration's Jacobian may do better, and max_iter bounds it */
        memcpy(y0, ytry, n * sizeof(double));
        memcpy(yT, yTt, n * sizeof(double));
        rd_shoot_update_scale(sh);
        nrm = rd_shoot_residual(sh, y0, yT, r);
        if (it->nhist < 64)
            it->hist[it->nhist++] = nrm;
    }
    it->converged = nrm <= sh->o.tol;
    rc = RD_OK;
out:
    free(A);
    free(r);
    free(work);
    return rc;
}

/* ---- multipliers ---- */

static int by_abs(const void *a, const void *b)
{
    const double *x = a, *y = b;
    double ax = hypot(x[0], x[1]), ay = hypot(y[0], y[1]);
    return ax < ay ? 1 : ax > ay ? -1 : (x[1] < y[1]) - (x[1] > y[1]);
}

int rd_shoot_floquet_of(const rd_shoot *sh, const double *Mo, double err, rd_shoot_floquet *fl)
{
    const size_t ns = sh->ns;
    int rc = RD_ENOMEM;
    double *A = malloc(ns * ns * sizeof(double)), *pair = malloc(2 * ns * sizeof(double));
    rd_shoot_floquet_clear(fl);
    fl->re = malloc(ns * sizeof(double));
    fl->im = malloc(ns * sizeof(double));
    if (!A || !pair || !fl->re || !fl->im)
        goto out;
    fl->n = ns;
    fl->err = err;
    /* + the own BDF error over the period of the flow the matrix came from,
     * <= 3000 rtol (measured on the linear rotor: 170 rtol at 1e-7, 60 at
     * 1e-8; on the cross-coupled rotor of test_continuation up to 1070 rtol
     * at 1e-8; docs/periodic.md §2). The sensitivity provider's matrix comes
     * from a run at RD_SHOOT_SENS_ACCURATE rtol, and its err (the distance to
     * the run at rtol) already holds the flow error at rtol. */
    double run_rtol = rd_rotor_sim_opts(sh->m).rtol;
    if (sh->monodromy == rd_shoot_monodromy_sens)
        run_rtol *= RD_SHOOT_SENS_ACCURATE;
    fl->tol = fl->err + RD_SHOOT_BDF_TOL * run_rtol;
    memcpy(A, Mo, ns * ns * sizeof(double));
    if ((rc = rd_dense_eig(ns, A, fl->re, fl->im)) != RD_OK)
        goto out;
    for (size_t i = 0; i < ns; i++)
        pair[2 * i] = fl->re[i], pair[2 * i + 1] = fl->im[i];
    qsort(pair, ns, 2 * sizeof(double), by_abs);
    for (size_t i = 0; i < ns; i++)
        fl->re[i] = pair[2 * i], fl->im[i] = pair[2 * i + 1];
out:
    free(A);
    free(pair);
    return rc;
}

int rd_shoot_multipliers(rd_shoot *sh, const double *y0, const double *yT, rd_shoot_floquet *fl)
{
    double err = 0, *Mo = malloc(sh->ns * sh->ns * sizeof(double));
    int rc = Mo ? rd_shoot_monodromy(sh, y0, yT, Mo, &err) : RD_ENOMEM;
    if (rc == RD_OK)
        rc = rd_shoot_floquet_of(sh, Mo, err, fl);
    free(Mo);
    return rc;
}

void rd_shoot_floquet_clear(rd_shoot_floquet *fl)
{
    free(fl->re);
    free(fl->im);
    *fl = (rd_shoot_floquet){0};
}

const char *rd_shoot_critical_kind(double re, double im, double tol)
{
    if (fabs(im) > tol)
        return "Neimark-Sacker (complex pair)";
    return re > 0 ? "fold or cyclic fold (+1)" : "period doubling (-1)";
}

/* ---- the model's spin-angle dependent blocks, amplitudes ---- */

int rd_shoot_spin_models(const rd_model *m, const rd_node *an, const char *what, char **bearing,
                         rd_diag *d)
{
    int rc = RD_OK;
    char *s = NULL;
    for (size_t i = 0; i < m->nblocks; i++) {
        const rd_block *b = &m->blocks[i].b;
        if (!b->type->spin_model)
            continue;
        bool periodic = true;
        const char *model = b->type->spin_model(b, &periodic);
        if (!periodic) {
            rd_node_error(d, an,
                          "%s: block '%s' (%s) has no periodic forcing: %s; a T-periodic "
                          "orbit does not exist with it",
                          what, b->name, b->type->name, model);
            rc = RD_EINVAL;
        }
        char *t = rd_asprintf("%s%s%s %s", s ? s : "", s ? "; " : "", b->name, model);
        free(s);
        if (!(s = t))
            return RD_ENOMEM;
    }
    *bearing = s ? s : rd_asprintf("no spin-angle dependent block (no bearing.ball)");
    return *bearing ? rc : RD_ENOMEM;
}

rd_shoot_amp rd_shoot_amplitudes(const double *xy, size_t ns, double w, double dt)
{
    rd_shoot_amp a = {0};
    double cx[2] = {0, 0}, cy[2] = {0, 0}; /* re, im of the 1X coefficients */
    for (size_t i = 0; i < ns; i++) {
        a.mean_x += xy[2 * i] / (double)ns;
        a.mean_y += xy[2 * i + 1] / (double)ns;
        double th = w * dt * (double)i;
        cx[0] += 2 * xy[2 * i] * cos(th) / (double)ns;
        cx[1] -= 2 * xy[2 * i] * sin(th) / (double)ns;
        cy[0] += 2 * xy[2 * i + 1] * cos(th) / (double)ns;
        cy[1] -= 2 * xy[2 * i + 1] * sin(th) / (double)ns;
    }
    for (size_t i = 0; i < ns; i++) {
        a.peak = fmax(a.peak, hypot(xy[2 * i], xy[2 * i + 1]));
        a.vib = fmax(a.vib, hypot(xy[2 * i] - a.mean_x, xy[2 * i + 1] - a.mean_y));
    }
    /* F = (X1 + i Y1)/2, B = (conj X1 + i conj Y1)/2 (steady.h) */
    double Fr = 0.5 * (cx[0] - cy[1]), Fi = 0.5 * (cx[1] + cy[0]);
    double Br = 0.5 * (cx[0] + cy[1]), Bi = 0.5 * (-cx[1] + cy[0]);
    double F = hypot(Fr, Fi), B = hypot(Br, Bi);
    a.semi_major = F + B;
    a.semi_minor = fabs(F - B);
    return a;
}
