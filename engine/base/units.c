/* units.c - "<number> <unit>" quantities with dimension checks (units.h).
 *
 * Grammar of a unit expression (whitespace allowed around operators):
 *     expr   := term (('*' | '/') term)*        left-associative: N*s/m = (N*s)/m
 *     term   := atom ('^' exponent)?            exponent: integer or half-integer
 *     atom   := NAME | '1' | '(' expr ')'
 * Dimensions are stored doubled (units.h) so half-integer exponents are exact.
 */
#include "base/units.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"

#define RD_PI 3.14159265358979323846

typedef struct unit_def {
    const char *name;
    double factor;
    rd_dim dim;
} unit_def;

/* Brace initialisers (exponents doubled): RD_DIM2 is a compound literal,
 * which -Wpedantic rejects in static tables. */
#define D(m, kg, s, A)                                                                             \
    {                                                                                              \
        2 * (m), 2 * (kg), 2 * (s), 2 * (A)                                                        \
    }

/* Explicit table (no generic prefixes: "min" must not read as milli-inch). */
static const unit_def units[] = {
    {"m", 1, D(1, 0, 0, 0)},
    {"mm", 1e-3, D(1, 0, 0, 0)},
    {"um", 1e-6, D(1, 0, 0, 0)},
    {"\xc2\xb5m", 1e-6, D(1, 0, 0, 0)},
    {"\xce\xbcm", 1e-6, D(1, 0, 0, 0)},
    {"nm", 1e-9, D(1, 0, 0, 0)},
    {"cm", 1e-2, D(1, 0, 0, 0)},
    {"km", 1e3, D(1, 0, 0, 0)},
    {"s", 1, D(0, 0, 1, 0)},
    {"ms", 1e-3, D(0, 0, 1, 0)},
    {"us", 1e-6, D(0, 0, 1, 0)},
    {"\xc2\xb5s", 1e-6, D(0, 0, 1, 0)},
    {"\xce\xbcs", 1e-6, D(0, 0, 1, 0)},
    {"ns", 1e-9, D(0, 0, 1, 0)},
    {"min", 60, D(0, 0, 1, 0)},
    {"h", 3600, D(0, 0, 1, 0)},
    {"kg", 1, D(0, 1, 0, 0)},
    {"g", 1e-3, D(0, 1, 0, 0)},
    {"mg", 1e-6, D(0, 1, 0, 0)},
    {"t", 1e3, D(0, 1, 0, 0)},
    {"N", 1, D(1, 1, -2, 0)},
    {"mN", 1e-3, D(1, 1, -2, 0)},
    {"kN", 1e3, D(1, 1, -2, 0)},
    {"MN", 1e6, D(1, 1, -2, 0)},
    {"Pa", 1, D(-1, 1, -2, 0)},
    {"mPa", 1e-3, D(-1, 1, -2, 0)},
    {"kPa", 1e3, D(-1, 1, -2, 0)},
    {"MPa", 1e6, D(-1, 1, -2, 0)},
    {"GPa", 1e9, D(-1, 1, -2, 0)},
    {"bar", 1e5, D(-1, 1, -2, 0)},
    {"mbar", 1e2, D(-1, 1, -2, 0)},
    {"cP", 1e-3, D(-1, 1, -1, 0)},
    {"P", 0.1, D(-1, 1, -1, 0)},
    {"rad", 1, D(0, 0, 0, 0)},
    {"mrad", 1e-3, D(0, 0, 0, 0)},
    {"deg", RD_PI / 180, D(0, 0, 0, 0)},
    {"rev", 2 * RD_PI, D(0, 0, 0, 0)},
    {"rpm", 2 * RD_PI / 60, D(0, 0, -1, 0)},
    {"Hz", 2 * RD_PI, D(0, 0, -1, 0)},
    {"kHz", 2e3 * RD_PI, D(0, 0, -1, 0)},
    {"A", 1, D(0, 0, 0, 1)},
    {"mA", 1e-3, D(0, 0, 0, 1)},
    {"kA", 1e3, D(0, 0, 0, 1)},
    {"T", 1, D(0, 1, -2, -1)},
    {"mT", 1e-3, D(0, 1, -2, -1)},
    {"W", 1, D(2, 1, -3, 0)},
    {"kW", 1e3, D(2, 1, -3, 0)},
    {"J", 1, D(2, 1, -2, 0)},
    {"V", 1, D(2, 1, -3, -1)},
    {"Ohm", 1, D(2, 1, -3, -2)},
    {"H", 1, D(2, 1, -2, -2)},
    {"mH", 1e-3, D(2, 1, -2, -2)},
    {"L", 1e-3, D(3, 0, 0, 0)},
};

