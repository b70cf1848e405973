/* test_rotor_system.c - the paper's nonlinear rotor system (issue 5): ball bearings, squirrel
 * cages and MR squeeze-film dampers in netlists (physics-spec §4-§6, netlist-schema §7).
 *
 * Small netlists in tests/data/rotor_*.yaml (a 4-element shaft keeps the Debug run short) and
 * examples/paper/rotor_mrd.yaml itself. Each check says where its tolerance comes from.
 */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/analysis.h"
#include "cli/cli_out.h"
#include "blocks/blocks.h"
#include "io/csv.h"
#include "models/hertz_ball.h"
#include "model/rotor_sim.h"
#include "model/model.h"
#include "solvers/motion_class.h"
#include "models/mrd_film.h"
#include "base/rd_status.h"
#include "model/signals.h"
#include "solvers/spectrum.h"
#include "analyses/steady.h"
#include "support/rd_test.h"

static const double pi = 3.14159265358979323846;

#define DATA RD_SOURCE_DIR "/tests/data/"
#define PAPER RD_SOURCE_DIR "/examples/paper/rotor_mrd.yaml"
#define MAXSIG 12

/* ------------------------------------------------------------------ helpers */

/* Every output sample at t >= t_from of nsig signals: v[k * nsig + j]. */
typedef struct recorder {
    rd_model *m;
    rd_signal sig[MAXSIG];
    size_t nsig;
    double t_from;
    double *t, *v;
    size_t n, cap;
    double *root_t; /* Poincaré root times */
    size_t nroot, root_cap;
} recorder;

static void rec_init(recorder *r, rd_model *m, const char *const *names, size_t n)
{
    memset(r, 0, sizeof(*r));
    r->m = m;
    r->nsig = n;
    ck_assert_uint_le(n, MAXSIG);
    for (size_t j = 0; j < n; j++) {
        rd_diag d;
        rd_diag_init(&d);
        int rc = rd_signal_parse(m, names[j], &r->sig[j], &d, NULL);
        ck_assert_msg(rc == RD_OK, "%s: %s", names[j], d.n ? d.items[0].msg : "");
        rd_diag_free(&d);
    }
}

static void rec_free(recorder *r)
{
    free(r->t);
    free(r->v);
    free(r->root_t);
    memset(r, 0, sizeof(*r));
}

static int rec_out(void *user, const rd_ctx *c, const double *y, const double *yp)
{
    recorder *r = user;
    if (c->t < r->t_from)
        return 0;
    if (r->n == r->cap) {
        r->cap = r->cap ? 2 * r->cap : 1024;
        r->t = realloc(r->t, r->cap * sizeof(double));
        r->v = realloc(r->v, r->cap * r->nsig * sizeof(double));
        if (!r->t || !r->v)
            return 1;
    }
    r->t[r->n] = c->t;
    if (rd_signals_eval(r->m, r->sig, r->nsig, c, y, yp, r->v + r->n * r->nsig) != 0)
        return 1;
    r->n++;
    return 0;
}

static int rec_root(void *user, const rd_ctx *c, const double *y, const double *yp)
{
    recorder *r = user;
    (void)y, (void)yp;
    if (r->nroot == r->root_cap) {
        r->root_cap = r->root_cap ? 2 * r->root_cap : 64;
        r->root_t = realloc(r->root_t, r->root_cap * sizeof(double));
        if (!r->root_t)
            return 1;
    }
    r->root_t[r->nroot++] = c->t;
    return 0;
}

/* Run m from rest at constant speed w for nrev revolutions, recording from rev_from on at
 * spr samples a revolution. Returns the solver's code; stats in *st. */
static int run_rec(rd_model *m, double w, double nrev, double rev_from, int spr, bool poincare,
                   recorder *r, rd_sim_stats *st)
{
    const double T = 2 * pi / w;
    rd_speed sp = {.w0 = w};
    rd_rotor_sim *s = NULL;
    r->t_from = rev_from * T - 0.25 * T / spr;
    int rc = rd_rotor_sim_create(&s, m, &sp, 0.0, RD_INIT_REST, NULL, NULL, poincare);
    if (rc == RD_OK)
        rc = rd_rotor_sim_run(s, nrev * T, T / spr, false, rec_out, poincare ? rec_root : NULL, r);
    if (rc != RD_OK)
        fprintf(stderr, "run failed: %s\n", s ? rd_rotor_sim_errmsg(s) : rd_strerror(rc));
    if (s && st)
        rd_rotor_sim_stats(s, st);
    rd_rotor_sim_free(&s);
    return rc;
}

