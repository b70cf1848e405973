/* test_mrd_block.c - the mrd.squeeze_film block and the `mrd` analysis
 * (blocks/mrd_squeeze_film.c, engine/analyses/an_mrd.c).
 *
 * The block is built from netlists written to a temporary folder and called
 * through its vtable; the analysis runs through rd_run. References: the pure
 * model (models/mrd_film.h) with an independently built film, the linear
 * oscillator (physics-spec §2.8 centred Newtonian damping), and the output
 * contract of netlist-schema §7. Each tolerance is derived next to its check.
 */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "analyses/analysis.h"
#include "cli/cli_out.h"
#include "blocks/blocks.h"
#include "model/model.h"
#include "models/mrd_film.h"
#include "base/rd_status.h"
#include "support/rd_test.h"

static const double pi = 3.14159265358979323846;
static char tmpdir[256];

/* The Sec. 3.1 damper between two free masses (both ports move). */
static const char *const two_masses =
    "netlist: 1\n"
    "blocks:\n"
    "  - name: mrd\n"
    "    type: mrd.squeeze_film\n"
    "    params: {length: 50 mm, radius: 75 mm, clearance: 1 mm, coil_turns: 100,\n"
    "             current: 0.5 A, fluid: {file: fluid.yaml}}\n"
    "  - {name: ring, type: mass.point2, params: {mass: 0.23 kg}}\n"
    "  - {name: house, type: mass.point2, params: {mass: 5 kg}}\n"
    "connections:\n"
    "  - [mrd.journal, ring.p]\n"
    "  - [mrd.housing, house.p]\n";

static const char *const sg_fluid =
    "fluid: 1\n"
    "name: SG-MRF2035\n"
    "constitutive: {law: bilinear, viscosity: 0.3 Pa*s, core_viscosity_ratio: 500}\n"
    "yield_stress: {law: rational, field_unit: kA/m, stress_unit: kPa, a1: 0.0297, a2: 19.75,\n"
    "               a3: 11020.0, a4: -24820.0, c1: -22.29, c2: 26010.0, clip: true}\n";

static void setup(void)
{
    snprintf(tmpdir, sizeof tmpdir, "/tmp/rd_test_mrd_XXXXXX");
    ck_assert_ptr_nonnull(mkdtemp(tmpdir));
    rd_test_write(tmpdir, "fluid.yaml", sg_fluid);
}

static void teardown(void)
{
    rd_test_rm_rf(tmpdir); /* our own mkdtemp folder */
}

/* Load and build a netlist; NULL on error with the diagnostics in d. */
static rd_model *build(const char *name, const char *text, rd_diag *d)
{
    rd_netlist *nl = rd_netlist_load(rd_test_write(tmpdir, name, text), rd_blocks_builtin(),
                                     rd_analysis_names(), NULL, 0, d);
    return nl ? rd_model_build(nl, d) : NULL;
}

static rd_model *build_ok(const char *text)
{
    return rd_test_model(rd_test_write(tmpdir, "n.yaml", text), NULL, 0);
}

static const rd_block *block_of(const rd_model *m, const char *name)
{
    int bi = rd_model_find_block(m, name);
    ck_assert_int_ge(bi, 0);
    return &m->blocks[bi].b;
}

/* The film model of b through its type's film_model hook, or NULL. */
static const rd_mrd_film *film_of(const rd_block *b)
{
    return b->type->film_model ? b->type->film_model(b, NULL) : NULL;
}

/* An independent film with the Sec. 3.1 parameters (the default) and the
 * block's default `stations: table` (table = false: `stations: exact`). */
static rd_mrd_film reference_film_ex(bool table)
{
    rd_mrd_params p;
    rd_mrd_params_default(&p);
    p.station_table = table;
    rd_mrd_film f;
    ck_assert_int_eq(rd_mrd_film_init(&f, &p), 0);
    return f;
}

static rd_mrd_film reference_film(void)
{
    return reference_film_ex(true);
}

/* Local state: journal (x, y), housing (x, y). */
static const double q0[4] = {3.5e-4, -2.0e-4, 4e-5, 3e-5};
static const double v0[4] = {0.05, 0.12, -0.01, 0.02};

