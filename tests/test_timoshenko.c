/* test_timoshenko.c - the Timoshenko element and rigid disc of models/timoshenko.h
 * against closed forms (physics-spec §3). */
#include <check.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "models/timoshenko.h"
#include "support/rd_test.h"

#define PI 3.14159265358979323846

/* Sec. 3.2 shaft element: l = 0.06 m, D = 0.05 m, E = 210 GPa, nu = 0.4, kappa = 0.9. */
static const rd_timo_section SEC32 = {0.06, 0.05, 0.0, 210e9, 0.4, 7850.0, 0.9, 0.0, 0.0, 0.0};

static double maxabs4(const double *A)
{
    double m = 0.0;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            m = fmax(m, fabs(A[4 * i + j]));
    return m;
}

/* Largest |A - f B| over max|A|. */
static double reldiff4(const double *A, double f, const double *B)
{
    double m = 0.0;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            m = fmax(m, fabs(A[4 * i + j] - f * B[4 * i + j]));
    return m / maxabs4(A);
}

static double quad4(const double *A, const double u[4], const double w[4])
{
    double s = 0.0;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            s += u[i] * A[4 * i + j] * w[j];
    return s;
}

static const rd_timo_section *sections(int k)
{
    static const rd_timo_section s[] = {
        {0.06, 0.05, 0.0, 210e9, 0.4, 7850.0, 0.9, 0.0, 0.0, 0.0},    /* Sec. 3.2, phi = 1.62 */
        {0.5, 0.03, 0.0, 70e9, 0.33, 2700.0, 0.0, 0.0, 0.0, 0.0},     /* slender, Cowper */
        {0.02, 0.08, 0.05, 200e9, 0.29, 7800.0, 0.0, 0.0, 0.0, 0.0},  /* short tube, Cowper */
        {1.0, 0.01, 0.004, 110e9, 0.0, 4400.0, 0.75, 0.0, 0.0, 0.0}}; /* nu = 0 */
    return &s[k];
}

START_TEST(test_phi_and_cowper)
{
    rd_timo_element e;
    ck_assert_int_eq(rd_timoshenko_element(&SEC32, &e), 0);
    /* physics-spec §3 gives phi = 1.620 to 4 digits: |error| <= 5e-4 from rounding. */
    ck_assert_double_eq_tol(e.phi, 1.620, 5e-4);
    rd_timo_section s = SEC32;
    s.poisson = 0.3;
    ck_assert_int_eq(rd_timoshenko_element(&s, &e), 0);
    ck_assert_double_eq_tol(e.phi, 1.505, 5e-4);
    /* Cowper, solid: 6(1.3)/(8.8); thin tube limit m -> 1: 2(1+nu)/(4+3nu) (Cowper 1966). */
    ck_assert_double_eq_tol(rd_timoshenko_cowper(0.3, 0.0), 7.8 / 8.8, 1e-15);
    ck_assert_double_eq_tol(rd_timoshenko_cowper(0.3, 1.0), 2.6 / 4.9, 1e-15);
    /* kappa <= 0 selects Cowper: same phi as giving it explicitly (round-off only). */
    rd_timo_section a = SEC32, b = SEC32;
    rd_timo_element ea, eb;
    a.kappa = 0.0;
    b.kappa = rd_timoshenko_cowper(0.4, 0.0);
    ck_assert_int_eq(rd_timoshenko_element(&a, &ea), 0);
    ck_assert_int_eq(rd_timoshenko_element(&b, &eb), 0);
    ck_assert_double_eq_tol(ea.phi, eb.phi, 1e-14 * eb.phi);
    ck_assert_double_eq_tol(e.mass, 7850.0 * PI * 0.025 * 0.025 * 0.06, 1e-12);
}
END_TEST

