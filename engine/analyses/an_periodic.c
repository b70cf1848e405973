/* an_periodic.c - the `periodic` analysis (netlist-schema §9, docs/periodic.md):
 * the T-periodic steady state at a constant speed by shooting, T = k 2 pi /
 * omega, with its Floquet multipliers.
 *
 * Method (docs/periodic.md §1-2). A short transient (`settle` revolutions)
 * gives the first guess y0; Newton then solves P(y0) = Phi_T(y0) - y0 = 0
 * over the shooting unknowns: every differential component of y (q_i, and v_i
 * of a DOF with mass) outside the free subsystems (below). Phi_T is one IDA
 * run of the model from y0 (IDACalcIC makes the algebraic velocities
 * consistent, so they follow from y0). The monodromy matrix dPhi_T/dy0 comes
 * from finite differences of the flow map, one run per shooting unknown
 * j: column j = (Phi_T(y0 + h s_j e_j) - Phi_T(y0)) / (h s_j), s_j the size
 * of component j over the orbit, h = `perturbation` [sqrt(rtol)]. Why finite
 * differences: they need no second derivatives of the blocks and no
 * variational DAE next to the model's (IDAS would move the whole driver);
 * their cost is n_s + 1 runs of one period per Newton step, fine for the
 * small and medium models this analysis is for. Their error: truncation
 * O(h |Phi''|) plus the integration error e of the two runs divided by h,
 * where e ~ rtol x the orbit size when the two runs take different steps
 * (less when they take the same: then the difference is the derivative of
 * the discrete map, which carries BDF's O(rtol) error). h = sqrt(rtol)
 * balances the two at O(sqrt(rtol)). At the converged orbit the monodromy is
 * taken by central differences (n_s more runs): the multipliers come from it
 * (truncation O(h^2)), and half the difference of the forward and backward
 * matrices (its largest column norm, scaled) is reported as
 * multiplier_error_estimate: by Bauer-Fike it bounds the multiplier error
 * times the eigenvector condition number.
 *
 * Free subsystems: a connected set of DOFs of the linearisation (K, C, M at
 * the start) with no stiffness and only gyroscopic (skew) damping, e.g. the
 * tilts of a disc.rigid on ring2 springs, is a rigid-body motion decoupled
 * from everything else: its multipliers lie on the unit circle whatever the
 * forcing (exactly 1 for the angles), which would make the Newton matrix
 * singular and the stability verdict meaningless. Such DOFs keep their
 * settled values and are left out (result free_dofs).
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

#include "analyses/an_common.h"
#include "analyses/analysis.h"
#include "base/fileio.h"
#include "base/rd_status.h"
#include "base/rd_string.h"
#include "model/state_file.h"
#include "solvers/linalg.h"

typedef struct pe_cfg {
    const rd_node *an;
    double w;       /* speed [rad/s] */
    int k;          /* period in revolutions */
    double settle;  /* revolutions before shooting */
    int initial;    /* 0 rest, 1 static, 2 state file */
    rd_state state; /* initial: FILE */
    int samples;    /* per revolution on the orbit */
    double tol;     /* Newton: scaled residual */
    int max_iter;
    double pert; /* relative perturbation h */
    rd_signal *node, *sig;
    size_t nnode, nsig;
    char *file, *mult_file;
    char *bearing; /* which phi-dependent models the run uses */
} pe_cfg;

static const char *const pe_keys[] = {
    "speed", "period",         "settle",       "initial", "samples_per_rev",
    "tol",   "max_iterations", "perturbation", "node",    NULL};

static void pe_free(void *p)
{
    pe_cfg *c = p;
    if (!c)
        return;
    free(c->node);
    free(c->sig);
    free(c->file);
    free(c->mult_file);
    free(c->bearing);
    rd_state_free(&c->state);
    free(c);
}

/* Every block with a spin_model hook: refuse the ones whose forcing is not
 * periodic in phi (the rotating cage), name the models used in c->bearing. */
