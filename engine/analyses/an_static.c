/* an_static.c - the `static` analysis (netlist-schema §9): the static
 * equilibrium under gravity and the constant loads of blocks such as
 * load.point (model/static_eq.h, at rest: omega = 0, t = 0)
 * and what a designer reads off it: the deflection line of every shaft, the
 * force every block exerts on the rotor there (the bearing reactions), and
 * the shear force and bending moment diagrams of every beam block (the
 * beam_cuts hook of block.h). docs/static.md gives the conventions and the
 * closed forms of its test. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/analysis.h"
#include "base/fileio.h"
#include "base/rd_status.h"
#include "model/static_eq.h"

typedef struct st_cfg {
    const rd_node *an;
    char *file, *loads_file, *reactions_file;
} st_cfg;

static const char *const st_keys[] = {NULL};

static void st_free(void *p)
{
    st_cfg *c = p;
    if (!c)
        return;
    free(c->file);
    free(c->loads_file);
    free(c->reactions_file);
    free(c);
}

static int st_parse(const rd_an_env *env, const rd_node *an, void **out, rd_diag *d)
{
    st_cfg *c = calloc(1, sizeof(*c));
    if (!c)
        return RD_ENOMEM;
    *out = c;
    c->an = an;
    int rc = rd_an_check_keys(an, st_keys, d);
    if (rd_node_get(an, "outputs")) {
        rd_node_error(d, rd_node_get(an, "outputs"),
                      "static writes every shaft node and every block's force; it takes no "
                      "outputs");
        rc = RD_EINVAL;
    }
    /* the equilibrium is at rest: a speed table must reach 0 rad/s (or clamp) */
    static const double rest = 0.0;
    rc |= rd_an_check_speeds(env, an, "static (at rest)", &rest, 1, d);
    c->file = rd_an_outfile(env, an, "static.csv");
    c->loads_file = c->file ? rd_an_sibling(c->file, "_loads") : NULL;
    c->reactions_file = c->file ? rd_an_sibling(c->file, "_reactions") : NULL;
    return rc == RD_OK && c->file && c->loads_file && c->reactions_file ? RD_OK : RD_EINVAL;
}

/* A beam block: one that can say its internal loads. */
static bool is_beam(const rd_model *m, size_t bi)
{
    return m->blocks[bi].b.type->beam_cuts != NULL;
}

/* The value of local DOF k of port p of block bi at q (0 when grounded). */
static double port_value(const rd_model *m, size_t bi, size_t p, size_t k, const double *q)
{
    size_t g = rd_model_port_dof(m, (int)bi, p, k);
    return g < m->ndof ? q[g] : 0.0;
}

/* The deflection line: every port of every beam block with its axial position.
 * The largest transverse deflection goes into rep. */
static int write_deflection(const rd_an_env *env, const st_cfg *c, const double *q,
                            rd_an_report *rep)
{
    rd_afile f;
    int rc = rd_afile_open(&f, c->file, &env->sink);
    if (rc != RD_OK)
        return rc;
    const rd_model *m = env->m;
    fprintf(f.fp, "z[m],x[m],y[m],tx[rad],ty[rad],shaft,node\n");
    double worst = -1.0, worst_z = NAN;
    const char *worst_block = "", *worst_port = "";
    for (size_t bi = 0; bi < m->nblocks; bi++) {
        const rd_block *b = &m->blocks[bi].b;
        if (!is_beam(m, bi) || !b->type->port_position)
            continue;
        for (size_t p = 0; p < b->nports; p++) {
            double z = NAN, v[4];
            (void)b->type->port_position(b, p, &z);
            for (size_t k = 0; k < 4; k++)
                v[k] = port_value(m, bi, p, k, q);
            fprintf(f.fp, "%.10g,%.10g,%.10g,%.10g,%.10g,%s,%s.%s\n", z, v[0], v[1], v[2], v[3],
                    b->name, b->name, b->port_name[p]);
            if (hypot(v[0], v[1]) > worst) {
                worst = hypot(v[0], v[1]);
                worst_z = z;
                worst_block = b->name;
                worst_port = b->port_name[p];
            }
        }
    }
    rc = rd_afile_commit(&f);
    if (worst >= 0) {
        char node[160];
        snprintf(node, sizeof(node), "%s.%s", worst_block, worst_port);
        rd_report_num(rep, "max_deflection", worst, "m");
        rd_report_num(rep, "max_deflection_z", worst_z, "m");
        rd_report_str(rep, "max_deflection_node", node);
    }
    return rc;
}

