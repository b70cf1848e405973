/* fluid_file.c - MR fluid files (netlist-schema §6), see fluid_file.h.
 *
 * Coefficients are kept in the units the file states (field_unit,
 * stress_unit); rd_yield_stress_eval converts (physics-spec §2.9). The writer
 * always uses kA/m and kPa and converts the coefficients exactly (powers of
 * the unit ratio), so a fluid read in other units is written back equivalent. */
#include "netlist/fluid_file.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/fileio.h"
#include "base/rd_status.h"
#include "base/rd_string.h"
#include "base/units.h"

rd_mr_fluid rd_fluid_default(void)
{
    rd_mr_fluid f;
    memset(&f, 0, sizeof f);
    f.law = RD_CONST_BILINEAR;
    f.viscosity = 0.3; /* physics-spec §7, paper Sec. 3.1 */
    f.core_ratio = 500.0;
    f.yield = rd_yield_stress_sg_mrf2035();
    return f;
}

static bool scalar(const rd_node *n, const char *what, rd_diag *d)
{
    if (n && n->kind == RD_NODE_SCALAR)
        return true;
    rd_node_error(d, n, "%s must be a scalar", what);
    return false;
}

/* A plain finite number (coefficients are pure numbers in the file's units). */
static int parse_number(const rd_node *n, const char *what, double *out, rd_diag *d)
{
    if (!scalar(n, what, d))
        return RD_EINVAL;
    char *end;
    double v = strtod(n->text, &end);
    while (*end == ' ')
        end++;
    if (end == n->text || *end != '\0' || !isfinite(v)) {
        rd_node_error(d, n, "%s must be a finite number, got '%s'", what, n->text);
        return RD_EINVAL;
    }
    *out = v;
    return RD_OK;
}

static int parse_unit(const rd_node *n, rd_dim dim, const char *what, double *out, rd_diag *d)
{
    if (!scalar(n, what, d))
        return RD_EINVAL;
    double f;
    if (rd_unit_factor(n->text, dim, &f) != RD_OK || !(f > 0)) {
        char buf[64];
        rd_node_error(d, n, "%s: '%s' is not a unit of %s", what, n->text,
                      rd_dim_name(dim, buf, sizeof buf));
        return RD_EINVAL;
    }
    *out = f;
    return RD_OK;
}

static int parse_law(const rd_node *n, rd_yield_law *law, rd_diag *d)
{
    static const char *const names[] = {"rational", "power", "saturating", "zero", NULL};
    if (!scalar(n, "yield_stress.law", d))
        return RD_EINVAL;
    for (int k = 0; names[k]; k++)
        if (strcmp(n->text, names[k]) == 0) {
            *law = (rd_yield_law)k; /* same order as rd_yield_law */
            return RD_OK;
        }
    const char *s = rd_suggest(n->text, names);
    rd_node_error(d, n, "unknown yield_stress law '%s'%s%s%s", n->text, s ? "; did you mean '" : "",
                  s ? s : "", s ? "'?" : " (rational, power, saturating or zero)");
    return RD_EINVAL;
}

static int parse_bool(const rd_node *n, const char *what, bool *out, rd_diag *d)
{
    if (!scalar(n, what, d))
        return RD_EINVAL;
    if (strcmp(n->text, "true") == 0 || strcmp(n->text, "yes") == 0)
        *out = true;
    else if (strcmp(n->text, "false") == 0 || strcmp(n->text, "no") == 0)
        *out = false;
    else {
        rd_node_error(d, n, "%s must be true or false, got '%s'", what, n->text);
        return RD_EINVAL;
    }
    return RD_OK;
}