START_TEST(test_rejects_bad_sections)
{
    rd_timo_element e;
    memset(&e, 0x5a, sizeof e);
    const rd_timo_element before = e;
    rd_timo_section s = SEC32;
    s.poisson = 0.5;
    ck_assert_int_eq(rd_timoshenko_element(&s, &e), -1);
    s = SEC32;
    s.d_inner = s.d_outer;
    ck_assert_int_eq(rd_timoshenko_element(&s, &e), -1);
    s = SEC32;
    s.length = NAN;
    ck_assert_int_eq(rd_timoshenko_element(&s, &e), -1);
    s = SEC32;
    s.E = 0.0;
    ck_assert_int_eq(rd_timoshenko_element(&s, &e), -1);
    ck_assert(memcmp(&e, &before, sizeof e) == 0);
    double m, id, ip;
    ck_assert_int_eq(rd_disc_properties(0.4, 0.03, 7850.0, 0.4, &m, &id, &ip), -1);
    ck_assert_int_eq(rd_disc_properties(0.4, -0.03, 7850.0, 0.0, &m, &id, &ip), -1);
}
END_TEST

/* K, M, J symmetric to round-off (they are built symmetric: exact equality). */
START_TEST(test_symmetry)
{
    rd_timo_element e;
    ck_assert_int_eq(rd_timoshenko_element(sections(_i), &e), 0);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            ck_assert(e.K[i][j] == e.K[j][i]);
            ck_assert(e.M[i][j] == e.M[j][i]);
            ck_assert(e.J[i][j] == e.J[j][i]);
        }
}
END_TEST

/* Rigid modes: translation [1,0,1,0] and rotation [-l/2,1,l/2,1] (about the
 * element centre) are in the null space of K; their kinetic energies are
 * exact because the shape functions reproduce rigid motion (no shear):
 * u_t^T M u_t = rho A l, u_r^T m_e u_r = rho A l^3/12 (+ rotary rho I l),
 * u_r^T J u_r = 2 rho I l (the polar inertia), u_t^T J u_t = 0.
 * Tolerance: a few hundred ulps of the largest term. */
START_TEST(test_rigid_modes)
{
    const rd_timo_section *s = sections(_i);
    rd_timo_element e;
    ck_assert_int_eq(rd_timoshenko_element(s, &e), 0);
    const double l = s->length, ro = s->d_outer, ri = s->d_inner;
    const double A = PI * (ro * ro - ri * ri) / 4, Ia = PI * (pow(ro, 4) - pow(ri, 4)) / 64;
    const double ut[4] = {1, 0, 1, 0}, ur[4] = {-l / 2, 1, l / 2, 1};
    const double kscale = maxabs4(&e.K[0][0]) * (1 + l);
    for (int i = 0; i < 4; i++) {
        double kt = 0, kr = 0;
        for (int j = 0; j < 4; j++) {
            kt += e.K[i][j] * ut[j];
            kr += e.K[i][j] * ur[j];
        }
        ck_assert_double_le(fabs(kt), 1e-13 * kscale);
        ck_assert_double_le(fabs(kr), 1e-13 * kscale);
    }
    const double mt = s->rho * A * l, mr = s->rho * A * l * l * l / 12 + s->rho * Ia * l;
    ck_assert_double_eq_tol(quad4(&e.M[0][0], ut, ut), mt, 1e-13 * mt);
    ck_assert_double_eq_tol(quad4(&e.M[0][0], ur, ur), mr, 1e-13 * mr);
    ck_assert_double_eq_tol(quad4(&e.J[0][0], ur, ur), 2 * s->rho * Ia * l,
                            1e-13 * s->rho * Ia * l);
    ck_assert_double_le(fabs(quad4(&e.J[0][0], ut, ut)), 1e-13 * maxabs4(&e.J[0][0]));
    ck_assert_double_le(fabs(quad4(&e.M[0][0], ut, ur)), 1e-13 * mr / l);
}
END_TEST

