/* an_unbalance.c - the `unbalance_response` analysis (netlist-schema §7):
 * steady harmonic response of the linearised system to every block that
 * forces the rotor synchronously (the harmonic_load hook of block.h: the
 * `unbalance` block), one complex solve per speed (solvers/unbalance.c). */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/analysis.h"
#include "base/fileio.h"
#include "model/linearise.h"
#include "solvers/modal.h"
#include "base/rd_status.h"

typedef struct ub_cfg {
    const rd_node *an;
    double *speeds;
    size_t nspeeds;
    int about;
    rd_signal *sig;
    size_t nsig;
    char *file;
} ub_cfg;

static const char *const ub_keys[] = {"speed", "about", NULL};

static void ub_free(void *p)
{
    ub_cfg *c = p;
    if (!c)
        return;
    free(c->speeds);
    free(c->sig);
    free(c->file);
    free(c);
}

static int ub_parse(const rd_an_env *env, const rd_node *an, void **out, rd_diag *d)
{
    ub_cfg *c = calloc(1, sizeof(*c));
    if (!c)
        return RD_ENOMEM;
    *out = c;
    c->an = an;
    int rc = rd_an_check_keys(an, ub_keys, d);
    rc |= rd_an_values(env, an, "speed", RD_ANG_SPEED, true, &c->speeds, &c->nspeeds, d);
    static const char *const about[] = {"rest", "static", NULL};
    rc |= rd_an_choice(an, "about", about, 0, &c->about, d);
    rc |= rd_an_signals(env, an, "outputs", &c->sig, &c->nsig, d);
    if (rc == RD_OK && c->nsig == 0) {
        c->sig = calloc(2, sizeof(rd_signal));
        c->nsig = 2;
        if (!c->sig || rd_an_default_node(env->m, c->sig) != RD_OK) {
            rd_node_error(d, an, "unbalance_response needs outputs (no rotor node to default to)");
            rc = RD_EINVAL;
        }
    }
    for (size_t i = 0; rc == RD_OK && i < c->nsig; i++)
        if (c->sig[i].kind != RD_SIG_Q) {
            rd_node_error(d, rd_node_get(an, "outputs"),
                          "unbalance_response outputs must be displacements (x, y, tx, ty), "
                          "got '%s'",
                          c->sig[i].name);
            rc = RD_EINVAL;
        } else if (c->sig[i].dof >= env->m->ndof) {
            rd_node_error(d, rd_node_get(an, "outputs"), "'%s' is grounded: it does not move",
                          c->sig[i].name);
            rc = RD_EINVAL;
        }
    c->file = rd_an_outfile(env, an, "unbalance_response.csv");
    return rc == RD_OK && c->file ? RD_OK : RD_EINVAL;
}

/* The harmonic solver (solvers/unbalance.c) scales every load as m e omega^2,
 * so a block's load is sampled at omega = 1 rad/s, which gives m e, and
 * checked to scale so at omega = 2 rad/s. It is passed as mass = m e,
 * eccentricity = 1: the solver's product m e omega^2 is then the same number
 * as with m and e apart (multiplying by 1 is exact). */
static int block_load(const rd_model *m, size_t i, rd_unbalance_load *l)
{
    const rd_block *b = &m->blocks[i].b;
    rd_harmonic_load f1, f2;
    if (b->type->harmonic_load(b, 1.0, &f1) != RD_OK ||
        b->type->harmonic_load(b, 2.0, &f2) != RD_OK)
        return RD_EINVAL;
    if (!(fabs(f2.amplitude - 4.0 * f1.amplitude) <= 1e-12 * fabs(f2.amplitude)) ||
        f1.phase != f2.phase || f1.port != f2.port || f1.port >= b->nports)
        return RD_EUNSUP;
    size_t ix = rd_model_port_dof(m, (int)i, f1.port, 0),
           iy = rd_model_port_dof(m, (int)i, f1.port, 1);
    if (ix >= m->ndof || iy >= m->ndof)
        return RD_EINVAL; /* a load on a clamped node does nothing */
    l->ix = (int)ix;
    l->iy = (int)iy;
    l->mass = f1.amplitude;
    l->eccentricity = 1.0;
    l->phase = f1.phase;
    return RD_OK;
}

/* Unbalance loads of the model: every block with a harmonic_load hook whose
 * node is free. A failure is reported in rep. */
