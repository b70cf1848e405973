/* test_static.c - the `static` analysis against beam theory: a shaft on two
 * elastic supports under a point load (a point-mass disc's weight on a
 * massless shaft) and under its own weight, with the Timoshenko closed forms
 * of the deflection (bending + shear + support compliance), the support
 * reactions, the shear force and the bending moment (docs/static.md).
 *
 * Tolerances: Nelson's element interpolates with the static solution of the
 * uniform Timoshenko beam, and the weight enters as its consistent load, so
 * the nodal deflections of the model are exact for both loads; what is left
 * is the static solve's force tolerance (RD_STATIC_FTOL = 1e-10 of the load)
 * through the stiffness, and round-off in printing (10 digits): 1e-8
 * relative. The reactions and internal loads follow from the equilibrium of
 * the elements: 1e-8 of the load.
 */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/analysis.h"
#include "base/fileio.h"
#include "base/rd_status.h"
#include "blocks/blocks.h"
#include "cli/cli_out.h"
#include "support/rd_test.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define TMPDIR RD_BINARY_DIR "/tests/static_tmp"

/* The beam: L = 1.2 m, d = 60 mm, E = 211 GPa, nu = 0.3, kappa = 0.9 (given,
 * so the closed form does not depend on Cowper's formula), 12 elements,
 * supports k = 2e8 N/m at both ends, the disc at node 4 (a = L/3). */
#define L_ 1.2
#define D_ 0.06
#define E_ 211e9
#define NU_ 0.3
#define KAPPA_ 0.9
#define KS_ 2e8
#define NEL 12
#define NDISC 4
#define G_ 9.81

static const char *netlist(const char *name, double rho, double mdisc)
{
    static char path[512];
    char text[2048];
    snprintf(text, sizeof(text),
             "netlist: 1\ntitle: two-bearing shaft, static test\n"
             "blocks:\n"
             "  - {name: shaft, type: shaft.timoshenko, params: {length: %g m, diameter: %g m, "
             "segments: %d, E: %g Pa, poisson: %g, rho: %g kg/m^3, shear_coefficient: %g}}\n"
             "  - {name: disc, type: disc.rigid, params: {mass: %g kg}}\n"
             "  - {name: brg_l, type: spring.linear, params: {kxx: %g N/m, kyy: %g N/m}}\n"
             "  - {name: brg_r, type: spring.linear, params: {like: brg_l}}\n"
             "connections:\n  - [shaft.n%d, disc.at]\n  - [shaft.n0, brg_l.a]\n"
             "  - [shaft.n%d, brg_r.a]\n  - [ground, brg_l.b, brg_r.b]\n"
             "environment: {gravity: [0, %g m/s^2]}\n"
             "analyses:\n  - {name: st, type: static, file: st.csv}\n",
             L_, D_, NEL, E_, NU_, rho, KAPPA_, mdisc, KS_, KS_, NDISC, NEL, -G_);
    ck_assert_int_eq(rd_mkdirs(TMPDIR, NULL), RD_OK);
    snprintf(path, sizeof(path), "%s/%s.yaml", TMPDIR, name);
    FILE *fp = fopen(path, "w");
    ck_assert_ptr_nonnull(fp);
    fputs(text, fp);
    fclose(fp);
    return path;
}

static int run(const char *nl, const char *outname)
{
    char out[512];
    snprintf(out, sizeof(out), "%s/%s", TMPDIR, outname);
    rd_run_opts o = {.types = rd_blocks_builtin(),
                     .netlist_path = nl,
                     .outdir = out,
                     .no_plots = true,
                     .quiet = true};
    return rd_cli_run(&o);
}

static char *out_file(const char *outname, const char *file)
{
    char path[768];
    snprintf(path, sizeof(path), "%s/%s/%s", TMPDIR, outname, file);
    char *s = rd_file_read(path, NULL);
    ck_assert_msg(s != NULL, "no %s", path);
    return s;
}