#define REC(r, k, j) ((r).v[(k) * (r).nsig + (j)])

/* Mean and extremes of the radius sqrt(v_jx^2 + v_jy^2) over the record. */
static void radius_stats(const recorder *r, size_t jx, double *mean, double *lo, double *hi)
{
    double s = 0, a = INFINITY, b = 0;
    for (size_t k = 0; k < r->n; k++) {
        double rad = hypot(REC(*r, k, jx), REC(*r, k, jx + 1));
        s += rad;
        a = fmin(a, rad);
        b = fmax(b, rad);
    }
    *mean = s / (double)r->n;
    if (lo)
        *lo = a;
    if (hi)
        *hi = b;
}

/* ------------------------------------------------------------------ tests */

/* An unbalance-free rotor hanging in its ball bearings under gravity: the loaded zone turns with
 * the cage, so the journal moves at the varying-compliance (VC) frequency
 * N_b omega_cage = N_b r_i/(r_i + r_o) omega = 3.6403 omega (physics-spec §4). The spectrum of
 * x + i y over R revolutions has native bins omega/R apart; the largest bin of a tone lies within
 * half a bin of it, so a peak within dw/2 of 3.6403 omega is the VC tone. The nearest wrong
 * kinematics are 10 or more bins away: a cage at omega/2 (4 omega), the inner-race ball pass
 * N_b (omega - omega_cage) (4.36 omega), or no cage rotation (no tone at all). */
START_TEST(test_vc_frequency)
{
    rd_model *m = rd_test_model(DATA "rotor_gravity.yaml", NULL, 0);
    const double w = 500.0, settle = 10, record = 32;
    const int spr = 64;
    static const char *const names[] = {"brg_l.inner.x", "brg_l.inner.y"};
    recorder r;
    rec_init(&r, m, names, 2);
    ck_assert_int_eq(run_rec(m, w, settle + record, settle, spr, false, &r, NULL), RD_OK);
    /* exactly record * spr samples (the last one at t_end is the start of the next window) */
    size_t n = (size_t)(record * spr);
    ck_assert_uint_ge(r.n, n);
    double *x = malloc(n * sizeof(double)), *y = malloc(n * sizeof(double));
    ck_assert_ptr_nonnull(x);
    ck_assert_ptr_nonnull(y);
    for (size_t k = 0; k < n; k++)
        x[k] = REC(r, k, 0), y[k] = REC(r, k, 1);
    rd_spectrum sp;
    rd_spectrum_opts so = {.pad = 1, .remove_mean = true};
    ck_assert_int_eq(rd_spectrum_compute(x, y, n, 2 * pi / w / spr, w, &so, &sp), RD_OK);
    rd_spectral_peak pk[12];
    size_t np = 0;
    ck_assert_int_eq(rd_spectrum_peaks(&sp, 12, 0.0, pk, &np), RD_OK);
    const double ratio = rd_hertz_ball_cage_ratio(59.2e-3, 70.9e-3);
    const double w_vc = 8 * ratio * w, dw = w / record;
    ck_assert_double_eq_tol(ratio, 59.2 / (59.2 + 70.9), 1e-15);
    bool found = false;
    for (size_t i = 0; i < np; i++)
        if (fabs(pk[i].frequency - w_vc) <= 0.5 * dw) {
            fprintf(stderr,
                    "vc: peak %zu of %zu at %.3f rad/s (%.5f omega, expected %.5f), %.3g m\n",
                    i + 1, np, pk[i].frequency, pk[i].order, w_vc / w, pk[i].amplitude);
            found = true;
        }
    ck_assert_msg(found, "no spectral peak within %g rad/s of N_b omega_cage = %g rad/s", 0.5 * dw,
                  w_vc);
    rd_spectrum_free(&sp);
    free(x);
    free(y);
    rec_free(&r);
    rd_model_free(&m);
}
END_TEST