static int collect_loads(const rd_model *m, rd_unbalance_load **loads, int *n, rd_an_report *rep)
{
    *loads = calloc(m->nblocks + 1, sizeof(**loads));
    *n = 0;
    if (!*loads) {
        rd_report_fail(rep, "out of memory");
        return RD_ENOMEM;
    }
    for (size_t i = 0; i < m->nblocks; i++) {
        if (!m->blocks[i].b.type->harmonic_load)
            continue;
        int rc = block_load(m, i, &(*loads)[*n]);
        if (rc == RD_OK)
            (*n)++;
        else if (rc == RD_EUNSUP) {
            rd_report_fail(rep,
                           "block '%s': its harmonic load is not a mass unbalance "
                           "(m e omega^2 at a fixed phase)",
                           m->blocks[i].b.name);
            return rc;
        }
    }
    if (*n == 0)
        rd_report_fail(rep, "the model has no unbalance block on a free node");
    return *n > 0 ? RD_OK : RD_EINVAL;
}

static int write_csv(const rd_an_env *env, const ub_cfg *c, const rd_unbalance_result *r)
{
    rd_afile f;
    int rc = rd_afile_open(&f, c->file, &env->sink);
    if (rc != RD_OK)
        return rc;
    fprintf(f.fp, "speed[rad/s]");
    for (size_t k = 0; k < c->nsig; k++)
        fprintf(f.fp, ",%s.amplitude[%s],%s.phase[rad]", c->sig[k].name, c->sig[k].unit,
                c->sig[k].name);
    fputc('\n', f.fp);
    for (int i = 0; i < r->nspeeds; i++) {
        fprintf(f.fp, "%.10g", r->speeds[i]);
        for (int k = 0; k < r->nout; k++)
            fprintf(f.fp, ",%.10g,%.10g", r->amplitude[i * r->nout + k], r->phase[i * r->nout + k]);
        fputc('\n', f.fp);
    }
    return rd_afile_commit(&f);
}

static int ub_run(const rd_an_env *env, void *p, rd_an_report *rep)
{
    ub_cfg *c = p;
    rd_unbalance_load *loads = NULL;
    int nload = 0;
    int rc = collect_loads(env->m, &loads, &nload, rep);
    if (rc != RD_OK) {
        free(loads);
        return RD_EINVAL;
    }
    rd_linear lin;
    rc = rd_linearise(env->m, c->about == 1, &lin);
    if (rc != RD_OK) {
        free(loads);
        rd_report_fail(rep, "linearisation failed: %s", rd_linear_errmsg(&lin));
        return rc;
    }
    int *out = calloc(c->nsig + 1, sizeof(int));
    rd_unbalance_result r;
    memset(&r, 0, sizeof(r));
    rc = out ? RD_OK : RD_ENOMEM;
    for (size_t k = 0; out && k < c->nsig; k++)
        out[k] = (int)c->sig[k].dof;
    if (rc == RD_OK)
        rc = rd_unbalance_sweep(&lin.sys, loads, nload, c->speeds, (int)c->nspeeds, out,
                                (int)c->nsig, 4, &r);
    if (rc != RD_OK)
        rd_report_fail(rep, "harmonic solve failed: %s", rd_unbalance_result_errmsg(&r));
    else if ((rc = write_csv(env, c, &r)) != RD_OK)
        rd_report_fail(rep, "cannot write %s", c->file);
    else {
        rd_report_add_file(rep, c->file, "unbalance_response");
        for (size_t k = 0; k < c->nsig; k++)
            for (int j = 0; j < r.npeaks[k] && j < 2; j++) {
                char key[200];
                snprintf(key, sizeof(key), "%s.peak_speed_%d", c->sig[k].name, j + 1);
                rd_report_num(rep, key, r.peak_speed[k * (size_t)r.max_peaks + (size_t)j], "rad/s");
                snprintf(key, sizeof(key), "%s.peak_amplitude_%d", c->sig[k].name, j + 1);
                rd_report_num(rep, key, r.peak_amp[k * (size_t)r.max_peaks + (size_t)j],
                              c->sig[k].unit);
            }
        rd_an_plot(env, c->an, c->file, "unbalance", rep);
    }
    rd_unbalance_result_free(&r);
    free(out);
    free(loads);
    rd_linear_free(&lin);
    return rc;
}

const rd_analysis_type rd_analysis_unbalance_response = {
    .name = "unbalance_response",
    .keys = ub_keys,
    .parse = ub_parse,
    .run = ub_run,
    .free_cfg = ub_free,
    .doc = "steady harmonic response to the synchronous loads, one complex solve per speed",
};