START_TEST(test_residual_is_model_force)
{
    rd_model *m = build_ok(two_masses);
    const rd_block *b = block_of(m, "mrd");
    ck_assert_uint_eq(b->ndof, 4);
    rd_mrd_film f = reference_film();
    rd_ctx c = {0};
    double a[4] = {0}, r[4] = {0};
    ck_assert_int_eq(b->type->residual(b, &c, q0, v0, a, r), 0);
    rd_mrd_state st = {q0[0] - q0[2], q0[1] - q0[3], v0[0] - v0[2], v0[1] - v0[3], 0.5};
    rd_mrd_force F;
    rd_mrd_force_eval(&f, RD_MRD_PATH_TIME, &st, &F);
    /* Same parameters, same node set, same arithmetic: equal to round-off
     * (a few ulps of the force; 1e-12 relative leaves room for nothing else). */
    ck_assert(fabs(F.fx) > 1.0 && fabs(F.fy) > 1.0);
    ck_assert_double_eq_tol(r[0], -F.fx, 1e-12 * fabs(F.fx));
    ck_assert_double_eq_tol(r[1], -F.fy, 1e-12 * fabs(F.fy));
    ck_assert_double_eq_tol(r[2], F.fx, 1e-12 * fabs(F.fx));
    ck_assert_double_eq_tol(r[3], F.fy, 1e-12 * fabs(F.fy));
    /* Only the relative motion matters: shift both ports by the same amount. */
    double q1[4], v1[4], r1[4] = {0};
    for (int i = 0; i < 4; i++)
        q1[i] = q0[i] + (i % 2 ? -1e-4 : 2e-4), v1[i] = v0[i] + (i % 2 ? 0.3 : -0.2);
    ck_assert_int_eq(b->type->residual(b, &c, q1, v1, a, r1), 0);
    /* The differences are the same up to the rounding of q + shift - shift
     * (~eps |q| / |d| ~ 1e-15 relative in the state, same in the force). */
    for (int i = 0; i < 4; i++)
        ck_assert_double_eq_tol(r1[i], r[i], 1e-9 * fabs(r[i]));
    /* Dissipative: the force on the journal opposes the relative velocity. */
    ck_assert(-r[0] * st.vx - r[1] * st.vy < 0.0);
    rd_mrd_film_free(&f);
    rd_model_free(&m);
    /* `stations: exact`: the closed-form root at every node, the film without
     * the table; the table's force differs from it by <= 2 err_ip of the
     * positive node sum (test_mrd_table), here 1e-8 of |F| is ample. */
    char text[1024];
    snprintf(text, sizeof text, "%s", two_masses);
    char *at = strstr(text, "current: 0.5 A,");
    ck_assert_ptr_nonnull(at);
    memmove(at + 17, at, strlen(at) + 1);
    memcpy(at, "stations: exact, ", 17);
    m = build_ok(text);
    b = block_of(m, "mrd");
    rd_mrd_film fe = reference_film_ex(false);
    rd_mrd_force Fe;
    rd_mrd_force_eval(&fe, RD_MRD_PATH_TIME, &st, &Fe);
    ck_assert_int_eq(b->type->residual(b, &c, q0, v0, a, r), 0);
    ck_assert_double_eq_tol(r[0], -Fe.fx, 1e-12 * fabs(Fe.fx));
    ck_assert_double_eq_tol(r[1], -Fe.fy, 1e-12 * fabs(Fe.fy));
    ck_assert(fabs(Fe.fx - F.fx) < 1e-8 * hypot(F.fx, F.fy) && Fe.fx != F.fx);
    rd_mrd_film_free(&fe);
    rd_model_free(&m);
}
END_TEST

