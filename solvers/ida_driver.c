/* ida_driver.c - IDA lifecycle, linear-solver choice, output loop (ida_driver.h). */
#include "solvers/ida_driver.h"

#include <ida/ida.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "base/rd_status.h"

struct rd_sim {
    rd_model *m;
    rd_speed speed;
    SUNContext ctx;
    void *ida;
    N_Vector y, yp, id, atol, dky;
    SUNMatrix A;
    SUNLinearSolver LS;
    rd_linear_kind linear;
    size_t n; /* 2N */
    double t; /* current time */
    double t0;
    bool poincare;
    bool started; /* first output written */
    double next_out;
    long order_hist[6];
    double h_min, h_max;
    long step_count;
    char err[1024];
    char ida_msg[512];
};

void rd_speed_eval(const rd_speed *s, double t, double *omega, double *omega_dot, double *phi)
{
    double tau = t - s->t0, phi0 = s->phi0;
    if (s->rate == 0.0) {
        *omega = s->w0;
        *omega_dot = 0.0;
        *phi = phi0 + s->w0 * tau;
        return;
    }
    double t_ramp = (s->w1 - s->w0) / s->rate; /* duration of the ramp (>= 0) */
    if (tau <= t_ramp) {
        *omega = s->w0 + s->rate * tau;
        *omega_dot = s->rate;
        *phi = phi0 + s->w0 * tau + 0.5 * s->rate * tau * tau;
    } else {
        *omega = s->w1;
        *omega_dot = 0.0;
        *phi = phi0 + s->w0 * t_ramp + 0.5 * s->rate * t_ramp * t_ramp + s->w1 * (tau - t_ramp);
    }
}

void rd_sim_ctx(const rd_sim *s, double t, rd_ctx *c)
{
    memset(c, 0, sizeof(*c));
    c->t = t;
    rd_speed_eval(&s->speed, t, &c->omega, &c->omega_dot, &c->phi);
    c->gravity[0] = s->m->gravity[0];
    c->gravity[1] = s->m->gravity[1];
}

