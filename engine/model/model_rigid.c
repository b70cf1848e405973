/* model_rigid.c - a free rigid-body translation at build time (issue 19
 * item 8): a group of nets joined by blocks that has neither stiffness nor
 * damping to ground in x or y at rest moves as one body under any load and
 * drifts without bound in the time domain. Found from the blocks' Jacobians
 * at rest that rd__model_check_mass leaves in their scratch: with u = 1 on
 * every x (or y) translation of the group and 0 elsewhere (rotations too),
 * K u = C u = 0 on every DOF of the group means the rigid translation costs
 * no force. Only groups of smooth blocks are told (a block with a
 * smoothness hook, like a ball bearing inside its clearance, stiffens once
 * loaded, so its tangent at rest says nothing), as a warning: a free-free
 * rotor is a fair model for `modal`. */
#include <math.h>
#include <stdlib.h>

#include "model/model_internal.h"
#include "base/rd_status.h"

static size_t find(size_t *p, size_t i)
{
    while (p[i] != i)
        i = p[i] = p[p[i]];
    return i;
}

/* Join the DOFs a block couples (any nonzero K, C or M entry between them). */
static void join_block(const rd_mblock *mb, size_t N, size_t *p)
{
    size_t n = mb->b.ndof;
    for (size_t k = 0; k < n; k++)
        for (size_t l = 0; l < n; l++) {
            size_t a = mb->map[k], b = mb->map[l];
            if (a >= N || b >= N || a == b)
                continue;
            size_t e = k * n + l;
            if (mb->K[e] != 0 || mb->C[e] != 0 || mb->M[e] != 0)
                p[find(p, a)] = find(p, b);
        }
}

/* true when the rigid translation of kind `kind` of group g costs no force:
 * every |(K u)_i| and |(C u)_i| of the group below 1e-9 of its largest
 * diagonal entry (rounding of a shaft element's rows). */
static bool free_translation(const rd_model *m, size_t *p, size_t g, rd_dof_kind kind, double *f)
{
    size_t N = m->ndof;
    double *c = f + N + 1, kmax = 0, cmax = 0;
    for (size_t i = 0; i <= N; i++)
        f[i] = c[i] = 0;
    for (size_t b = 0; b < m->nblocks; b++) {
        const rd_mblock *mb = &m->blocks[b];
        size_t n = mb->b.ndof;
        for (size_t k = 0; k < n; k++) {
            size_t i = mb->map[k];
            if (i >= N || find(p, i) != g)
                continue;
            kmax = fmax(kmax, fabs(mb->K[k * n + k]));
            cmax = fmax(cmax, fabs(mb->C[k * n + k]));
            for (size_t l = 0; l < n; l++) {
                size_t j = mb->map[l];
                if (j < N && m->dof_kind[j] == kind && find(p, j) == g) {
                    f[i] += mb->K[k * n + l];
                    c[i] += mb->C[k * n + l];
                }
            }
        }
    }
    bool any = false; /* the group has a translation of this kind */
    for (size_t i = 0; i < N; i++) {
        if (fabs(f[i]) > 1e-9 * kmax || fabs(c[i]) > 1e-9 * cmax)
            return false;
        any |= m->dof_kind[i] == kind && find(p, i) == g;
    }
    return any;
}

int rd__model_check_rigid(rd_model *m, rd_diag *d)
{
    size_t N = m->ndof;
    size_t *p = malloc((N + 1) * sizeof(size_t));
    double *f = malloc(2 * (N + 1) * sizeof(double));
    bool *smooth = malloc((N + 1) * sizeof(bool)), *seen = calloc(N + 1, sizeof(bool));
    int rc = p && f && smooth && seen ? RD_OK : RD_ENOMEM;
    for (size_t i = 0; rc == RD_OK && i < N; i++) {
        p[i] = i;
        smooth[i] = true;
    }
    for (size_t b = 0; rc == RD_OK && b < m->nblocks; b++)
        join_block(&m->blocks[b], N, p);
    /* a net is one body: its x and y planes, uncoupled at rest, are one group */
    for (size_t i = 1; rc == RD_OK && i < N; i++) /* a net's DOFs are consecutive */
        if (m->dof_net[i] == m->dof_net[i - 1])
            p[find(p, i)] = find(p, i - 1);
    for (size_t b = 0; rc == RD_OK && b < m->nblocks; b++)
        for (size_t k = 0; k < m->blocks[b].b.ndof; k++)
            if (m->blocks[b].b.type->smoothness && m->blocks[b].map[k] < N)
                smooth[find(p, m->blocks[b].map[k])] = false;
    for (size_t i = 0; rc == RD_OK && i < N; i++) {
        size_t g = find(p, i);
        if (seen[g] || !smooth[g])
            continue;
        seen[g] = true;
        for (int kind = RD_DOF_X; kind <= RD_DOF_Y; kind++) {
            if (!free_translation(m, p, g, (rd_dof_kind)kind, f))
                continue;
            const rd_net *net = &m->nets[m->dof_net[i]];
            rd_diag_add(d, RD_SEV_WARNING, m->nl->path, net->line, net->col,
                        "net '%s' and the nets joined to it have neither stiffness nor damping "
                        "to ground in %s: a free rigid-body mode; under any load the model "
                        "drifts without bound (a time-domain run stops as a runaway)",
                        net->label, kind == RD_DOF_X ? "x" : "y");
            break;
        }
    }
    free(p);
    free(f);
    free(smooth);
    free(seen);
    return rc;
}