int rd_fluid_parse_yield(const rd_node *map, rd_yield_stress *y, rd_diag *d)
{
    static const char *const keys[] = {"law", "field_unit", "stress_unit", "a1",    "a2",
                                       "a3",  "a4",         "c1",          "c2",    "clip",
                                       "k",   "n",          "tau_sat",     "h_sat", NULL};
    if (!map || map->kind != RD_NODE_MAP) {
        rd_node_error(d, map, "yield_stress must be a mapping");
        return RD_EINVAL;
    }
    int bad = rd_node_check_keys(map, keys, "yield_stress", d) > 0;
    const rd_node *n = rd_node_get(map, "law");
    rd_yield_law law = y->law;
    if (n && parse_law(n, &law, d) != RD_OK)
        return RD_EINVAL;
    if (law != y->law) { /* a new law: its coefficients become required */
        rd_yield_stress fresh = {0};
        fresh.law = law;
        fresh.field_unit = y->field_unit > 0 ? y->field_unit : 1000.0;
        fresh.stress_unit = y->stress_unit > 0 ? y->stress_unit : 1000.0;
        fresh.clip = true;
        const char *const *names = rd_yield_param_names(law);
        for (size_t k = 0; names[k]; k++)
            *rd_yield_param_ptr(&fresh, names[k]) = NAN;
        *y = fresh;
    }
    if ((n = rd_node_get(map, "field_unit")) &&
        parse_unit(n, RD_FIELD, "field_unit", &y->field_unit, d))
        bad = 1;
    if ((n = rd_node_get(map, "stress_unit")) &&
        parse_unit(n, RD_PRESSURE, "stress_unit", &y->stress_unit, d))
        bad = 1;
    if ((n = rd_node_get(map, "clip")) && parse_bool(n, "clip", &y->clip, d))
        bad = 1;
    for (size_t k = 0; k < map->n; k++) {
        const char *key = map->pairs[k].key;
        size_t j = 0;
        while (keys[j] && strcmp(keys[j], key) != 0)
            j++;
        if (!keys[j] || j < 3 || j == 9) /* unknown (reported), law, units, clip */
            continue;
        double *slot = rd_yield_param_ptr(y, key);
        if (!slot) {
            rd_node_error(d, map->pairs[k].val, "'%s' is not a coefficient of this law", key);
            bad = 1;
        } else if (parse_number(map->pairs[k].val, key, slot, d) != RD_OK) {
            bad = 1;
        }
    }
    const char *const *names = rd_yield_param_names(y->law);
    for (size_t k = 0; names[k]; k++) {
        double v = *rd_yield_param_ptr(y, names[k]);
        if (!isfinite(v)) {
            rd_node_error(d, map, "yield_stress: missing coefficient '%s'", names[k]);
            bad = 1;
        } else if ((strcmp(names[k], "h_sat") == 0 || strcmp(names[k], "k") == 0 ||
                    strcmp(names[k], "tau_sat") == 0) &&
                   !(v > 0)) {
            rd_node_error(d, rd_node_get(map, names[k]), "%s must be > 0, got %g", names[k], v);
            bad = 1;
        }
    }
    return bad ? RD_EINVAL : RD_OK;
}

/* A field law `{law: constant|power|saturating, field_unit, NAME0, ...}` of
 * quantity q ('K' [Pa] or 'n' [-]); coefficient names as `rotordyn fit`
 * gives them (K0, Kk, Ke / K0, Ks, Kh; n0, ...). The law must stay positive
 * for every field: c0 > 0, and c1 >= 0 (power) or c0 + c1 > 0
 * (saturating), with c2 > 0. */