/* The force block bi exerts on the nets of its ports at q: minus its residual
 * (block.h: r = -force), port by port. With a port in a ground set the block
 * is a support, and the sum over its free ports is its reaction on the rotor
 * (results NAME.reaction_x, NAME.reaction_y). */
static int block_forces(const rd_an_env *env, size_t bi, const rd_ctx *ctx, const double *q,
                        const double *zero, const double *znet, FILE *fp, rd_an_report *rep)
{
    rd_model *m = env->m;
    rd_mblock *mb = &m->blocks[bi];
    int rc = rd_model_block_eval(m, (int)bi, ctx, q, zero, zero);
    if (rc != 0)
        return RD_ESOLVER;
    double sum[2] = {0, 0};
    bool support = false;
    size_t off = 0;
    for (size_t p = 0; p < mb->b.nports; p++) {
        const size_t nd = (size_t)mb->b.port_kind[p];
        const rd_net *net = &m->nets[mb->port_net[p]];
        double f[4] = {0, 0, 0, 0};
        for (size_t k = 0; k < nd; k++)
            f[k] = -mb->r[off + k];
        off += nd;
        if (net->grounded) {
            support = true;
            continue;
        }
        sum[0] += f[0];
        sum[1] += f[1];
        fprintf(fp, "%.10g,%.10g,%.10g,%.10g,%.10g,%s,%s,%s\n", znet[mb->port_net[p]], f[0], f[1],
                f[2], f[3], mb->b.name, mb->b.port_name[p], net->label);
    }
    if (support) {
        char key[200];
        snprintf(key, sizeof(key), "%s.reaction_x", mb->b.name);
        rd_report_num(rep, key, sum[0], "N");
        snprintf(key, sizeof(key), "%s.reaction_y", mb->b.name);
        rd_report_num(rep, key, sum[1], "N");
    }
    return RD_OK;
}

/* The axial position of every net that holds a port with one (NaN else). */
static void net_positions(const rd_model *m, double *z)
{
    for (size_t k = 0; k < m->nnets; k++)
        z[k] = NAN;
    for (size_t i = 0; i < m->nblocks; i++) {
        const rd_mblock *mb = &m->blocks[i];
        for (size_t p = 0; mb->b.type->port_position && p < mb->b.nports; p++) {
            double zp;
            if (mb->b.type->port_position(&mb->b, p, &zp) == 0 && isnan(z[mb->port_net[p]]))
                z[mb->port_net[p]] = zp;
        }
    }
}

/* NAME_reactions.csv: the force of every block other than the beams on each
 * of its free ports. */
static int write_reactions(const rd_an_env *env, const st_cfg *c, const rd_ctx *ctx,
                           const double *q, rd_an_report *rep)
{
    rd_model *m = env->m;
    double *zero = calloc(m->ndof + 1, sizeof(double)), *z = calloc(m->nnets + 1, sizeof(double));
    rd_afile f;
    int rc = zero && z ? rd_afile_open(&f, c->reactions_file, &env->sink) : RD_ENOMEM;
    if (rc != RD_OK)
        goto cleanup;
    net_positions(m, z);
    fprintf(f.fp, "z[m],fx[N],fy[N],mx[N*m],my[N*m],block,port,net\n");
    for (size_t bi = 0; rc == RD_OK && bi < m->nblocks; bi++)
        if (!is_beam(m, bi))
            rc = block_forces(env, bi, ctx, q, zero, z, f.fp, rep);
    if (rc == RD_OK)
        rc = rd_afile_commit(&f);
    else
        rd_afile_abort(&f);
cleanup:
    free(zero);
    free(z);
    return rc;
}

/* The cuts of beam block bi at q into fp; the largest |V| and |M| so far in
 * vmax, mmax. */