/* A CSV of TMPDIR/outname/file as numbers (text cells NaN; tests/support). */
typedef rd_test_csv csv;

static csv csv_read(const char *outname, const char *file)
{
    return rd_test_csv_read(TMPDIR, outname, file);
}

#define CSV(c, r, k) ((c).v[(r) * (c).cols + (k)])

static double json_num(const char *json, const char *key)
{
    char pat[160];
    snprintf(pat, sizeof(pat), "\"%s\": ", key);
    const char *p = strstr(json, pat);
    ck_assert_msg(p != NULL, "no %s in summary.json", key);
    return strtod(p + strlen(pat), NULL);
}

static double EI(void)
{
    return E_ * M_PI * pow(D_, 4) / 64;
}

static double kGA(void)
{
    return KAPPA_ * E_ / (2 * (1 + NU_)) * M_PI * D_ * D_ / 4;
}

/* Point load P (downwards) at z = a on a simply supported Timoshenko beam on
 * supports of stiffness k: the deflection y(z) (negative), with b = L - a.
 * Bending: P b z (L^2 - b^2 - z^2) / (6 E I L) for z <= a (mirrored beyond);
 * shear: P b z / (L kGA) for z <= a, P a (L - z) / (L kGA) beyond; the
 * supports sink by R/k and the beam follows them linearly. */
static double point_defl(double P, double a, double z)
{
    const double L = L_, b = L - a;
    double bend, shear;
    if (z <= a) {
        bend = P * b * z * (L * L - b * b - z * z) / (6 * EI() * L);
        shear = P * b * z / (L * kGA());
    } else {
        const double u = L - z;
        bend = P * a * u * (L * L - a * a - u * u) / (6 * EI() * L);
        shear = P * a * u / (L * kGA());
    }
    const double Rl = P * b / L, Rr = P * a / L;
    return -(bend + shear + Rl / KS_ * (1 - z / L) + Rr / KS_ * (z / L));
}

/* The own weight w per length of the same beam: the deflection (negative),
 * bending w z (L^3 - 2 L z^2 + z^3) / (24 E I), shear w z (L - z) / (2 kGA),
 * the supports w L / (2 k). */
static double weight_defl(double w, double z)
{
    const double L = L_;
    return -(w * z * (pow(L, 3) - 2 * L * z * z + pow(z, 3)) / (24 * EI()) +
             w * z * (L - z) / (2 * kGA()) + w * L / (2 * KS_));
}

/* A point-mass disc (50 kg) at a = L/3 on a nearly massless shaft (rho =
 * 1 kg/m^3: the model needs mass at every node; its weight is superposed in
 * the closed form, 0.2 % of the load). */