static int parse_field_law(const rd_node *map, char q, rd_field_law *l, rd_diag *d)
{
    static const char *const laws[] = {"constant", "power", "saturating", NULL};
    const char *what = q == 'K' ? "consistency" : "flow_index";
    if (!map || map->kind != RD_NODE_MAP) {
        rd_node_error(d, map, "%s must be a mapping {law, %c0, ...}", what, q);
        return RD_EINVAL;
    }
    memset(l, 0, sizeof *l);
    l->field_unit = 1000.0;
    const rd_node *n = rd_node_get(map, "law");
    if (n && scalar(n, "law", d)) {
        int k = 0;
        while (laws[k] && strcmp(laws[k], n->text) != 0)
            k++;
        if (!laws[k]) {
            rd_node_error(d, n, "unknown %s law '%s' (constant, power or saturating)", what,
                          n->text);
            return RD_EINVAL;
        }
        l->law = (rd_field_law_kind)k;
    }
    char n0[4] = {q, '0', 0}, n1[4] = {q, l->law == RD_FLAW_POWER ? 'k' : 's', 0},
         n2[4] = {q, l->law == RD_FLAW_POWER ? 'e' : 'h', 0};
    const char *keys[] = {"law", "field_unit", n0, n1, n2, NULL};
    if (l->law == RD_FLAW_CONSTANT)
        keys[3] = NULL;
    int bad = rd_node_check_keys(map, keys, what, d) > 0;
    if ((n = rd_node_get(map, "field_unit")) &&
        parse_unit(n, RD_FIELD, "field_unit", &l->field_unit, d))
        bad = 1;
    size_t nc = rd_field_law_ncoef(l->law);
    for (size_t k = 0; k < nc; k++) {
        const rd_node *c = rd_node_get(map, keys[2 + k]);
        if (!c) {
            rd_node_error(d, map, "%s: missing coefficient '%s'", what, keys[2 + k]);
            bad = 1;
        } else if (parse_number(c, keys[2 + k], &l->c[k], d) != RD_OK)
            bad = 1;
    }
    if (bad)
        return RD_EINVAL;
    bool ok = l->c[0] > 0 && (nc == 1 || l->c[2] > 0);
    ok = ok && (l->law != RD_FLAW_POWER || l->c[1] >= 0);
    ok = ok && (l->law != RD_FLAW_SATURATING || l->c[0] + l->c[1] > 0);
    if (!ok) {
        rd_node_error(d, map,
                      "%s must stay > 0 at every field: %c0 > 0, the exponent or field scale > "
                      "0, and %s",
                      what, q,
                      l->law == RD_FLAW_POWER ? "the power coefficient >= 0"
                                              : "the saturated value > 0");
        return RD_EINVAL;
    }
    return RD_OK;
}

/* The Herschel-Bulkley keys: consistency and flow_index are required. */
static int parse_hb(const rd_node *map, rd_mr_fluid *f, rd_diag *d)
{
    int bad = 0;
    const rd_node *n;
    f->shear_rate_ref = 1.0;
    if ((n = rd_node_get(map, "shear_rate_ref")) && scalar(n, "shear_rate_ref", d)) {
        rd_diag_at at = {n->file, n->line, n->col, "shear_rate_ref: ", NULL};
        if (rd_quantity_parse(n->text, RD_SHEAR_RATE, &f->shear_rate_ref, NULL, d, &at) != RD_OK)
            bad = 1;
        else if (!(f->shear_rate_ref > 0)) {
            rd_node_error(d, n, "shear_rate_ref must be > 0");
            bad = 1;
        }
    }
    const char *need[] = {"consistency", "flow_index"};
    rd_field_law *laws[] = {&f->consistency, &f->flow_index};
    for (int k = 0; k < 2; k++) {
        if (!(n = rd_node_get(map, need[k]))) {
            rd_node_error(d, map, "a herschel_bulkley fluid needs '%s'", need[k]);
            bad = 1;
        } else if (parse_field_law(n, need[k][0] == 'c' ? 'K' : 'n', laws[k], d) != RD_OK)
            bad = 1;
    }
    if (rd_node_get(map, "viscosity")) {
        rd_node_error(d, rd_node_get(map, "viscosity"),
                      "herschel_bulkley has no 'viscosity': its consistency K0 at "
                      "shear_rate_ref sets the scale (core viscosity alpha K0/shear_rate_ref)");
        bad = 1;
    }
    if (!bad) /* for readers of eta: the n = 1 equivalent at zero field */
        f->viscosity = rd_field_law_eval(&f->consistency, 0.0) / f->shear_rate_ref;
    return bad ? RD_EINVAL : RD_OK;
}