/* Central differences of the block residual over all 8 local inputs. */
static void fd_jacobian(const rd_block *b, const double *q, const double *v, double *K, double *C)
{
    rd_ctx c = {0};
    double a[4] = {0};
    /* Steps 1e-5 of the scale (c for positions, |v| for velocities): different
     * from the model's cbrt(eps) so the check is independent. Truncation error
     * ~ (step/h)^2 with h ~ 5e-4 m the film thickness -> 4e-10; round-off
     * ~ eps/1e-5 ~ 2e-11 (relative to the largest entry). */
    const double hq = 1e-5 * 1e-3, hv = 1e-5 * 0.13;
    for (int j = 0; j < 8; j++) {
        double qp[4], qm[4], vp[4], vm[4], rp[4] = {0}, rm[4] = {0};
        memcpy(qp, q, sizeof qp), memcpy(qm, q, sizeof qm);
        memcpy(vp, v, sizeof vp), memcpy(vm, v, sizeof vm);
        double h = j < 4 ? hq : hv;
        if (j < 4)
            qp[j] += h, qm[j] -= h;
        else
            vp[j - 4] += h, vm[j - 4] -= h;
        ck_assert_int_eq(b->type->residual(b, &c, qp, vp, a, rp), 0);
        ck_assert_int_eq(b->type->residual(b, &c, qm, vm, a, rm), 0);
        for (int i = 0; i < 4; i++)
            (j < 4 ? K : C)[i * 4 + j % 4] = (rp[i] - rm[i]) / (2.0 * h);
    }
}

static double max_abs(const double *A, int n)
{
    double m = 0.0;
    for (int i = 0; i < n; i++)
        m = fmax(m, fabs(A[i]));
    return m;
}

START_TEST(test_jacobian_fd)
{
    rd_model *m = build_ok(two_masses);
    const rd_block *b = block_of(m, "mrd");
    static const double states[3][8] = {
        {3.5e-4, -2.0e-4, 4e-5, 3e-5, 0.05, 0.12, -0.01, 0.02},
        {-6e-4, 1e-4, 0.0, 0.0, 0.01, -0.2, 0.0, 0.0},
        {1e-5, 2e-5, -3e-5, 1e-5, -0.001, 0.0005, 0.0002, 0.0},
    };
    for (int s = 0; s < 3; s++) {
        const double *q = states[s], *v = states[s] + 4;
        double K[16] = {0}, C[16] = {0}, M[16] = {0}, Kf[16], Cf[16];
        rd_ctx c = {0};
        double a[4] = {0};
        ck_assert_int_eq(b->type->jacobian(b, &c, q, v, a, K, C, M), 0);
        fd_jacobian(b, q, v, Kf, Cf);
        /* Both are central differences (ours and the model's, step cbrt(eps)
         * c): each is within ~1e-9 of the exact derivative relative to the
         * largest entry (see fd_jacobian). 1e-6 also absorbs the cosine node
         * set rotating with the velocity direction (smooth, same order). */
        double ks = max_abs(Kf, 16), cs = max_abs(Cf, 16);
        ck_assert(ks > 0.0 && cs > 0.0);
        for (int i = 0; i < 16; i++) {
            ck_assert_msg(fabs(K[i] - Kf[i]) <= 1e-6 * ks, "state %d K[%d] %g vs %g", s, i, K[i],
                          Kf[i]);
            ck_assert_msg(fabs(C[i] - Cf[i]) <= 1e-6 * cs, "state %d C[%d] %g vs %g", s, i, C[i],
                          Cf[i]);
            ck_assert(M[i] == 0.0);
        }
        /* Sign structure: housing rows are minus journal rows; housing
         * columns minus journal columns (exact by construction). */
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++) {
                ck_assert(K[(i + 2) * 4 + j] == -K[i * 4 + j]);
                ck_assert(K[i * 4 + j + 2] == -K[i * 4 + j]);
                ck_assert(C[(i + 2) * 4 + j + 2] == C[i * 4 + j]);
            }
    }
    rd_model_free(&m);
}
END_TEST