/* A rotor floating inside the 30 um clearance (tiny unbalance, no gravity): every ball has
 * delta_i < 0, so H(delta_i) = 0 and the bearing force is exactly 0 (physics-spec §4): no
 * tolerance, the Heaviside is exact arithmetic. The journal must still move (else the test would
 * pass trivially): its relative displacement must exceed 1e-8 m, far above atol 1e-9 m. */
START_TEST(test_zero_force_in_clearance)
{
    rd_model *m = rd_test_model(DATA "rotor_clearance.yaml", NULL, 0);
    static const char *const names[] = {
        "brg_l.inner.x", "brg_l.inner.y", "brg_l.outer.x", "brg_l.outer.y",  "brg_l.fx",
        "brg_l.fy",      "brg_r.fx",      "brg_r.fy",      "brg_l.contacts", "brg_r.contacts"};
    recorder r;
    rec_init(&r, m, names, 10);
    ck_assert_int_eq(run_rec(m, 500.0, 10, 0, 64, false, &r, NULL), RD_OK);
    ck_assert_uint_ge(r.n, 600);
    double dmax = 0;
    for (size_t k = 0; k < r.n; k++) {
        double d = hypot(REC(r, k, 0) - REC(r, k, 2), REC(r, k, 1) - REC(r, k, 3));
        dmax = fmax(dmax, d);
        for (size_t j = 4; j < 10; j++)
            ck_assert_msg(REC(r, k, j) == 0.0, "%s = %g at t = %g with |d| = %g m", names[j],
                          REC(r, k, j), r.t[k], d);
    }
    fprintf(stderr, "clearance: largest relative journal displacement %.4g m\n", dmax);
    ck_assert_double_lt(dmax, 30e-6);
    ck_assert_double_gt(dmax, 1e-8);
    rec_free(&r);
    rd_model_free(&m);
}
END_TEST

/* ---------------------------------------------- MRD vs its linear equivalent */

/* The film model of block name (its type's film_model hook). */
static const rd_mrd_film *film_of(const rd_model *m, const char *name)
{
    int bi = rd_model_find_block(m, name);
    ck_assert_int_ge(bi, 0);
    const rd_block *b = &m->blocks[bi].b;
    return b->type->film_model ? b->type->film_model(b, NULL) : NULL;
}

/* K_eq, C_eq [N/m, N s/m] of block name's film on the circular centred orbit of radius e [m]
 * and whirl w [rad/s] at I = 0 (physics-spec §2.10, table path). */
static rd_mrd_orbit_result characterise(const rd_model *m, const char *name, double e, double w)
{
    const rd_mrd_film *f = film_of(m, name);
    ck_assert_ptr_nonnull(f);
    rd_mrd_orbit o = {.e = e, .whirl = w, .current = 0.0};
    rd_mrd_orbit_result res;
    ck_assert(rd_mrd_orbit_characterise(f, &o, &res));
    ck_assert(!res.contact);
    return res;
}

/* |C_time - C_table| / C_table: the quadrature difference between the 64-node time path that
 * the integration uses and the 400-node table path of the characterisation, on the orbit. */
static double path_difference(const rd_model *m, const char *name, double e, double w, double C)
{
    const rd_mrd_film *f = film_of(m, name);
    rd_mrd_state st = {.x = e, .y = 0, .vx = 0, .vy = e * w, .current = 0.0};
    rd_mrd_force F;
    rd_mrd_force_eval(f, RD_MRD_PATH_TIME, &st, &F);
    return fabs(-F.fy / (e * w) - C) / C;
}

/* Relative force error of the linear support (K, C fixed at radius e) on a circular orbit of
 * radius e2 instead of e: | |F_mrd(e2)| - |F_lin(e2)| | / |F_mrd(e)|, |F| = e w |C + i K/w|. */
static double radius_error(const rd_model *m, const char *name, double e, double e2, double w,
                           const rd_mrd_orbit_result *at_e)
{
    rd_mrd_orbit_result r2 = characterise(m, name, e2, w);
    double f_e = e * w * hypot(at_e->c_eq, at_e->k_eq / w);
    double f_nl = e2 * w * hypot(r2.c_eq, r2.k_eq / w);
    double f_lin = e2 * w * hypot(at_e->c_eq, at_e->k_eq / w);
    return fabs(f_nl - f_lin) / f_e;
}