static int beam_rows(rd_model *m, size_t bi, const rd_ctx *ctx, const double *q, FILE *fp,
                     double *vmax, double *mmax)
{
    rd_mblock *mb = &m->blocks[bi];
    for (size_t k = 0; k < mb->b.ndof; k++)
        mb->q[k] = q[mb->map[k]];
    int n = mb->b.type->beam_cuts(&mb->b, ctx, mb->q, NULL, 0);
    if (n < 0)
        return n;
    rd_beam_cut *cut = calloc((size_t)n + 1, sizeof(*cut));
    if (!cut)
        return RD_ENOMEM;
    n = mb->b.type->beam_cuts(&mb->b, ctx, mb->q, cut, (size_t)n);
    for (int i = 0; i < n; i++) {
        fprintf(fp, "%.10g,%.10g,%.10g,%.10g,%.10g,%s\n", cut[i].z, cut[i].shear[0],
                cut[i].shear[1], cut[i].moment[0], cut[i].moment[1], mb->b.name);
        *vmax = fmax(*vmax, hypot(cut[i].shear[0], cut[i].shear[1]));
        *mmax = fmax(*mmax, hypot(cut[i].moment[0], cut[i].moment[1]));
    }
    free(cut);
    return n < 0 ? n : RD_OK;
}

/* NAME_loads.csv: shear force and bending moment along every beam block. */
static int write_loads(const rd_an_env *env, const st_cfg *c, const rd_ctx *ctx, const double *q,
                       rd_an_report *rep)
{
    rd_afile f;
    int rc = rd_afile_open(&f, c->loads_file, &env->sink);
    if (rc != RD_OK)
        return rc;
    fprintf(f.fp, "z[m],shear_x[N],shear_y[N],moment_x[N*m],moment_y[N*m],shaft\n");
    double vmax = 0, mmax = 0;
    for (size_t bi = 0; rc == RD_OK && bi < env->m->nblocks; bi++)
        if (is_beam(env->m, bi))
            rc = beam_rows(env->m, bi, ctx, q, f.fp, &vmax, &mmax);
    if (rc != RD_OK) {
        rd_afile_abort(&f);
        return rc;
    }
    rd_report_num(rep, "max_shear", vmax, "N");
    rd_report_num(rep, "max_moment", mmax, "N*m");
    return rd_afile_commit(&f);
}

static int st_run(const rd_an_env *env, void *p, rd_an_report *rep)
{
    st_cfg *c = p;
    rd_model *m = env->m;
    rd_ctx ctx = {0};
    ctx.gravity[0] = m->gravity[0];
    ctx.gravity[1] = m->gravity[1];
    double *q = calloc(m->ndof + 1, sizeof(double));
    if (!q) {
        rd_report_fail(rep, "out of memory");
        return RD_ENOMEM;
    }
    rd_static_info info;
    char why[400];
    int rc = rd_static_solve(m, &ctx, q, &info, why, sizeof(why));
    if (rc != RD_OK) {
        rd_report_fail(rep, "no static equilibrium: %s", why);
        goto cleanup;
    }
    if (info.load == 0.0) /* neither gravity nor a load.point (nor any other force) */
        rd_report_warn(rep, &env->sink,
                       "no gravity (environment.gravity) and no load: nothing loads the rotor at "
                       "rest, so every deflection, reaction and internal load is zero");
    rd_report_num(rep, "static_residual", info.residual, "N");
    rd_report_num(rep, "static_steps", info.steps, NULL);
    if ((rc = write_deflection(env, c, q, rep)) != RD_OK) {
        rd_report_fail(rep, "cannot write %s", c->file);
        goto cleanup;
    }
    rd_report_add_file(rep, c->file, "deflection");
    if ((rc = write_reactions(env, c, &ctx, q, rep)) != RD_OK) {
        rd_report_fail(rep, "cannot write %s (or a block failed to evaluate)", c->reactions_file);
        goto cleanup;
    }
    rd_report_add_file(rep, c->reactions_file, "reactions");
    if ((rc = write_loads(env, c, &ctx, q, rep)) != RD_OK) {
        rd_report_fail(rep, "cannot write %s", c->loads_file);
        goto cleanup;
    }
    rd_report_add_file(rep, c->loads_file, "shear_moment");
    rd_an_plot(env, c->an, c->file, "deflection", rep);
    rd_an_plot(env, c->an, c->loads_file, "shear_moment", rep);
cleanup:
    free(q);
    return rc;
}

const rd_analysis_type rd_analysis_static = {
    .name = "static",
    .keys = st_keys,
    .parse = st_parse,
    .run = st_run,
    .free_cfg = st_free,
    .doc = "static equilibrium under gravity: deflection line, bearing reactions, shear force "
           "and bending moment diagrams",
};