static int check_spin_models(const rd_an_env *env, const rd_node *an, pe_cfg *c, rd_diag *d)
{
    int rc = RD_OK;
    char *s = NULL;
    for (size_t i = 0; i < env->m->nblocks; i++) {
        const rd_block *b = &env->m->blocks[i].b;
        if (!b->type->spin_model)
            continue;
        bool periodic = true;
        const char *what = b->type->spin_model(b, &periodic);
        if (!periodic) {
            rd_node_error(d, an,
                          "periodic: block '%s' (%s) has no periodic forcing: %s; a T-periodic "
                          "orbit does not exist with it",
                          b->name, b->type->name, what);
            rc = RD_EINVAL;
        }
        char *t = rd_asprintf("%s%s%s %s", s ? s : "", s ? "; " : "", b->name, what);
        free(s);
        if (!(s = t))
            return RD_ENOMEM;
    }
    c->bearing = s ? s : rd_asprintf("no spin-angle dependent block (no bearing.ball)");
    return c->bearing ? rc : RD_ENOMEM;
}

/* `initial: rest|static|FILE` as `transient` reads it. */
static int parse_initial(const rd_an_env *env, const rd_node *an, pe_cfg *c, rd_diag *d)
{
    const rd_node *n = rd_node_get(an, "initial");
    if (!n || n->kind != RD_NODE_SCALAR || strcmp(n->text, "rest") == 0 ||
        strcmp(n->text, "static") == 0)
        return rd_an_init_kind(an, &c->initial, d);
    char *path = rd_netlist_path(env->nl, n->text);
    rd_diag_at at = {n->file, n->line, n->col, "initial: expected rest, static or a state file; ",
                     NULL};
    int rc = path ? rd_state_read(path, env->m, &c->state, d, &at) : RD_ENOMEM;
    free(path);
    if (rc == RD_OK)
        c->initial = 2;
    return rc == RD_OK ? RD_OK : RD_EINVAL;
}

static int pe_parse(const rd_an_env *env, const rd_node *an, void **out, rd_diag *d)
{
    pe_cfg *c = calloc(1, sizeof(*c));
    if (!c)
        return RD_ENOMEM;
    *out = c;
    c->an = an;
    int rc = rd_an_check_keys(an, pe_keys, d);
    rc |= rd_an_quantity(env, an, "speed", RD_ANG_SPEED, true, 0, &c->w, NULL, d);
    if (rc == RD_OK && !(c->w > 0)) {
        rd_node_error(d, rd_node_get(an, "speed"), "speed must be a constant > 0");
        rc = RD_EINVAL;
    }
    double k = 1, spr = 64, it = 20;
    rc |= rd_an_quantity(env, an, "period", RD_DIMLESS, false, 1, &k, NULL, d);
    if (k != floor(k) || k < 1 || k > 64) {
        rd_node_error(d, rd_node_get(an, "period"), "period: a whole number of revolutions 1..64");
        rc = RD_EINVAL;
    }
    c->k = (int)k;
    bool rev = true;
    rc |= rd_an_quantity(env, an, "settle", RD_TIME, false, 20, &c->settle, &rev, d);
    if (!rev)
        c->settle *= c->w / (2 * M_PI);
    if (c->settle < 0) {
        rd_node_error(d, rd_node_get(an, "settle"), "settle must be >= 0");
        rc = RD_EINVAL;
    }
    rc |= rd_an_quantity(env, an, "samples_per_rev", RD_DIMLESS, false, 64, &spr, NULL, d);
    c->samples = (int)spr;
    if (spr < 8 || spr > 1e5 || spr != floor(spr)) {
        rd_node_error(d, rd_node_get(an, "samples_per_rev"), "samples_per_rev: 8..1e5");
        rc = RD_EINVAL;
    }
    const double rtol = rd_rotor_sim_opts(env->m).rtol;
    rc |= rd_an_quantity(env, an, "tol", RD_DIMLESS, false, 10 * rtol, &c->tol, NULL, d);
    rc |= rd_an_quantity(env, an, "max_iterations", RD_DIMLESS, false, 20, &it, NULL, d);
    c->max_iter = (int)it;
    rc |= rd_an_quantity(env, an, "perturbation", RD_DIMLESS, false,
                         fmin(1e-2, fmax(1e-6, sqrt(rtol))), &c->pert, NULL, d);
    if (!(c->tol > 0) || !(c->pert > 0 && c->pert < 1) || c->max_iter < 1) {
        rd_node_error(d, an, "tol > 0, 0 < perturbation < 1 and max_iterations >= 1");
        rc = RD_EINVAL;
    }
    rc |= parse_initial(env, an, c, d);
    rc |= rd_an_node(env, an, &c->node, &c->nnode, d);
    rc |= rd_an_signals(env, an, "outputs", &c->sig, &c->nsig, d);
    if (rc == RD_OK && c->nsig == 0)
        rc = rd_an_default_outputs(env->m, &c->sig, &c->nsig);
    rc |= check_spin_models(env, an, c, d);
    c->file = rd_an_outfile(env, an, "periodic.csv");
    c->mult_file = c->file ? rd_an_sibling(c->file, "_multipliers") : NULL;
    if (!c->file || !c->mult_file)
        rc = RD_ENOMEM;
    return rc == RD_OK ? RD_OK : rc == RD_ENOMEM ? RD_ENOMEM : RD_EINVAL;
}

