/* test_modal.c - modal analysis, Campbell tracking, critical speeds and unbalance
 * response (solvers/modal.h) against closed forms (physics-spec §3).
 *
 * The global matrices are assembled here from models/timoshenko.h with the DOF
 * order x, y, tx, ty per node and the gyroscopic convention of physics-spec §3:
 * C = omega G with G[x-plane row, y-plane col] = +J, G[y row, x col] = -J.
 */
#include <check.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "solvers/modal.h"
#include "base/rd_status.h"
#include "models/timoshenko.h"
#include "support/rd_test.h"

#define PI 3.14159265358979323846

typedef struct rotor {
    int n;
    double *M, *K, *C0, *G;
    rd_modal_dof *dofs;
} rotor;

static void rotor_init(rotor *r, int nnodes, double length)
{
    r->n = 4 * nnodes;
    size_t nn = (size_t)r->n * r->n;
    r->M = calloc(nn, sizeof(double));
    r->K = calloc(nn, sizeof(double));
    r->C0 = calloc(nn, sizeof(double));
    r->G = calloc(nn, sizeof(double));
    r->dofs = calloc((size_t)r->n, sizeof(rd_modal_dof));
    ck_assert(r->M && r->K && r->C0 && r->G && r->dofs);
    for (int d = 0; d < r->n; ++d) {
        r->dofs[d].node = d / 4;
        r->dofs[d].kind = "xyab"[d % 4];
        r->dofs[d].z = nnodes > 1 ? length * (d / 4) / (nnodes - 1) : 0.0;
    }
}

static void rotor_free(rotor *r)
{
    free(r->M);
    free(r->K);
    free(r->C0);
    free(r->G);
    free(r->dofs);
    memset(r, 0, sizeof(*r));
}

static rd_modal_system sys_of(const rotor *r)
{
    rd_modal_system s = {.n = r->n, .M = r->M, .K = r->K, .C0 = r->C0, .G = r->G, .dofs = r->dofs};
    return s;
}

#define AT(A, i, j) (A)[(size_t)(i)*r->n + (j)]

/* Element between nodes a and a+1 in both planes. */
static void add_element(rotor *r, int a, const rd_timo_section *sec)
{
    rd_timo_element e;
    ck_assert_int_eq(rd_timoshenko_element(sec, &e), 0);
    int px[4] = {4 * a, 4 * a + 2, 4 * a + 4, 4 * a + 6};
    int py[4] = {4 * a + 1, 4 * a + 3, 4 * a + 5, 4 * a + 7};
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            AT(r->M, px[i], px[j]) += e.M[i][j];
            AT(r->M, py[i], py[j]) += e.M[i][j];
            AT(r->K, px[i], px[j]) += e.K[i][j];
            AT(r->K, py[i], py[j]) += e.K[i][j];
            AT(r->G, px[i], py[j]) += e.J[i][j];
            AT(r->G, py[i], px[j]) -= e.J[i][j];
        }
}

static void add_disc(rotor *r, int node, double m, double id, double ip)
{
    int b = 4 * node;
    AT(r->M, b, b) += m;
    AT(r->M, b + 1, b + 1) += m;
    AT(r->M, b + 2, b + 2) += id;
    AT(r->M, b + 3, b + 3) += id;
    AT(r->G, b + 2, b + 3) += ip; /* I_d a'' + I_p w b' = M_a (physics-spec §3) */
    AT(r->G, b + 3, b + 2) -= ip;
}

static void add_support(rotor *r, int node, double k, double c)
{
    int b = 4 * node;
    AT(r->K, b, b) += k;
    AT(r->K, b + 1, b + 1) += k;
    AT(r->C0, b, b) += c;
    AT(r->C0, b + 1, b + 1) += c;
}

/* Remove the DOFs with drop[d] set (clamps and pins). */
static void rotor_reduce(rotor *r, const bool *drop)
{
    int m = 0, map[r->n];
    for (int d = 0; d < r->n; ++d)
        if (!drop[d])
            map[m++] = d;
    double *mats[4] = {r->M, r->K, r->C0, r->G};
    for (int k = 0; k < 4; ++k) {
        double *a = mats[k];
        for (int i = 0; i < m; ++i)
            for (int j = 0; j < m; ++j)
                a[(size_t)i * m + j] = a[(size_t)map[i] * r->n + map[j]];
    }
    for (int i = 0; i < m; ++i)
        r->dofs[i] = r->dofs[map[i]];
    r->n = m;
}

static void build_beam(rotor *r, int nel, double len, double dia, double kappa, double rho,
                       double nu)
{
    rd_timo_section s = {len / nel, dia, 0.0, 210e9, nu, rho, kappa, 0.0, 0.0, 0.0};
    rotor_init(r, nel + 1, len);
    for (int e = 0; e < nel; ++e)
        add_element(r, e, &s);
}