typedef struct named_dim {
    rd_dim dim;
    const char *name;
} named_dim;

/* Names for messages; the first match wins (1/s reads as angular speed). */
static const named_dim dim_names[] = {
    {D(0, 0, 0, 0), "dimensionless"},
    {D(1, 0, 0, 0), "length [m]"},
    {D(0, 1, 0, 0), "mass [kg]"},
    {D(0, 0, 1, 0), "time [s]"},
    {D(0, 0, 0, 1), "current [A]"},
    {D(0, 0, -1, 0), "angular speed [rad/s]"},
    {D(0, 0, -2, 0), "angular acceleration [rad/s^2]"},
    {D(1, 0, -1, 0), "velocity [m/s]"},
    {D(1, 0, -2, 0), "acceleration [m/s^2]"},
    {D(1, 1, -2, 0), "force [N]"},
    {D(0, 1, -2, 0), "stiffness [N/m]"},
    {D(0, 1, -1, 0), "damping [N*s/m]"},
    {D(-1, 1, -2, 0), "pressure [Pa]"},
    {D(-3, 1, 0, 0), "density [kg/m^3]"},
    {D(-1, 1, -1, 0), "viscosity [Pa*s]"},
    {{-1, 2, -4, 0}, "Hertz contact stiffness [N/m^1.5]"},
    {D(-2, 1, -2, 0), "cubic stiffness [N/m^3]"},
    {D(2, 1, 0, 0), "moment of inertia [kg*m^2]"},
    {D(-1, 0, 0, 1), "magnetic field [A/m]"},
    {D(0, 1, -2, -1), "flux density [T]"},
    {D(2, 0, 0, 0), "area [m^2]"},
    {D(3, 0, 0, 0), "volume [m^3]"},
    {D(2, 1, -2, 0), "energy or torque [J]"},
    {D(2, 1, -3, 0), "power [W]"},
    {D(2, 1, -3, -1), "voltage [V]"},
    {D(1, 1, 0, 0), "mass times length [kg*m]"},
};

bool rd_dim_eq(rd_dim a, rd_dim b)
{
    return a.m2 == b.m2 && a.kg2 == b.kg2 && a.s2 == b.s2 && a.A2 == b.A2;
}

/* append_exp - "m", "m^2", "m^-0.5" for a doubled exponent e2 != 0. */
static void append_exp(char *buf, size_t len, const char *base, int e2)
{
    size_t used = strlen(buf);
    if (used >= len)
        return;
    const char *sep = used ? "*" : "";
    if (e2 == 2)
        snprintf(buf + used, len - used, "%s%s", sep, base);
    else if (e2 % 2 == 0)
        snprintf(buf + used, len - used, "%s%s^%d", sep, base, e2 / 2);
    else
        snprintf(buf + used, len - used, "%s%s^%s%d.5", sep, base, e2 < 0 ? "-" : "", abs(e2) / 2);
}

const char *rd_dim_name(rd_dim d, char *buf, size_t len)
{
    if (len == 0)
        return buf;
    for (size_t i = 0; i < sizeof(dim_names) / sizeof(dim_names[0]); i++) {
        if (rd_dim_eq(d, dim_names[i].dim)) {
            snprintf(buf, len, "%s", dim_names[i].name);
            return buf;
        }
    }
    buf[0] = '\0';
    append_exp(buf, len, "m", d.m2);
    if (d.m2 == 0)
        buf[0] = '\0';
    if (d.kg2)
        append_exp(buf, len, "kg", d.kg2);
    if (d.s2)
        append_exp(buf, len, "s", d.s2);
    if (d.A2)
        append_exp(buf, len, "A", d.A2);
    return buf;
}