/* Largest |v_r|/|v| of the recorded orbit (columns jq: x, y, vx, vy). */
static double radial_velocity_fraction(const recorder *r, size_t jq)
{
    double b = 0;
    for (size_t k = 0; k < r->n; k++) {
        double x = REC(*r, k, jq), y = REC(*r, k, jq + 1);
        double vx = REC(*r, k, jq + 2), vy = REC(*r, k, jq + 3);
        b = fmax(b, fabs(x * vx + y * vy) / (hypot(x, y) * hypot(vx, vy)));
    }
    return b;
}

/* The small-orbit, I = 0 rotor with each MRD replaced by damper.linear C_eq and spring.linear
 * K_eq, both evaluated at the mean orbit radius e of the outer ring that the nonlinear run
 * measured (the MRD force is not linear in the radius: C_eq grows like (1 - eps^2)^(-3/2), K_eq
 * like eps). On a circular orbit of radius e the two supports exert the same force up to the
 * quadrature difference of the time and table paths (path). What remains is the
 * non-circularity of the real orbit (the ball passage modulates it at 3.64 omega), which also
 * makes every higher harmonic of the film force (a circular centred orbit has none). To first
 * order it enters in two ways, each bounded from the recorded orbit alone (not from the forces,
 * so that a wrong C_eq cannot widen its own tolerance):
 *  - radius: on the orbit's extreme radii e_min, e_max the linear force misses the film force by
 *    radius_error (C_eq and K_eq characterised there);
 *  - direction: a radial velocity fraction beta = max |v_r|/|v| meets the film's radial and
 *    cross damping instead of C_tt; for the centred Newtonian pi-film (I = 0: tau_y = 0, physics-
 *    spec §2.8) C_rr/C_tt - 1 = 3 eps^2 and C_tr/C_tt = 4 eps/pi to leading order, so the error
 *    is <= beta (4 eps/pi + 3 eps^2).
 * The disc feels supports whose force is off by at most that fraction, and its amplitude changes
 * at most in proportion (A ~ 1/|Z_support| near resonance, d ln A/d ln Z <= 1). The integration
 * error of each mean radius at rtol 1e-6 is below 1e-4 (local errors of 1e-6 amplified by the
 * mode's Q of 10-50, averaged over 640 samples), 2e-4 for the pair. So
 *     |A_nl - A_lin| / A_nl <= radius + direction + path + 2e-4. */
