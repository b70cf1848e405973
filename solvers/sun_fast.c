/* sun_fast.c - compiled serial vector operations and band LU for IDA
 * (sun_fast.h). Every loop does the library's floating-point operations in
 * the library's order (no reassociation: the build uses no -ffast-math), so
 * results are bitwise those of SUNDIALS's own serial kernels. */
#include "solvers/sun_fast.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sunmatrix/sunmatrix_band.h>

/* ------------------------------------------------------------ vectors */

#define LEN(v) NV_LENGTH_S(v)
#define DAT(v) NV_DATA_S(v)

/* z = a x + b y, dispatched on a and b as the library does: its special
 * forms (x - y, a (x + y), a (x - y), b y - x ...) round, or sign a zero,
 * differently from a x + b y. The operand order of an addition does not
 * matter; that of a subtraction does. */
static void v_linearsum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z)
{
    const sunindextype n = LEN(x);
    const sunrealtype *xd = DAT(x), *yd = DAT(y);
    sunrealtype *zd = DAT(z);
    if (b == 1.0 && z == y && a == -1.0) /* in-place axpy forms */
        for (sunindextype i = 0; i < n; i++)
            zd[i] = yd[i] - xd[i];
    else if (a == 1.0 && z == x && b == -1.0)
        for (sunindextype i = 0; i < n; i++)
            zd[i] = xd[i] - yd[i];
    else if ((b == 1.0 && z == y) || (a == 1.0 && z == x) || (a == 1.0 && b == 1.0))
        for (sunindextype i = 0; i < n; i++)
            zd[i] = a * xd[i] + b * yd[i]; /* x + b y, a x + y: a or b is 1 */
    else if (a == 1.0 && b == -1.0)
        for (sunindextype i = 0; i < n; i++)
            zd[i] = xd[i] - yd[i];
    else if (a == -1.0 && b == 1.0)
        for (sunindextype i = 0; i < n; i++)
            zd[i] = yd[i] - xd[i];
    else if (a == 1.0 || b == 1.0)
        for (sunindextype i = 0; i < n; i++)
            zd[i] = a * xd[i] + b * yd[i];
    else if (a == -1.0)
        for (sunindextype i = 0; i < n; i++)
            zd[i] = b * yd[i] - xd[i];
    else if (b == -1.0)
        for (sunindextype i = 0; i < n; i++)
            zd[i] = a * xd[i] - yd[i];
    else if (a == b)
        for (sunindextype i = 0; i < n; i++)
            zd[i] = a * (xd[i] + yd[i]);
    else if (a == -b)
        for (sunindextype i = 0; i < n; i++)
            zd[i] = a * (xd[i] - yd[i]);
    else
        for (sunindextype i = 0; i < n; i++)
            zd[i] = a * xd[i] + b * yd[i];
}

static void v_const(sunrealtype c, N_Vector z)
{
    sunrealtype *zd = DAT(z);
    for (sunindextype i = 0, n = LEN(z); i < n; i++)
        zd[i] = c;
}

static void v_prod(N_Vector x, N_Vector y, N_Vector z)
{
    const sunrealtype *xd = DAT(x), *yd = DAT(y);
    sunrealtype *zd = DAT(z);
    for (sunindextype i = 0, n = LEN(x); i < n; i++)
        zd[i] = xd[i] * yd[i];
}

static void v_div(N_Vector x, N_Vector y, N_Vector z)
{
    const sunrealtype *xd = DAT(x), *yd = DAT(y);
    sunrealtype *zd = DAT(z);
    for (sunindextype i = 0, n = LEN(x); i < n; i++)
        zd[i] = xd[i] / yd[i];
}

/* c x; the library's copy (c = 1) and negation (c = -1) are c x exactly */
static void v_scale(sunrealtype c, N_Vector x, N_Vector z)
{
    const sunrealtype *xd = DAT(x);
    sunrealtype *zd = DAT(z);
    for (sunindextype i = 0, n = LEN(x); i < n; i++)
        zd[i] = c * xd[i];
}