START_TEST(test_signals)
{
    rd_model *m = build_ok(two_masses);
    const rd_block *b = block_of(m, "mrd");
    rd_mrd_film f = reference_film();
    rd_ctx c = {0};
    double a[4] = {0}, out[3];
    ck_assert_int_eq(b->type->output(b, &c, q0, v0, a, out), 0);
    double dx = q0[0] - q0[2], dy = q0[1] - q0[3];
    /* ecc_ratio = |d|/c: one hypot and one division, 2 ulps. */
    ck_assert_double_eq_tol(out[0], hypot(dx, dy) / 1e-3, 4 * DBL_EPSILON);
    ck_assert(out[1] == 0.0);
    rd_mrd_state st = {dx, dy, v0[0] - v0[2], v0[1] - v0[3], 0.5};
    rd_mrd_force F;
    rd_mrd_force_eval(&f, RD_MRD_PATH_TIME, &st, &F);
    ck_assert(F.p_max > 1e5);
    ck_assert_double_eq_tol(out[2], F.p_max, 1e-12 * F.p_max); /* same computation */
    /* Contact: film thinner than the guard 1e-3 c, and beyond the clearance.
     * The force stays finite (h clamped) and the flag is raised. */
    static const double ecc[2] = {0.9995e-3, 1.2e-3};
    for (int k = 0; k < 2; k++) {
        double q[4] = {ecc[k], 0.0, 0.0, 0.0}, v[4] = {0.0, 0.1, 0.0, 0.0}, r[4] = {0};
        ck_assert_int_eq(b->type->output(b, &c, q, v, a, out), 0);
        ck_assert(out[1] == 1.0);
        ck_assert_double_eq_tol(out[0], ecc[k] / 1e-3, 4 * DBL_EPSILON);
        ck_assert_int_eq(b->type->residual(b, &c, q, v, a, r), 0);
        for (int i = 0; i < 4; i++)
            ck_assert(isfinite(r[i]));
        ck_assert(isfinite(out[2]) && out[2] > 0.0);
    }
    rd_mrd_film_free(&f);
    rd_model_free(&m);
}
END_TEST

/* Film parameters: fluid file values apply unless the block gives them;
 * inline `yield_stress: {clip: false}` keeps the default coefficients. */
START_TEST(test_fluid_sources)
{
    rd_test_write(tmpdir, "thin.yaml",
                  "fluid: 1\n"
                  "constitutive: {law: bilinear, viscosity: 0.2 Pa*s, "
                  "core_viscosity_ratio: 300}\n"
                  "yield_stress: {law: power, field_unit: kA/m, stress_unit: kPa, "
                  "k: 0.5, n: 1}\n");
    static const char *const fmt =
        "netlist: 1\n"
        "blocks:\n"
        "  - name: mrd\n"
        "    type: mrd.squeeze_film\n"
        "    params: {length: 50 mm, radius: 75 mm, clearance: 1 mm, coil_turns: 100,\n"
        "             current: 0 A, %s}\n"
        "  - {name: ring, type: mass.point2, params: {mass: 0.23 kg}}\n"
        "connections:\n"
        "  - [mrd.journal, ring.p]\n"
        "  - [mrd.housing, ground]\n";
    static const char *const variants[4] = {
        "fluid: {file: thin.yaml}", "fluid: {file: thin.yaml}, viscosity: 0.5 Pa*s",
        "fluid: {yield_stress: {clip: false}}", "core_viscosity_ratio: 1e6"};
    char text[1024];
    for (int k = 0; k < 4; k++) {
        snprintf(text, sizeof text, fmt, variants[k]);
        rd_model *m = build_ok(text);
        const rd_mrd_film *f = film_of(block_of(m, "mrd"));
        ck_assert_ptr_nonnull(f);
        static const double eta[4] = {0.2, 0.5, 0.3, 0.3}, alpha[4] = {300, 300, 500, 1e6};
        ck_assert(f->p.viscosity == eta[k] && f->p.core_ratio == alpha[k]);
        ck_assert_int_eq(f->p.yield.law, k < 2 ? RD_YIELD_POWER : RD_YIELD_RATIONAL);
        ck_assert(f->p.yield.clip == (k != 2));
        if (k == 2) {
            /* physics-spec §0 item 4: paper-compat mode gives 0.931 MPa at
             * I = 0 (model test: 0.93077 MPa); 1e-4 covers the printed digits. */
            rd_mrd_orbit o = {6e-4, 350.0, 0.0};
            rd_mrd_orbit_result r;
            ck_assert(rd_mrd_orbit_characterise(f, &o, &r));
            ck_assert(fabs(r.p_max - 0.93077e6) < 1e-4 * 0.93077e6);
        }
        ck_assert_ptr_null(film_of(block_of(m, "ring")));
        rd_model_free(&m);
    }
}
END_TEST

/* ---- a short transient through the engine -------------------------------- */