/* phi -> 0 (kappa = 1e12): the textbook Euler-Bernoulli matrices (Przemieniecki;
 * Friswell et al. 2010 eq. 5.86-5.90). The difference is O(phi) ~ 1e-12. */
START_TEST(test_euler_bernoulli_limit)
{
    rd_timo_section s = SEC32;
    s.kappa = 1e12;
    rd_timo_element e;
    ck_assert_int_eq(rd_timoshenko_element(&s, &e), 0);
    ck_assert_double_le(e.phi, 1e-11);
    const double l = s.length, A = PI * 0.05 * 0.05 / 4, Ia = PI * pow(0.05, 4) / 64;
    const double l2 = l * l;
    const double K0[4][4] = {{12, 6 * l, -12, 6 * l},
                             {6 * l, 4 * l2, -6 * l, 2 * l2},
                             {-12, -6 * l, 12, -6 * l},
                             {6 * l, 2 * l2, -6 * l, 4 * l2}};
    const double MT[4][4] = {{156, 22 * l, 54, -13 * l},
                             {22 * l, 4 * l2, 13 * l, -3 * l2},
                             {54, 13 * l, 156, -22 * l},
                             {-13 * l, -3 * l2, -22 * l, 4 * l2}};
    const double MR[4][4] = {{36, 3 * l, -36, 3 * l},
                             {3 * l, 4 * l2, -3 * l, -l2},
                             {-36, -3 * l, 36, -3 * l},
                             {3 * l, -l2, -3 * l, 4 * l2}};
    double Mt[4][4], Mr[4][4];
    ck_assert_double_le(reldiff4(&e.K[0][0], s.E * Ia / (l * l2), &K0[0][0]), 1e-10);
    ck_assert_double_le(reldiff4(&e.J[0][0], 2 * s.rho * Ia / (30 * l), &MR[0][0]), 1e-10);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            Mr[i][j] = 0.5 * e.J[i][j];
            Mt[i][j] = e.M[i][j] - Mr[i][j];
        }
    ck_assert_double_le(reldiff4(&Mt[0][0], s.rho * A * l / 420, &MT[0][0]), 1e-10);
    ck_assert_double_le(reldiff4(&Mr[0][0], s.rho * Ia / (30 * l), &MR[0][0]), 1e-10);
}
END_TEST

/* Eigenvalues of K (any phi): 0, 0, 2EI/l (pure bending [0,1,0,-1], no shear)
 * and EI(24 + 6l^2)/(l^3(1+phi)) (the shear mode [2,l,-2,l]); dsyev to ~1e-13. */
START_TEST(test_element_eigenvalues)
{
    const rd_timo_section *s = sections(_i);
    rd_timo_element e;
    ck_assert_int_eq(rd_timoshenko_element(s, &e), 0);
    const double l = s->length, ro = s->d_outer, ri = s->d_inner;
    const double EI = s->E * PI * (pow(ro, 4) - pow(ri, 4)) / 64;
    double a[16], w[4];
    for (int i = 0; i < 16; i++)
        a[i] = e.K[i / 4][i % 4];
    ck_assert_int_eq(LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'N', 'U', 4, a, 4, w), 0);
    double ex[4] = {0, 0, 2 * EI / l, EI * (24 + 6 * l * l) / (l * l * l * (1 + e.phi))};
    if (ex[2] > ex[3]) {
        double t = ex[2];
        ex[2] = ex[3];
        ex[3] = t;
    }
    const double tol = 1e-12 * w[3];
    for (int i = 0; i < 4; i++)
        ck_assert_double_eq_tol(w[i], ex[i], tol);
    /* M positive definite: its smallest eigenvalue > 0. */
    for (int i = 0; i < 16; i++)
        a[i] = e.M[i / 4][i % 4];
    ck_assert_int_eq(LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'N', 'U', 4, a, 4, w), 0);
    ck_assert_double_gt(w[0], 0.0);
}
END_TEST