static void pin_ends(rotor *r, int last)
{
    bool drop[r->n];
    memset(drop, 0, sizeof(drop));
    drop[0] = drop[1] = drop[4 * last] = drop[4 * last + 1] = true;
    rotor_reduce(r, drop);
}

/* Frequencies of a pinned-pinned beam with nel elements (modes 0, 2, 4 of 6). */
static void pinned_freqs(int nel, double L, double D, double kappa, double rho, double nu,
                         double f[3])
{
    rotor r;
    build_beam(&r, nel, L, D, kappa, rho, nu);
    pin_ends(&r, nel);
    rd_modal_system s = sys_of(&r);
    rd_modal_result res;
    ck_assert_int_eq(rd_modal_solve(&s, 0.0, 6, NULL, &res), RD_OK);
    ck_assert_int_eq(res.count, 6);
    for (int m = 0; m < 3; ++m) {
        f[m] = res.modes[2 * m].freq;
        /* x and y planes are degenerate */
        ck_assert_double_le(fabs(res.modes[2 * m + 1].freq / f[m] - 1), 1e-9);
    }
    rd_modal_result_free(&res);
    rotor_free(&r);
}

START_TEST(test_pinned_pinned)
{
    /* Stocky beam (L/D = 10): shear and rotary inertia change the frequencies by
     * c_T = (k r)^2 (1 + E/(kappa G))/2 (1.2 % .. 11 %), so compare with the
     * Timoshenko closed form. The element's rotation field is one degree below
     * its deflection, so that part (a fraction c_T of the Rayleigh quotient)
     * converges at O(h^2): relative error <= c_T (k h)^2/6 (linear-interpolation
     * energy error (k h)^2/12, doubled for numerator and denominator), plus the
     * O(h^4) bending term. The order itself is checked between 20 and 40 elements. */
    const double L = 1.0, D = 0.1, kappa = 0.9, rho = 7850, nu = 0.3;
    double f20[3], f40[3], EI_rA = 210e9 * D * D / 16 / rho, rg = D / 4;
    pinned_freqs(20, L, D, kappa, rho, nu, f20);
    pinned_freqs(40, L, D, kappa, rho, nu, f40);
    for (int m = 1; m <= 3; ++m) {
        double k = m * PI / L, exact = rd_test_timo_pinned(k, D, kappa, rho, nu);
        double eb = k * k * sqrt(EI_rA), kh = k * L / 20;
        double cT = 0.5 * (k * rg) * (k * rg) * (1 + 2 * (1 + nu) / kappa);
        double e20 = f20[m - 1] / exact - 1, e40 = f40[m - 1] / exact - 1;
        double tol = cT * kh * kh / 6 + rd_test_fe_tol(kh);
        printf("pinned-pinned L/D=10, mode %d: FE(20 el) %.6f  FE(40 el) %.6f  Timoshenko %.6f "
               "(rel %.2e, %.2e; tol %.1e; order %.2f)  EB %.6f rad/s\n",
               m, f20[m - 1], f40[m - 1], exact, e20, e40, tol, log2(e20 / e40), eb);
        ck_assert_double_le(fabs(e20), tol);
        ck_assert_double_le(fabs(e40), tol / 4);
        /* second order: the error ratio is 4 (3..5 allows the O(h^4) admixture) */
        ck_assert_double_ge(e20 / e40, 3.0);
        ck_assert_double_le(e20 / e40, 5.0);
    }
}
END_TEST

START_TEST(test_pinned_slender_eb)
{
    /* L/D = 1000: Timoshenko corrections ~ (k r)^2 (1 + E/(kappa G))/2 <= 1.1e-5 (mode 3) */
    const double L = 1.0, D = 0.001, kappa = 0.9, rho = 7850, nu = 0.3;
    const int nel = 20;
    rotor r;
    build_beam(&r, nel, L, D, kappa, rho, nu);
    pin_ends(&r, nel);
    rd_modal_system s = sys_of(&r);
    rd_modal_result res;
    ck_assert_int_eq(rd_modal_solve(&s, 0.0, 6, NULL, &res), RD_OK);
    double EI_rA = 210e9 * D * D / 16 / rho, rg = D / 4, ekg = 2 * (1 + nu) / kappa;
    for (int m = 1; m <= 3; ++m) {
        double k = m * PI / L, eb = k * k * sqrt(EI_rA), fe = res.modes[2 * (m - 1)].freq;
        double corr = 0.5 * (k * rg) * (k * rg) * (1 + ekg);
        double tol = rd_test_fe_tol(k * L / nel) + 2 * corr, err = fe / eb - 1;
        printf("pinned-pinned L/D=1000, mode %d: FE %.6f  EB %.6f rad/s (rel %.2e, tol %.1e)\n", m,
               fe, eb, err, tol);
        ck_assert_double_le(fabs(err), tol);
    }
    rd_modal_result_free(&res);
    rotor_free(&r);
}
END_TEST