/* Read a numeric CSV (header + rows) into a malloc'ed row-major array. */
static double *read_csv(const char *path, char *header, size_t hlen, size_t *nrow, size_t *ncol)
{
    FILE *fp = fopen(path, "r");
    ck_assert_msg(fp != NULL, "cannot open %s", path);
    ck_assert_ptr_nonnull(fgets(header, (int)hlen, fp));
    header[strcspn(header, "\n")] = '\0';
    *ncol = 1;
    for (const char *s = header; *s; s++)
        *ncol += *s == ',';
    size_t cap = 1024, n = 0;
    double *v = malloc(cap * sizeof(double));
    char line[4096];
    while (v && fgets(line, sizeof line, fp)) {
        char *s = line;
        for (size_t k = 0; k < *ncol; k++) {
            if (n == cap)
                v = realloc(v, (cap *= 2) * sizeof(double));
            ck_assert_ptr_nonnull(v);
            v[n++] = strtod(s, &s);
            s += *s == ',';
        }
    }
    fclose(fp);
    ck_assert_ptr_nonnull(v);
    *nrow = n / *ncol;
    return v;
}

static int run_netlist(const char *name, const char *text)
{
    char path[512], out[512];
    rd_test_write(tmpdir, name, text);
    snprintf(path, sizeof path, "%s/%s", tmpdir, name);
    snprintf(out, sizeof out, "%s/out", tmpdir);
    rd_run_opts o = {.types = rd_blocks_builtin(),
                     .netlist_path = path,
                     .outdir = out,
                     .no_plots = true,
                     .quiet = true};
    return rd_cli_run(&o);
}

/* A ring on a squirrel cage with the MRD (I = 0) to ground, dropped under
 * gravity from rest: near the centre the pi-film is a linear damper with
 * C = pi eta R L^3/(2 c^3) (physics-spec §2.8 short-SFD integral at e = 0),
 * so the step response overshoots by exp(-pi zeta/sqrt(1 - zeta^2)),
 * zeta = C/(2 sqrt(k m)), and settles at the static deflection -m g/k (the
 * MRD has no static stiffness). */
START_TEST(test_transient_drop)
{
    static const char *const text =
        "netlist: 1\n"
        "environment: {gravity: [0, -9.81]}\n"
        "blocks:\n"
        "  - name: mrd\n"
        "    type: mrd.squeeze_film\n"
        "    params: {length: 50 mm, radius: 75 mm, clearance: 1 mm, coil_turns: 100,\n"
        "             current: 0 A}\n"
        "  - {name: ring, type: mass.point2, params: {mass: 2 kg}}\n"
        "  - {name: cage, type: spring.squirrel_cage, params: {stiffness: 1e8 N/m}}\n"
        "connections:\n"
        "  - [mrd.journal, ring.p, cage.a]\n"
        "  - [ground, mrd.housing, cage.b]\n"
        "solver:\n"
        "  rtol: 1e-9\n"
        "  atol: {displacement: 1e-15 m, rotation: 1e-9 rad, velocity: 1e-12 m/s,\n"
        "         angular_velocity: 1e-6 rad/s}\n"
        "analyses:\n"
        "  - {name: drop, type: transient, speed: 0 rad/s, t_stop: 20 ms, dt_out: 1 us,\n"
        "     outputs: [ring.y, mrd.ecc_ratio, mrd.p_max, mrd.fy, mrd.contact],\n"
        "     file: drop.csv}\n";
    ck_assert_int_eq(run_netlist("drop.yaml", text), 0);
    char path[600], header[512];
    snprintf(path, sizeof path, "%s/out/drop.csv", tmpdir);
    size_t nr, nc;
    double *v = read_csv(path, header, sizeof header, &nr, &nc);
    ck_assert_str_eq(header,
                     "time[s],ring.y[m],mrd.ecc_ratio[1],mrd.p_max[Pa],mrd.fy[N],mrd.contact[1]");
    ck_assert_uint_eq(nr, 20001);
    const double m = 2.0, k = 1e8, g = 9.81, delta = m * g / k;
    const double C = pi * 0.3 * 0.075 * pow(0.05, 3) / (2.0 * pow(1e-3, 3));
    const double zeta = C / (2.0 * sqrt(k * m));
    const double overshoot = exp(-pi * zeta / sqrt(1.0 - zeta * zeta));
    double ymin = 0.0;
    for (size_t i = 0; i < nr; i++) {
        const double *row = v + i * nc;
        ymin = fmin(ymin, row[1]);
        /* ecc_ratio = |y|/c (x stays 0); 1e-9 relative = the 12 printed digits */
        ck_assert(fabs(row[2] - fabs(row[1]) / 1e-3) <= 1e-9 * fabs(row[2]) + 1e-300);
        ck_assert(row[3] >= 0.0 && row[5] == 0.0);
    }
    /* Overshoot: the film is linear only to O(eps) ~ 2.55 eps with
     * eps <= 2 delta/c = 4e-4 (1e-3 in C, 5e-4 in the overshoot); sampling of
     * the peak at 1 us costs (omega dt)^2/2 = 2.5e-5; rtol 1e-9. 2e-3. */
    ck_assert_msg(fabs((-ymin / delta - 1.0) - overshoot) < 2e-3 * overshoot,
                  "overshoot %.6g, expected %.6g", -ymin / delta - 1.0, overshoot);
    /* Settled after 22 decay times (e^-22) to -m g/k; the film force then
     * vanishes with the velocity. 1e-6 relative is far above rtol = 1e-9. */
    const double *last = v + (nr - 1) * nc;
    ck_assert(fabs(last[1] + delta) < 1e-6 * delta);
    ck_assert(fabs(last[4]) < 1e-6 * m * g);
    free(v);
}
END_TEST