START_TEST(test_static_point_load)
{
    const double m = 50.0, P = m * G_, a = L_ * NDISC / NEL, L = L_;
    const double w = 1.0 * M_PI * D_ * D_ / 4 * G_, W = P + w * L;
    ck_assert_int_eq(run(netlist("point", 1.0, m), "point"), 0);
    csv d = csv_read("point", "st.csv"); /* z,x,y,tx,ty,shaft,node */
    ck_assert_uint_eq(d.rows, NEL + 1);
    const double yref = fabs(point_defl(P, a, a));
    double ymax = 0;
    for (size_t r = 0; r < d.rows; r++) {
        const double z = CSV(d, r, 0), y = CSV(d, r, 2);
        const double ex = point_defl(P, a, z) + weight_defl(w, z);
        ck_assert_double_eq_tol(z, L * (double)r / NEL, 1e-12);
        ck_assert_double_eq_tol(CSV(d, r, 1), 0.0, 1e-20);
        ck_assert_msg(fabs(y - ex) <= 1e-8 * yref, "z = %g: y = %.10g, closed form %.10g", z, y,
                      ex);
        ymax = fmax(ymax, fabs(y));
    }
    fprintf(stderr, "static point load: y(a) = %.10g m, closed form %.10g m\n", CSV(d, NDISC, 2),
            point_defl(P, a, a) + weight_defl(w, a));
    free(d.v);
    char *js = out_file("point", "summary.json");
    const double Rl = P * (L - a) / L + w * L / 2, Rr = P * a / L + w * L / 2;
    ck_assert_double_eq_tol(json_num(js, "brg_l.reaction_y"), Rl, 1e-8 * W);
    ck_assert_double_eq_tol(json_num(js, "brg_r.reaction_y"), Rr, 1e-8 * W);
    ck_assert_double_eq_tol(json_num(js, "brg_l.reaction_x"), 0.0, 1e-8 * W);
    ck_assert_double_eq_tol(json_num(js, "max_deflection") / ymax, 1.0, 1e-9);
    ck_assert_double_eq_tol(json_num(js, "max_moment"), Rl * a - w * a * a / 2, 1e-8 * W * L);
    free(js);
    /* shear and moment at every cut: V = R_l - w z left of the load,
     * R_l - P - w z right of it; M = R_l z - w z^2/2 left, R_r (L - z) -
     * w (L - z)^2/2 right. At z = a both sides appear (two cuts). */
    csv s = csv_read("point", "st_loads.csv"); /* z,Vx,Vy,Mx,My,shaft */
    ck_assert_uint_gt(s.rows, 2 * NEL);
    int left_at_a = 0, right_at_a = 0;
    for (size_t r = 0; r < s.rows; r++) {
        const double z = CSV(s, r, 0), V = CSV(s, r, 2), M = CSV(s, r, 4), u = L - z;
        const bool at_a = fabs(z - a) <= 1e-12;
        const bool left = z < a - 1e-12 || (at_a && fabs(V - (Rl - w * z)) < 1e-3 * P);
        left_at_a += at_a && left;
        right_at_a += at_a && !left;
        ck_assert_double_eq_tol(V, left ? Rl - w * z : Rl - P - w * z, 1e-8 * W);
        ck_assert_double_eq_tol(M, left ? Rl * z - w * z * z / 2 : Rr * u - w * u * u / 2,
                                1e-8 * W * L);
        ck_assert_double_eq_tol(CSV(s, r, 1), 0.0, 1e-8 * W);
    }
    ck_assert_int_eq(left_at_a, 1);
    ck_assert_int_eq(right_at_a, 1);
    free(s.v);
    /* the reactions file: the disc's weight on its node and both supports */
    char *rx = out_file("point", "st_reactions.csv");
    ck_assert_ptr_nonnull(strstr(rx, "z[m],fx[N],fy[N],mx[N*m],my[N*m],block,port,net\n"));
    ck_assert_ptr_nonnull(strstr(rx, ",disc,at,"));
    free(rx);
}
END_TEST

/* Its own weight w = rho A g per length: y(z) = -(w z (L^3 - 2 L z^2 + z^3) /
 * (24 E I) + w z (L - z) / (2 kGA) + w L / (2 k)), V = w (L/2 - z),
 * M = w z (L - z) / 2. The disc is nearly massless (1e-9 kg). */