static int parse_constitutive(const rd_node *map, rd_mr_fluid *f, rd_diag *d)
{
    static const char *const keys[] = {"law",         "viscosity",  "core_viscosity_ratio",
                                       "consistency", "flow_index", "shear_rate_ref",
                                       NULL};
    static const char *const laws[] = {"bilinear",         "bingham", "newtonian",
                                       "herschel_bulkley", "casson",  NULL};
    if (!map || map->kind != RD_NODE_MAP) {
        rd_node_error(d, map, "constitutive must be a mapping");
        return RD_EINVAL;
    }
    int bad = rd_node_check_keys(map, keys, "constitutive", d) > 0;
    const rd_node *n = rd_node_get(map, "law");
    if (n && scalar(n, "constitutive.law", d)) {
        int k = 0;
        while (laws[k] && strcmp(laws[k], n->text) != 0)
            k++;
        if (!laws[k]) {
            rd_node_error(d, n,
                          "unknown constitutive law '%s' (bilinear, bingham, newtonian, "
                          "herschel_bulkley or casson)",
                          n->text);
            bad = 1;
        } else {
            f->law = (rd_constitutive)k; /* same order as rd_constitutive */
        }
    }
    if (f->law == RD_CONST_HB) {
        if (parse_hb(map, f, d) != RD_OK)
            bad = 1;
    } else {
        for (int k = 3; k < 6; k++)
            if ((n = rd_node_get(map, keys[k]))) {
                rd_node_error(d, n, "'%s' belongs to a herschel_bulkley fluid", keys[k]);
                bad = 1;
            }
    }
    if (f->law != RD_CONST_HB && (n = rd_node_get(map, "viscosity")) && scalar(n, "viscosity", d)) {
        rd_diag_at at = {n->file, n->line, n->col, "viscosity: ", NULL};
        if (rd_quantity_parse(n->text, RD_VISCOSITY, &f->viscosity, NULL, d, &at) != RD_OK) {
            bad = 1;
        } else if (!(f->viscosity > 0)) {
            rd_node_error(d, n, "viscosity must be > 0, got %g Pa*s", f->viscosity);
            bad = 1;
        }
    }
    if ((n = rd_node_get(map, "core_viscosity_ratio"))) {
        if (parse_number(n, "core_viscosity_ratio", &f->core_ratio, d) != RD_OK)
            bad = 1;
        else if (!(f->core_ratio > 1)) {
            rd_node_error(d, n, "core_viscosity_ratio must be > 1, got %g", f->core_ratio);
            bad = 1;
        }
    }
    if (f->law == RD_CONST_BINGHAM)
        f->core_ratio = RD_BINGHAM_RATIO;
    return bad ? RD_EINVAL : RD_OK;
}

/* `fitted_shear_rate: [LO, HI]` (0 <= LO < HI, shear rates): the data a fit
 * was made from, so that a film sheared beyond them can say so. */
static int parse_fitted_range(const rd_node *n, rd_mr_fluid *f, rd_diag *d)
{
    if (n->kind != RD_NODE_SEQ || n->n != 2) {
        rd_node_error(d, n, "fitted_shear_rate: a list [lowest, highest] of two shear rates");
        return RD_EINVAL;
    }
    double v[2];
    for (int k = 0; k < 2; k++) {
        const rd_node *it = n->items[k];
        if (!scalar(it, "fitted_shear_rate", d))
            return RD_EINVAL;
        rd_diag_at at = {it->file, it->line, it->col, "fitted_shear_rate: ", NULL};
        if (rd_quantity_parse(it->text, RD_SHEAR_RATE, &v[k], NULL, d, &at) != RD_OK)
            return RD_EINVAL;
    }
    if (!(v[0] >= 0.0 && v[1] > v[0] && isfinite(v[1]))) {
        rd_node_error(d, n, "fitted_shear_rate: need 0 <= lowest < highest, got [%g, %g] 1/s", v[0],
                      v[1]);
        return RD_EINVAL;
    }
    f->fit_gdot_lo = v[0], f->fit_gdot_hi = v[1];
    return RD_OK;
}

