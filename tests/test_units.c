/* test_units.c - quantities and units (units.c, netlist-schema §2). */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "base/rd_status.h"
#include "base/units.h"
#include "support/rd_test.h"

#define PI 3.14159265358979323846

/* The message of the last diagnostic of d, "" when there is none. */
static const char *last_msg(const rd_diag *d)
{
    return d->n ? d->items[d->n - 1].msg : "";
}

typedef struct ucase {
    const char *text;
    rd_dim dim;
    double si;
} ucase;

/* Every conversion is the written number times a factor built from at most a
 * few exact decimal scalings, pow() of an exact value, or one product with pi:
 * a handful of roundings, so 1e-14 relative is ample and still catches any
 * wrong factor (the smallest wrong one would be off by 1e-3 or more). */
#define REL 1e-14

/* The tables live in functions: RD_DIM2 is a compound literal, which
 * -Wpedantic rejects in a static initialiser. */
static size_t unit_case(size_t i, ucase *out)
{
    const ucase cases[] = {
        {"2 m", RD_LENGTH, 2},
        {"2 mm", RD_LENGTH, 2e-3},
        {"2 um", RD_LENGTH, 2e-6},
        {"2 \xc2\xb5m", RD_LENGTH, 2e-6}, /* micro sign */
        {"2 \xce\xbcm", RD_LENGTH, 2e-6}, /* Greek mu */
        {"2 cm", RD_LENGTH, 2e-2},
        {"2 km", RD_LENGTH, 2e3},
        {"3 s", RD_TIME, 3},
        {"3 ms", RD_TIME, 3e-3},
        {"3 us", RD_TIME, 3e-6},
        {"3 min", RD_TIME, 180},
        {"3 h", RD_TIME, 10800},
        {"4 kg", RD_MASS, 4},
        {"4 g", RD_MASS, 4e-3},
        {"4 t", RD_MASS, 4e3},
        {"5 N", RD_FORCE, 5},
        {"5 kN", RD_FORCE, 5e3},
        {"5 MN", RD_FORCE, 5e6},
        {"6 Pa", RD_PRESSURE, 6},
        {"6 kPa", RD_PRESSURE, 6e3},
        {"6 MPa", RD_PRESSURE, 6e6},
        {"210 GPa", RD_PRESSURE, 210e9},
        {"6 bar", RD_PRESSURE, 6e5},
        {"1 rad", RD_ANGLE, 1},
        {"180 deg", RD_ANGLE, PI},
        {"2 rev", RD_ANGLE, 4 * PI},
        {"500 rad/s", RD_ANG_SPEED, 500},
        {"60 rpm", RD_ANG_SPEED, 2 * PI},
        {"1 Hz", RD_ANG_SPEED, 2 * PI}, /* rotational frequency: rev/s */
        {"7 A", RD_CURRENT, 7},
        {"7 mA", RD_CURRENT, 7e-3},
        {"8 1/s", RD_SHEAR_RATE, 8},
        {"0.3 Pa*s", RD_VISCOSITY, 0.3},
        {"300 mPa*s", RD_VISCOSITY, 0.3},
        {"300 cP", RD_VISCOSITY, 0.3},
        {"1e7 N/m", RD_STIFFNESS, 1e7},
        {"400 N*s/m", RD_DAMPING, 400},
        {"100 kA/m", RD_FIELD, 1e5},
        {"100 A/m", RD_FIELD, 100},
        {"1.2 T", RD_FLUX, 1.2},
        {"800 mT", RD_FLUX, 0.8},
        {"7850 kg/m^3", RD_DENSITY, 7850},
        {"5 W", RD_DIM2(4, 2, -6, 0), 5},
        {"5 J", RD_DIM2(4, 2, -4, 0), 5},
        {"5 V", RD_DIM2(4, 2, -6, -2), 5},
        /* compound, half-integer exponents, spacing, no space before the unit */
        {"1.33e10 N/m^1.5", RD_HERTZ_K, 1.33e10},
        {"1 N/mm^1.5", RD_HERTZ_K, 1e4 * 3.16227766016837933}, /* 10^4.5 */
        {"4 m^-0.5", RD_DIM2(-1, 0, 0, 0), 4},
        {"4 mm^0.5", RD_DIM2(1, 0, 0, 0), 4 * 0.0316227766016837933},
        {"2 kg*m^2", RD_INERTIA, 2},
        {"100 rad/s^2", RD_ANG_ACCEL, 100},
        {"-9.81 m/s^2", RD_ACCEL, -9.81},
        {"3 N / m", RD_STIFFNESS, 3},
        {"5kN/mm", RD_STIFFNESS, 5e6},
        {"0.3A", RD_CURRENT, 0.3},
        {"2 (N/m)^0.5", RD_DIM2(0, 1, -2, 0), 2},
        {"  1.5e-3  ", RD_LENGTH, 1.5e-3}, /* bare number: SI */
        {"-2", RD_STIFFNESS, -2},
        {"+.5 m", RD_LENGTH, 0.5},
    };
    size_t n = sizeof(cases) / sizeof(cases[0]);
    if (out && i < n)
        *out = cases[i];
    return n;
}