START_TEST(test_static_own_weight)
{
    const double rho = 7810, w = rho * M_PI * D_ * D_ / 4 * G_, L = L_;
    ck_assert_int_eq(run(netlist("weight", rho, 1e-9), "weight"), 0);
    csv d = csv_read("weight", "st.csv");
    const double ymid =
        -(5 * w * pow(L, 4) / (384 * EI()) + w * L * L / (8 * kGA()) + w * L / (2 * KS_));
    for (size_t r = 0; r < d.rows; r++) {
        const double z = CSV(d, r, 0), y = CSV(d, r, 2);
        const double ex = weight_defl(w, z);
        ck_assert_msg(fabs(y - ex) <= 1e-8 * fabs(ymid), "z = %g: y = %.10g, closed form %.10g", z,
                      y, ex);
    }
    fprintf(stderr, "static own weight: y(L/2) = %.10g m, closed form %.10g m\n",
            CSV(d, NEL / 2, 2), ymid);
    free(d.v);
    char *js = out_file("weight", "summary.json");
    const double W = w * L + 1e-9 * G_;
    ck_assert_double_eq_tol(json_num(js, "brg_l.reaction_y"), W / 2, 1e-8 * W);
    ck_assert_double_eq_tol(json_num(js, "brg_r.reaction_y"), W / 2, 1e-8 * W);
    ck_assert_double_eq_tol(json_num(js, "max_moment"), w * L * L / 8, 1e-8 * W * L);
    free(js);
    csv s = csv_read("weight", "st_loads.csv");
    for (size_t r = 0; r < s.rows; r++) {
        const double z = CSV(s, r, 0);
        ck_assert_double_eq_tol(CSV(s, r, 2), w * (L / 2 - z), 2e-8 * W);
        ck_assert_double_eq_tol(CSV(s, r, 4), w * z * (L - z) / 2, 2e-8 * W * L);
    }
    free(s.v);
}
END_TEST

/* A couple C (the generalised force on ty = dy/dz) at z = a on the simply
 * supported beam: the shear is the constant R_l = C/L, so the Timoshenko
 * shear strain is constant and the supports cancel its deflection: the
 * Euler-Bernoulli line, -C z (L^2 - 3 b^2 - z^2) / (6 E I L) for z <= a and
 * C u (L^2 - 3 a^2 - u^2) / (6 E I L) beyond (u = L - z; the a-derivative of
 * the unit-force influence line), plus the supports' sinking -R_l/k, -R_r/k
 * with R_l = C/L = -R_r. */
static double couple_defl(double C, double a, double z)
{
    const double L = L_, b = L - a, u = L - z;
    const double bend = z <= a ? -C * z * (L * L - 3 * b * b - z * z) / (6 * EI() * L)
                               : C * u * (L * L - 3 * a * a - u * u) / (6 * EI() * L);
    return bend - C / (L * KS_) * (1 - z / L) + C / (L * KS_) * (z / L);
}

/* User loads (load.point) without gravity: fx = 300 N, fy = -500 N and a
 * couple my = 80 N m at a = L/3 on the massless-shaft beam. x: the point-load
 * line of +300 N; y: the -500 N point-load line plus the couple's; the
 * reactions R_x = -300 (b, a)/L, R_y = 500 (b, a)/L +- C/L; the moment
 * M_y = R_l z left of a, R_r (L - z) right (a jump of -C at a), the shear
 * V_y = R_l left, R_l - 500 right. Tolerances as above (nodal values exact). */