START_TEST(test_free_free)
{
    /* slender free-free beam vs Euler-Bernoulli (beta L)^2 sqrt(EI/(rho A L^4)) */
    const double L = 1.0, D = 0.001, kappa = 0.9, rho = 7850, nu = 0.3;
    const double bl[3] = {4.730040744862704, 7.853204624095838, 10.995607838001671};
    const int nel = 30;
    rotor r;
    build_beam(&r, nel, L, D, kappa, rho, nu);
    rd_modal_system s = sys_of(&r);
    rd_modal_opts o = rd_modal_opts_default();
    /* rigid-body zeros come out at ~sqrt(eps) lambda_max ~ 0.2 rad/s; the first
     * flexible mode is 28.9 rad/s: a 1 rad/s floor separates them */
    o.freq_floor = 1.0;
    rd_modal_result res;
    ck_assert_int_eq(rd_modal_solve(&s, 0.0, 6, &o, &res), RD_OK);
    ck_assert_int_eq(res.count, 6);
    double EI_rA = 210e9 * D * D / 16 / rho, rg = D / 4, ekg = 2 * (1 + nu) / kappa;
    for (int m = 0; m < 3; ++m) {
        double beta = bl[m] / L, eb = beta * beta * sqrt(EI_rA), fe = res.modes[2 * m].freq;
        double corr = 0.5 * (beta * rg) * (beta * rg) * (1 + ekg);
        double tol = rd_test_fe_tol(beta * L / nel) + 2 * corr, err = fe / eb - 1;
        printf("free-free L/D=1000, %d el, mode %d: FE %.6f  EB %.6f rad/s (rel %.2e, tol %.1e)\n",
               nel, m + 1, fe, eb, err, tol);
        ck_assert_double_le(fabs(err), tol);
    }
    rd_modal_result_free(&res);
    rotor_free(&r);
}
END_TEST

/* Roots of m Id v^4 - m Ip w v^3 - (k11 Id + k22 m) v^2 + k11 Ip w v + det k = 0, the
 * circular-whirl equation of the disc on a massless cantilever (v > 0 forward). */
static int cantilever_roots(double m, double id, double ip, double w, const double k[3],
                            double roots[4])
{
    double c[4] = {-m * ip * w, -(k[0] * id + k[2] * m), k[0] * ip * w, k[0] * k[2] - k[1] * k[1]};
    double comp[16] = {0}, wr[4], wi[4];
    for (int j = 0; j < 4; ++j)
        comp[j] = -c[j] / (m * id);
    for (int i = 1; i < 4; ++i)
        comp[i * 4 + i - 1] = 1.0;
    int info = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', 4, comp, 4, wr, wi, NULL, 1, NULL, 1);
    for (int i = 0; i < 4; ++i)
        roots[i] = wr[i];
    return info;
}

START_TEST(test_cantilever_disc)
{
    const double L = 0.5, D = 0.02, m = 10.0, id = 0.05, ip = 0.1;
    const double EI = 210e9 * PI * pow(D, 4) / 64;
    const double k[3] = {12 * EI / pow(L, 3), -6 * EI / (L * L), 4 * EI / L};
    rotor r;
    /* massless, shear-rigid element (kappa = 1e9 -> phi ~ 1e-9): the EB tip matrix */
    build_beam(&r, 1, L, D, 1e9, 0.0, 0.3);
    add_disc(&r, 1, m, id, ip);
    bool drop[8] = {true, true, true, true, false, false, false, false};
    rotor_reduce(&r, drop);
    rd_modal_system s = sys_of(&r);
    double maxerr = 0;
    for (int i = 0; i <= 10; ++i) {
        double w = 100.0 * i, roots[4];
        rd_modal_result res;
        ck_assert_int_eq(cantilever_roots(m, id, ip, w, k, roots), 0);
        ck_assert_int_eq(rd_modal_solve(&s, w, 4, NULL, &res), RD_OK);
        ck_assert_int_eq(res.count, 4);
        for (int j = 0; j < 4; ++j) {
            const rd_modal_mode *md = &res.modes[j];
            int best = 0;
            for (int q = 1; q < 4; ++q)
                if (fabs(fabs(roots[q]) - md->freq) < fabs(fabs(roots[best]) - md->freq))
                    best = q;
            double err = fabs(md->freq / fabs(roots[best]) - 1);
            maxerr = fmax(maxerr, err);
            /* phi ~ 1e-9 shear flexibility and round-off: 1e-7 */
            ck_assert_double_le(err, 1e-7);
            if (w > 0) /* a forward root (v > 0) must be labelled forward at every w > 0 */
                ck_assert_int_eq(md->whirl, roots[best] > 0 ? RD_WHIRL_FORWARD : RD_WHIRL_BACKWARD);
            if (i == 10 || i == 1)
                printf("cantilever disc w=%4.0f: mode %d %s %.6f (closed form %.6f) rad/s\n", w, j,
                       rd_modal_whirl_name(md->whirl), md->freq, roots[best]);
        }
        rd_modal_result_free(&res);
    }
    printf("cantilever disc: max relative error %.2e over 11 speeds x 4 modes\n", maxerr);
    rotor_free(&r);
}
END_TEST

