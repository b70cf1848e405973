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

static int parse_constitutive(const rd_node *map, rd_mr_fluid *f, rd_diag *d)
{
    static const char *const keys[] = {"law", "viscosity", "core_viscosity_ratio", NULL};
    static const char *const laws[] = {"bilinear", "bingham", "newtonian", NULL};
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
            rd_node_error(d, n, "unknown constitutive law '%s' (bilinear, bingham or newtonian)",
                          n->text);
            bad = 1;
        } else {
            f->law = (rd_constitutive)k; /* same order as rd_constitutive */
        }
    }
    if ((n = rd_node_get(map, "viscosity")) && scalar(n, "viscosity", d)) {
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
    static const char *const keys[] = {"fluid",        "name",         "source",
                                       "constitutive", "yield_stress", NULL};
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

int rd_fluid_write(const char *path, const rd_mr_fluid *f, const char *name, const char *source,
                   const rd_sink *sink)
{
    static const char *const claws[] = {"bilinear", "bingham", "newtonian"};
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
    fprintf(fp, "constitutive:\n  law: %s\n  viscosity: %.17g\n", claws[f->law], f->viscosity);
    if (f->law == RD_CONST_BILINEAR)
        fprintf(fp, "  core_viscosity_ratio: %.17g\n", f->core_ratio);
    write_yield(fp, &f->yield);
    if (ferror(fp)) {
        rd_afile_abort(&af);
        return RD_EIO;
    }
    return rd_afile_commit(&af);
}
