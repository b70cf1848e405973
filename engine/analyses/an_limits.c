/* an_limits.c - the bounds of every count key of the analyses (issue 19:
 * no input allocates or loops without limit; docs/security.md "Limits").
 *
 * One line per count: FAMILY.KEY (the key is the part after the dot; the
 * family names the analyses that share the bound), the closed range of
 * integers allowed, why, and the analysis types that read it (`rotordyn
 * analyses TYPE` prints their lines). A new count key is a new line here, parsed with
 * rd_an_count(..., "FAMILY.KEY", ...), and a line in the table of
 * tests/test_hostile.c (test_count_bounds fails for a line it has no case
 * for). The bounds come from physical or practical sense, far above any
 * real use, and well below the sizes that would exhaust memory or time. */
#include <math.h>
#include <string.h>

#include "analyses/analysis.h"
#include "base/rd_status.h"

static const rd_an_count_limit limits[] = {
    {"modal.modes", 1, 1000,
     "each mode is tracked over every speed; a model has few modes below its top speed", "modal"},
    {"steady.samples_per_rev", 8, 4096,
     "sweep, spectrum, poincare and orbits: every sample of the record is kept",
     "sweep spectrum poincare modal"},
    {"periodic.samples_per_rev", 8, 1e5,
     "periodic, continuation, stability_map: samples of one period, each a state",
     "periodic continuation stability_map"},
    {"periodic.period", 1, 64, "a period-64 orbit is not told from a quasi-periodic one",
     "periodic continuation stability_map"},
    {"periodic.max_iterations", 1, 1000,
     "Newton converges in a handful of iterations or not at all",
     "periodic continuation stability_map"},
    {"continuation.max_points", 2, 1e6, "each point is a shooting solve", "continuation"},
    {"critical_speed_map.points", 2, 10000, "each stiffness is an eigen-solve",
     "critical_speed_map"},
    {"stability_level1.points", 2, 10000, "each Q is an eigen-solve", "stability_level1"},
    {"critical_speed_map.modes", 1, 64, "modes of the map per stiffness", "critical_speed_map"},
    {"spectrum.pad", 1, 64, "zero padding only interpolates the spectrum; the FFT grows with it",
     "spectrum poincare"},
    {"spectrum.peaks", 1, 16, "components listed in the results", "spectrum poincare"},
    {"study.samples", 1, 1e5, "each sample is a run; a bigger study is several studies", "study"},
    {"points.jobs", 1, 64, "processes at a time on one machine", "parameter_sweep study"},
    {NULL, 0, 0, NULL, NULL}};

const rd_an_count_limit *rd_an_count_limits(void)
{
    return limits;
}

const rd_an_count_limit *rd_an_count_limit_find(const char *name)
{
    for (const rd_an_count_limit *l = limits; name && l->name; l++)
        if (strcmp(l->name, name) == 0)
            return l;
    return NULL;
}

const char *rd_an_count_limit_key(const rd_an_count_limit *l)
{
    const char *dot = strchr(l->name, '.');
    return dot ? dot + 1 : l->name;
}

bool rd_an_count_limit_applies(const rd_an_count_limit *l, const char *type)
{
    size_t n = strlen(type);
    for (const char *s = l->types; s && *s;) {
        size_t w = strcspn(s, " ");
        if (w == n && strncmp(s, type, n) == 0)
            return true;
        s += w;
        s += strspn(s, " ");
    }
    return false;
}

int rd_an_count(const rd_an_env *env, const rd_node *an, const char *name, int def, int *out,
                rd_diag *d)
{
    const rd_an_count_limit *l = rd_an_count_limit_find(name);
    *out = def;
    if (!l) { /* a parser names a line that is not in the table */
        rd_node_error(d, an, "internal error: no count limit '%s'", name);
        return RD_EINVAL;
    }
    const char *key = rd_an_count_limit_key(l);
    const rd_node *n = rd_node_get(an, key);
    if (!n)
        return RD_OK;
    double v = def;
    if (rd_netlist_quantity_named(env->nl, n, key, RD_DIMLESS, &v, NULL, d) != RD_OK)
        return RD_EINVAL;
    if (!(v >= l->lo && v <= l->hi) || v != floor(v)) {
        rd_node_error(d, n, "%s: must be an integer in [%g, %g], got %g (%s)", key, l->lo, l->hi, v,
                      l->why);
        return RD_EINVAL;
    }
    *out = (int)v;
    return RD_OK;
}

int rd_an_record_bound(const rd_node *an, double record_rev, int samples_per_rev, rd_diag *d)
{
    double n = record_rev * samples_per_rev;
    if (n <= RD_AN_RECORD_MAX)
        return RD_OK;
    const rd_node *at = rd_node_get(an, "record");
    rd_node_error(d, at ? at : an,
                  "record: %.3g revolutions x %d samples_per_rev is %.3g samples; at most %.3g "
                  "(every sample is kept)",
                  record_rev, samples_per_rev, n, RD_AN_RECORD_MAX);
    return RD_EINVAL;
}