/* Jeffcott rotor: point disc m at mid-span of a massless shaft on rigid pins,
 * damping c at the disc; k = 48 EI / L^3. Slopes are massless: M is singular. */
static void build_jeffcott(rotor *r, double *k, double *m, double *c)
{
    const double L = 0.6, D = 0.02, zeta = 0.02;
    build_beam(r, 2, L, D, 1e9, 0.0, 0.3);
    *m = 20.0;
    *k = 48 * 210e9 * PI * pow(D, 4) / 64 / pow(L, 3);
    *c = 2 * zeta * sqrt(*k * *m);
    add_disc(r, 1, *m, 0.0, 0.0);
    add_support(r, 1, 0.0, *c);
    pin_ends(r, 2);
}

START_TEST(test_jeffcott_modal)
{
    rotor r;
    double k, m, c;
    build_jeffcott(&r, &k, &m, &c);
    rd_modal_system s = sys_of(&r);
    double wn = sqrt(k / m), zeta = c / (2 * sqrt(k * m)), wd = wn * sqrt(1 - zeta * zeta);
    rd_modal_result res;
    ck_assert_int_eq(rd_modal_solve(&s, 0.0, 2, NULL, &res), RD_OK);
    ck_assert_int_eq(res.count, 2);
    ck_assert_int_eq(res.method_used, RD_MODAL_GENERALISED);
    ck_assert_int_gt(res.infinite, 0);
    /* phi ~ 1e-9 and round-off of the QZ with infinite eigenvalues: 1e-8 */
    ck_assert_double_le(fabs(res.modes[0].freq / wd - 1), 1e-8);
    ck_assert_double_le(fabs(res.modes[0].zeta / zeta - 1), 1e-8);
    double ld = 2 * PI * zeta / sqrt(1 - zeta * zeta);
    ck_assert_double_le(fabs(res.modes[0].log_dec / ld - 1), 1e-8);
    /* the degenerate pair is split into one forward and one backward circular orbit */
    ck_assert_int_eq(res.modes[0].whirl + res.modes[1].whirl, 0);
    ck_assert_double_le(fabs(fabs(res.modes[0].whirl_index) - 1), 1e-9);
    printf("Jeffcott: w_d %.9f (closed form %.9f), zeta %.6f, %d infinite eigenvalues\n",
           res.modes[0].freq, wd, res.modes[0].zeta, res.infinite);
    rd_modal_result_free(&res);

    rd_modal_opts o = rd_modal_opts_default();
    o.method = RD_MODAL_STANDARD;
    ck_assert_int_eq(rd_modal_solve(&s, 0.0, 2, &o, &res), RD_EINVAL);
    ck_assert_ptr_nonnull(strstr(rd_modal_result_errmsg(&res), "no mass"));
    rd_modal_result_free(&res);

    double speeds[41];
    for (int i = 0; i < 41; ++i)
        speeds[i] = 2 * wn * i / 40.0;
    rd_campbell cb;
    ck_assert_int_eq(rd_modal_campbell(&s, speeds, 41, 2, NULL, &cb), RD_OK);
    ck_assert_int_eq(cb.ncritical, 1);
    /* Brent to 1e-9 relative on a speed-independent branch; phi ~ 1e-9 */
    ck_assert_double_le(fabs(cb.critical[0] / wd - 1), 1e-8);
    printf("Jeffcott: critical speed %.9f rad/s (closed form %.9f)\n", cb.critical[0], wd);
    rd_campbell_free(&cb);
    rotor_free(&r);
}
END_TEST