/* ---- unit expression parser ---- */

typedef struct uparse {
    const char *p;
    char *err;
    size_t errlen;
    int depth;
} uparse;

static void skip_ws(uparse *u)
{
    while (*u->p == ' ' || *u->p == '\t')
        u->p++;
}

static int fail(uparse *u, const char *fmt, const char *arg)
{
    if (u->err && u->errlen)
        snprintf(u->err, u->errlen, fmt, arg);
    return RD_EINVAL;
}

static bool name_char(unsigned char c)
{
    return isalpha(c) || c >= 0x80; /* UTF-8 bytes of the micro sign */
}

static int parse_expr(uparse *u, double *f, int dim[4]);

static int parse_atom(uparse *u, double *f, int dim[4])
{
    skip_ws(u);
    if (*u->p == '(') {
        if (++u->depth > 8)
            return fail(u, "unit nested too deeply%s", "");
        u->p++;
        int rc = parse_expr(u, f, dim);
        if (rc != RD_OK)
            return rc;
        skip_ws(u);
        if (*u->p != ')')
            return fail(u, "missing ')' in unit%s", "");
        u->p++;
        u->depth--;
        return RD_OK;
    }
    if (*u->p == '1' && !isdigit((unsigned char)u->p[1]) && u->p[1] != '.') {
        u->p++;
        *f = 1;
        memset(dim, 0, 4 * sizeof(int));
        return RD_OK;
    }
    const char *s = u->p;
    while (name_char((unsigned char)*u->p))
        u->p++;
    size_t n = (size_t)(u->p - s);
    if (n == 0)
        return fail(u, "expected a unit name at '%s'", s);
    for (size_t i = 0; i < sizeof(units) / sizeof(units[0]); i++) {
        if (strlen(units[i].name) == n && strncmp(units[i].name, s, n) == 0) {
            *f = units[i].factor;
            dim[0] = units[i].dim.m2;
            dim[1] = units[i].dim.kg2;
            dim[2] = units[i].dim.s2;
            dim[3] = units[i].dim.A2;
            return RD_OK;
        }
    }
    char name[64];
    snprintf(name, sizeof(name), "%.*s", (int)(n < 40 ? n : 40), s);
    return fail(u, "unknown unit '%s'", name);
}

/* parse_exponent - integer or half-integer, returned doubled. */
static int parse_exponent(uparse *u, int *e2)
{
    skip_ws(u);
    const char *s = u->p;
    int sign = 1;
    if (*u->p == '-' || *u->p == '+')
        sign = (*u->p++ == '-') ? -1 : 1;
    if (!isdigit((unsigned char)*u->p))
        return fail(u, "expected an exponent after '^' at '%s'", s);
    long v = 0;
    while (isdigit((unsigned char)*u->p) && v < 100)
        v = 10 * v + (*u->p++ - '0');
    if (isdigit((unsigned char)*u->p))
        return fail(u, "exponent too large at '%s'", s);
    long half = 0;
    if (*u->p == '.') {
        u->p++;
        if (*u->p == '5')
            half = 1;
        else if (*u->p != '0')
            return fail(u, "exponent must be an integer or a half-integer at '%s'", s);
        u->p++;
        while (*u->p == '0')
            u->p++;
        if (isdigit((unsigned char)*u->p))
            return fail(u, "exponent must be an integer or a half-integer at '%s'", s);
    }
    *e2 = sign * (int)(2 * v + half);
    return RD_OK;
}

