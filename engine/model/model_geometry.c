/* model_geometry.c - the drawable geometry of a model (geometry.h). */
#include "model/geometry.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"

typedef struct net_place {
    double *z; /* [nnets] axial position [m]; NaN = unknown */
    int *level;
} net_place;

static bool is_shaft(const rd_mblock *mb)
{
    return mb->b.type->port_position != NULL;
}

/* Place shaft block mb with offset off: every port net without a z gets one. */
static void place_shaft(const rd_model *m, const rd_mblock *mb, double off, net_place *np)
{
    for (size_t p = 0; p < mb->b.nports; p++) {
        double zp;
        size_t k = mb->port_net[p];
        if (mb->b.type->port_position(&mb->b, p, &zp) == 0 && isnan(np->z[k]) &&
            !m->nets[k].grounded) {
            np->z[k] = off + zp;
            np->level[k] = 0;
        }
    }
}

/* The offset that puts a port of mb on a net already placed; NaN when none is. */
static double chained_offset(const rd_mblock *mb, const net_place *np)
{
    for (size_t p = 0; p < mb->b.nports; p++) {
        double zp;
        double zn = np->z[mb->port_net[p]];
        if (isfinite(zn) && mb->b.type->port_position(&mb->b, p, &zp) == 0)
            return zn - zp;
    }
    return NAN;
}

/* Shafts in block order, each chained to a placed one through a shared net
 * where it can be, else after the furthest z so far. */
static void place_shafts(const rd_model *m, net_place *np, bool *done)
{
    double zmax = 0.0;
    for (size_t pass = 0; pass < m->nblocks; pass++) {
        bool progress = false;
        for (size_t i = 0; i < m->nblocks; i++) {
            if (done[i] || !is_shaft(&m->blocks[i]))
                continue;
            double off = chained_offset(&m->blocks[i], np);
            if (isnan(off))
                continue;
            place_shaft(m, &m->blocks[i], off, np);
            done[i] = progress = true;
        }
        if (progress)
            continue;
        for (size_t k = 0; k < m->nnets; k++)
            if (isfinite(np->z[k]))
                zmax = fmax(zmax, np->z[k]);
        size_t i = 0;
        while (i < m->nblocks && (done[i] || !is_shaft(&m->blocks[i])))
            i++;
        if (i == m->nblocks)
            return;
        place_shaft(m, &m->blocks[i], zmax, np);
        done[i] = true;
    }
}

/* Nets reached through other blocks: the z of the net they hang from and one
 * level further out (breadth first: the lowest level wins). */
static void place_outer(const rd_model *m, net_place *np)
{
    for (int lev = 0; lev < (int)m->nnets; lev++) {
        bool progress = false;
        for (size_t i = 0; i < m->nblocks; i++) {
            const rd_mblock *mb = &m->blocks[i];
            if (is_shaft(mb))
                continue;
            double z = NAN;
            for (size_t p = 0; p < mb->b.nports && isnan(z); p++)
                if (np->level[mb->port_net[p]] == lev)
                    z = np->z[mb->port_net[p]];
            for (size_t p = 0; isfinite(z) && p < mb->b.nports; p++) {
                size_t k = mb->port_net[p];
                if (isnan(np->z[k]) && !m->nets[k].grounded) {
                    np->z[k] = z;
                    np->level[k] = lev + 1;
                    progress = true;
                }
            }
        }
        if (!progress)
            return;
    }
}

static int level_of(const rd_model *m, const net_place *np, size_t k)
{
    return m->nets[k].grounded ? RD_GEOM_GROUND : np->level[k];
}

/* The shapes of block mb appended to g (sections into *sec, the others into
 * *oth, both with room). */
