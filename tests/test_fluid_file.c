/* test_fluid_file.c - fluid files (engine/netlist/fluid_file.h) and the CSV reader. */
#define _POSIX_C_SOURCE 200809L

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/csv.h"
#include "netlist/fluid_file.h"
#include "base/rd_status.h"
#include "support/rd_test.h"

static char *out_path(const char *name)
{
    static char buf[512];
    snprintf(buf, sizeof buf, "%s/test_fluid_out/%s", RD_BINARY_DIR, name);
    return buf;
}

/* Round trip: %.17g prints every double exactly, so the laws agree to the
 * last bit at the same coefficients (kA/m, kPa in and out). */
START_TEST(round_trip_each_law)
{
    rd_yield_law laws[] = {RD_YIELD_RATIONAL, RD_YIELD_POWER, RD_YIELD_SATURATING};
    for (int k = 0; k < 3; k++) {
        rd_mr_fluid f = rd_fluid_default(), g;
        f.yield.law = laws[k];
        f.yield.k = 1.7, f.yield.n = 0.61, f.yield.tau_sat = 48.5, f.yield.h_sat = 171.25;
        f.viscosity = 0.123456789;
        f.core_ratio = 777.5;
        const char *p = out_path("rt.yaml");
        ck_assert_int_eq(rd_fluid_write(p, &f, "test \"fluid\"", "unit test", NULL), RD_OK);
        rd_diag d;
        rd_diag_init(&d);
        char *name, *src;
        int rc = rd_fluid_load(p, &g, &name, &src, &d);
        rd_diag_print(&d, stderr);
        ck_assert_int_eq(rc, RD_OK);
        ck_assert_str_eq(name, "test \"fluid\"");
        ck_assert_str_eq(src, "unit test");
        ck_assert_int_eq(g.law, f.law);
        ck_assert_double_eq(g.viscosity, f.viscosity);
        ck_assert_double_eq(g.core_ratio, f.core_ratio);
        ck_assert_int_eq(g.yield.law, laws[k]);
        for (double H = 0; H <= 6e5; H += 5e4)
            ck_assert_double_eq(rd_yield_stress_eval(&g.yield, H),
                                rd_yield_stress_eval(&f.yield, H));
        free(name);
        free(src);
        rd_diag_free(&d);
    }
}
END_TEST

/* A law stated in A/m and Pa is written in kA/m and kPa; the converted
 * coefficients give the same tau_y to round-off (a few ulps: 1e-12). */
START_TEST(write_converts_units)
{
    rd_yield_law laws[] = {RD_YIELD_RATIONAL, RD_YIELD_POWER, RD_YIELD_SATURATING};
    for (int k = 0; k < 3; k++) {
        rd_mr_fluid f = rd_fluid_default(), g;
        rd_yield_stress y = f.yield; /* kA/m, kPa: restate in A/m and Pa */
        f.yield.law = y.law = laws[k];
        y.k = 1.7, y.n = 0.61, y.tau_sat = 48.5, y.h_sat = 171.25;
        f.yield = y;
        f.yield.field_unit = 1.0, f.yield.stress_unit = 1.0;
        f.yield.a1 = y.a1 * 1e3 / 1e3, f.yield.a2 = y.a2 * 1e3, f.yield.a3 = y.a3 * 1e3 * 1e3;
        f.yield.a4 = y.a4 * 1e3 * 1e6, f.yield.c1 = y.c1 * 1e3, f.yield.c2 = y.c2 * 1e6;
        f.yield.k = y.k * 1e3 * pow(1e3, -y.n), f.yield.tau_sat = y.tau_sat * 1e3;
        f.yield.h_sat = y.h_sat * 1e3;
        const char *p = out_path("units.yaml");
        ck_assert_int_eq(rd_fluid_write(p, &f, NULL, NULL, NULL), RD_OK);
        rd_diag d;
        rd_diag_init(&d);
        ck_assert_int_eq(rd_fluid_load(p, &g, NULL, NULL, &d), RD_OK);
        ck_assert_double_eq(g.yield.field_unit, 1000.0);
        for (double H = 1e4; H <= 6e5; H += 5e4) {
            double a = rd_yield_stress_eval(&g.yield, H), b = rd_yield_stress_eval(&f.yield, H);
            ck_assert_double_le(fabs(a - b), 1e-12 * fabs(b));
        }
        rd_diag_free(&d);
    }
}
END_TEST

static int parse_text(const char *text, rd_mr_fluid *f, rd_diag *d)
{
    rd_node *root = rd_yaml_load_string("f.yaml", text, strlen(text), d);
    if (!root)
        return RD_EINVAL;
    int rc = rd_fluid_parse(root, f, NULL, NULL, d);
    rd_node_free(&root);
    return rc;
}