START_TEST(test_jeffcott_unbalance)
{
    rotor r;
    double k, m, c;
    build_jeffcott(&r, &k, &m, &c);
    rd_modal_system s = sys_of(&r);
    const double mu = 1e-3, e = 0.01; /* 1 g at 10 mm */
    double wn = sqrt(k / m), zeta = c / (2 * sqrt(k * m));
    /* after pinning node 0 keeps tx, ty: node 1 x, y are DOFs 2, 3 */
    ck_assert(r.dofs[2].node == 1 && r.dofs[2].kind == 'x' && r.dofs[3].kind == 'y');
    rd_unbalance_load ld = {2, 3, mu, e, 0.3};
    int out[2] = {2, 3};
    enum { NS = 101 };
    double speeds[NS];
    for (int i = 0; i < NS; ++i)
        speeds[i] = wn * (0.5 + i / (double)(NS - 1));
    rd_unbalance_result u;
    ck_assert_int_eq(rd_unbalance_sweep(&s, &ld, 1, speeds, NS, out, 2, 4, &u), RD_OK);
    double maxa = 0, maxp = 0;
    for (int i = 0; i < NS; ++i) {
        double w = speeds[i];
        double amp = mu * e * w * w / sqrt(pow(k - m * w * w, 2) + pow(c * w, 2));
        double lag = atan2(c * w, k - m * w * w); /* in [0, pi] */
        for (int o = 0; o < 2; ++o) {
            maxa = fmax(maxa, fabs(u.amplitude[i * 2 + o] / amp - 1));
            maxp = fmax(maxp, fabs(u.phase[i * 2 + o] - lag));
        }
    }
    /* direct solve of a 10-DOF system, condition ~ 1/zeta: round-off 1e-10 */
    ck_assert_double_le(maxa, 1e-10);
    ck_assert_double_le(maxp, 1e-10);
    double wpk = wn / sqrt(1 - 2 * zeta * zeta);
    double apk = mu * e / (m * 2 * zeta * sqrt(1 - zeta * zeta));
    ck_assert_int_eq(u.npeaks[0], 1);
    /* |X| is flat at the peak: its maximiser is only defined to ~sqrt(eps) relative
     * (amplitude rounding 1e-16 vs curvature), so 1e-6 on the speed; the peak value
     * itself to 1e-10 */
    ck_assert_double_le(fabs(u.peak_speed[0] / wpk - 1), 1e-6);
    ck_assert_double_le(fabs(u.peak_amp[0] / apk - 1), 1e-10);
    printf("Jeffcott unbalance: max rel amplitude err %.2e, max phase err %.2e rad\n", maxa, maxp);
    printf("Jeffcott unbalance: peak %.9f rad/s %.9e m (closed form %.9f, %.9e; rel %.1e, %.1e)\n",
           u.peak_speed[0], u.peak_amp[0], wpk, apk, u.peak_speed[0] / wpk - 1,
           u.peak_amp[0] / apk - 1);
    rd_unbalance_result_free(&u);

    rotor_free(&r);
}
END_TEST

/* Seed rotor of physics-spec §3 Sec. 3.2: 10 elements, disc at node 5. k_sup <= 0: pins. */
static void build_seed(rotor *r, double k_sup)
{
    const double L = 0.6, D = 0.05;
    rd_timo_section s = {L / 10, D, 0.0, 210e9, 0.4, 7850, 0.9, 0.0, 0.0, 0.0};
    double md, id, ip;
    rotor_init(r, 11, L);
    for (int e = 0; e < 10; ++e)
        add_element(r, e, &s);
    ck_assert_int_eq(rd_disc_properties(0.4, 0.03, 7850, 0.0, &md, &id, &ip), 0);
    add_disc(r, 5, md, id, ip);
    if (k_sup > 0) {
        add_support(r, 0, k_sup, 0.0);
        add_support(r, 10, k_sup, 0.0);
    } else {
        pin_ends(r, 10);
    }
}