static int add_shapes(const rd_model *m, const rd_mblock *mb, const net_place *np, rd_rotor_geom *g,
                      rd_geom_item *sec, size_t *nsec, rd_geom_item *oth, size_t *noth)
{
    int n = mb->b.type->shapes(&mb->b, NULL, 0);
    if (n <= 0)
        return n;
    rd_block_shape *sh = calloc((size_t)n, sizeof(*sh));
    if (!sh)
        return RD_ENOMEM;
    n = mb->b.type->shapes(&mb->b, sh, (size_t)n);
    for (int j = 0; j < n; j++) {
        const rd_block_shape *s = &sh[j];
        if (s->port >= mb->b.nports || s->port_b >= mb->b.nports)
            continue;
        size_t ka = mb->port_net[s->port], kb = mb->port_net[s->port_b];
        double za = np->z[ka], zb = np->z[kb];
        rd_geom_item it = {s->kind,       mb->b.name,         za,           za,
                           s->d_outer,    s->d_inner,         s->d_outer_b, s->d_inner_b,
                           np->level[ka], level_of(m, np, kb)};
        if (s->kind == RD_SHAPE_SECTION) {
            it.z1 = zb;
        } else if (s->kind == RD_SHAPE_DISC) {
            double hw = isfinite(s->length) ? 0.5 * s->length : 0.0;
            it.z0 = za - hw;
            it.z1 = za + hw;
        } else if (isnan(za) && isfinite(zb)) { /* a connector hung by its second port */
            it.z0 = it.z1 = zb;
            it.level = level_of(m, np, ka);
            it.level_b = np->level[kb];
        }
        if (!isfinite(it.z0) || !isfinite(it.z1)) {
            g->unplaced++;
            continue;
        }
        if (s->kind == RD_SHAPE_SECTION)
            sec[(*nsec)++] = it;
        else
            oth[(*noth)++] = it;
    }
    free(sh);
    return RD_OK;
}

static int cmp_item_z(const void *a, const void *b)
{
    const rd_geom_item *x = a, *y = b;
    return (x->z0 > y->z0) - (x->z0 < y->z0);
}

static int cmp_node_z(const void *a, const void *b)
{
    const rd_geom_node *x = a, *y = b;
    return (x->z > y->z) - (x->z < y->z);
}

static size_t shape_count(const rd_model *m)
{
    size_t n = 0;
    for (size_t i = 0; i < m->nblocks; i++) {
        const rd_mblock *mb = &m->blocks[i];
        int k = mb->b.type->shapes ? mb->b.type->shapes(&mb->b, NULL, 0) : 0;
        n += k > 0 ? (size_t)k : 0;
    }
    return n;
}

static int collect(const rd_model *m, const net_place *np, rd_rotor_geom *g)
{
    size_t cap = shape_count(m);
    rd_geom_item *sec = calloc(cap + 1, sizeof(*sec)), *oth = calloc(cap + 1, sizeof(*oth));
    int rc = sec && oth ? RD_OK : RD_ENOMEM;
    size_t nsec = 0, noth = 0;
    for (size_t i = 0; rc == RD_OK && i < m->nblocks; i++)
        if (m->blocks[i].b.type->shapes)
            rc = add_shapes(m, &m->blocks[i], np, g, sec, &nsec, oth, &noth);
    if (rc == RD_OK) {
        qsort(sec, nsec, sizeof(*sec), cmp_item_z);
        memcpy(sec + nsec, oth, noth * sizeof(*oth));
        g->item = sec;
        g->nitem = nsec + noth;
        sec = NULL;
    }
    free(sec);
    free(oth);
    return rc;
}

static int collect_nodes(const rd_model *m, const net_place *np, rd_rotor_geom *g)
{
    g->node = calloc(m->nnets + 1, sizeof(*g->node));
    if (!g->node)
        return RD_ENOMEM;
    for (size_t k = 0; k < m->nnets; k++)
        if (np->level[k] == 0 && isfinite(np->z[k]))
            g->node[g->nnode++] = (rd_geom_node){np->z[k], 0, m->nets[k].label};
    qsort(g->node, g->nnode, sizeof(*g->node), cmp_node_z);
    for (size_t k = 0; k < g->nnode; k++)
        g->node[k].index = (int)k;
    return RD_OK;
}

int rd_model_geometry(const rd_model *m, rd_rotor_geom *g)
{
    memset(g, 0, sizeof(*g));
    net_place np = {calloc(m->nnets + 1, sizeof(double)), calloc(m->nnets + 1, sizeof(int))};
    bool *done = calloc(m->nblocks + 1, sizeof(*done));
    int rc = np.z && np.level && done ? RD_OK : RD_ENOMEM;
    if (rc != RD_OK)
        goto cleanup;
    for (size_t k = 0; k < m->nnets; k++) {
        np.z[k] = NAN;
        np.level[k] = INT_MAX;
    }
    place_shafts(m, &np, done);
    place_outer(m, &np);
    rc = collect(m, &np, g);
    if (rc == RD_OK)
        rc = collect_nodes(m, &np, g);
cleanup:
    free(np.z);
    free(np.level);
    free(done);
    if (rc != RD_OK)
        rd_rotor_geom_free(g);
    return rc;
}

void rd_rotor_geom_free(rd_rotor_geom *g)
{
    free(g->item);
    free(g->node);
    memset(g, 0, sizeof(*g));
}