START_TEST(test_units_each)
{
    ucase cc, *c = &cc;
    unit_case((size_t)_i, &cc);
    double v = NAN;
    rd_diag d;
    rd_diag_init(&d);
    int rc = rd_quantity_parse(c->text, c->dim, &v, NULL, &d, NULL);
    ck_assert_msg(rc == RD_OK, "'%s': %s", c->text, last_msg(&d));
    rd_diag_free(&d);
    ck_assert_msg(fabs(v - c->si) <= REL * fabs(c->si), "'%s': %.17g != %.17g", c->text, v, c->si);
}
END_TEST

START_TEST(test_rev_duration)
{
    bool rev = false;
    double v = 0;
    rd_diag d;
    rd_diag_init(&d);
    ck_assert_int_eq(rd_quantity_parse("150 rev", RD_TIME, &v, &rev, &d, NULL), RD_OK);
    ck_assert(rev);
    ck_assert_double_eq(v, 150);
    ck_assert_int_eq(rd_quantity_parse("2 s", RD_TIME, &v, &rev, &d, NULL), RD_OK);
    ck_assert(!rev);
    ck_assert_uint_eq(d.n, 0);
    /* without is_rev, rev is an angle and does not fit a time */
    ck_assert_int_eq(rd_quantity_parse("150 rev", RD_TIME, &v, NULL, &d, NULL), RD_EINVAL);
    ck_assert_str_eq(last_msg(&d), "expected time [s], got \"150 rev\" (dimensionless)");
    /* with is_rev but another dimension expected: the angle */
    ck_assert_int_eq(rd_quantity_parse("1 rev", RD_ANGLE, &v, &rev, &d, NULL), RD_OK);
    rd_diag_free(&d);
    ck_assert(!rev);
    ck_assert_double_eq_tol(v, 2 * PI, REL * 2 * PI);
}
END_TEST

typedef struct bad {
    const char *text;
    rd_dim dim;
    const char *err;
} bad;

static size_t bad_case(size_t i, bad *out)
{
    const bad bads[] = {
        {"30 N", RD_STIFFNESS, "expected stiffness [N/m], got \"30 N\" (force [N])"},
        {"30 N", RD_LENGTH, "expected length [m], got \"30 N\" (force [N])"},
        {"1 N/m^1.5", RD_STIFFNESS,
         "expected stiffness [N/m], got \"1 N/m^1.5\" (Hertz contact stiffness [N/m^1.5])"},
        {"1 kg^0.5", RD_MASS, "expected mass [kg], got \"1 kg^0.5\" (kg^0.5)"},
        {"1 m^-0.5*kg*s^-1.5", RD_MASS,
         "expected mass [kg], got \"1 m^-0.5*kg*s^-1.5\" "
         "(m^-0.5*kg*s^-1.5)"},
        {"", RD_LENGTH, "expected length [m], got \"\" (empty value)"},
        {"   ", RD_LENGTH, "expected length [m], got \"   \" (empty value)"},
        {"abc", RD_LENGTH, "expected length [m], got \"abc\" (not a number)"},
        {"nan", RD_LENGTH, "expected length [m], got \"nan\" (not a number)"},
        {"NaN m", RD_LENGTH, "expected length [m], got \"NaN m\" (not a number)"},
        {".nan", RD_LENGTH, "expected length [m], got \".nan\" (not a number)"},
        {"inf", RD_LENGTH, "expected length [m], got \"inf\" (not a number)"},
        {"-inf N", RD_FORCE, "expected force [N], got \"-inf N\" (not a number)"},
        {"1e999", RD_LENGTH, "expected length [m], got \"1e999\" (not a finite number)"},
        {"1e308 km", RD_LENGTH, "expected length [m], got \"1e308 km\" (overflows in SI)"},
        {"3 m junk", RD_LENGTH,
         "expected length [m], got \"3 m junk\" (unexpected 'junk' in unit)"},
        {"3 N//m", RD_STIFFNESS,
         "expected stiffness [N/m], got \"3 N//m\" (expected a unit name at "
         "'/m')"},
        {"3 m^", RD_LENGTH,
         "expected length [m], got \"3 m^\" (expected an exponent after '^' at "
         "'')"},
        {"3 m^0.25", RD_LENGTH,
         "expected length [m], got \"3 m^0.25\" (exponent must be an integer "
         "or a half-integer at '0.25')"},
        {"3 m^1.5^0.5", RD_LENGTH,
         "expected length [m], got \"3 m^1.5^0.5\" (unexpected '^0.5' in "
         "unit)"},
        {"0x10", RD_LENGTH, "expected length [m], got \"0x10\" (unknown unit 'x')"},
        {"1,5 m", RD_LENGTH, "expected length [m], got \"1,5 m\" (trailing characters)"},
        {"3 N m", RD_FORCE, "expected force [N], got \"3 N m\" (unexpected 'm' in unit)"},
        {"3 furlong", RD_LENGTH, "expected length [m], got \"3 furlong\" (unknown unit 'furlong')"},
        {"3 (m", RD_LENGTH, "expected length [m], got \"3 (m\" (missing ')' in unit)"},
        {"m", RD_LENGTH, "expected length [m], got \"m\" (not a number)"},
    };
    size_t n = sizeof(bads) / sizeof(bads[0]);
    if (out && i < n)
        *out = bads[i];
    return n;
}