START_TEST(test_mrd_linear_equivalent)
{
    const double w = 500.0, settle = 30, record = 10, c = 1e-3;
    const int spr = 64;
    rd_override ov[2] = {{"I", "0 A"}, {"ecc", "0.06 mm"}};
    rd_model *m = rd_test_model(DATA "rotor_mrd_small.yaml", ov, 2);
    static const char *const names[] = {"disc.x",      "disc.y",      "ring_l.p.x", "ring_l.p.y",
                                        "ring_l.p.vx", "ring_l.p.vy", "ring_r.p.x", "ring_r.p.y",
                                        "ring_r.p.vx", "ring_r.p.vy"};
    recorder r;
    rec_init(&r, m, names, 10);
    ck_assert_int_eq(run_rec(m, w, settle + record, settle, spr, false, &r, NULL), RD_OK);
    double a_nl, e[2], lo[2], hi[2], worst = 0;
    rd_mrd_orbit_result q[2];
    radius_stats(&r, 0, &a_nl, NULL, NULL);
    for (int s = 0; s < 2; s++) {
        const char *name = s ? "mrd_r" : "mrd_l";
        size_t jq = s ? 6 : 2;
        radius_stats(&r, jq, &e[s], &lo[s], &hi[s]);
        q[s] = characterise(m, name, e[s], w);
        double eps = hi[s] / c, beta = radial_velocity_fraction(&r, jq);
        double rad = fmax(radius_error(m, name, e[s], lo[s], w, &q[s]),
                          radius_error(m, name, e[s], hi[s], w, &q[s]));
        double dir = beta * (4 * eps / pi + 3 * eps * eps);
        double path = path_difference(m, name, e[s], w, q[s].c_eq);
        fprintf(stderr,
                "mrd-lin %s: ring %.5g m (%.5g..%.5g), C_eq %.6g N s/m, K_eq %.6g N/m; "
                "radius %.3g, beta %.3g dir %.3g, path %.2g\n",
                name, e[s], lo[s], hi[s], q[s].c_eq, q[s].k_eq, rad, beta, dir, path);
        /* the two supports share the load: the error of their sum is at most the larger */
        worst = fmax(worst, rad + dir + path);
    }
    const double tol = worst + 2e-4;
    rec_free(&r);
    rd_model_free(&m);

    char cl[64], kl[64], cr[64], kr[64];
    snprintf(cl, sizeof cl, "%.17g N*s/m", q[0].c_eq);
    snprintf(kl, sizeof kl, "%.17g N/m", q[0].k_eq);
    snprintf(cr, sizeof cr, "%.17g N*s/m", q[1].c_eq);
    snprintf(kr, sizeof kr, "%.17g N/m", q[1].k_eq);
    rd_override lv[5] = {{"ecc", "0.06 mm"}, {"C_l", cl}, {"K_l", kl}, {"C_r", cr}, {"K_r", kr}};
    m = rd_test_model(DATA "rotor_mrd_linear.yaml", lv, 5);
    static const char *const lnames[] = {"disc.x", "disc.y", "ring_l.p.x", "ring_l.p.y"};
    rec_init(&r, m, lnames, 4);
    ck_assert_int_eq(run_rec(m, w, settle + record, settle, spr, false, &r, NULL), RD_OK);
    double a_lin, e_lin;
    radius_stats(&r, 0, &a_lin, NULL, NULL);
    radius_stats(&r, 2, &e_lin, NULL, NULL);
    double diff = fabs(a_lin - a_nl) / a_nl;
    fprintf(stderr,
            "mrd-lin: disc %.6g m (MRD) vs %.6g m (linear), ring_l %.5g m: "
            "|dA|/A = %.3g <= %.3g\n",
            a_nl, a_lin, e_lin, diff, tol);
    ck_assert_double_le(diff, tol);
    /* the ring's orbit follows the support force through the same impedance: same bound */
    ck_assert_double_le(fabs(e_lin - e[0]) / e[0], tol);
    rec_free(&r);
    rd_model_free(&m);
}
END_TEST

/* --------------------------------------------------------- Poincaré sampling */

/* Once-per-revolution roots of sin(phi) (engine/model/rotor_sim.c) sit at t_k = 2 pi k/omega. IDA
 * locates a root to 100 uround (|t| + |h|) and phi = omega t itself carries one rounding of
 * phi, so |t_root - t_k| <= 200 eps (t_k + T) with the step h below a revolution T. */
START_TEST(test_poincare_root_times)
{
    rd_model *m = rd_test_model(DATA "rotor_clearance.yaml", NULL, 0);
    static const char *const names[] = {"disc.x", "disc.y"};
    recorder r;
    rec_init(&r, m, names, 2);
    const double w = 500.0, T = 2 * pi / w;
    rd_sim_stats st;
    double worst = 0;
    ck_assert_int_eq(run_rec(m, w, 10.5, 0, 16, true, &r, &st), RD_OK);
    ck_assert_uint_eq(r.nroot, 10);
    ck_assert_double_lt(st.h_max, T);
    for (size_t i = 0; i < r.nroot; i++) {
        double tk = 2 * pi * (double)(i + 1) / w;
        ck_assert_double_eq_tol(r.root_t[i], tk, 200 * DBL_EPSILON * (tk + T));
        worst = fmax(worst, fabs(r.root_t[i] - tk) / (DBL_EPSILON * (tk + T)));
    }
    fprintf(stderr, "poincare roots: worst |t_root - t_k| = %.3g eps (t_k + T)\n", worst);
    rec_free(&r);
    rd_model_free(&m);
}
END_TEST

/* Cubic Hermite value at t from (t0, x0, v0), (t1, x1, v1). */
static double hermite(double t, double t0, double x0, double v0, double t1, double x1, double v1)
{
    double h = t1 - t0, s = (t - t0) / h, s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * x0 + (s3 - 2 * s2 + s) * h * v0 + (-2 * s3 + 3 * s2) * x1 +
           (s3 - s2) * h * v1;
}

static void read_csv(const char *dir, const char *file, rd_csv *c)
{
    char path[600];
    snprintf(path, sizeof path, "%s/%s", dir, file);
    rd_diag d;
    rd_diag_init(&d);
    int rc = rd_csv_read(path, c, &d);
    if (rc != RD_OK)
        rd_diag_print(&d, stderr);
    rd_diag_free(&d);
    ck_assert_int_eq(rc, RD_OK);
}