static void set_err(rd_sim *s, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void set_err(rd_sim *s, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(s->err, sizeof(s->err), fmt, ap);
    va_end(ap);
}

static int res_fn(sunrealtype t, N_Vector yy, N_Vector yp, N_Vector rr, void *user)
{
    rd_sim *s = user;
    rd_ctx c;
    rd_sim_ctx(s, t, &c);
    return rd_model_residual(s->m, &c, N_VGetArrayPointer(yy), N_VGetArrayPointer(yp),
                             N_VGetArrayPointer(rr));
}

static int jac_fn(sunrealtype t, sunrealtype cj, N_Vector yy, N_Vector yp, N_Vector rr, SUNMatrix J,
                  void *user, N_Vector t1, N_Vector t2, N_Vector t3)
{
    (void)rr;
    (void)t1;
    (void)t2;
    (void)t3;
    rd_sim *s = user;
    rd_model *m = s->m;
    rd_ctx c;
    rd_sim_ctx(s, t, &c);
    int rc = rd_model_jacobian(m, &c, N_VGetArrayPointer(yy), N_VGetArrayPointer(yp), cj);
    if (rc != 0)
        return rc;
    size_t n = s->n;
    if (s->linear == RD_LIN_KLU) {
        sunindextype *cp = SUNSparseMatrix_IndexPointers(J);
        sunindextype *ri = SUNSparseMatrix_IndexValues(J);
        sunrealtype *data = SUNSparseMatrix_Data(J);
        for (size_t k = 0; k <= n; k++)
            cp[k] = (sunindextype)m->colptr[k];
        for (size_t k = 0; k < m->nnz; k++) {
            ri[k] = (sunindextype)m->rowind[k];
            data[k] = m->jval[k];
        }
        return 0;
    }
    SUNMatZero(J);
    for (size_t col = 0; col < n; col++)
        for (size_t k = m->colptr[col]; k < m->colptr[col + 1]; k++) {
            size_t row = m->rowind[k];
            if (s->linear == RD_LIN_DENSE)
                SM_ELEMENT_D(J, (sunindextype)row, (sunindextype)col) = m->jval[k];
            else
                SM_ELEMENT_B(J, (sunindextype)row, (sunindextype)col) = m->jval[k];
        }
    return 0;
}

static int root_fn(sunrealtype t, N_Vector yy, N_Vector yp, sunrealtype *g, void *user)
{
    (void)yy;
    (void)yp;
    rd_sim *s = user;
    double w, wd, phi;
    rd_speed_eval(&s->speed, t, &w, &wd, &phi);
    /* sin(phi) rises through 0 exactly at phi = 2 pi k (direction +1 below) */
    g[0] = sin(phi);
    return 0;
}

#if SUNDIALS_VERSION_MAJOR < 7
static void err_fn(int code, const char *module, const char *function, char *msg, void *user)
{
    rd_sim *s = user;
    snprintf(s->ida_msg, sizeof(s->ida_msg), "%s/%s (%d): %s", module, function, code, msg);
}
#endif

static rd_linear_kind choose_linear(const rd_model *m)
{
    rd_linear_kind k = m->nl->solver.linear;
    if (k != RD_LIN_AUTO)
        return k;
    /* Measured on the seed rotor (96 unknowns, half-bandwidth 15): band is 1.2x
     * faster than dense per step. Band wins while the band is narrow; a small
     * dense matrix beats everything; KLU for large, wide-band systems. */
    size_t n = 2 * m->ndof;
    if (4 * m->bandwidth <= n)
        return RD_LIN_BAND;
    if (n <= 200)
        return RD_LIN_DENSE;
    return RD_LIN_KLU;
}

static const char *linear_name(rd_linear_kind k)
{
    return k == RD_LIN_DENSE ? "dense" : k == RD_LIN_BAND ? "band" : "klu";
}

static void fill_tolerances(rd_sim *s)
{
    const rd_solver_opts *o = &s->m->nl->solver;
    double *at = N_VGetArrayPointer(s->atol), *id = N_VGetArrayPointer(s->id);
    for (size_t i = 0; i < s->m->ndof; i++) {
        bool rot = s->m->dof_kind[i] == RD_DOF_TX || s->m->dof_kind[i] == RD_DOF_TY;
        at[2 * i] = rot ? o->atol_rot : o->atol_disp;
        at[2 * i + 1] = rot ? o->atol_angvel : o->atol_vel;
        id[2 * i] = 1.0;
        id[2 * i + 1] = s->m->dof_massless[i] ? 0.0 : 1.0;
    }
}

static int check_flag(rd_sim *s, int flag, const char *what)
{
    if (flag >= 0)
        return RD_OK;
    char *name = IDAGetReturnFlagName(flag);
    set_err(s, "%s failed: %s%s%s", what, name ? name : "?", s->ida_msg[0] ? ": " : "", s->ida_msg);
    free(name);
    return RD_ESOLVER;
}

static int make_linear_solver(rd_sim *s)
{
    sunindextype n = (sunindextype)s->n;
    s->linear = choose_linear(s->m);
    if (s->linear == RD_LIN_DENSE) {
        s->A = SUNDenseMatrix(n, n, s->ctx);
        s->LS = s->A ? SUNLinSol_Dense(s->y, s->A, s->ctx) : NULL;
    } else if (s->linear == RD_LIN_BAND) {
        sunindextype bw = (sunindextype)s->m->bandwidth;
        s->A = SUNBandMatrix(n, bw, bw, s->ctx);
        s->LS = s->A ? SUNLinSol_Band(s->y, s->A, s->ctx) : NULL;
    } else {
        s->A = SUNSparseMatrix(n, n, (sunindextype)s->m->nnz, CSC_MAT, s->ctx);
        s->LS = s->A ? SUNLinSol_KLU(s->y, s->A, s->ctx) : NULL;
    }
    if (!s->A || !s->LS) {
        set_err(s, "cannot create the %s linear solver", linear_name(s->linear));
        return RD_ENOMEM;
    }
    int rc = check_flag(s, IDASetLinearSolver(s->ida, s->LS, s->A), "IDASetLinearSolver");
    if (rc == RD_OK)
        rc = check_flag(s, IDASetJacFn(s->ida, jac_fn), "IDASetJacFn");
    return rc;
}

static int set_options(rd_sim *s)
{
    const rd_solver_opts *o = &s->m->nl->solver;
    int rc = check_flag(s, IDASVtolerances(s->ida, o->rtol, s->atol), "IDASVtolerances");
    if (rc == RD_OK)
        rc = check_flag(s, IDASetUserData(s->ida, s), "IDASetUserData");
    if (rc == RD_OK)
        rc = check_flag(s, IDASetId(s->ida, s->id), "IDASetId");
    if (rc == RD_OK && o->max_step > 0)
        rc = check_flag(s, IDASetMaxStep(s->ida, o->max_step), "IDASetMaxStep");
    if (rc == RD_OK && o->max_order >= 1)
        rc = check_flag(s, IDASetMaxOrd(s->ida, o->max_order), "IDASetMaxOrd");
    if (rc == RD_OK && o->initial_step > 0)
        rc = check_flag(s, IDASetInitStep(s->ida, o->initial_step), "IDASetInitStep");
        /* One-step mode: IDA's own limit counts steps per call (always 1), so the
         * run's budget solver.max_steps is enforced in rd_sim_run. */
#if SUNDIALS_VERSION_MAJOR < 7
    if (rc == RD_OK)
        rc = check_flag(s, IDASetErrHandlerFn(s->ida, err_fn, s), "IDASetErrHandlerFn");
#endif
    if (rc == RD_OK && s->poincare) {
        rc = check_flag(s, IDARootInit(s->ida, 1, root_fn), "IDARootInit");
        int dir = 1;
        if (rc == RD_OK)
            rc = check_flag(s, IDASetRootDirection(s->ida, &dir), "IDASetRootDirection");
    }
    return rc;
}

static int initial_conditions(rd_sim *s, rd_init_kind init, const double *y0, const double *yp0)
{
    double *y = N_VGetArrayPointer(s->y), *yp = N_VGetArrayPointer(s->yp);
    memset(y, 0, s->n * sizeof(double));
    memset(yp, 0, s->n * sizeof(double));
    if (init == RD_INIT_STATE && y0)
        memcpy(y, y0, s->n * sizeof(double));
    /* a previous run's derivatives are the best start for IDACalcIC's Newton
     * iteration (continuation in a sweep: stiff, nearly massless DOFs need it) */
    if (init == RD_INIT_STATE && yp0)
        memcpy(yp, yp0, s->n * sizeof(double));
    int rc = check_flag(s, IDAInit(s->ida, res_fn, s->t0, s->y, s->yp), "IDAInit");
    if (rc != RD_OK)
        return rc;
    rc = set_options(s);
    if (rc == RD_OK)
        rc = make_linear_solver(s);
    if (rc != RD_OK)
        return rc;
    /* A short horizon for CalcIC: a fraction of a revolution or 1 ms. */
    double w = fabs(s->speed.w0) > 1.0 ? fabs(s->speed.w0) : 1.0;
    double tic = s->t0 + fmin(1e-3, 0.1 / w);
    /* A continued run starts at the previous run's end time, phase and speed,
     * from its (y, y'), which IDA left consistent to its Newton tolerance:
     * IDACalcIC is skipped there, since for stiff, nearly massless DOFs its
     * line search can fail even from a consistent start. */
    if (init == RD_INIT_STATE && yp0)
        return RD_OK;
    int icopt = init == RD_INIT_STATIC ? IDA_Y_INIT : IDA_YA_YDP_INIT;
    rc = check_flag(s, IDACalcIC(s->ida, icopt, tic),
                    init == RD_INIT_STATIC
                        ? "IDACalcIC (static equilibrium from q = 0; a rotor held only inside "
                          "bearing clearances has no stiffness there: start from rest)"
                        : "IDACalcIC (consistent initial state)");
    if (rc == RD_OK)
        rc = check_flag(s, IDAGetConsistentIC(s->ida, s->y, s->yp), "IDAGetConsistentIC");
    return rc;
}

int rd_sim_create(rd_sim **out, rd_model *m, const rd_speed *sp, double t0, rd_init_kind init,
                  const double *y0, bool poincare)
{
    return rd_sim_create_from(out, m, sp, t0, init, y0, NULL, poincare);
}

int rd_sim_create_from(rd_sim **out, rd_model *m, const rd_speed *sp, double t0, rd_init_kind init,
                       const double *y0, const double *yp0, bool poincare)
{
    *out = NULL;
    rd_sim *s = calloc(1, sizeof(*s));
    if (!s)
        return RD_ENOMEM;
    s->m = m;
    s->speed = *sp;
    s->t0 = s->t = t0;
    s->n = 2 * m->ndof;
    s->poincare = poincare;
    s->h_min = INFINITY;
#if SUNDIALS_VERSION_MAJOR >= 7
    int flag = SUNContext_Create(SUN_COMM_NULL, &s->ctx);
#else
    int flag = SUNContext_Create(NULL, &s->ctx);
#endif
    if (flag != 0 || s->n == 0) {
        int rc = s->n == 0 ? RD_EINVAL : RD_ENOMEM;
        if (flag == 0)
            SUNContext_Free(&s->ctx);
        free(s);
        return rc;
    }
    sunindextype n = (sunindextype)s->n;
    s->y = N_VNew_Serial(n, s->ctx);
    s->yp = s->y ? N_VClone(s->y) : NULL;
    s->id = s->y ? N_VClone(s->y) : NULL;
    s->atol = s->y ? N_VClone(s->y) : NULL;
    s->dky = s->y ? N_VClone(s->y) : NULL;
    s->ida = IDACreate(s->ctx);
    int rc = (s->y && s->yp && s->id && s->atol && s->dky && s->ida) ? RD_OK : RD_ENOMEM;
    if (rc == RD_OK) {
        fill_tolerances(s);
        rc = initial_conditions(s, init, y0, yp0);
    }
    *out = s;
    return rc;
}

static void note_step(rd_sim *s)
{
    int ord = 0;
    double h = 0;
    if (IDAGetLastOrder(s->ida, &ord) == IDA_SUCCESS && ord >= 1 && ord <= 5)
        s->order_hist[ord]++;
    if (IDAGetLastStep(s->ida, &h) == IDA_SUCCESS && h > 0) {
        s->h_min = fmin(s->h_min, h);
        s->h_max = fmax(s->h_max, h);
    }
    s->step_count++;
}

static int emit(rd_sim *s, double t, rd_sim_out_fn fn, void *user)
{
    int f0 = IDAGetDky(s->ida, t, 0, s->dky);
    if (f0 < 0)
        return check_flag(s, f0, "IDAGetDky");
    static const int k1 = 1;
    N_Vector d1 = N_VClone(s->dky);
    if (!d1)
        return RD_ENOMEM;
    int f1 = IDAGetDky(s->ida, t, k1, d1);
    rd_ctx c;
    rd_sim_ctx(s, t, &c);
    int stop = f1 < 0 ? 0 : fn(user, &c, N_VGetArrayPointer(s->dky), N_VGetArrayPointer(d1));
    N_VDestroy(d1);
    if (f1 < 0)
        return check_flag(s, f1, "IDAGetDky");
    return stop ? RD_EINTR : RD_OK;
}

static int fail_message(rd_sim *s, int flag, double t)
{
    char *name = IDAGetReturnFlagName(flag);
    const rd_model *m = s->m;
    char blk[200] = "";
    if (m->last_bad_block >= 0)
        snprintf(blk, sizeof(blk), "; block '%s' (%s) returned a non-finite residual at t = %.9g s",
                 m->blocks[m->last_bad_block].b.name, m->blocks[m->last_bad_block].b.type->name,
                 m->last_bad_t);
    set_err(s, "integration failed at t = %.9g s: %s%s%s%s", t, name ? name : "?",
            s->ida_msg[0] ? " (" : "", s->ida_msg, s->ida_msg[0] ? ")" : "");
    size_t len = strlen(s->err);
    snprintf(s->err + len, sizeof(s->err) - len, "%s", blk);
    free(name);
    return RD_ESOLVER;
}

int rd_sim_run(rd_sim *s, double t_end, double dt_out, bool at_start, rd_sim_out_fn out,
               rd_sim_out_fn on_root, void *user)
{
    int rc = RD_OK;
    if (!s->started) {
        s->started = true;
        s->next_out = s->t + dt_out;
        if (at_start && out) {
            rd_ctx c;
            rd_sim_ctx(s, s->t, &c);
            if (out(user, &c, N_VGetArrayPointer(s->y), N_VGetArrayPointer(s->yp)))
                return RD_EINTR;
        }
    }
    if (dt_out <= 0)
        dt_out = t_end - s->t;
    rc = check_flag(s, IDASetStopTime(s->ida, t_end), "IDASetStopTime");
    long budget = s->m->nl->solver.max_steps > 0 ? s->m->nl->solver.max_steps : 1000000;
    while (rc == RD_OK && s->t < t_end) {
        double tret = s->t;
        if (s->step_count >= budget) {
            double h = 0;
            IDAGetLastStep(s->ida, &h);
            set_err(s,
                    "integration stopped at t = %.9g s: solver.max_steps = %ld steps used up "
                    "(last step %.3g s); raise max_steps or loosen rtol/atol",
                    s->t, budget, h);
            return RD_ESOLVER;
        }
        int flag = IDASolve(s->ida, t_end, &tret, s->y, s->yp, IDA_ONE_STEP);
        if (flag < 0)
            return fail_message(s, flag, s->t);
        note_step(s);
        /* outputs on the grid up to tret (tolerance: a grid point within 1e-12 of
         * the end is emitted at the end, not lost to round-off) */
        while (out && rc == RD_OK && s->next_out <= tret + 1e-12 * fabs(tret)) {
            rc = emit(s, fmin(s->next_out, tret), out, user);
            s->next_out += dt_out;
        }
        if (!out)
            while (s->next_out <= tret)
                s->next_out += dt_out;
        if (rc == RD_OK && flag == IDA_ROOT_RETURN && on_root) {
            rd_ctx c;
            rd_sim_ctx(s, tret, &c);
            if (on_root(user, &c, N_VGetArrayPointer(s->y), N_VGetArrayPointer(s->yp)))
                rc = RD_EINTR;
        }
        s->t = tret;
        if (flag == IDA_TSTOP_RETURN)
            break;
    }
    return rc;
}

double rd_sim_state(const rd_sim *s, const double **y, const double **yp)
{
    if (y)
        *y = N_VGetArrayPointer(s->y);
    if (yp)
        *yp = N_VGetArrayPointer(s->yp);
    return s->t;
}

void rd_sim_stats_get(const rd_sim *s, rd_sim_stats *st)
{
    memset(st, 0, sizeof(*st));
    long v = 0;
    if (IDAGetNumSteps(s->ida, &v) == IDA_SUCCESS)
        st->steps = v;
    if (IDAGetNumResEvals(s->ida, &v) == IDA_SUCCESS)
        st->res_evals = v;
    if (IDAGetNumJacEvals(s->ida, &v) == IDA_SUCCESS)
        st->jac_evals = v;
    if (IDAGetNumErrTestFails(s->ida, &v) == IDA_SUCCESS)
        st->err_fails = v;
    if (IDAGetNumNonlinSolvConvFails(s->ida, &v) == IDA_SUCCESS)
        st->nl_fails = v;
    if (IDAGetNumNonlinSolvIters(s->ida, &v) == IDA_SUCCESS)
        st->nl_iters = v;
    memcpy(st->order_hist, s->order_hist, sizeof(st->order_hist));
    st->h_min = isfinite(s->h_min) ? s->h_min : 0;
    st->h_max = s->h_max;
    double h = 0;
    if (IDAGetLastStep(s->ida, &h) == IDA_SUCCESS)
        st->h_last = h;
    st->linear = linear_name(s->linear);
    st->unknowns = s->n;
    st->nnz = s->m->nnz;
    st->bandwidth = s->m->bandwidth;
}

const char *rd_sim_error(const rd_sim *s)
{
    return s->err;
}

void rd_sim_free(rd_sim **ps)
{
    if (!ps || !*ps)
        return;
    rd_sim *s = *ps;
    if (s->ida)
        IDAFree(&s->ida);
    if (s->LS)
        SUNLinSolFree(s->LS);
    if (s->A)
        SUNMatDestroy(s->A);
    N_Vector *vs[] = {&s->y, &s->yp, &s->id, &s->atol, &s->dky};
    for (size_t i = 0; i < sizeof(vs) / sizeof(vs[0]); i++)
        if (*vs[i])
            N_VDestroy(*vs[i]);
    if (s->ctx)
        SUNContext_Free(&s->ctx);
    free(s);
    *ps = NULL;
}