/* ---- the mrd analysis ------------------------------------------------------ */

static const char *const analysis_netlist =
    "netlist: 1\n"
    "blocks:\n"
    "  - name: mrd\n"
    "    type: mrd.squeeze_film\n"
    "    params: {length: 50 mm, radius: 75 mm, clearance: 1 mm, coil_turns: 100,\n"
    "             current: 2 A, fluid: {file: fluid.yaml}}\n"
    "  - {name: ring, type: mass.point2, params: {mass: 0.23 kg}}\n"
    "connections:\n"
    "  - [mrd.journal, ring.p]\n"
    "  - [mrd.housing, ground]\n"
    "analyses:\n"
    "  - {name: ch, type: mrd, block: mrd, orbit: {eccentricity: 0.6 mm, whirl: 350 rad/s},\n"
    "     current: [0 A, 0.5 A], eccentricity_ratio: [0.5, 0.7], angles: [30 deg, 90 deg],\n"
    "     file: ch.csv}\n";

/* Equal to the 10 significant digits the files print (5e-10 relative). */
static bool same10(double file, double ref)
{
    return fabs(file - ref) <= 1e-9 * fabs(ref) + 1e-300;
}

static double *read_out(const char *name, const char *expect_header, size_t expect_rows, size_t *nc)
{
    char path[600], header[512];
    size_t nr;
    snprintf(path, sizeof path, "%s/out/%s", tmpdir, name);
    double *v = read_csv(path, header, sizeof header, &nr, nc);
    ck_assert_str_eq(header, expect_header);
    ck_assert_uint_eq(nr, expect_rows);
    return v;
}