static int parse_term(uparse *u, double *f, int dim[4])
{
    int rc = parse_atom(u, f, dim);
    if (rc != RD_OK)
        return rc;
    skip_ws(u);
    if (*u->p != '^')
        return RD_OK;
    u->p++;
    int e2;
    rc = parse_exponent(u, &e2);
    if (rc != RD_OK)
        return rc;
    for (int i = 0; i < 4; i++) {
        if ((dim[i] * e2) % 2 != 0)
            return fail(u, "exponent gives a quarter power%s", "");
        dim[i] = dim[i] * e2 / 2;
    }
    *f = pow(*f, e2 / 2.0);
    return RD_OK;
}

static int parse_expr(uparse *u, double *f, int dim[4])
{
    int rc = parse_term(u, f, dim);
    while (rc == RD_OK) {
        skip_ws(u);
        char op = *u->p;
        if (op != '*' && op != '/')
            break;
        u->p++;
        double f2;
        int d2[4];
        rc = parse_term(u, &f2, d2);
        if (rc != RD_OK)
            break;
        int sign = (op == '*') ? 1 : -1;
        *f = (op == '*') ? *f * f2 : *f / f2;
        for (int i = 0; i < 4; i++)
            dim[i] += sign * d2[i];
    }
    return rc;
}

/* unit_parse - rd_unit_parse with the reason written to err (truncated). */
static int unit_parse(const char *unit, double *factor, rd_dim *dim, char *err, size_t errlen)
{
    uparse u = {unit, err, errlen, 0};
    double f = 1;
    int d[4] = {0, 0, 0, 0};
    skip_ws(&u);
    if (*u.p == '\0')
        return fail(&u, "empty unit%s", "");
    int rc = parse_expr(&u, &f, d);
    if (rc != RD_OK)
        return rc;
    skip_ws(&u);
    if (*u.p != '\0')
        return fail(&u, "unexpected '%s' in unit", u.p);
    for (int i = 0; i < 4; i++)
        if (d[i] < -100 || d[i] > 100)
            return fail(&u, "unit exponent out of range%s", "");
    if (factor)
        *factor = f;
    if (dim)
        *dim = RD_DIM2((signed char)d[0], (signed char)d[1], (signed char)d[2], (signed char)d[3]);
    return RD_OK;
}

/* scan_number - length of a decimal number at s (sign, digits, point,
 * exponent), 0 when there is none. No hex, inf or nan (strtod would take them). */
static size_t scan_number(const char *s)
{
    size_t i = 0, digits = 0;
    if (s[i] == '+' || s[i] == '-')
        i++;
    while (isdigit((unsigned char)s[i]))
        i++, digits++;
    if (s[i] == '.') {
        i++;
        while (isdigit((unsigned char)s[i]))
            i++, digits++;
    }
    if (digits == 0)
        return 0;
    if (s[i] == 'e' || s[i] == 'E') {
        size_t j = i + 1;
        if (s[j] == '+' || s[j] == '-')
            j++;
        if (isdigit((unsigned char)s[j])) {
            while (isdigit((unsigned char)s[j]))
                j++;
            i = j;
        }
    }
    return i;
}

/* split_quantity - the number and the unit text of a quantity. On success
 * *v is the number as written and ubuf the unit ("" for a bare number); on
 * failure why says what is wrong. A unit may follow the number without a
 * space when it starts with a letter ("0.3A", netlist-schema §1 --set). */
static int split_quantity(const char *text, double *v, char *ubuf, size_t ulen, char *why,
                          size_t whylen)
{
    const char *s = text;
    while (isspace((unsigned char)*s))
        s++;
    size_t n = scan_number(s);
    char num[64];
    const char *problem = NULL;
    if (*s == '\0')
        problem = "empty value";
    else if (n == 0)
        problem = "not a number";
    else if (n >= sizeof(num))
        problem = "number too long";
    if (problem) {
        snprintf(why, whylen, "%s", problem);
        return RD_EINVAL;
    }
    memcpy(num, s, n);
    num[n] = '\0';
    *v = strtod(num, NULL);
    if (!isfinite(*v)) {
        snprintf(why, whylen, "not a finite number");
        return RD_EINVAL;
    }
    const char *u = s + n;
    bool space = isspace((unsigned char)*u);
    while (isspace((unsigned char)*u))
        u++;
    size_t ul = strlen(u);
    while (ul > 0 && isspace((unsigned char)u[ul - 1]))
        ul--;
    if (ul > 0 && (ul >= ulen || (!space && !name_char((unsigned char)*u) && *u != '('))) {
        snprintf(why, whylen, "trailing characters");
        return RD_EINVAL;
    }
    memcpy(ubuf, u, ul);
    ubuf[ul] = '\0';
    return RD_OK;
}