START_TEST(test_seed_rotor)
{
    rotor r;
    build_seed(&r, 1e7);
    rd_modal_system s = sys_of(&r);
    rd_modal_result res;
    ck_assert_int_eq(rd_modal_solve(&s, 0.0, 8, NULL, &res), RD_OK);
    for (int j = 0; j < res.count; ++j)
        printf("seed rotor k=1e7 N/m, 0 rpm: mode %d %.3f rad/s (%.3f Hz) %s\n", j,
               res.modes[j].freq, res.modes[j].freq / (2 * PI),
               rd_modal_whirl_name(res.modes[j].whirl));
    rd_modal_result_free(&res);
    rotor_free(&r);

    /* spec sign check (same supports): conical forward 1390 -> 2245 -> 2971 rad/s,
     * backward -> 823 -> 536 at 0, 1000, 2000 rad/s; track the conical pair. */
    build_seed(&r, 1e7);
    s = sys_of(&r);
    double sp[21];
    for (int i = 0; i <= 20; ++i)
        sp[i] = 100.0 * i;
    rd_campbell cb;
    ck_assert_int_eq(rd_modal_campbell(&s, sp, 21, 4, NULL, &cb), RD_OK);
    for (int t = 0; t < cb.ntracks; ++t)
        printf("seed rotor k=1e7, track %d: %.1f / %.1f / %.1f rad/s at 0/1000/2000, %s\n", t,
               cb.track[t].freq, cb.track[10 * 4 + t].freq, cb.track[20 * 4 + t].freq,
               rd_modal_whirl_name(cb.track[20 * 4 + t].whirl));
    int fw = -1, bw = -1;
    for (int t = 0; t < cb.ntracks; ++t) {
        if (fabs(cb.track[t].freq / 1390 - 1) > 0.01)
            continue;
        if (cb.track[20 * 4 + t].whirl == RD_WHIRL_FORWARD)
            fw = t;
        else
            bw = t;
    }
    ck_assert(fw >= 0 && bw >= 0);
    for (int i = 1; i <= 20; ++i) { /* forward rises, backward falls, labels stay */
        ck_assert_double_gt(cb.track[i * 4 + fw].freq, cb.track[(i - 1) * 4 + fw].freq);
        ck_assert_double_lt(cb.track[i * 4 + bw].freq, cb.track[(i - 1) * 4 + bw].freq);
        ck_assert_int_eq(cb.track[i * 4 + fw].whirl, RD_WHIRL_FORWARD);
        ck_assert_int_eq(cb.track[i * 4 + bw].whirl, RD_WHIRL_BACKWARD);
    }
    /* the spec quotes 4 digits: 0.1 % */
    double ref[2][3] = {{1390, 2245, 2971}, {1390, 823, 536}};
    for (int q = 0; q < 3; ++q) {
        ck_assert_double_le(fabs(cb.track[q * 40 + fw].freq / ref[0][q] - 1), 1e-3);
        ck_assert_double_le(fabs(cb.track[q * 40 + bw].freq / ref[1][q] - 1), 1e-3);
    }
    printf("seed rotor k=1e7: %d forward critical speeds, first %.3f rad/s\n", cb.ncritical,
           cb.ncritical ? cb.critical[0] : 0.0);
    rd_campbell_free(&cb);
    rotor_free(&r);
}
END_TEST

START_TEST(test_tracking_crossing)
{
    /* seed rotor on 1e7 N/m springs, 0..3000 rad/s: the falling conical backward
     * branch crosses lower modes; sorting would swap labels there, MAC tracking
     * must keep every track smooth and its whirl label constant for w > 0. */
    rotor r;
    build_seed(&r, 1e7);
    rd_modal_system s = sys_of(&r);
    enum { NS = 61, NM = 4 };
    double sp[NS];
    for (int i = 0; i < NS; ++i)
        sp[i] = 50.0 * i;
    rd_campbell cb;
    ck_assert_int_eq(rd_modal_campbell(&s, sp, NS, NM, NULL, &cb), RD_OK);
    ck_assert_int_eq(cb.ntracks, NM);
    int crossings = 0;
    for (int i = 1; i < NS; ++i)
        for (int t = 0; t < NM; ++t) {
            const rd_modal_mode *a = &cb.track[(i - 1) * NM + t], *b = &cb.track[i * NM + t];
            if (i > 1)
                ck_assert_int_eq(a->whirl, b->whirl);
            ck_assert_double_gt(cb.track_mac[i * NM + t], 0.9);
            for (int u = t + 1; u < NM; ++u) {
                double d0 = a->freq - cb.track[(i - 1) * NM + u].freq;
                double d1 = b->freq - cb.track[i * NM + u].freq;
                crossings += d0 * d1 < 0;
            }
        }
    printf("tracking: %d track crossings over 0..3000 rad/s; final tracks", crossings);
    for (int t = 0; t < NM; ++t)
        printf(" %.1f(%s)", cb.track[(NS - 1) * NM + t].freq,
               rd_modal_whirl_name(cb.track[(NS - 1) * NM + t].whirl));
    printf("; critical speeds:");
    for (int k = 0; k < cb.ncritical; ++k)
        printf(" %.3f", cb.critical[k]);
    printf(" rad/s\n");
    ck_assert_int_ge(crossings, 1);
    rd_campbell_free(&cb);
    rotor_free(&r);
}
END_TEST