/* Assemble nel equal elements (plane 1, 2 DOFs per node) into n x n arrays. */
static void assemble(const rd_timo_element *e, int nel, double *K, double *M, double *J)
{
    const int n = 2 * (nel + 1);
    memset(K, 0, sizeof(double) * n * n);
    memset(M, 0, sizeof(double) * n * n);
    memset(J, 0, sizeof(double) * n * n);
    for (int k = 0; k < nel; k++)
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++) {
                const int ij = (2 * k + i) * n + 2 * k + j;
                K[ij] += e->K[i][j];
                M[ij] += e->M[i][j];
                J[ij] += e->J[i][j];
            }
}

/* Cantilever of 4 elements clamped at node 0: tip force F and tip moment C give
 * the exact Timoshenko answers w = F L^3/(3EI) + F L/(kappa G A), psi = F L^2/(2EI)
 * and psi = C L/EI (the element is exact for nodal loads): solve to ~1e-12. */
START_TEST(test_cantilever_static)
{
    enum { NEL = 4, N = 2 * (NEL + 1), NF = N - 2 };
    rd_timo_section s = SEC32;
    s.length = 0.6 / NEL;
    rd_timo_element e;
    ck_assert_int_eq(rd_timoshenko_element(&s, &e), 0);
    double K[N * N], M[N * N], J[N * N], Kf[NF * NF], b[NF * 2];
    int piv[NF];
    assemble(&e, NEL, K, M, J);
    for (int i = 0; i < NF; i++)
        for (int j = 0; j < NF; j++)
            Kf[i * NF + j] = K[(i + 2) * N + j + 2];
    memset(b, 0, sizeof b);
    b[(NF - 2) * 2 + 0] = 1000.0; /* tip force [N] */
    b[(NF - 1) * 2 + 1] = 100.0;  /* tip moment [N m] */
    ck_assert_int_eq(LAPACKE_dgesv(LAPACK_ROW_MAJOR, NF, 2, Kf, NF, piv, b, 2), 0);
    const double L = 0.6, A = PI * 0.05 * 0.05 / 4, EI = s.E * PI * pow(0.05, 4) / 64;
    const double kGA = s.kappa * s.E / (2 * (1 + s.poisson)) * A;
    const double w = 1000 * L * L * L / (3 * EI) + 1000 * L / kGA;
    ck_assert_double_eq_tol(b[(NF - 2) * 2], w, 1e-12 * w);
    ck_assert_double_eq_tol(b[(NF - 1) * 2], 1000 * L * L / (2 * EI), 1e-12 * w / L);
    ck_assert_double_eq_tol(b[(NF - 1) * 2 + 1], 100 * L / EI, 1e-12 * 100 * L / EI);
}
END_TEST

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Whirl frequencies of M z'' - i omega J z' + K z = 0 (z = q1 + i q2, physics-spec §3):
 * z = Z e^{i lambda t} gives (K + omega lambda J - lambda^2 M) Z = 0; lambda > 0 is
 * forward whirl (x = cos, y = sin), lambda < 0 backward. Linearised as
 * lambda [Z; W] = [0 I; M^-1 K  M^-1 omega J] [Z; W]. Fixed DOFs (fix[i] != 0) are
 * removed. Writes the 2m real eigenvalues, sorted, into lam; returns m. */