static void expect_parse_error(const char *text, const char *msg)
{
    rd_diag d;
    rd_diag_init(&d);
    rd_mr_fluid f;
    ck_assert_int_ne(parse_text(text, &f, &d), RD_OK);
    ck_assert_msg(rd_test_diag_has(&d, msg), "expected '%s'", msg);
    rd_diag_free(&d);
}

START_TEST(parse_errors)
{
    const char *c = "constitutive: {law: bilinear, viscosity: 0.3, core_viscosity_ratio: 500}\n";
    expect_parse_error("fluid: 2\n", "fluid: 1");
    expect_parse_error(
        "fluid: 1\nconstitutive: {law: bilinear}\nyield_stress: {law: power, k: 1}\n",
        "missing coefficient 'n'");
    expect_parse_error("fluid: 1\nconstitutive: {law: bilinear, viscosity: -1}\n"
                       "yield_stress: {law: power, k: 1, n: 1}\n",
                       "viscosity must be > 0");
    char buf[512];
    snprintf(buf, sizeof buf,
             "fluid: 1\n%syield_stress: {law: saturating, tau_sat: 1, h_sat: 2, "
             "k: 3}\n",
             c);
    expect_parse_error(buf, "not a coefficient");
    snprintf(buf, sizeof buf, "fluid: 1\n%syield_stress: {law: saturating, tau_sat: 1, hsat: 2}\n",
             c);
    expect_parse_error(buf, "did you mean 'h_sat'");
    snprintf(buf, sizeof buf,
             "fluid: 1\n%syield_stress: {law: power, field_unit: kPa, k: 1, n: 1}\n", c);
    expect_parse_error(buf, "not a unit of");
}
END_TEST

/* Inline `{clip: false}` keeps the default coefficients (fluid_file.h). */
START_TEST(parse_yield_partial)
{
    rd_diag d;
    rd_diag_init(&d);
    rd_node *n = rd_yaml_load_string("y", "{clip: false}", 13, &d);
    ck_assert_ptr_nonnull(n);
    rd_yield_stress y = rd_yield_stress_sg_mrf2035();
    ck_assert_int_eq(rd_fluid_parse_yield(n, &y, &d), RD_OK);
    ck_assert(!y.clip);
    ck_assert_double_eq(y.a3, rd_yield_stress_sg_mrf2035().a3);
    rd_node_free(&n);
    rd_diag_free(&d);
}
END_TEST

START_TEST(csv_reader)
{
    const char *t = "# source: x\n\nname,\"a, b\" ,v[Pa]\r\n s1 , \"q\"\"x\" ,1.5\n#c\ns2,,nan\n";
    rd_csv c;
    rd_diag d;
    rd_diag_init(&d);
    ck_assert_int_eq(rd_csv_parse("t.csv", t, strlen(t), &c, &d), RD_OK);
    ck_assert_uint_eq(c.ncols, 3);
    ck_assert_uint_eq(c.nrows, 2);
    ck_assert_uint_eq(c.ncomments, 2);
    ck_assert_str_eq(c.comments[0], "source: x");
    ck_assert_str_eq(c.names[1], "a, b");
    ck_assert_int_eq(rd_csv_find(&c, "v"), 2);
    ck_assert_str_eq(rd_csv_cell(&c, 0, 0), "s1");
    ck_assert_str_eq(rd_csv_cell(&c, 0, 1), "q\"x");
    double v;
    ck_assert_int_eq(rd_csv_number(&c, 0, 2, &v, &d), RD_OK);
    ck_assert_double_eq(v, 1.5);
    ck_assert(rd_csv_try_number(&c, 1, 2, &v) && isnan(v));
    ck_assert_int_eq(rd_csv_number(&c, 1, 2, &v, &d), RD_EINVAL);
    ck_assert_int_eq(rd_csv_number(&c, 1, 1, &v, &d), RD_EINVAL);
    ck_assert_uint_eq(d.nerrors, 2);
    ck_assert_int_eq(d.items[0].line, 6); /* s2 row: line 6, the cell at column 5 */
    ck_assert_int_eq(d.items[0].col, 5);
    char nm[16], un[16];
    ck_assert(rd_csv_split_unit("v[Pa]", nm, sizeof nm, un, sizeof un));
    ck_assert_str_eq(nm, "v");
    ck_assert_str_eq(un, "Pa");
    rd_csv_free(&c);
    const char *bad = "a,b\n1,2,3\n4\n\"x,5\n";
    ck_assert_int_eq(rd_csv_parse("b.csv", bad, strlen(bad), &c, &d), RD_EINVAL);
    ck_assert_uint_eq(d.nerrors, 5);
    rd_diag_free(&d);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("fluid_file");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, round_trip_each_law);
    tcase_add_test(tc, write_converts_units);
    tcase_add_test(tc, parse_errors);
    tcase_add_test(tc, parse_yield_partial);
    tcase_add_test(tc, csv_reader);
    suite_add_tcase(s, tc);
    int failed = rd_test_run(s, CK_FORK_GETENV);
    return failed != 0;
}