/* Fast path (eigenvalues without vectors + pencil inverse iteration, banded sweep)
 * against the full dgeev/dggev reference and the dense zgesv solve. Both eigen-paths
 * run a backward-stable QR on the same balanced matrix, so frequencies differ by
 * ~eps ||A_bal|| / |lambda| ~ 1e-12 here; the brief's bound 1e-10 leaves a margin of
 * 100. Vectors: MAC 1 - 1e-8 (an eigenvector's rounding error is ~1e-13 / gap). */
static void compare_campbell(const rd_modal_system *s, const double *sp, int ns, int nm)
{
    rd_modal_opts ref = rd_modal_opts_default(), fast = rd_modal_opts_default();
    ref.reference = true;
    ref.shapes = fast.shapes = true;
    rd_campbell a, b;
    ck_assert_int_eq(rd_modal_campbell(s, sp, ns, nm, &fast, &a), RD_OK);
    ck_assert_int_eq(rd_modal_campbell(s, sp, ns, nm, &ref, &b), RD_OK);
    ck_assert_int_eq(a.ntracks, b.ntracks);
    ck_assert_int_eq(a.ncritical, b.ncritical);
    double worst = 0.0, macmin = 1.0;
    for (int i = 0; i < ns; ++i) {
        ck_assert_int_eq(a.sorted_count[i], b.sorted_count[i]);
        for (int t = 0; t < nm; ++t) {
            const rd_modal_mode *p = &a.track[i * nm + t], *q = &b.track[i * nm + t];
            worst = fmax(worst, fabs(p->freq / q->freq - 1));
            ck_assert_int_eq(p->whirl, q->whirl); /* same tracks, same labels */
            const rd_modal_mode *u = &a.sorted[i * nm + t], *v = &b.sorted[i * nm + t];
            worst = fmax(worst, fabs(u->freq / v->freq - 1));
            ck_assert_int_eq(u->whirl, v->whirl);
            /* shapes of a degenerate pair are fixed only up to the split rotation */
            size_t o = ((size_t)i * nm + t) * s->n;
            bool pair = (t > 0 && fabs(v->freq / b.sorted[i * nm + t - 1].freq - 1) < 1e-8) ||
                        (t + 1 < nm && fabs(v->freq / b.sorted[i * nm + t + 1].freq - 1) < 1e-8);
            if (!pair)
                macmin = fmin(macmin, rd_modal_mac(s->n, a.shape + o, b.shape + o));
        }
    }
    for (int k = 0; k < a.ncritical; ++k) {
        ck_assert_int_eq(a.critical_track[k], b.critical_track[k]);
        worst = fmax(worst, fabs(a.critical[k] / b.critical[k] - 1));
    }
    printf("fast vs reference, %d speeds x %d modes: max rel frequency/critical diff %.2e, "
           "min MAC %.15f\n",
           ns, nm, worst, macmin);
    ck_assert_double_le(worst, 1e-10);
    ck_assert_double_ge(macmin, 1 - 1e-8);
    rd_campbell_free(&a);
    rd_campbell_free(&b);
}

START_TEST(test_fast_vs_reference)
{
    rotor r;
    build_seed(&r, 1e7); /* standard form, degenerate pairs at 0 rad/s, branch crossings */
    rd_modal_system s = sys_of(&r);
    enum { NS = 61 };
    double sp[NS], spj[41];
    for (int i = 0; i < NS; ++i)
        sp[i] = 50.0 * i;
    compare_campbell(&s, sp, NS, 6);
    rotor_free(&r);

    double k, m, c;
    build_jeffcott(&r, &k, &m, &c); /* singular M: the generalised (dggev) path */
    s = sys_of(&r);
    for (int i = 0; i < 41; ++i)
        spj[i] = 2 * sqrt(k / m) * i / 40.0;
    compare_campbell(&s, spj, 41, 2);
    rotor_free(&r);

    /* banded sweep vs the dense zgesv of rd_unbalance_solve: both are Gaussian elimination
     * with the same partial pivots (the band only skips zeros), so they agree to
     * rounding, normwise ~cond eps ~ 1e-13 near the lightly damped peak; 1e-10. Normwise
     * (over the outputs): DOF 22, the disc tilt, is a nodal point by symmetry and carries
     * rounding only. */
    build_seed(&r, 1e7);
    add_support(&r, 0, 0.0, 1e3);
    add_support(&r, 10, 0.0, 1e3);
    s = sys_of(&r);
    rd_unbalance_load ld = {20, 21, 29.594, 1.5e-4, 0.3};
    int out[3] = {20, 21, 22};
    enum { NU = 301 };
    double su[NU], worst = 0.0;
    for (int i = 0; i < NU; ++i)
        su[i] = 10.0 * i;
    rd_unbalance_result u;
    ck_assert_int_eq(rd_unbalance_sweep(&s, &ld, 1, su, NU, out, 3, 2, &u), RD_OK);
    for (int i = 0; i < NU; ++i) {
        double complex x[44];
        ck_assert_int_eq(rd_unbalance_solve(&s, &ld, 1, su[i], x, NULL), RD_OK);
        double scale = 0.0, diff = 0.0;
        for (int o = 0; o < 3; ++o) {
            scale = fmax(scale, cabs(x[out[o]]));
            diff = fmax(diff, cabs(u.amp[i * 3 + o] - x[out[o]]));
        }
        if (scale > 0)
            worst = fmax(worst, diff / scale);
    }
    printf("banded sweep vs dense zgesv: max normwise rel diff %.2e over %d speeds\n", worst, NU);
    ck_assert_double_le(worst, 1e-10);
    rd_unbalance_result_free(&u);
    rotor_free(&r);
}
END_TEST