int rd_unit_parse(const char *unit, double *factor, rd_dim *dim, rd_diag *d, const rd_diag_at *at)
{
    char why[256];
    int rc = unit_parse(unit, factor, dim, why, sizeof(why));
    if (rc != RD_OK)
        rd_diag_add_at(d, RD_SEV_ERROR, at, "%s", why);
    return rc;
}

int rd_quantity_parse(const char *text, rd_dim expect, double *out, bool *is_rev, rd_diag *d,
                      const rd_diag_at *at)
{
    char want[64], why[128], ubuf[128];
    double v, f;
    rd_dim dm;
    if (is_rev)
        *is_rev = false;
    int rc = split_quantity(text, &v, ubuf, sizeof(ubuf), why, sizeof(why));
    if (rc == RD_OK && ubuf[0] == '\0') {
        *out = v; /* bare number: SI of whatever is expected */
        return RD_OK;
    }
    if (rc == RD_OK && is_rev && rd_dim_eq(expect, RD_TIME) && strcmp(ubuf, "rev") == 0) {
        *is_rev = true;
        *out = v;
        return RD_OK;
    }
    if (rc == RD_OK)
        rc = unit_parse(ubuf, &f, &dm, why, sizeof(why));
    if (rc == RD_OK && !rd_dim_eq(dm, expect)) {
        rd_dim_name(dm, why, sizeof(why));
        rc = RD_EINVAL;
    }
    if (rc == RD_OK && !isfinite(v * f)) {
        snprintf(why, sizeof(why), "overflows in SI");
        rc = RD_EINVAL;
    }
    if (rc != RD_OK) {
        rd_diag_add_at(d, RD_SEV_ERROR, at, "expected %s, got \"%s\" (%s)",
                       rd_dim_name(expect, want, sizeof(want)), text, why);
        return RD_EINVAL;
    }
    *out = v * f;
    return RD_OK;
}

int rd_quantity_parse_any(const char *text, double *si, rd_dim *dim, bool *bare, rd_diag *d,
                          const rd_diag_at *at)
{
    char why[128], ubuf[128];
    double v, f = 1;
    rd_dim dm = RD_DIMLESS;
    int rc = split_quantity(text, &v, ubuf, sizeof(ubuf), why, sizeof(why));
    if (rc == RD_OK && ubuf[0] != '\0')
        rc = unit_parse(ubuf, &f, &dm, why, sizeof(why));
    if (rc == RD_OK && !isfinite(v * f)) {
        snprintf(why, sizeof(why), "overflows in SI");
        rc = RD_EINVAL;
    }
    if (rc != RD_OK) {
        rd_diag_add_at(d, RD_SEV_ERROR, at, "expected a quantity, got \"%s\" (%s)", text, why);
        return RD_EINVAL;
    }
    if (si)
        *si = v * f;
    if (dim)
        *dim = dm;
    if (bare)
        *bare = ubuf[0] == '\0';
    return RD_OK;
}

int rd_unit_factor(const char *unit, rd_dim expect, double *factor)
{
    const char *s = unit;
    while (*s == ' ')
        s++;
    if (*s == '\0') {
        if (!rd_dim_eq(expect, RD_DIMLESS))
            return RD_EINVAL;
        *factor = 1;
        return RD_OK;
    }
    double f;
    rd_dim d;
    if (unit_parse(unit, &f, &d, NULL, 0) != RD_OK || !rd_dim_eq(d, expect))
        return RD_EINVAL;
    *factor = f;
    return RD_OK;
}