/* ---- the flow map ---- */

typedef struct shoot {
    rd_model *m;
    const pe_cfg *c;
    rd_speed sp; /* constant speed from (t0, phi0) */
    double T;    /* k 2 pi / omega */
    size_t n;    /* 2N unknowns */
    size_t ns;   /* shooting unknowns */
    size_t *idx; /* ns of them */
    double *s;   /* n: size of each component over the orbit */
    double *peak;
    long runs;
    rd_sim_stats st;
    char *err;
} shoot;

/* What a run collects at each sample. */
typedef struct orbit_rec {
    shoot *sh;
    rd_trace *tr; /* the orbit CSV, or NULL */
    double *xy;   /* node x, y per sample (the final run), or NULL */
    size_t nxy;
    int err;
} orbit_rec;

static int on_sample(void *user, const rd_ctx *cx, const double *y, const double *yp)
{
    orbit_rec *o = user;
    shoot *sh = o->sh;
    if (cx->t >= sh->sp.t0 + sh->T * (1 - 1e-9) && !o->tr)
        return 0; /* the end point repeats the start */
    for (size_t j = 0; j < sh->n; j++)
        sh->peak[j] = fmax(sh->peak[j], fabs(y[j]));
    if (o->tr && rd_trace_row(o->tr, cx, y, yp))
        return 1;
    if (o->xy && cx->t < sh->sp.t0 + sh->T * (1 - 1e-9)) {
        o->err = rd_signals_eval(sh->m, sh->c->node, 2, cx, y, yp, o->xy + 2 * o->nxy);
        o->nxy++;
    }
    return o->err ? 1 : 0;
}

/* flow - yT = Phi_T(y0) (n values); o (may be NULL) collects samples. */
static int flow(shoot *sh, const double *y0, double *yT, orbit_rec *o)
{
    rd_rotor_sim *sim = NULL;
    orbit_rec none = {sh, NULL, NULL, 0, 0};
    if (!o)
        o = &none;
    memset(sh->peak, 0, sh->n * sizeof(double));
    int rc = rd_rotor_sim_create(&sim, sh->m, &sh->sp, sh->sp.t0, RD_INIT_STATE, y0, NULL, false);
    if (rc == RD_OK)
        rc = rd_rotor_sim_run(sim, sh->sp.t0 + sh->T, sh->T / (sh->c->samples * sh->c->k), true,
                              on_sample, NULL, o);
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
        sh->st.steps += st.steps;
        sh->st.res_evals += st.res_evals;
        sh->st.jac_evals += st.jac_evals;
        sh->st.err_fails += st.err_fails;
        sh->st.nl_fails += st.nl_fails;
        sh->st.nl_iters += st.nl_iters;
        sh->st.linear = st.linear;
        sh->st.unknowns = st.unknowns;
        sh->st.nnz = st.nnz;
        sh->st.bandwidth = st.bandwidth;
    }
    rd_rotor_sim_free(&sim);
    sh->runs++;
    return rc;
}

/* Component sizes from the last run's peaks: each component's own peak, at
 * least 1e-3 of the largest of its kind (q or v), so a component that stays
 * near zero is still perturbed on the scale of the motion. */