START_TEST(test_static_user_loads)
{
    const double Px = 300.0, Py = 500.0, C = 80.0, a = L_ * NDISC / NEL, L = L_, b = L - a;
    char text[2048];
    snprintf(text, sizeof(text),
             "netlist: 1\n"
             "blocks:\n"
             "  - {name: shaft, type: shaft.timoshenko, params: {length: %g m, diameter: %g m, "
             "segments: %d, E: %g Pa, poisson: %g, rho: 1e-6 kg/m^3, shear_coefficient: %g}}\n"
             "  - {name: f, type: load.point, params: {fx: %g N, fy: %g N, my: %g N*m}}\n"
             "  - {name: brg_l, type: spring.linear, params: {kxx: %g N/m, kyy: %g N/m}}\n"
             "  - {name: brg_r, type: spring.linear, params: {like: brg_l}}\n"
             "connections:\n  - [shaft.n%d, f.at]\n  - [shaft.n0, brg_l.a]\n"
             "  - [shaft.n%d, brg_r.a]\n  - [ground, brg_l.b, brg_r.b]\n"
             "analyses:\n  - {name: st, type: static, file: st.csv}\n",
             L_, D_, NEL, E_, NU_, KAPPA_, Px, -Py, C, KS_, KS_, NDISC, NEL);
    const char *p = rd_test_write(TMPDIR, "loads.yaml", text);
    ck_assert_int_eq(run(p, "loads"), 0);
    csv d = csv_read("loads", "st.csv"); /* z,x,y,tx,ty,shaft,node */
    ck_assert_uint_eq(d.rows, NEL + 1);
    const double yref = fabs(point_defl(Py, a, a)) + fabs(couple_defl(C, a, a));
    for (size_t r = 0; r < d.rows; r++) {
        const double z = CSV(d, r, 0);
        const double ex = point_defl(-Px, a, z), ey = point_defl(Py, a, z) + couple_defl(C, a, z);
        ck_assert_msg(fabs(CSV(d, r, 1) - ex) <= 1e-8 * yref, "z = %g: x = %.10g, closed %.10g", z,
                      CSV(d, r, 1), ex);
        ck_assert_msg(fabs(CSV(d, r, 2) - ey) <= 1e-8 * yref, "z = %g: y = %.10g, closed %.10g", z,
                      CSV(d, r, 2), ey);
    }
    fprintf(stderr,
            "static user loads: x(a) = %.10g m (closed %.10g), y(a) = %.10g m (closed %.10g)\n",
            CSV(d, NDISC, 1), point_defl(-Px, a, a), CSV(d, NDISC, 2),
            point_defl(Py, a, a) + couple_defl(C, a, a));
    free(d.v);
    const double W = Px + Py + C / L;
    const double Rl = Py * b / L + C / L, Rr = Py * a / L - C / L;
    char *js = out_file("loads", "summary.json");
    ck_assert_double_eq_tol(json_num(js, "brg_l.reaction_y"), Rl, 1e-8 * W);
    ck_assert_double_eq_tol(json_num(js, "brg_r.reaction_y"), Rr, 1e-8 * W);
    ck_assert_double_eq_tol(json_num(js, "brg_l.reaction_x"), -Px * b / L, 1e-8 * W);
    ck_assert_double_eq_tol(json_num(js, "brg_r.reaction_x"), -Px * a / L, 1e-8 * W);
    ck_assert_ptr_null(strstr(js, "nothing loads the rotor"));
    free(js);
    csv s = csv_read("loads", "st_loads.csv"); /* z,Vx,Vy,Mx,My,shaft */
    int jumps = 0;
    for (size_t r = 0; r < s.rows; r++) {
        const double z = CSV(s, r, 0), V = CSV(s, r, 2), M = CSV(s, r, 4);
        const bool at_a = fabs(z - a) <= 1e-12;
        const bool left = z < a - 1e-12 || (at_a && fabs(M - Rl * z) < 1e-3 * C);
        jumps += at_a && !left;
        ck_assert_double_eq_tol(V, left ? Rl : Rl - Py, 1e-8 * W);
        ck_assert_double_eq_tol(M, left ? Rl * z : Rr * (L - z), 1e-8 * W * L);
    }
    ck_assert_int_eq(jumps, 1);
    free(s.v);
}
END_TEST

/* No gravity: a warning in summary.json (every load is zero); outputs: is refused. */
START_TEST(test_static_warnings)
{
    char *text = rd_file_read(netlist("nograv", 1.0, 1.0), NULL);
    char *g = strstr(text, "environment:");
    ck_assert_ptr_nonnull(g);
    memcpy(g, "#", 1);
    const char *p = rd_test_write(TMPDIR, "nograv.yaml", text);
    free(text);
    ck_assert_int_eq(run(p, "nograv"), 0);
    char *js = out_file("nograv", "summary.json");
    ck_assert_ptr_nonnull(strstr(js, "nothing loads the rotor at rest"));
    free(js);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("static");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_static_point_load);
    tcase_add_test(tc, test_static_own_weight);
    tcase_add_test(tc, test_static_warnings);
    tcase_add_test(tc, test_static_user_loads);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    return rd_test_run(suite(), CK_FORK_GETENV) ? EXIT_FAILURE : EXIT_SUCCESS;
}