static void v_abs(N_Vector x, N_Vector z)
{
    const sunrealtype *xd = DAT(x);
    sunrealtype *zd = DAT(z);
    for (sunindextype i = 0, n = LEN(x); i < n; i++)
        zd[i] = fabs(xd[i]);
}

static void v_inv(N_Vector x, N_Vector z)
{
    const sunrealtype *xd = DAT(x);
    sunrealtype *zd = DAT(z);
    for (sunindextype i = 0, n = LEN(x); i < n; i++)
        zd[i] = 1.0 / xd[i];
}

static void v_addconst(N_Vector x, sunrealtype b, N_Vector z)
{
    const sunrealtype *xd = DAT(x);
    sunrealtype *zd = DAT(z);
    for (sunindextype i = 0, n = LEN(x); i < n; i++)
        zd[i] = xd[i] + b;
}

static sunrealtype v_dotprod(N_Vector x, N_Vector y)
{
    const sunrealtype *xd = DAT(x), *yd = DAT(y);
    sunrealtype s = 0.0;
    for (sunindextype i = 0, n = LEN(x); i < n; i++)
        s += xd[i] * yd[i];
    return s;
}

static sunrealtype v_maxnorm(N_Vector x)
{
    const sunrealtype *xd = DAT(x);
    sunrealtype m = 0.0;
    for (sunindextype i = 0, n = LEN(x); i < n; i++)
        if (fabs(xd[i]) > m)
            m = fabs(xd[i]);
    return m;
}

static sunrealtype v_wsqrsum(N_Vector x, N_Vector w)
{
    const sunrealtype *xd = DAT(x), *wd = DAT(w);
    sunrealtype s = 0.0;
    for (sunindextype i = 0, n = LEN(x); i < n; i++) {
        sunrealtype p = xd[i] * wd[i];
        s += p * p;
    }
    return s;
}

static sunrealtype v_wsqrsummask(N_Vector x, N_Vector w, N_Vector id)
{
    const sunrealtype *xd = DAT(x), *wd = DAT(w), *md = DAT(id);
    sunrealtype s = 0.0;
    for (sunindextype i = 0, n = LEN(x); i < n; i++)
        if (md[i] > 0.0) {
            sunrealtype p = xd[i] * wd[i];
            s += p * p;
        }
    return s;
}

static sunrealtype v_wrmsnorm(N_Vector x, N_Vector w)
{
    return sqrt(v_wsqrsum(x, w) / (sunrealtype)LEN(x));
}

static sunrealtype v_wrmsnormmask(N_Vector x, N_Vector w, N_Vector id)
{
    return sqrt(v_wsqrsummask(x, w, id) / (sunrealtype)LEN(x));
}

static sunrealtype v_min(N_Vector x)
{
    const sunrealtype *xd = DAT(x);
    sunrealtype m = xd[0];
    for (sunindextype i = 1, n = LEN(x); i < n; i++)
        if (xd[i] < m)
            m = xd[i];
    return m;
}

int rd_nvec_fast_ops(N_Vector v)
{
    if (!v || !v->ops || N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL)
        return -1;
    N_Vector_Ops o = v->ops;
    o->nvlinearsum = v_linearsum;
    o->nvconst = v_const;
    o->nvprod = v_prod;
    o->nvdiv = v_div;
    o->nvscale = v_scale;
    o->nvabs = v_abs;
    o->nvinv = v_inv;
    o->nvaddconst = v_addconst;
    o->nvdotprod = o->nvdotprodlocal = v_dotprod;
    o->nvmaxnorm = o->nvmaxnormlocal = v_maxnorm;
    o->nvwrmsnorm = v_wrmsnorm;
    o->nvwrmsnormmask = v_wrmsnormmask;
    o->nvwsqrsumlocal = v_wsqrsum;
    o->nvwsqrsummasklocal = v_wsqrsummask;
    o->nvmin = o->nvminlocal = v_min;
    return 0;
}