static int copy_text(const rd_node *root, const char *key, char **out, rd_diag *d)
{
    const rd_node *n = rd_node_get(root, key);
    if (!out)
        return RD_OK;
    *out = NULL;
    if (!n)
        return RD_OK;
    if (!scalar(n, key, d))
        return RD_EINVAL;
    *out = rd_strdup(n->text);
    return *out ? RD_OK : RD_ENOMEM;
}

int rd_fluid_parse(const rd_node *root, rd_mr_fluid *f, char **name, char **source, rd_diag *d)
{
    static const char *const keys[] = {
        "fluid", "name", "source", "constitutive", "yield_stress", "fitted_shear_rate", NULL};
    if (name)
        *name = NULL;
    if (source)
        *source = NULL;
    if (!root || root->kind != RD_NODE_MAP) {
        rd_node_error(d, root, "a fluid file must be a mapping");
        return RD_EINVAL;
    }
    int bad = rd_node_check_keys(root, keys, "fluid file", d) > 0;
    const rd_node *v = rd_node_get(root, "fluid");
    if (!v || v->kind != RD_NODE_SCALAR || strcmp(v->text, "1") != 0) {
        rd_node_error(d, v ? v : root, "a fluid file starts with 'fluid: 1'");
        bad = 1;
    }
    *f = rd_fluid_default();
    const rd_node *c = rd_node_get(root, "constitutive");
    if (c && parse_constitutive(c, f, d) != RD_OK)
        bad = 1;
    const rd_node *y = rd_node_get(root, "yield_stress");
    if (y && rd_fluid_parse_yield(y, &f->yield, d) != RD_OK)
        bad = 1;
    if (!c || !y) {
        rd_node_error(d, root, "a fluid file needs 'constitutive' and 'yield_stress'");
        bad = 1;
    }
    const rd_node *fr = rd_node_get(root, "fitted_shear_rate");
    if (fr && parse_fitted_range(fr, f, d) != RD_OK)
        bad = 1;
    if (!bad && (copy_text(root, "name", name, d) != RD_OK ||
                 copy_text(root, "source", source, d) != RD_OK))
        bad = 1;
    if (bad) {
        if (name) {
            free(*name);
            *name = NULL;
        }
        if (source) {
            free(*source);
            *source = NULL;
        }
        return RD_EINVAL;
    }
    return RD_OK;
}

int rd_fluid_load(const char *path, rd_mr_fluid *f, char **name, char **source, rd_diag *d)
{
    rd_node *root = rd_yaml_load_file(path, d);
    if (!root)
        return RD_EINVAL;
    int rc = rd_fluid_parse(root, f, name, source, d);
    rd_node_free(&root);
    return rc;
}

/* A YAML double-quoted string. */
static void put_string(FILE *fp, const char *s)
{
    fputc('"', fp);
    for (; s && *s; s++) {
        unsigned char ch = (unsigned char)*s;
        if (ch == '"' || ch == '\\')
            fprintf(fp, "\\%c", ch);
        else if (ch == '\n')
            fputs("\\n", fp);
        else if (ch < 0x20)
            fprintf(fp, "\\x%02x", ch);
        else
            fputc(ch, fp);
    }
    fputc('"', fp);
}

/* The law in kA/m and kPa: with h = s h' (s = field_unit/1000) and
 * t' = t (stress_unit/1000) every coefficient scales by a power of s. */
static rd_yield_stress to_kilo(const rd_yield_stress *y)
{
    rd_yield_stress o = *y;
    double s = y->field_unit / 1000.0, t = y->stress_unit / 1000.0;
    o.field_unit = o.stress_unit = 1000.0;
    o.a1 = y->a1 * t / s;
    o.a2 = y->a2 * t;
    o.a3 = y->a3 * t * s;
    o.a4 = y->a4 * t * s * s;
    o.c1 = y->c1 * s;
    o.c2 = y->c2 * s * s;
    o.k = y->k * t * pow(s, -y->n);
    o.tau_sat = y->tau_sat * t;
    o.h_sat = y->h_sat * s;
    return o;
}