static double num(const rd_csv *c, size_t row, size_t col)
{
    double v = NAN;
    ck_assert_int_eq(rd_csv_number(c, row, col, &v, NULL), RD_OK);
    return v;
}

/* The `poincare` analysis through rd_run: its rev column counts revolutions settle..settle+record
 * (4..20) and each sample equals the `transient` analysis's disc position at t_k = 2 pi k/omega.
 * Both analyses integrate the same model from rest with the same steps (a root return does not
 * change IDA's step sequence), so they differ only by interpolation:
 *  - the transient's 0.05 ms grid, interpolated by a cubic Hermite from x and vx: error
 *    <= h^4/384 max|x''''| <= (w_hi h)^4/384 A for a response whose tones lie below
 *    w_hi = 2 N_b omega_cage = 3640 rad/s (1x, the VC tone and its combinations): 2.9e-6 A;
 *  - IDA's interpolants at the grid and at the root, each within the local error test's
 *    rtol |x| + atol of the solution: 2 (rtol A + atol);
 *  - the CSVs' 12 significant digits: 1e-12 A, negligible.
 * A wrong rev column (an off-by-one revolution) would miss by the orbit size, ~A. */
START_TEST(test_poincare_analysis)
{
    char dir[] = "/tmp/rd_test_rotor_XXXXXX";
    ck_assert_ptr_nonnull(mkdtemp(dir));
    rd_run_opts o = {.types = rd_blocks_builtin(),
                     .netlist_path = DATA "rotor_mrd_small.yaml",
                     .outdir = dir,
                     .no_plots = true,
                     .quiet = true};
    ck_assert_int_eq(rd_cli_run(&o), 0);
    rd_csv p, tr;
    read_csv(dir, "poincare.csv", &p);
    read_csv(dir, "transient.csv", &tr);
    ck_assert_uint_eq(p.nrows, 17);
    int ix = rd_csv_find(&tr, "disc.x"), iy = rd_csv_find(&tr, "disc.y");
    int ivx = rd_csv_find(&tr, "disc.vx"), ivy = rd_csv_find(&tr, "disc.vy");
    ck_assert(ix > 0 && iy > 0 && ivx > 0 && ivy > 0);
    const double w = 500.0, dt = 5e-5, rtol = 1e-6, atol = 1e-9;
    double amax = 0;
    for (size_t i = 0; i < tr.nrows; i++)
        amax = fmax(amax, hypot(num(&tr, i, (size_t)ix), num(&tr, i, (size_t)iy)));
    const double w_hi = 2 * 8 * rd_hertz_ball_cage_ratio(59.2e-3, 70.9e-3) * w;
    const double tol = pow(w_hi * dt, 4) / 384 * amax + 2 * (rtol * amax + atol);
    double worst = 0;
    for (size_t k = 0; k < p.nrows; k++) {
        ck_assert_double_eq(num(&p, k, 0), 4.0 + (double)k);
        double tk = 2 * pi * num(&p, k, 0) / w;
        size_t i = (size_t)floor(tk / dt);
        ck_assert_uint_lt(i + 1, tr.nrows);
        /* the CSV's first row is t = 0 (the transient writes the initial state too) or t = dt */
        double t0 = num(&tr, i, 0);
        if (t0 > tk) {
            i--;
            t0 = num(&tr, i, 0);
        }
        double t1 = num(&tr, i + 1, 0);
        ck_assert(t0 <= tk && tk <= t1);
        for (int c = 0; c < 2; c++) {
            size_t jx = (size_t)(c ? iy : ix), jv = (size_t)(c ? ivy : ivx);
            double xi = hermite(tk, t0, num(&tr, i, jx), num(&tr, i, jv), t1, num(&tr, i + 1, jx),
                                num(&tr, i + 1, jv));
            double err = fabs(xi - num(&p, k, 1 + (size_t)c));
            worst = fmax(worst, err);
            ck_assert_msg(err <= tol, "rev %zu: |x_poincare - x_transient| = %g > %g", k, err, tol);
        }
    }
    fprintf(stderr, "poincare: worst %.3g m, tol %.3g m (A = %.4g m)\n", worst, tol, amax);
    rd_csv_free(&p);
    rd_csv_free(&tr);
    rd_test_rm_rf(dir); /* our own mkdtemp folder */
}
END_TEST