/* ------------------------------------------------------------- band LU */

static int band_zero(SUNMatrix A)
{
    memset(SM_DATA_B(A), 0, (size_t)SM_LDATA_B(A) * sizeof(sunrealtype));
    return 0;
}

int rd_band_fast_zero(SUNMatrix A)
{
    if (!A || SUNMatGetID(A) != SUNMATRIX_BAND)
        return -1;
    A->ops->zero = band_zero;
    return 0;
}

typedef struct band_ls {
    sunindextype n;
    sunindextype *piv; /* row interchanged with row k at step k */
    sunindextype last_flag;
} band_ls;

#define BLS(S) ((band_ls *)(S)->content)

/* The entries of column j, rows j - smu .. j + ml, start at col[j]; A(i, j)
 * is col[j][smu + i - j]. */

/* Pivot row of column k: the first of the largest |A(i, k)|, i = k .. last. */
static sunindextype pivot_row(const sunrealtype *diag, sunindextype k, sunindextype last)
{
    sunindextype l = k;
    sunrealtype big = fabs(diag[0]);
    for (sunindextype i = k + 1; i <= last; i++)
        if (fabs(diag[i - k]) > big) {
            l = i;
            big = fabs(diag[i - k]);
        }
    return l;
}

/* In place LU of the band matrix (dgbfa): at step k swap rows k and the
 * pivot row in columns k .. k + smu, store -A(i, k)/A(k, k) below the
 * diagonal, and add A(k, j) times that column to each column j. Returns 0,
 * or k + 1 when the pivot of step k is zero. */
static sunindextype band_factor(SUNMatrix A, sunindextype *piv)
{
    const sunindextype n = SM_COLUMNS_B(A), mu = SM_UBAND_B(A), ml = SM_LBAND_B(A);
    const sunindextype smu = SM_SUBAND_B(A);
    sunrealtype **col = SM_COLS_B(A);
    for (sunindextype j = 0; j < n && smu > mu; j++) /* fill-in rows start at zero */
        memset(col[j], 0, (size_t)(smu - mu) * sizeof(sunrealtype));
    for (sunindextype k = 0; k < n - 1; k++) {
        sunrealtype *diag = col[k] + smu;
        sunindextype last = k + ml < n - 1 ? k + ml : n - 1;
        sunindextype l = pivot_row(diag, k, last);
        piv[k] = l;
        if (diag[l - k] == 0.0)
            return k + 1;
        if (l != k) {
            sunrealtype t = diag[l - k];
            diag[l - k] = diag[0];
            diag[0] = t;
        }
        sunrealtype mult = -1.0 / diag[0];
        for (sunindextype i = 1; i <= last - k; i++)
            diag[i] *= mult;
        sunindextype last_col = k + smu < n - 1 ? k + smu : n - 1;
        for (sunindextype j = k + 1; j <= last_col; j++) {
            sunrealtype *cj = col[j] + smu - j; /* cj[i] = A(i, j) */
            sunrealtype akj = cj[l];
            if (l != k) {
                cj[l] = cj[k];
                cj[k] = akj;
            }
            if (akj != 0.0)
                for (sunindextype i = k + 1; i <= last; i++)
                    cj[i] += akj * diag[i - k];
        }
    }
    piv[n - 1] = n - 1;
    return col[n - 1][smu] == 0.0 ? n : 0;
}