static void update_scale(shoot *sh)
{
    double big[2] = {1e-12, 1e-12 * sh->c->w};
    for (size_t j = 0; j < sh->n; j++)
        big[j & 1] = fmax(big[j & 1], sh->peak[j]);
    for (size_t j = 0; j < sh->n; j++)
        sh->s[j] = fmax(sh->peak[j], 1e-3 * big[j & 1]);
}

/* Scaled residual r_i = (yT - y0)_i / s_i over the shooting unknowns; its max norm. */
static double residual(const shoot *sh, const double *y0, const double *yT, double *r)
{
    double nrm = 0;
    for (size_t i = 0; i < sh->ns; i++) {
        size_t j = sh->idx[i];
        r[i] = (yT[j] - y0[j]) / sh->s[j];
        nrm = fmax(nrm, fabs(r[i]));
    }
    return nrm;
}

/* The scaled monodromy S^-1 dPhi/dy0 S (ns x ns row-major) by differences at
 * y0 with the step sign x h (sign +1 forward, -1 backward) from yT = Phi(y0). */
static int monodromy(shoot *sh, const double *y0, const double *yT, double sign, double *Mo,
                     double *work)
{
    double *yp = work, *yq = work + sh->n;
    for (size_t col = 0; col < sh->ns; col++) {
        size_t j = sh->idx[col];
        memcpy(yp, y0, sh->n * sizeof(double));
        double h = sign * sh->c->pert * sh->s[j];
        yp[j] += h;
        int rc = flow(sh, yp, yq, NULL);
        if (rc != RD_OK)
            return rc;
        for (size_t row = 0; row < sh->ns; row++) {
            size_t i = sh->idx[row];
            Mo[row * sh->ns + col] = (yq[i] - yT[i]) / sh->s[i] * (sh->s[j] / h);
        }
    }
    return RD_OK;
}

/* ---- free subsystems and the shooting unknowns ---- */

static size_t uf_find(size_t *p, size_t i)
{
    while (p[i] != i)
        i = p[i] = p[p[i]];
    return i;
}

/* sh->idx: the differential unknowns of the DOFs outside free subsystems
 * (see the top); *nfree counts the DOFs left out. */