static void write_yield(FILE *fp, const rd_yield_stress *y)
{
    static const char *const laws[] = {"rational", "power", "saturating", "zero"};
    rd_yield_stress o = to_kilo(y);
    fprintf(fp, "yield_stress:\n  law: %s\n  field_unit: kA/m\n  stress_unit: kPa\n", laws[o.law]);
    const char *const *names = rd_yield_param_names(o.law);
    for (size_t k = 0; names[k]; k++)
        fprintf(fp, "  %s: %.17g\n", names[k], *rd_yield_param_ptr(&o, names[k]));
    if (o.law == RD_YIELD_RATIONAL)
        fprintf(fp, "  clip: %s\n", o.clip ? "true" : "false");
}

/* A field law in kA/m (the coefficients c2 of the power law and of the
 * saturating law scale with the field unit). */
static void write_field_law(FILE *fp, char q, const rd_field_law *l)
{
    static const char *const laws[] = {"constant", "power", "saturating"};
    double s = (l->field_unit > 0 ? l->field_unit : 1000.0) / 1000.0, c[3];
    memcpy(c, l->c, sizeof c);
    if (l->law == RD_FLAW_POWER)
        c[1] = l->c[1] * pow(s, -l->c[2]);
    else if (l->law == RD_FLAW_SATURATING)
        c[2] = l->c[2] * s;
    fprintf(fp, "  %s:\n    law: %s\n    field_unit: kA/m\n",
            q == 'K' ? "consistency" : "flow_index", laws[l->law]);
    char n1 = l->law == RD_FLAW_POWER ? 'k' : 's', n2 = l->law == RD_FLAW_POWER ? 'e' : 'h';
    fprintf(fp, "    %c0: %.17g%s\n", q, c[0], q == 'K' ? "  # Pa" : "");
    if (l->law != RD_FLAW_CONSTANT)
        fprintf(fp, "    %c%c: %.17g\n    %c%c: %.17g\n", q, n1, c[1], q, n2, c[2]);
}

int rd_fluid_write(const char *path, const rd_mr_fluid *f, const char *name, const char *source,
                   const rd_sink *sink)
{
    static const char *const claws[] = {"bilinear", "bingham", "newtonian", "herschel_bulkley",
                                        "casson"};
    rd_afile af;
    if (rd_afile_open(&af, path, sink) != RD_OK)
        return RD_EIO;
    FILE *fp = af.fp;
    fprintf(fp, "# MR fluid file (netlist-schema §6), written by rotordyn\nfluid: 1\n");
    if (name) {
        fputs("name: ", fp);
        put_string(fp, name);
        fputc('\n', fp);
    }
    if (source) {
        fputs("source: ", fp);
        put_string(fp, source);
        fputc('\n', fp);
    }
    fprintf(fp, "constitutive:\n  law: %s\n", claws[f->law]);
    if (f->law == RD_CONST_HB) {
        fprintf(fp, "  shear_rate_ref: %.17g  # 1/s\n", f->shear_rate_ref);
        write_field_law(fp, 'K', &f->consistency);
        write_field_law(fp, 'n', &f->flow_index);
    } else {
        fprintf(fp, "  viscosity: %.17g\n", f->viscosity);
    }
    if (f->law == RD_CONST_BILINEAR || f->law == RD_CONST_HB || f->law == RD_CONST_CASSON)
        fprintf(fp, "  core_viscosity_ratio: %.17g\n", f->core_ratio);
    write_yield(fp, &f->yield);
    if (f->fit_gdot_hi > 0.0)
        fprintf(fp, "fitted_shear_rate: [%.17g, %.17g]  # 1/s, the flow curves fitted\n",
                f->fit_gdot_lo, f->fit_gdot_hi);
    if (ferror(fp)) {
        rd_afile_abort(&af);
        return RD_EIO;
    }
    return rd_afile_commit(&af);
}