/* ------------------------------------------------------------ paper system */

/* examples/paper/rotor_mrd.yaml from rest at 0.3 A and 500 rad/s for 3 revolutions: the start
 * from rest is the hard part (the outer rings start at v = 0 in the MRD's full-core regime,
 * physics-spec §6 item 2). No solver failure, no film contact (h never reaches the 1e-3 c guard),
 * eccentricity ratios < 1 (exact criteria: flags and a ratio, no tolerance). */
START_TEST(test_paper_start)
{
    rd_override ov[1] = {{"I", "0.3 A"}};
    rd_model *m = rd_test_model(PAPER, ov, 1);
    static const char *const names[] = {"mrd_l.ecc_ratio", "mrd_r.ecc_ratio", "mrd_l.contact",
                                        "mrd_r.contact",   "disc.x",          "disc.y"};
    recorder r;
    rec_init(&r, m, names, 6);
    rd_sim_stats st;
    ck_assert_int_eq(run_rec(m, 500.0, 3, 0, 64, false, &r, &st), RD_OK);
    ck_assert_uint_ge(r.n, 3 * 64);
    double emax = 0, amax = 0;
    for (size_t k = 0; k < r.n; k++) {
        emax = fmax(emax, fmax(REC(r, k, 0), REC(r, k, 1)));
        ck_assert(REC(r, k, 2) == 0.0 && REC(r, k, 3) == 0.0);
        amax = fmax(amax, hypot(REC(r, k, 4), REC(r, k, 5)));
    }
    fprintf(stderr, "paper start: max ecc ratio %.4g, disc %.4g m, %ld steps\n", emax, amax,
            st.steps);
    ck_assert_double_lt(emax, 1.0);
    ck_assert_double_gt(amax, 1e-6); /* the unbalance did move the rotor */
    rec_free(&r);
    rd_model_free(&m);
}
END_TEST

/* The paper system at 0 A and 400 rad/s (below the first critical speed) settles to a period-1
 * orbit: the Poincaré section of the disc is a small loop (the ball passage at 3.64 omega is
 * incommensurate, physics-spec §6 item 4) well inside the classifier's default 2 % of the orbit
 * size (docs/postprocessing.md §2). */
START_TEST(test_paper_period1)
{
    rd_override ov[1] = {{"I", "0 A"}};
    rd_model *m = rd_test_model(PAPER, ov, 1);
    rd_steady_opts o = {.speed = 400.0,
                        .settle_rev = 40,
                        .record_rev = 20,
                        .samples_per_rev = 16,
                        .init = RD_INIT_REST,
                        .poincare = true};
    ck_assert_int_eq(rd_signal_parse(m, "disc.x", &o.node[0], NULL, NULL), RD_OK);
    ck_assert_int_eq(rd_signal_parse(m, "disc.y", &o.node[1], NULL, NULL), RD_OK);
    rd_steady_result res;
    ck_assert_int_eq(rd_steady_run(m, &o, &res), RD_OK);
    ck_assert_uint_ge(res.np, RD_MOTION_MIN_SAMPLES);
    rd_motion_class mc;
    ck_assert_int_eq(rd_motion_classify(res.px, res.py, res.np, res.amplitude, NULL, &mc), RD_OK);
    fprintf(stderr, "paper 0 A 400 rad/s: %s, A = %.4g m, rel spread %.3g, %zu samples\n", mc.label,
            res.amplitude, mc.rel_spread, res.np);
    ck_assert_str_eq(mc.label, "period-1");
    rd_steady_free(&res);
    rd_model_free(&m);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("rotor_system");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_vc_frequency);
    tcase_add_test(tc, test_zero_force_in_clearance);
    tcase_add_test(tc, test_mrd_linear_equivalent);
    tcase_add_test(tc, test_poincare_root_times);
    tcase_add_test(tc, test_poincare_analysis);
    tcase_add_test(tc, test_paper_start);
    tcase_add_test(tc, test_paper_period1);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    int nf = rd_test_run(suite(), CK_FORK_GETENV);
    return nf != 0;
}