START_TEST(test_bad_input)
{
    double m[1] = {NAN}, k[1] = {1.0};
    rd_modal_system s = {.n = 1, .M = m, .K = k};
    rd_modal_result res;
    ck_assert_int_eq(rd_modal_solve(&s, 0.0, 1, NULL, &res), RD_EINVAL);
    ck_assert_ptr_nonnull(strstr(rd_modal_result_errmsg(&res), "non-finite"));
    rd_modal_result_free(&res);
    ck_assert_str_eq(rd_modal_result_errmsg(&res), "");
    m[0] = 1.0;
    ck_assert_int_eq(rd_modal_solve(&s, 0.0, 0, NULL, &res), RD_EINVAL);
    ck_assert_ptr_nonnull(strstr(rd_modal_result_errmsg(&res), "modes >= 1"));
    rd_modal_result_free(&res);
    ck_assert_int_eq(rd_modal_solve(&s, 0.0, 1, NULL, &res), RD_OK);
    ck_assert_str_eq(rd_modal_result_errmsg(&res), "");
    ck_assert_double_le(fabs(res.modes[0].freq - 1.0), 1e-14);
    ck_assert_int_eq(res.modes[0].whirl, RD_WHIRL_MIXED); /* no DOF description */
    rd_modal_result_free(&res);
    double sp[2] = {1.0, 0.5};
    rd_campbell cb;
    ck_assert_int_eq(rd_modal_campbell(&s, sp, 2, 1, NULL, &cb), RD_EINVAL);
    ck_assert_ptr_nonnull(strstr(rd_campbell_errmsg(&cb), "strictly ascending"));
    rd_campbell_free(&cb);
    rd_unbalance_load ld = {0, 0, 1.0, 1.0, 0.0};
    double complex x[1];
    ck_assert_int_eq(rd_unbalance_solve(&s, &ld, 1, 1.0, x, NULL), RD_EINVAL);
    /* undamped 2-DOF system driven exactly at its resonance: K - w^2 M = 0 exactly */
    double m2[4] = {1, 0, 0, 1}, k2[4] = {4, 0, 0, 4};
    rd_modal_system s2 = {.n = 2, .M = m2, .K = k2};
    rd_unbalance_load l2 = {0, 1, 1.0, 1.0, 0.0};
    double complex x2[2];
    char *err = NULL;
    ck_assert_int_eq(rd_unbalance_solve(&s2, &l2, 1, 2.0, x2, &err), RD_ESOLVER);
    ck_assert_ptr_nonnull(err);
    ck_assert_ptr_nonnull(strstr(err, "singular"));
    free(err);
    /* off resonance: X = m e w^2 / (k - m w^2), Y = -i X */
    ck_assert_int_eq(rd_unbalance_solve(&s2, &l2, 1, 1.0, x2, &err), RD_OK);
    ck_assert_ptr_null(err);
    ck_assert_double_le(cabs(x2[0] - 1.0 / 3.0), 1e-15);
    ck_assert_double_le(cabs(x2[1] + I / 3.0), 1e-15);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("modal");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_pinned_pinned);
    tcase_add_test(tc, test_pinned_slender_eb);
    tcase_add_test(tc, test_free_free);
    tcase_add_test(tc, test_cantilever_disc);
    tcase_add_test(tc, test_jeffcott_modal);
    tcase_add_test(tc, test_jeffcott_unbalance);
    tcase_add_test(tc, test_seed_rotor);
    tcase_add_test(tc, test_tracking_crossing);
    tcase_add_test(tc, test_fast_vs_reference);
    tcase_add_test(tc, test_bad_input);
    suite_add_tcase(s, tc);
    int nf = rd_test_run(s, CK_NOFORK);
    return nf != 0;
}