START_TEST(test_analysis_table)
{
    ck_assert_int_eq(run_netlist("an.yaml", analysis_netlist), 0);
    size_t nc;
    double *v = read_out("ch.csv",
                         "current[A],eccentricity_ratio,core_fraction,full_core_fraction,p_max[Pa],"
                         "theta_pmax[rad],tau_y_max[Pa],F_r[N],F_t[N],K_eq[N/m],C_eq[N*s/m],"
                         "gdot_wall_max[1/s]",
                         4, &nc);
    rd_mrd_film f = reference_film();
    static const double cur[4] = {0, 0, 0.5, 0.5}, eps[4] = {0.5, 0.7, 0.5, 0.7};
    for (int i = 0; i < 4; i++) {
        const double *row = v + i * nc;
        rd_mrd_orbit o = {eps[i] * 1e-3, 350.0, cur[i]};
        rd_mrd_orbit_result r;
        ck_assert(rd_mrd_orbit_characterise(&f, &o, &r));
        const double ref[12] = {cur[i],  eps[i],       r.core_fraction, r.full_core_fraction,
                                r.p_max, r.theta_pmax, r.tau_y_max,     r.f_r,
                                r.f_t,   r.k_eq,       r.c_eq,          r.gdot_wall_max};
        for (int k = 0; k < 12; k++)
            ck_assert_msg(same10(row[k], ref[k]), "row %d col %d: %.12g vs %.12g", i, k, row[k],
                          ref[k]);
    }
    free(v);
    /* Mid-plane: 361 angles 0..2 pi per row; p from the model at those angles. */
    v = read_out("ch_midplane.csv", "current[A],eccentricity_ratio,theta[rad],p[Pa]", 4 * 361, &nc);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 361; j += 15) {
            const double *row = v + (i * 361 + j) * nc;
            double th = 2.0 * pi * j / 360.0;
            rd_mrd_orbit o = {eps[i] * 1e-3, 350.0, cur[i]};
            ck_assert(row[0] == cur[i] && row[1] == eps[i] && same10(row[2], th));
            ck_assert(same10(row[3], rd_mrd_orbit_pressure(&f, &o, th, 0.0)));
        }
    free(v);
    v = read_out("ch_field.csv", "current[A],eccentricity_ratio,theta[rad],z[m],p[Pa]", 4 * 73 * 21,
                 &nc);
    ck_assert(same10(v[3], -0.025) && same10(v[(73 * 21 - 1) * nc + 3], 0.025));
    ck_assert(same10(v[(73 * 21 - 1) * nc + 2], 2.0 * pi));
    free(v);
    v = read_out("ch_yield_surface.csv",
                 "current[A],eccentricity_ratio,theta[rad],z[m],y_lower[m],y_upper[m]", 4 * 2 * 101,
                 &nc);
    for (size_t i = 0; i < 4 * 2 * 101; i++) {
        const double *row = v + i * nc;
        double th = (i / 101) % 2 ? pi / 2 : pi / 6;
        ck_assert(same10(row[2], th));
        rd_mrd_orbit o = {row[1] * 1e-3, 350.0, row[0]};
        double lo, hi;
        rd_mrd_orbit_yield_surface(&f, &o, th, row[3], &lo, &hi);
        /* z is read back from 10 digits: lo/hi move by |dY/dz| dz, tiny
         * except at the kink z = 0 where the core fills the gap; compare to
         * 1e-6 of the gap. */
        ck_assert(fabs(row[4] - lo) < 1e-9 && fabs(row[5] - hi) < 1e-9);
        ck_assert(row[4] <= row[5]);
    }
    free(v);
    rd_mrd_film_free(&f);
}
END_TEST

/* ---- bad input ------------------------------------------------------------- */

/* Line (1-based) of the first occurrence of marker in text. */
static int line_of(const char *text, const char *marker)
{
    const char *p = strstr(text, marker);
    ck_assert_ptr_nonnull(p);
    int line = 1;
    for (const char *s = text; s < p; s++)
        line += *s == '\n';
    return line;
}

/* An error at line `line` whose message contains every piece (NULL-ended). */
static bool has_error(const rd_diag *d, int line, const char *const *pieces)
{
    for (size_t i = 0; i < d->n; i++) {
        const rd_diag_item *it = &d->items[i];
        bool ok = it->sev == RD_SEV_ERROR && it->line == line && it->msg;
        for (size_t k = 0; ok && pieces[k]; k++)
            ok = strstr(it->msg, pieces[k]) != NULL;
        if (ok)
            return true;
    }
    rd_diag_print(d, stderr);
    return false;
}

static const char *const bad_block_fmt =
    "netlist: 1\n"
    "blocks:\n"
    "  - name: mrd\n"
    "    type: mrd.squeeze_film\n"
    "    params:\n"
    "      length: 50 mm\n"
    "      radius: 75 mm\n"
    "      clearance: 1 mm\n"
    "      coil_turns: 100\n"
    "      %s\n"
    "  - {name: ring, type: mass.point2, params: {mass: 1 kg}}\n"
    "connections:\n"
    "  - [mrd.journal, ring.p]\n"
    "  - [mrd.housing, ground]\n";

