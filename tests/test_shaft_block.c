/* test_shaft_block.c - the shaft.timoshenko block on hand-built blocks: the
 * gyroscopic coupling sign of physics-spec §3 against the element matrices,
 * the set-up errors, and the `sections:` form (masses against the closed form,
 * located errors). The shaft's Jacobian and ports are in test_blocks.c. */
#define _DEFAULT_SOURCE /* M_PI */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"
#include "blocks/blocks.h"
#include "io/node.h"
#include "models/timoshenko.h"
#include "netlist/block.h"
#include "support/rd_test.h"
#include "support/rd_test_block.h"

#define PI 3.14159265358979323846

/* The block's plane coupling is the model's: r_x-plane = +omega J v_y-plane +
 * omega_dot J q_y-plane and r_y-plane = -omega J v_x-plane - omega_dot J q_x-plane
 * (physics-spec §3), checked on one element with a y-only and an x-only state. */
START_TEST(test_shaft_gyroscopic_sign)
{
    rd_block *b = rd_test_block_new(&rd_block_shaft_timoshenko);
    rd_test_block_set(b, "length", 0.06), rd_test_block_set(b, "diameter", 0.05),
        rd_test_block_set(b, "segments", 1);
    rd_test_block_set(b, "E", 210e9), rd_test_block_set(b, "poisson", 0.4),
        rd_test_block_set(b, "rho", 7850), rd_test_block_set(b, "shear_coefficient", 0.9);
    ck_assert_int_eq(rd_test_block_finish(b), 0);
    rd_timo_element e;
    const rd_timo_section s = {0.06, 0.05, 0.0, 210e9, 0.4, 7850.0, 0.9, 0.0, 0.0, 0.0};
    ck_assert_int_eq(rd_timoshenko_element(&s, &e), 0);
    const int px[4] = {0, 2, 4, 6}, py[4] = {1, 3, 5, 7};
    const double w2[4] = {0.3, -1.0, 0.7, 2.0}, q2[4] = {1e-4, 2e-3, -3e-4, 1e-3};
    const rd_ctx c = {0, 1000, 200, 0, {0, 0}};
    for (int plane = 0; plane < 2; plane++) {
        const int *src = plane == 0 ? py : px, *dst = plane == 0 ? px : py;
        const double sg = plane == 0 ? 1.0 : -1.0;
        double q[8] = {0}, v[8] = {0}, a[8] = {0}, r[8] = {0}, qk[8] = {0};
        for (int i = 0; i < 4; i++)
            v[src[i]] = w2[i], q[src[i]] = q2[i];
        ck_assert_int_eq(b->type->residual(b, &c, q, v, a, r), 0);
        for (int i = 0; i < 4; i++) {
            double ex = 0, kq = 0;
            for (int j = 0; j < 4; j++) {
                ex += sg * e.J[i][j] * (1000 * w2[j] + 200 * q2[j]);
                kq += e.K[i][j] * q2[j];
            }
            qk[i] = kq;
            ck_assert_double_eq_tol(r[dst[i]], ex, 1e-12 * (fabs(ex) + 1));
            ck_assert_double_eq_tol(r[src[i]], qk[i], 1e-12 * (fabs(kq) + 1));
        }
    }
    rd_test_block_free(b);
}
END_TEST

START_TEST(test_shaft_setup_errors)
{
    const double seg[3] = {0, 1001, 3}; /* 1..1000 */
    for (int k = 0; k < 3; k++) {
        rd_block *b = rd_test_block_new(&rd_block_shaft_timoshenko);
        rd_test_block_set(b, "E", 210e9), rd_test_block_set(b, "poisson", 0.3),
            rd_test_block_set(b, "rho", 7850);
        rd_test_block_set(b, "segments", seg[k]), rd_test_block_set(b, "length", 0.6);
        if (k < 2)
            rd_test_block_set(b, "diameter", 0.05); /* k = 2: diameter missing */
        ck_assert_int_eq(rd_test_block_finish(b), RD_EINVAL);
        rd_test_block_free(b);
    }
    rd_block *b = rd_test_block_new(&rd_block_shaft_timoshenko);
    rd_test_block_set(b, "E", 210e9), rd_test_block_set(b, "poisson", 0.3),
        rd_test_block_set(b, "rho", 7850);
    rd_test_block_set(b, "segments", 2), rd_test_block_set(b, "length", 0.6),
        rd_test_block_set(b, "diameter", 0.05);
    rd_test_block_set(b, "inner_diameter", 0.05);
    ck_assert_int_eq(rd_test_block_finish(b), RD_EINVAL);
    rd_test_block_free(b);
}
END_TEST