static int whirl(const double *K, const double *M, const double *J, int n, const int *fix,
                 double omega, double *lam)
{
    int keep[256], m = 0;
    for (int i = 0; i < n; i++)
        if (!fix[i])
            keep[m++] = i;
    const int m2 = 2 * m;
    double *A = calloc((size_t)m2 * m2, sizeof *A), *Mm = calloc((size_t)m * m, sizeof *Mm);
    double *B = calloc((size_t)m * m2, sizeof *B), *wi = calloc((size_t)m2, sizeof *wi);
    int *piv = calloc((size_t)m, sizeof *piv);
    ck_assert(A && Mm && B && wi && piv);
    for (int i = 0; i < m; i++)
        for (int j = 0; j < m; j++) {
            Mm[i * m + j] = M[keep[i] * n + keep[j]];
            B[i * m2 + j] = K[keep[i] * n + keep[j]];
            B[i * m2 + m + j] = omega * J[keep[i] * n + keep[j]];
        }
    ck_assert_int_eq(LAPACKE_dgesv(LAPACK_ROW_MAJOR, m, m2, Mm, m, piv, B, m2), 0);
    for (int i = 0; i < m; i++) {
        A[i * m2 + m + i] = 1.0;
        for (int j = 0; j < m2; j++)
            A[(m + i) * m2 + j] = B[i * m2 + j];
    }
    double vdum[1];
    ck_assert_int_eq(
        LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', m2, A, m2, lam, wi, vdum, 1, vdum, 1), 0);
    /* A conservative gyroscopic system has real whirl frequencies. */
    for (int i = 0; i < m2; i++)
        ck_assert_double_le(fabs(wi[i]), 1e-6 * fabs(lam[i]) + 1e-6);
    qsort(lam, (size_t)m2, sizeof *lam, cmp_double);
    free(A), free(Mm), free(B), free(wi), free(piv);
    return m;
}

/* Pinned-pinned Rayleigh beam (phi -> 0) of 30 elements against the closed form of
 * its sine modes k = n pi/L: lambda^2 (rho A + rho I k^2) - 2 rho I k^2 omega lambda
 * - EI k^4 = 0 (the continuum of K + omega lambda J - lambda^2 M). Forward (lambda > 0)
 * rises with omega. Tolerance 2e-5: cubic Hermite elements with consistent mass
 * have an eigenvalue error ~ (k h)^4/720 (Strang & Fix), 2.7e-6 in lambda^2 for
 * mode 2 at k h = 0.21. */
START_TEST(test_gyroscopic_rayleigh_beam)
{
    enum { NEL = 30, N = 2 * (NEL + 1) };
    const double L = 0.6;
    rd_timo_section s = {L / NEL, 0.05, 0.0, 210e9, 0.3, 7850.0, 1e12, 0.0, 0.0, 0.0};
    rd_timo_element e;
    ck_assert_int_eq(rd_timoshenko_element(&s, &e), 0);
    static double K[N * N], M[N * N], J[N * N], lam[2 * N];
    int fix[N] = {0};
    fix[0] = fix[N - 2] = 1;
    assemble(&e, NEL, K, M, J);
    const double A = PI * 0.05 * 0.05 / 4, Ia = PI * pow(0.05, 4) / 64;
    const double omegas[3] = {0.0, 1e4, 3e4};
    for (int w = 0; w < 3; w++) {
        const int m = whirl(K, M, J, N, fix, omegas[w], lam);
        for (int mode = 1; mode <= 2; mode++) {
            const double k = mode * PI / L, a = s.rho * (A + Ia * k * k);
            const double b = 2 * s.rho * Ia * k * k * omegas[w], c = s.E * Ia * pow(k, 4);
            const double fwd = (b + sqrt(b * b + 4 * a * c)) / (2 * a);
            const double bwd = (b - sqrt(b * b + 4 * a * c)) / (2 * a);
            ck_assert_double_eq_tol(lam[m + mode - 1], fwd, 2e-5 * fwd);
            ck_assert_double_eq_tol(lam[m - mode], bwd, 2e-5 * fabs(bwd));
        }
    }
}
END_TEST

/* The Sec. 3.2 rotor (10 elements, disc of physics-spec §3 at mid-span, pinned
 * ends): the conical mode's forward whirl rises with speed, the backward one
 * falls, and the translational (cylindrical) mode hardly moves. */
START_TEST(test_gyroscopic_conical_mode)
{
    enum { NEL = 10, N = 2 * (NEL + 1) };
    rd_timo_element e;
    ck_assert_int_eq(rd_timoshenko_element(&SEC32, &e), 0);
    double md, Id, Ip;
    ck_assert_int_eq(rd_disc_properties(0.4, 0.03, 7850.0, 0.0, &md, &Id, &Ip), 0);
    /* physics-spec §3 values, given to 5 and 4 digits. */
    ck_assert_double_eq_tol(md, 29.594, 5e-4);
    ck_assert_double_eq_tol(Id, 0.2982, 5e-5);
    ck_assert_double_eq_tol(Ip, 0.5919, 5e-5);
    static double K[N * N], M[N * N], J[N * N], lam[3][2 * N];
    int fix[N] = {0}, m = 0;
    fix[0] = fix[N - 2] = 1;
    assemble(&e, NEL, K, M, J);
    M[10 * N + 10] += md, M[11 * N + 11] += Id, J[11 * N + 11] += Ip;
    for (int w = 0; w < 3; w++)
        m = whirl(K, M, J, N, fix, 1000.0 * w, lam[w]);
    /* Sorted roots: lam[m], lam[m+1] are the forward cylindrical and conical
     * whirls, lam[m-1], lam[m-2] the backward ones (no crossing below 2000 rad/s
     * here). The conical pair splits by far more than 20 % per 1000 rad/s, the
     * cylindrical one (disc at the node of no slope) by < 0.1 %. */
    const double *l0 = lam[0], *l1 = lam[1], *l2 = lam[2];
    ck_assert_double_gt(l1[m + 1], 1.2 * l0[m + 1]);
    ck_assert_double_gt(l2[m + 1], 1.2 * l1[m + 1]);
    ck_assert_double_lt(-l1[m - 2], -l0[m - 2] / 1.2);
    ck_assert_double_lt(-l2[m - 2], -l1[m - 2] / 1.2);
    ck_assert_double_eq_tol(l1[m], l0[m], 1e-3 * l0[m]);
    ck_assert_double_eq_tol(-l1[m - 1], l0[m], 1e-3 * l0[m]);
}
END_TEST

START_TEST(test_disc_properties)
{
    double m, id, ip;
    /* Annular disc against the direct integrals: m = rho pi (r^2 - ri^2) w,
     * Ip = m (r^2 + ri^2)/2, Id = Ip/2 + m w^2/12. */
    ck_assert_int_eq(rd_disc_properties(0.4, 0.03, 7850.0, 0.05, &m, &id, &ip), 0);
    const double mm = 7850.0 * PI * (0.04 - 0.000625) * 0.03;
    ck_assert_double_eq_tol(m, mm, 1e-12 * mm);
    ck_assert_double_eq_tol(ip, mm * (0.04 + 0.000625) / 2, 1e-12 * ip);
    ck_assert_double_eq_tol(id, ip / 2 + mm * 0.03 * 0.03 / 12, 1e-12 * id);
    /* physics-spec §3: an annular disc with the shaft bore gives 29.13 kg. */
    ck_assert_double_eq_tol(m, 29.13, 5e-3);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("timoshenko");
    TCase *tc = tcase_create("element");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_phi_and_cowper);
    tcase_add_test(tc, test_rejects_bad_sections);
    tcase_add_loop_test(tc, test_symmetry, 0, 4);
    tcase_add_loop_test(tc, test_rigid_modes, 0, 4);
    tcase_add_test(tc, test_euler_bernoulli_limit);
    tcase_add_loop_test(tc, test_element_eigenvalues, 0, 4);
    tcase_add_test(tc, test_cantilever_static);
    tcase_add_test(tc, test_gyroscopic_rayleigh_beam);
    tcase_add_test(tc, test_gyroscopic_conical_mode);
    tcase_add_test(tc, test_disc_properties);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    const int nf = rd_test_run(suite(), CK_FORK_GETENV);
    return nf != 0;
}