/* b := A^-1 b from the factors (dgbsl): L y = P b forward, then U x = y. */
static void band_solve(SUNMatrix A, const sunindextype *piv, sunrealtype *b)
{
    const sunindextype n = SM_COLUMNS_B(A), ml = SM_LBAND_B(A), smu = SM_SUBAND_B(A);
    sunrealtype **col = SM_COLS_B(A);
    for (sunindextype k = 0; k < n - 1; k++) {
        sunindextype l = piv[k];
        sunrealtype m = b[l];
        if (l != k) {
            b[l] = b[k];
            b[k] = m;
        }
        const sunrealtype *diag = col[k] + smu;
        sunindextype last = k + ml < n - 1 ? k + ml : n - 1;
        for (sunindextype i = k + 1; i <= last; i++)
            b[i] += m * diag[i - k];
    }
    for (sunindextype k = n - 1; k >= 0; k--) {
        const sunrealtype *diag = col[k] + smu;
        sunindextype first = k - smu > 0 ? k - smu : 0;
        b[k] /= diag[0];
        sunrealtype m = -b[k];
        for (sunindextype i = first; i < k; i++)
            b[i] += m * diag[i - k];
    }
}

static SUNLinearSolver_Type ls_type(SUNLinearSolver S)
{
    (void)S;
    return SUNLINEARSOLVER_DIRECT;
}

static SUNLinearSolver_ID ls_id(SUNLinearSolver S)
{
    (void)S;
    return SUNLINEARSOLVER_CUSTOM;
}

static int ls_initialize(SUNLinearSolver S)
{
    BLS(S)->last_flag = SUNLS_SUCCESS;
    return SUNLS_SUCCESS;
}

/* A positive return (a zero pivot) lets IDA retry with a smaller step, as
 * SUNLinSol_Band's SUNLS_LUFACT_FAIL does. */
static int ls_setup(SUNLinearSolver S, SUNMatrix A)
{
    if (!A || SUNMatGetID(A) != SUNMATRIX_BAND || SM_COLUMNS_B(A) != BLS(S)->n)
        return BLS(S)->last_flag = SUNLS_ILL_INPUT;
    BLS(S)->last_flag = band_factor(A, BLS(S)->piv);
    return BLS(S)->last_flag > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}

static int ls_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, sunrealtype tol)
{
    (void)tol;
    if (!A || !x || !b)
        return SUNLS_MEM_NULL;
    memcpy(DAT(x), DAT(b), (size_t)BLS(S)->n * sizeof(sunrealtype));
    band_solve(A, BLS(S)->piv, DAT(x));
    BLS(S)->last_flag = SUNLS_SUCCESS;
    return SUNLS_SUCCESS;
}

static sunindextype ls_lastflag(SUNLinearSolver S)
{
    return BLS(S)->last_flag;
}

static int ls_free(SUNLinearSolver S)
{
    if (!S)
        return SUNLS_SUCCESS;
    if (S->content) {
        free(BLS(S)->piv);
        free(S->content);
        S->content = NULL;
    }
    SUNLinSolFreeEmpty(S);
    return SUNLS_SUCCESS;
}

SUNLinearSolver rd_linsol_band_fast(N_Vector y, SUNMatrix A, SUNContext ctx)
{
    if (!A || !y || SUNMatGetID(A) != SUNMATRIX_BAND || N_VGetVectorID(y) != SUNDIALS_NVEC_SERIAL)
        return NULL;
    sunindextype n = SM_COLUMNS_B(A), need = SM_UBAND_B(A) + SM_LBAND_B(A);
    need = need < n - 1 ? need : n - 1;
    if (SM_ROWS_B(A) != n || LEN(y) != n || SM_SUBAND_B(A) < need)
        return NULL;
    SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
    if (!S)
        return NULL;
    band_ls *c = calloc(1, sizeof(*c));
    sunindextype *piv = malloc((size_t)n * sizeof(*piv));
    if (!c || !piv) {
        free(c);
        free(piv);
        SUNLinSolFreeEmpty(S);
        return NULL;
    }
    c->n = n;
    c->piv = piv;
    S->content = c;
    S->ops->gettype = ls_type;
    S->ops->getid = ls_id;
    S->ops->initialize = ls_initialize;
    S->ops->setup = ls_setup;
    S->ops->solve = ls_solve;
    S->ops->lastflag = ls_lastflag;
    S->ops->free = ls_free;
    return S;
}