START_TEST(test_bad_block_input)
{
    static const char *const cases[5][2] = {
        {"current: 0.5 A\n      fluid: {file: nothere.yaml}", "nothere.yaml"},
        {"current: -0.5 A", "current: -0.5"},
        {"current: 0.5 A\n      core_viscosity_ratio: 0.8", "core_viscosity_ratio"},
        {"current: 0.5 A\n      fluid: {yield_stress: {law: power, k: 1}}", "yield_stress"},
        {"current: 0.5 A\n      stations: closed", "stations"},
    };
    static const char *const msgs[5][3] = {{"nothere.yaml", "No such file", NULL},
                                           {"mrd.current", ">= 0", NULL},
                                           {"core_viscosity_ratio", "> 1", NULL},
                                           {"missing coefficient 'n'", NULL, NULL},
                                           {"mrd.stations", "table or exact", NULL}};
    char text[2048];
    for (int k = 0; k < 5; k++) {
        snprintf(text, sizeof text, bad_block_fmt, cases[k][0]);
        rd_diag d;
        rd_diag_init(&d);
        rd_model *m = build("bad.yaml", text, &d);
        ck_assert_ptr_null(m);
        ck_assert_msg(has_error(&d, line_of(text, cases[k][1]), msgs[k]), "case %d", k);
        rd_diag_free(&d);
    }
}
END_TEST

START_TEST(test_bad_analysis_input)
{
    /* Each case's key is on its own line of the analysis entry. */
    static const char *const cases[4] = {"current: [0.5 A, -1 A]", "eccentricity_ratio: [0.5, 1.2]",
                                         "block: ring", "orbit: {eccentricity_ratio: 0.6}"};
    static const char *const msgs[4][3] = {{"current", ">= 0", NULL},
                                           {"(0, 1)", "1.2", NULL},
                                           {"'ring'", "mrd.squeeze_film", NULL},
                                           {"whirl", NULL, NULL}};
    char text[2048];
    for (int k = 0; k < 4; k++) {
        snprintf(text, sizeof text,
                 "%sanalyses:\n"
                 "  - name: ch\n"
                 "    type: mrd\n"
                 "    %s\n"
                 "%s%s",
                 two_masses, cases[k],
                 k == 3 ? ""
                        : "    orbit: {eccentricity_ratio: 0.6, "
                          "whirl: 350 rad/s}\n",
                 k == 2 ? "" : "    block: mrd\n");
        rd_diag d;
        rd_diag_init(&d);
        rd_model *m = build("bad_an.yaml", text, &d);
        ck_assert_ptr_nonnull(m);
        const rd_analysis_type *t = rd_analysis_find("mrd");
        ck_assert_ptr_nonnull(t);
        rd_run_opts o = {0};
        o.types = rd_blocks_builtin();
        rd_an_env env = {.m = m, .nl = m->nl, .opts = &o, .outdir = tmpdir};
        void *cfg = NULL;
        ck_assert_int_ne(t->parse(&env, m->nl->analyses[0], &cfg, &d), RD_OK);
        ck_assert_msg(has_error(&d, line_of(text, cases[k]), msgs[k]), "case %d", k);
        t->free_cfg(cfg);
        rd_diag_free(&d);
        rd_model_free(&m);
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("mrd_block");
    TCase *tb = tcase_create("block");
    tcase_add_checked_fixture(tb, setup, teardown);
    tcase_set_timeout(tb, 60);
    tcase_add_test(tb, test_residual_is_model_force);
    tcase_add_test(tb, test_jacobian_fd);
    tcase_add_test(tb, test_signals);
    tcase_add_test(tb, test_fluid_sources);
    tcase_add_test(tb, test_bad_block_input);
    suite_add_tcase(s, tb);
    TCase *te = tcase_create("engine");
    tcase_add_checked_fixture(te, setup, teardown);
    tcase_set_timeout(te, 60);
    tcase_add_test(te, test_transient_drop);
    tcase_add_test(te, test_analysis_table);
    tcase_add_test(te, test_bad_analysis_input);
    suite_add_tcase(s, te);
    int nf = rd_test_run(s, CK_FORK_GETENV);
    return nf != 0;
}