static int shooting_unknowns(shoot *sh, const rd_ctx *cx, const double *y, const double *yp,
                             size_t *nfree)
{
    rd_model *m = sh->m;
    size_t N = m->ndof;
    int rc = RD_ENOMEM;
    double *K = malloc(3 * N * N * sizeof(double)), *q = malloc(3 * N * sizeof(double));
    size_t *par = malloc(N * sizeof(size_t));
    bool *bad = calloc(N, sizeof(bool)); /* component root has stiffness or dissipation */
    sh->idx = malloc(sh->n * sizeof(size_t));
    if (!K || !q || !par || !bad || !sh->idx)
        goto out;
    double *C = K + N * N, *M = C + N * N, *v = q + N, *a = v + N;
    for (size_t i = 0; i < N; i++) {
        q[i] = y[2 * i], v[i] = y[2 * i + 1], a[i] = yp[2 * i + 1];
        par[i] = i;
    }
    if ((rc = rd_model_linearise(m, cx, q, v, a, K, C, M)) != RD_OK)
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

typedef struct newton {
    double *y0, *yT; /* n: the current guess and its image */
    double hist[64]; /* scaled residual norm per iteration */
    int nhist;
    bool converged;
} newton;

/* Shoot from nw->y0 until the scaled residual <= tol. RD_OK (converged or
 * not: nw->converged), or a run's error code (sh->err says why). */
static int shoot_newton(shoot *sh, newton *nw)
{
    const size_t n = sh->n, ns = sh->ns;
    int rc = RD_ENOMEM;
    double *A = malloc(ns * ns * sizeof(double)), *r = malloc(2 * ns * sizeof(double));
    double *work = malloc(4 * n * sizeof(double));
    if (!A || !r || !work)
        goto out;
    double *dx = r + ns, *ytry = work + 2 * n, *yTt = work + 3 * n;
    if ((rc = flow(sh, nw->y0, nw->yT, NULL)) != RD_OK)
        goto out;
    update_scale(sh);
    double nrm = residual(sh, nw->y0, nw->yT, r);
    nw->hist[nw->nhist++] = nrm;
    for (int it = 0; it < sh->c->max_iter && nrm > sh->c->tol; it++) {
        if ((rc = monodromy(sh, nw->y0, nw->yT, 1.0, A, work)) != RD_OK)
            goto out;
        for (size_t i = 0; i < ns; i++) {
            A[i * ns + i] -= 1.0; /* (M - I) dx = -r */
            dx[i] = -r[i];
        }
        if ((rc = rd_dense_lstsq(ns, A, dx, 1e-10, NULL)) != RD_OK)
            goto out;
        double lam = 1.0, ntry = INFINITY;
        for (int half = 0; half <= 4; half++, lam *= 0.5) {
            memcpy(ytry, nw->y0, n * sizeof(double));
            for (size_t i = 0; i < ns; i++)
                ytry[sh->idx[i]] += lam * dx[i] * sh->s[sh->idx[i]];
            if ((rc = flow(sh, ytry, yTt, NULL)) != RD_OK)
                goto out;
            ntry = residual(sh, ytry, yTt, r);
            if (ntry < nrm)
                break;
        }
        /* take the last try even when it did not decrease: the next
         * iteration's Jacobian may do better, and max_iter bounds it */
        memcpy(nw->y0, ytry, n * sizeof(double));
        memcpy(nw->yT, yTt, n * sizeof(double));
        update_scale(sh);
        nrm = residual(sh, nw->y0, nw->yT, r);
        if (nw->nhist < 64)
            nw->hist[nw->nhist++] = nrm;
    }
    nw->converged = nrm <= sh->c->tol;
    rc = RD_OK;
out:
    free(A);
    free(r);
    free(work);
    return rc;
}

/* ---- multipliers ---- */

typedef struct floquet {
    double *re, *im; /* ns, sorted by |mu| descending */
    double err;      /* multiplier_error_estimate */
} floquet;

static int by_abs(const void *a, const void *b)
{
    const double *x = a, *y = b;
    double ax = hypot(x[0], x[1]), ay = hypot(y[0], y[1]);
    return ax < ay ? 1 : ax > ay ? -1 : (x[1] < y[1]) - (x[1] > y[1]);
}

/* Central-difference monodromy at the orbit, its eigenvalues, and the error
 * estimate max_j |column j of (M_fwd - M_bwd)/2| (scaled). */
static int multipliers(shoot *sh, const newton *nw, floquet *fl)
{
    const size_t ns = sh->ns, n = sh->n;
    int rc = RD_ENOMEM;
    double *Mf = malloc(2 * ns * ns * sizeof(double)), *work = malloc(2 * n * sizeof(double));
    double *pair = malloc(2 * ns * sizeof(double));
    fl->re = malloc(ns * sizeof(double));
    fl->im = malloc(ns * sizeof(double));
    if (!Mf || !work || !pair || !fl->re || !fl->im)
        goto out;
    double *Mb = Mf + ns * ns;
    if ((rc = monodromy(sh, nw->y0, nw->yT, 1.0, Mf, work)) != RD_OK ||
        (rc = monodromy(sh, nw->y0, nw->yT, -1.0, Mb, work)) != RD_OK)
        goto out;
    fl->err = 0;
    for (size_t j = 0; j < ns; j++) {
        double s2 = 0;
        for (size_t i = 0; i < ns; i++) {
            double d = 0.5 * (Mf[i * ns + j] - Mb[i * ns + j]);
            s2 += d * d;
            Mf[i * ns + j] = 0.5 * (Mf[i * ns + j] + Mb[i * ns + j]);
        }
        fl->err = fmax(fl->err, sqrt(s2));
    }
    if ((rc = rd_dense_eig(ns, Mf, fl->re, fl->im)) != RD_OK)
        goto out;
    for (size_t i = 0; i < ns; i++)
        pair[2 * i] = fl->re[i], pair[2 * i + 1] = fl->im[i];
    qsort(pair, ns, 2 * sizeof(double), by_abs);
    for (size_t i = 0; i < ns; i++)
        fl->re[i] = pair[2 * i], fl->im[i] = pair[2 * i + 1];
out:
    free(Mf);
    free(work);
    free(pair);
    return rc;
}

/* The kind of bifurcation the critical multiplier mu would mark at |mu| = 1. */
static const char *critical_kind(double re, double im, double tol)
{
    if (fabs(im) > tol)
        return "Neimark-Sacker (complex pair)";
    return re > 0 ? "fold or cyclic fold (+1)" : "period doubling (-1)";
}

/* ---- the run ---- */

/* The first guess: the state file, or `settle` revolutions from rest or the
 * static equilibrium; y0 (n), its time and spin angle into sh->sp. */
static int first_guess(const rd_an_env *env, pe_cfg *c, shoot *sh, double *y0, double *yp0,
                       rd_an_report *rep)
{
    rd_speed sp = {.w0 = c->w};
    rd_rotor_sim *sim = NULL;
    int rc;
    if (c->initial == 2) {
        sp.t0 = c->state.t;
        sp.phi0 = c->state.phi;
        rc = rd_rotor_sim_create(&sim, env->m, &sp, sp.t0, RD_INIT_STATE, c->state.y, NULL, false);
    } else {
        rc = rd_rotor_sim_create(&sim, env->m, &sp, 0.0, c->initial ? RD_INIT_STATIC : RD_INIT_REST,
                                 NULL, NULL, false);
    }
    if (rc == RD_OK && c->settle > 0)
        rc = rd_rotor_sim_run(sim, sp.t0 + 2 * M_PI * c->settle / c->w, 0, false, NULL, NULL, NULL);
    if (rc == RD_OK) {
        const double *y, *yp;
        rd_ctx cx;
        rd_rotor_sim_ctx(sim, rd_rotor_sim_state(sim, &y, &yp), &cx);
        memcpy(y0, y, sh->n * sizeof(double));
        memcpy(yp0, yp, sh->n * sizeof(double));
        sh->sp = (rd_speed){.w0 = c->w, .t0 = cx.t, .phi0 = cx.phi};
    } else {
        rd_report_fail(rep, "the settling run failed: %s",
                       sim ? rd_rotor_sim_errmsg(sim) : "cannot set up the run");
    }
    rd_rotor_sim_free(&sim);
    return rc;
}

static int write_multipliers(const rd_an_env *env, const pe_cfg *c, const shoot *sh,
                             const floquet *fl)
{
    rd_afile f;
    int rc = rd_afile_open(&f, c->mult_file, &env->sink);
    if (rc != RD_OK)
        return rc;
    fprintf(f.fp, "# rotordyn periodic: speed %.9g rad/s, period %d rev; %s\n", c->w, c->k,
            c->bearing);
    fprintf(f.fp, "re,im,abs\n");
    for (size_t i = 0; i < sh->ns; i++)
        fprintf(f.fp, "%.12g,%.12g,%.12g\n", fl->re[i], fl->im[i], hypot(fl->re[i], fl->im[i]));
    return rd_afile_commit(&f);
}

/* Amplitudes of the node's orbit as `sweep` reports them (steady.h): peak
 * radius, mean, vibration about the mean, 1X ellipse semi-axes. */
static void report_orbit(rd_an_report *rep, const pe_cfg *c, const double *xy, size_t ns, double dt)
{
    double mx = 0, my = 0, peak = 0, vib = 0;
    double complex_x[2] = {0, 0}, complex_y[2] = {0, 0}; /* re, im of the 1X coefficients */
    for (size_t i = 0; i < ns; i++) {
        mx += xy[2 * i] / (double)ns;
        my += xy[2 * i + 1] / (double)ns;
        double th = c->w * dt * (double)i;
        complex_x[0] += 2 * xy[2 * i] * cos(th) / (double)ns;
        complex_x[1] -= 2 * xy[2 * i] * sin(th) / (double)ns;
        complex_y[0] += 2 * xy[2 * i + 1] * cos(th) / (double)ns;
        complex_y[1] -= 2 * xy[2 * i + 1] * sin(th) / (double)ns;
    }
    for (size_t i = 0; i < ns; i++) {
        peak = fmax(peak, hypot(xy[2 * i], xy[2 * i + 1]));
        vib = fmax(vib, hypot(xy[2 * i] - mx, xy[2 * i + 1] - my));
    }
    /* F = (X1 + i Y1)/2, B = (conj X1 + i conj Y1)/2 (steady.h) */
    double Fr = 0.5 * (complex_x[0] - complex_y[1]), Fi = 0.5 * (complex_x[1] + complex_y[0]);
    double Br = 0.5 * (complex_x[0] + complex_y[1]), Bi = 0.5 * (-complex_x[1] + complex_y[0]);
    double F = hypot(Fr, Fi), B = hypot(Br, Bi);
    rd_report_num(rep, "amplitude", peak, "m");
    rd_report_num(rep, "vib_amplitude", vib, "m");
    rd_report_num(rep, "semi_major", F + B, "m");
    rd_report_num(rep, "semi_minor", fabs(F - B), "m");
    rd_report_num(rep, "mean_x", mx, "m");
    rd_report_num(rep, "mean_y", my, "m");
}

static void report_floquet(const rd_an_env *env, const pe_cfg *c, const shoot *sh,
                           const floquet *fl, rd_an_report *rep)
{
    double mu = hypot(fl->re[0], fl->im[0]);
    rd_report_num(rep, "multiplier_max_abs", mu, NULL);
    rd_report_num(rep, "critical_multiplier_re", fl->re[0], NULL);
    rd_report_num(rep, "critical_multiplier_im", fl->im[0], NULL);
    rd_report_str(
        rep, "critical_kind",
        critical_kind(fl->re[0], fl->im[0], fl->err + 300 * rd_rotor_sim_opts(sh->m).rtol));
    rd_report_str(rep, "stable", mu < 1 ? "true" : "false");
    rd_report_num(rep, "multiplier_error_estimate", fl->err, NULL);
    /* + the flow's own BDF error over the period, <= 300 rtol (measured on
     * the linear rotor: 170 rtol at 1e-7, 60 at 1e-8, docs/periodic.md §2) */
    double tol = fl->err + 300 * rd_rotor_sim_opts(sh->m).rtol;
    rd_report_num(rep, "multiplier_tolerance", tol, NULL);
    if (fabs(mu - 1) <= tol)
        rd_report_warn(rep, &env->sink,
                       "%s: the largest Floquet multiplier |mu| = %.6g is within its error "
                       "tolerance %.2g of the unit circle: stability is undecided here",
                       rd_an_string(c->an, "name", "periodic"), mu, tol);
}

static void report_newton(const pe_cfg *c, const shoot *sh, const newton *nw, size_t nfree,
                          rd_an_report *rep)
{
    char hist[64 * 12] = "", *p = hist;
    for (int i = 0; i < nw->nhist; i++)
        p += snprintf(p, sizeof hist - (size_t)(p - hist), "%s%.3g", i ? " " : "", nw->hist[i]);
    rd_report_str(rep, "converged", nw->converged ? "true" : "false");
    rd_report_num(rep, "newton_iterations", nw->nhist - 1, NULL);
    rd_report_num(rep, "residual_norm", nw->hist[nw->nhist - 1], NULL);
    rd_report_str(rep, "residual_history", hist);
    rd_report_num(rep, "tol", c->tol, NULL);
    rd_report_num(rep, "perturbation", c->pert, NULL);
    rd_report_num(rep, "shooting_unknowns", (double)sh->ns, NULL);
    rd_report_num(rep, "free_dofs", (double)nfree, NULL);
    rd_report_num(rep, "period", sh->T, "s");
    rd_report_num(rep, "period_revolutions", c->k, "rev");
    rd_report_num(rep, "speed", c->w, "rad/s");
    rd_report_num(rep, "t_start", sh->sp.t0, "s");
    rd_report_num(rep, "phi_start", sh->sp.phi0, "rad");
    rd_report_str(rep, "bearing_model", c->bearing);
}

/* The converged orbit once more, into the CSV and the node's samples. */
static int write_orbit(const rd_an_env *env, const pe_cfg *c, shoot *sh, const newton *nw,
                       rd_an_report *rep)
{
    size_t nsamp = (size_t)c->samples * (size_t)c->k;
    double *xy = malloc(2 * (nsamp + 2) * sizeof(double)), *yT = malloc(sh->n * sizeof(double));
    rd_trace tr;
    int rc = xy && yT ? rd_trace_open(&tr, env, c->file, c->sig, c->nsig, sh->sp.t0 + sh->T,
                                      rd_an_string(c->an, "name", "periodic"))
                      : RD_ENOMEM;
    if (rc == RD_OK) {
        rd_report_add_file(rep, c->file, "timeseries");
        orbit_rec o = {sh, &tr, xy, 0, 0};
        rc = flow(sh, nw->y0, yT, &o);
        if (rc == RD_OK && o.err)
            rc = RD_EINVAL;
        rc = rd_trace_close(&tr, rc, rep);
        if (rc == RD_OK)
            report_orbit(rep, c, xy, o.nxy, sh->T / (double)nsamp);
    }
    free(xy);
    free(yT);
    return rc;
}

static int pe_run(const rd_an_env *env, void *p, rd_an_report *rep)
{
    pe_cfg *c = p;
    shoot sh = {.m = env->m, .c = c, .n = 2 * env->m->ndof, .T = 2 * M_PI * c->k / c->w};
    newton nw = {0};
    floquet fl = {0};
    size_t nfree = 0;
    double *yp0 = malloc(sh.n * sizeof(double));
    nw.y0 = malloc(sh.n * sizeof(double));
    nw.yT = malloc(sh.n * sizeof(double));
    sh.s = malloc(sh.n * sizeof(double));
    sh.peak = calloc(sh.n, sizeof(double));
    int rc = RD_ENOMEM;
    if (!yp0 || !nw.y0 || !nw.yT || !sh.s || !sh.peak)
        goto out;
    if ((rc = first_guess(env, c, &sh, nw.y0, yp0, rep)) != RD_OK)
        goto out;
    rd_ctx cx;
    rd_speed_eval(&sh.sp, sh.sp.t0, &cx.omega, &cx.omega_dot, &cx.phi);
    cx.t = sh.sp.t0;
    memcpy(cx.gravity, env->m->gravity, sizeof cx.gravity);
    if ((rc = shooting_unknowns(&sh, &cx, nw.y0, yp0, &nfree)) != RD_OK) {
        rd_report_fail(rep, "no shooting unknowns: the model has no stiffness or damping");
        goto out;
    }
    if (nfree)
        rd_report_warn(rep, &env->sink,
                       "%s: %zu DOFs form free subsystems (no stiffness, no dissipation, e.g. "
                       "the tilts of a disc with no tilt support): left out of the shooting "
                       "and the multipliers",
                       rd_an_string(c->an, "name", "periodic"), nfree);
    rc = shoot_newton(&sh, &nw);
    if (rc == RD_OK)
        report_newton(c, &sh, &nw, nfree, rep);
    if (rc == RD_OK && !nw.converged)
        rd_report_warn(rep, &env->sink,
                       "%s: shooting did not converge in %d iterations: residual %.3g > tol "
                       "%.3g (the orbit and multipliers below are of the last iterate)",
                       rd_an_string(c->an, "name", "periodic"), c->max_iter, nw.hist[nw.nhist - 1],
                       c->tol);
    if (rc == RD_OK)
        rc = multipliers(&sh, &nw, &fl);
    if (rc == RD_OK && write_multipliers(env, c, &sh, &fl) == RD_OK)
        rd_report_add_file(rep, c->mult_file, "multipliers");
    if (rc == RD_OK) {
        report_floquet(env, c, &sh, &fl, rep);
        rc = write_orbit(env, c, &sh, &nw, rep);
    }
    if (rc == RD_OK)
        rd_report_num(rep, "integrations", (double)sh.runs, NULL);
    if (rc != RD_OK && !rep->message)
        rd_report_fail(rep, "%s", sh.err ? sh.err : "shooting failed");
    rep->has_stats = true;
    rep->stats = sh.st;
out:
    if (rc == RD_ENOMEM && !rep->message)
        rd_report_fail(rep, "out of memory");
    free(yp0);
    free(nw.y0);
    free(nw.yT);
    free(sh.s);
    free(sh.peak);
    free(sh.idx);
    free(sh.err);
    free(fl.re);
    free(fl.im);
    if (rep->status[0] != 'f')
        rd_an_plot(env, c->an, c->file, "transient", rep);
    return rc;
}

const rd_analysis_type rd_analysis_periodic = {
    .name = "periodic",
    .keys = pe_keys,
    .parse = pe_parse,
    .run = pe_run,
    .free_cfg = pe_free,
    .doc = "the T-periodic orbit at a constant speed by shooting, with its Floquet multipliers "
           "and stability",
};