/* sections: parsed from a YAML tree through rd_params_apply (b->nl = NULL). */
static int sections_block(const char *yaml, rd_block **out, rd_diag *d)
{
    rd_node *root = rd_yaml_load_string("t.yaml", yaml, strlen(yaml), d);
    ck_assert_ptr_nonnull(root);
    rd_block *b = rd_test_block_new(&rd_block_shaft_timoshenko);
    free(b->given);
    b->given = NULL;
    int rc = rd_params_apply(b, root, root, d);
    if (rc == 0)
        rc = b->type->setup(b, root, d);
    b->ndof = 4 * b->nports;
    rd_node_free(&root);
    *out = b;
    return rc;
}

START_TEST(test_shaft_sections)
{
    rd_diag d;
    rd_diag_init(&d);
    rd_block *b = NULL;
    const char *good = "E: 210 GPa\npoisson: 0.3\nrho: 7850 kg/m^3\ninner_diameter: 5 mm\n"
                       "sections:\n  - {length: 100 mm, diameter: 50 mm}\n"
                       "  - {length: 0.2, diameter: 0.04, inner_diameter: 0}\n";
    ck_assert_int_eq(sections_block(good, &b, &d), 0);
    ck_assert_uint_eq(d.nerrors, 0);
    ck_assert_uint_eq(b->nports, 3);
    static double K[144], C[144], M[144];
    const double z[12] = {0};
    const rd_ctx c = {0, 0, 0, 0, {0, 0}};
    ck_assert_int_eq(b->type->jacobian(b, &c, z, z, z, K, C, M), 0);
    double mass = 0; /* u^T M u over the x translations: the total mass */
    for (int i = 0; i < 12; i += 4)
        for (int j = 0; j < 12; j += 4)
            mass += M[i * 12 + j];
    const double ex = 7850 * PI / 4 * ((0.05 * 0.05 - 0.005 * 0.005) * 0.1 + 0.04 * 0.04 * 0.2);
    ck_assert_double_eq_tol(mass, ex, 1e-12 * ex);
    rd_test_block_free(b);
    const char *bad[] = {
        "E: 210 GPa\npoisson: 0.3\nrho: 7850\nsections:\n  - {lenght: 0.1, diameter: 0.05}\n",
        "E: 210 GPa\npoisson: 0.3\nrho: 7850\nsections:\n  - {length: 0.1, diameter: 0.05, "
        "inner_diameter: 0.06}\n",
        "E: 210 GPa\npoisson: 0.3\nrho: 7850\nsections:\n  - {length: 30 N, diameter: 0.05}\n",
        "E: 210 GPa\npoisson: 0.3\nrho: 7850\nsegments: 2\nsections:\n  - {length: 0.1, "
        "diameter: 0.05}\n",
        "E: 210 GPa\npoisson: 0.3\nrho: 7850\nsections: []\n"};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        rd_diag_free(&d);
        rd_diag_init(&d);
        ck_assert_int_ne(sections_block(bad[k], &b, &d), 0);
        ck_assert_uint_ge(d.nerrors, 1);
        ck_assert_int_gt(d.items[0].line, 0); /* located */
        rd_test_block_free(b);
    }
    rd_diag_free(&d);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("shaft_block");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_shaft_gyroscopic_sign);
    tcase_add_test(tc, test_shaft_setup_errors);
    tcase_add_test(tc, test_shaft_sections);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    const int nf = rd_test_run(suite(), CK_FORK_GETENV);
    return nf != 0;
}