START_TEST(test_units_bad)
{
    bad bb, *b = &bb;
    bad_case((size_t)_i, &bb);
    double v = 12345;
    rd_diag d;
    rd_diag_init(&d);
    ck_assert_int_eq(rd_quantity_parse(b->text, b->dim, &v, NULL, &d, NULL), RD_EINVAL);
    ck_assert_uint_eq(d.n, 1);
    ck_assert_str_eq(last_msg(&d), b->err);
    rd_diag_free(&d);
    ck_assert_double_eq(v, 12345); /* untouched on error */
}
END_TEST

START_TEST(test_unit_parse_and_factor)
{
    double f = 0;
    rd_dim d;
    rd_diag dg;
    rd_diag_init(&dg);
    ck_assert_int_eq(rd_unit_parse("N*s/m", &f, &d, &dg, NULL), RD_OK);
    ck_assert(rd_dim_eq(d, RD_DAMPING));
    ck_assert_int_eq(rd_unit_parse("1/s", &f, &d, &dg, NULL), RD_OK);
    ck_assert(rd_dim_eq(d, RD_SHEAR_RATE));
    ck_assert_int_eq(rd_unit_parse("", &f, &d, &dg, NULL), RD_EINVAL);
    ck_assert_str_eq(last_msg(&dg), "empty unit");
    rd_diag_free(&dg);
    ck_assert_int_eq(rd_unit_factor("kPa", RD_PRESSURE, &f), RD_OK);
    ck_assert_double_eq(f, 1e3);
    ck_assert_int_eq(rd_unit_factor("kA/m", RD_FIELD, &f), RD_OK);
    ck_assert_double_eq(f, 1e3);
    ck_assert_int_eq(rd_unit_factor("", RD_DIMLESS, &f), RD_OK);
    ck_assert_double_eq(f, 1);
    ck_assert_int_eq(rd_unit_factor("kPa", RD_FORCE, &f), RD_EINVAL);
    ck_assert_int_eq(rd_unit_factor("", RD_LENGTH, &f), RD_EINVAL);
    char buf[64];
    ck_assert_str_eq(rd_dim_name(RD_STIFFNESS, buf, sizeof(buf)), "stiffness [N/m]");
    ck_assert_str_eq(rd_dim_name(RD_DIM2(-1, 2, -3, 0), buf, sizeof(buf)), "m^-0.5*kg*s^-1.5");
    ck_assert_str_eq(rd_dim_name(RD_DIM2(0, 0, 0, 4), buf, sizeof(buf)), "A^2");
    ck_assert(!rd_dim_eq(RD_LENGTH, RD_MASS));
}
END_TEST

/* Each named dimension against the SI unit it stands for, in a static table:
 * the RD_DIMI_* spellings are what the blocks' static rd_param_spec tables
 * use, and this table checks they compile there under -Wpedantic. */
static const struct {
    rd_dim dim;
    const char *unit;
} named_dims[] = {
    {RD_DIMI_DIMLESS, "rad"},     {RD_DIMI_LENGTH, "m"},
    {RD_DIMI_MASS, "kg"},         {RD_DIMI_TIME, "s"},
    {RD_DIMI_CURRENT, "A"},       {RD_DIMI_ANGLE, "rad"},
    {RD_DIMI_ANG_SPEED, "rad/s"}, {RD_DIMI_ANG_ACCEL, "rad/s^2"},
    {RD_DIMI_VELOCITY, "m/s"},    {RD_DIMI_ACCEL, "m/s^2"},
    {RD_DIMI_FORCE, "N"},         {RD_DIMI_STIFFNESS, "N/m"},
    {RD_DIMI_DAMPING, "N*s/m"},   {RD_DIMI_PRESSURE, "Pa"},
    {RD_DIMI_DENSITY, "kg/m^3"},  {RD_DIMI_VISCOSITY, "Pa*s"},
    {RD_DIMI_HERTZ_K, "N/m^1.5"}, {RD_DIMI_INERTIA, "kg*m^2"},
    {RD_DIMI_FIELD, "A/m"},       {RD_DIMI_FLUX, "T"},
    {RD_DIMI_SHEAR_RATE, "1/s"},
};

START_TEST(test_named_dimensions)
{
    for (size_t i = 0; i < sizeof named_dims / sizeof named_dims[0]; i++) {
        double f = 0;
        rd_dim d;
        ck_assert_int_eq(rd_unit_parse(named_dims[i].unit, &f, &d, NULL, 0), RD_OK);
        ck_assert_msg(rd_dim_eq(d, named_dims[i].dim), "%s", named_dims[i].unit);
        ck_assert_double_eq(f, 1);
    }
    ck_assert(rd_dim_eq(RD_STIFFNESS, named_dims[11].dim)); /* the value form is the same */
    ck_assert(rd_dim_eq(RD_HERTZ_K, named_dims[16].dim));
}
END_TEST

START_TEST(test_quantity_any)
{
    double v;
    rd_dim d;
    bool bare;
    rd_diag dg;
    rd_diag_init(&dg);
    ck_assert_int_eq(rd_quantity_parse_any("0.3 A", &v, &d, &bare, &dg, NULL), RD_OK);
    ck_assert(rd_dim_eq(d, RD_CURRENT) && !bare);
    ck_assert_double_eq(v, 0.3);
    ck_assert_int_eq(rd_quantity_parse_any("42", &v, &d, &bare, &dg, NULL), RD_OK);
    ck_assert(rd_dim_eq(d, RD_DIMLESS) && bare);
    ck_assert_int_eq(rd_quantity_parse_any("3 Q", &v, &d, &bare, &dg, NULL), RD_EINVAL);
    ck_assert_str_eq(last_msg(&dg), "expected a quantity, got \"3 Q\" (unknown unit 'Q')");
    /* the place and the text around the message come from the caller */
    rd_diag_at at = {"n.yaml", 4, 7, "k: ", ", through '$k'"};
    ck_assert_int_eq(rd_quantity_parse("3 Q", RD_STIFFNESS, &v, NULL, &dg, &at), RD_EINVAL);
    const rd_diag_item *it = &dg.items[dg.n - 1];
    ck_assert_str_eq(it->file, "n.yaml");
    ck_assert_int_eq(it->line, 4);
    ck_assert_int_eq(it->col, 7);
    ck_assert_str_eq(it->msg, "k: expected stiffness [N/m], got \"3 Q\" (unknown unit 'Q'), "
                              "through '$k'");
    /* no list: no message, the same answer */
    ck_assert_int_eq(rd_quantity_parse("3 Q", RD_STIFFNESS, &v, NULL, NULL, &at), RD_EINVAL);
    rd_diag_free(&dg);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("units");
    TCase *tc = tcase_create("units");
    tcase_set_timeout(tc, 60);
    tcase_add_loop_test(tc, test_units_each, 0, (int)unit_case(0, NULL));
    tcase_add_loop_test(tc, test_units_bad, 0, (int)bad_case(0, NULL));
    tcase_add_test(tc, test_rev_duration);
    tcase_add_test(tc, test_unit_parse_and_factor);
    tcase_add_test(tc, test_quantity_any);
    tcase_add_test(tc, test_named_dimensions);
    suite_add_tcase(s, tc);
    int failed = rd_test_run(s, CK_FORK_GETENV);
    return failed != 0;
}
