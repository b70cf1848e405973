/* wiring.c - resolving, evaluating and differentiating `signals:` wires (wiring.h). */
#include "model/wiring.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/model_internal.h"
#include "base/rd_status.h"

#define RD_TWO_PI 6.283185307179586476925286766559

static size_t count_outputs(const rd_block_type *t)
{
    size_t n = 0;
    while (t->signals && t->signals[n].name)
        n++;
    return n;
}

/* feeds_through - the value of src depends directly on its block's inputs. */
static bool feeds_through(const rd_model *m, const rd_signal *src)
{
    if (src->kind != RD_SIG_FORCE && src->kind != RD_SIG_EXTRA)
        return false;
    const rd_block *b = &m->blocks[src->block].b;
    if (b->ninputs == 0)
        return false;
    if (src->kind == RD_SIG_EXTRA && src->local < 64 &&
        (b->type->state_outputs >> src->local) & 1ul)
        return false;
    return true;
}

/* ---- resolving ---- */

static int parse_source(const rd_model *m, const rd_node *n, rd_signal *s, rd_diag *d)
{
    static const char *const reserved[] = {"time", "speed", "phase", NULL};
    static const rd_signal_kind kinds[] = {RD_SIG_TIME, RD_SIG_SPEED, RD_SIG_PHASE};
    static const char *const units[] = {"s", "rad/s", "rad"};
    rd_diag_at at = {n->file, n->line, n->col, "signals: ", NULL};
    if (!strchr(n->text, '.')) {
        for (int k = 0; reserved[k]; k++)
            if (strcmp(n->text, reserved[k]) == 0) {
                memset(s, 0, sizeof(*s));
                s->kind = kinds[k];
                snprintf(s->name, sizeof(s->name), "%s", n->text);
                snprintf(s->unit, sizeof(s->unit), "%s", units[k]);
                return RD_OK;
            }
        const char *sug = rd_suggest(n->text, reserved);
        rd_diag_add_at(d, RD_SEV_ERROR, &at,
                       "unknown source '%s'%s%s%s; a source is time, speed, phase, "
                       "BLOCK.SIGNAL or BLOCK.PORT.DOF",
                       n->text, sug ? "; did you mean '" : "", sug ? sug : "", sug ? "'?" : "");
        return RD_EINVAL;
    }
    return rd_signal_parse(m, n->text, s, d, &at);
}

/* Wire index feeding input j of block bi, or nwires. */
static size_t wire_into(const rd_model *m, int bi, size_t j)
{
    for (size_t w = 0; w < m->nwires; w++)
        if (m->wires[w].block == bi && m->wires[w].input == j)
            return w;
    return m->nwires;
}

/* DFS over "w reads an output of the block that wire v drives, directly":
 * post-order into order[]; a back edge is an algebraic loop. */
typedef struct topo {
    rd_model *m;
    unsigned char *color; /* 0 new, 1 on the stack, 2 done */
    size_t *stack, depth;
    size_t *order, norder;
    bool loop;
    rd_diag *d;
} topo;

static void report_loop(topo *t, size_t from)
{
    char list[512] = "";
    size_t used = 0;
    for (size_t k = from; k < t->depth && used + 80 < sizeof(list); k++) {
        const rd_wire *w = &t->m->wires[t->stack[k]];
        used += (size_t)snprintf(list + used, sizeof(list) - used, "%s%s", k > from ? " -> " : "",
                                 t->m->blocks[w->block].b.name);
    }
    const rd_wire *w0 = &t->m->wires[t->stack[from]];
    snprintf(list + used, sizeof(list) - used, " -> %s", t->m->blocks[w0->block].b.name);
    rd_node_error(t->d, w0->at,
                  "signals: algebraic loop (outputs that depend directly on their inputs, no "
                  "state between): %s; put a block with a state (lag, coil.rl) in the loop",
                  list);
    t->loop = true;
}

static void visit(topo *t, size_t w)
{
    if (t->color[w] == 2 || t->loop)
        return;
    if (t->color[w] == 1) {
        size_t k = 0;
        while (k < t->depth && t->stack[k] != w)
            k++;
        report_loop(t, k);
        return;
    }
    t->color[w] = 1;
    t->stack[t->depth++] = w;
    const rd_wire *wi = &t->m->wires[w];
    if (feeds_through(t->m, &wi->src)) {
        int sb = wi->src.block;
        for (size_t v = 0; v < t->m->nwires && !t->loop; v++)
            if (t->m->wires[v].block == sb)
                visit(t, v);
    }
    t->depth--;
    t->color[w] = 2;
    t->order[t->norder++] = w;
}

static int order_wires(rd_model *m, rd_diag *d)
{
    size_t n = m->nwires;
    if (n == 0) /* no signals: nothing to order (and m->wires is NULL) */
        return RD_OK;
    topo t = {
        m, calloc(n, 1), calloc(n + 1, sizeof(size_t)), 0, calloc(n + 1, sizeof(size_t)), 0, false,
        d};
    int rc = (t.color && t.stack && t.order) ? RD_OK : RD_ENOMEM;
    for (size_t w = 0; w < n && rc == RD_OK && !t.loop; w++)
        visit(&t, w);
    if (rc == RD_OK && !t.loop) {
        rd_wire *sorted = malloc(n * sizeof(*sorted));
        if (!sorted) {
            rc = RD_ENOMEM;
        } else {
            for (size_t k = 0; k < n; k++)
                sorted[k] = m->wires[t.order[k]];
            memcpy(m->wires, sorted, n * sizeof(*sorted));
            free(sorted);
        }
    }
    if (t.loop)
        rc = RD_EINVAL;
    free(t.color);
    free(t.stack);
    free(t.order);
    return rc;
}

/* dep of each wire (in evaluation order): its source DOF, or every DOF of the
 * source block plus, through direct feedthrough, the deps of that block's wires. */
static int make_deps(rd_model *m)
{
    size_t N = m->ndof;
    unsigned char *mark = calloc(N + 1, 1);
    if (!mark)
        return RD_ENOMEM;
    for (size_t w = 0; w < m->nwires; w++) {
        rd_wire *wi = &m->wires[w];
        const rd_signal *s = &wi->src;
        if (s->kind == RD_SIG_Q || s->kind == RD_SIG_V) {
            mark[s->dof] = 1;
        } else if (s->kind == RD_SIG_FORCE || s->kind == RD_SIG_EXTRA) {
            const rd_mblock *sb = &m->blocks[s->block];
            for (size_t k = 0; k < sb->b.ndof; k++)
                mark[sb->map[k]] = 1;
            if (feeds_through(m, s))
                for (size_t v = 0; v < w; v++)
                    if (m->wires[v].block == s->block)
                        for (size_t k = 0; k < m->wires[v].ndep; k++)
                            mark[m->wires[v].dep[k]] = 1;
        }
        mark[N] = 0;
        size_t nd = 0;
        for (size_t g = 0; g < N; g++)
            nd += mark[g];
        size_t nb = m->blocks[wi->block].b.ndof;
        wi->dep = malloc((nd + 1) * sizeof(size_t));
        wi->grad = calloc(3 * nd + 1, sizeof(double));
        wi->pos_q = calloc(nb * nd + 1, sizeof(size_t));
        wi->pos_v = calloc(nb * nd + 1, sizeof(size_t));
        if (!wi->dep || !wi->grad || !wi->pos_q || !wi->pos_v) {
            free(mark);
            return RD_ENOMEM;
        }
        for (size_t g = 0; g < N; g++)
            if (mark[g]) {
                wi->dep[wi->ndep++] = g;
                mark[g] = 0;
            }
    }
    free(mark);
    return RD_OK;
}

static void check_unwired(rd_model *m, rd_diag *d, int *rc)
{
    for (size_t i = 0; i < m->nblocks; i++) {
        const rd_block *b = &m->blocks[i].b;
        for (size_t j = 0; j < b->ninputs; j++) {
            const rd_input_spec *in = &b->type->inputs[j];
            if (in->required && !b->wired[j]) {
                rd_node_error(d, m->nl->blocks[i].entry,
                              "block '%s' (%s): input '%s' is not wired and has no default; "
                              "wire it in signals: ([SOURCE, %s.%s])",
                              b->name, b->type->name, in->name, b->name, in->name);
                *rc = RD_EINVAL;
            }
        }
    }
}

int rd__wires_resolve(rd_model *m, rd_diag *d)
{
    const rd_netlist *nl = m->nl;
    int rc = RD_OK;
    if (nl->nwires) {
        m->wires = calloc(nl->nwires, sizeof(*m->wires));
        m->wire_scratch = calloc(3 * (m->ndof + 1), sizeof(double));
        if (!m->wires || !m->wire_scratch)
            return RD_ENOMEM;
    }
    for (size_t w = 0; w < nl->nwires; w++) {
        const rd_node *dst = nl->wires[w].dst;
        const char *dot = strchr(dst->text, '.');
        char bname[128];
        snprintf(bname, sizeof(bname), "%.*s", (int)(dot - dst->text), dst->text);
        int bi = rd_model_find_block(m, bname);
        if (bi < 0)
            continue; /* checked by the loader */
        const rd_block *b = &m->blocks[bi].b;
        size_t j = 0;
        while (j < b->ninputs && strcmp(b->type->inputs[j].name, dot + 1) != 0)
            j++;
        if (j == b->ninputs)
            continue;
        rd_wire *wi = &m->wires[m->nwires];
        wi->block = bi, wi->input = j, wi->at = dst;
        if (parse_source(m, nl->wires[w].src, &wi->src, d) != RD_OK) {
            rc = RD_EINVAL;
            continue;
        }
        m->nwires++;
    }
    check_unwired(m, d, &rc);
    if (rc == RD_OK)
        rc = order_wires(m, d);
    if (rc == RD_OK)
        rc = make_deps(m);
    return rc;
}

void rd__wires_free(rd_model *m)
{
    for (size_t w = 0; w < m->nwires; w++) {
        free(m->wires[w].dep);
        free(m->wires[w].grad);
        free(m->wires[w].pos_q);
        free(m->wires[w].pos_v);
    }
    free(m->wires);
    free(m->wire_scratch);
    m->wires = NULL;
    m->wire_scratch = NULL;
    m->nwires = 0;
}

/* ---- evaluation ---- */

static void gather(rd_mblock *mb, const double *q, const double *v, const double *a)
{
    for (size_t k = 0; k < mb->b.ndof; k++) {
        mb->q[k] = q[mb->map[k]];
        mb->v[k] = v[mb->map[k]];
        mb->a[k] = a[mb->map[k]];
    }
}

static int eval_source(rd_model *m, const rd_signal *s, const rd_ctx *c, const double *q,
                       const double *v, const double *a, double *out)
{
    switch (s->kind) {
    case RD_SIG_Q: *out = q[s->dof]; return 0;
    case RD_SIG_V: *out = v[s->dof]; return 0;
    case RD_SIG_TIME: *out = c->t; return 0;
    case RD_SIG_SPEED: *out = c->omega; return 0;
    case RD_SIG_PHASE: *out = fmod(c->phi, RD_TWO_PI); return 0;
    default: break;
    }
    rd_mblock *mb = &m->blocks[s->block];
    gather(mb, q, v, a);
    if (s->kind == RD_SIG_FORCE) {
        memset(mb->r, 0, mb->b.ndof * sizeof(double));
        int rc = mb->b.type->residual(&mb->b, c, mb->q, mb->v, mb->a, mb->r);
        *out = -mb->r[s->local];
        return rc;
    }
    double extra[64] = {0};
    if (count_outputs(mb->b.type) > 64 || !mb->b.type->output)
        return RD_EUNSUP;
    int rc = mb->b.type->output(&mb->b, c, mb->q, mb->v, mb->a, extra);
    *out = extra[s->local];
    return rc;
}

int rd__wires_fill(rd_model *m, const rd_ctx *c, const double *q, const double *v, const double *a)
{
    for (size_t w = 0; w < m->nwires; w++) {
        rd_wire *wi = &m->wires[w];
        double u = 0;
        int rc = eval_source(m, &wi->src, c, q, v, a, &u);
        if (rc != 0)
            return rc;
        m->blocks[wi->block].b.in[wi->input] = u;
    }
    return 0;
}

/* ---- derivatives ---- */

/* Central-difference step for an input of value u: as assemble.c's fd_step,
 * on the scale max(|u|, 1e-3). */
static double in_step(double u)
{
    return 1e-6 * (fabs(u) > 1e-3 ? fabs(u) : 1e-3);
}

/* dr/du of block mb (gathered) into J (ndof x ninputs). */
static int input_jacobian(rd_mblock *mb, const rd_ctx *c, double *J)
{
    rd_block *b = &mb->b;
    size_t n = b->ndof, ni = b->ninputs;
    memset(J, 0, n * ni * sizeof(double));
    if (b->type->input_jacobian)
        return b->type->input_jacobian(b, c, mb->q, mb->v, mb->a, J);
    double *rp = malloc((n + 1) * sizeof(double));
    if (!rp)
        return RD_ENOMEM;
    int rc = 0;
    for (size_t j = 0; j < ni && rc == 0; j++) {
        double u0 = b->in[j], h = in_step(u0);
        b->in[j] = u0 + h;
        memset(mb->r, 0, n * sizeof(double));
        rc = b->type->residual(b, c, mb->q, mb->v, mb->a, mb->r);
        memcpy(rp, mb->r, n * sizeof(double));
        b->in[j] = u0 - h;
        memset(mb->r, 0, n * sizeof(double));
        if (rc == 0)
            rc = b->type->residual(b, c, mb->q, mb->v, mb->a, mb->r);
        b->in[j] = u0;
        for (size_t k = 0; k < n && rc == 0; k++)
            J[k * ni + j] = (rp[k] - mb->r[k]) / (2 * h);
    }
    free(rp);
    return rc;
}

/* One central difference of output e in the variable *x. */
static int fd_output(rd_mblock *mb, const rd_ctx *c, size_t e, double *x, double h, double *der)
{
    double op[64], om[64], x0 = *x;
    *x = x0 + h;
    int rc = mb->b.type->output(&mb->b, c, mb->q, mb->v, mb->a, op);
    *x = x0 - h;
    if (rc == 0)
        rc = mb->b.type->output(&mb->b, c, mb->q, mb->v, mb->a, om);
    *x = x0;
    *der = (op[e] - om[e]) / (2 * h);
    return rc;
}

/* Row e of the output Jacobian of mb (gathered): D = [dq | dv | da] (3 ndof), Du (ninputs). */
static int output_row(rd_mblock *mb, const rd_ctx *c, size_t e, double *D, double *Du)
{
    rd_block *b = &mb->b;
    size_t n = b->ndof, ni = b->ninputs, no = count_outputs(b->type);
    memset(D, 0, 3 * n * sizeof(double));
    memset(Du, 0, (ni + 1) * sizeof(double));
    if (b->type->output_jacobian) {
        double *all = calloc(no * (3 * n + ni) + 1, sizeof(double));
        if (!all)
            return RD_ENOMEM;
        int rc = b->type->output_jacobian(b, c, mb->q, mb->v, mb->a, all, all + no * n,
                                          all + 2 * no * n, all + 3 * no * n);
        for (size_t k = 0; k < n; k++)
            for (int p = 0; p < 3; p++)
                D[p * n + k] = all[p * no * n + e * n + k];
        for (size_t j = 0; j < ni; j++)
            Du[j] = all[3 * no * n + e * ni + j];
        free(all);
        return rc;
    }
    if (no > 64)
        return RD_EUNSUP;
    static const double typ[3] = {1e-6, 1e-3, 1.0}; /* as assemble.c's fd_step */
    double *vars[3] = {mb->q, mb->v, mb->a};
    int rc = 0;
    for (int p = 0; p < 3 && rc == 0; p++)
        for (size_t k = 0; k < n && rc == 0; k++) {
            double x = vars[p][k], h = 1e-6 * (fabs(x) > typ[p] ? fabs(x) : typ[p]);
            rc = fd_output(mb, c, e, &vars[p][k], h, &D[p * n + k]);
        }
    for (size_t j = 0; j < ni && rc == 0; j++)
        rc = fd_output(mb, c, e, &b->in[j], in_step(b->in[j]), &Du[j]);
    return rc;
}

/* acc (3 (N + 1): q, v, a parts) += f * grad of wire v. */
static void acc_wire(rd_model *m, const rd_wire *wv, double f, double *acc)
{
    size_t N1 = m->ndof + 1;
    for (size_t k = 0; k < wv->ndep; k++)
        for (int p = 0; p < 3; p++)
            acc[p * N1 + wv->dep[k]] += f * wv->grad[3 * k + p];
}

/* The gradient of wire w's value (sources gathered from m->qbuf ...). */
static int wire_gradient(rd_model *m, const rd_ctx *c, rd_wire *wi)
{
    size_t N1 = m->ndof + 1;
    double *acc = m->wire_scratch;
    const rd_signal *s = &wi->src;
    int rc = 0;
    if (s->kind == RD_SIG_Q || s->kind == RD_SIG_V) {
        acc[(s->kind == RD_SIG_V ? N1 : 0) + s->dof] = 1.0;
    } else if (s->kind == RD_SIG_FORCE || s->kind == RD_SIG_EXTRA) {
        rd_mblock *sb = &m->blocks[s->block];
        size_t n = sb->b.ndof, ni = sb->b.ninputs;
        double *D = calloc(3 * n + ni + 1 + n * ni, sizeof(double));
        if (!D)
            return RD_ENOMEM;
        double *Du = D + 3 * n, *J = Du + ni + 1;
        gather(sb, m->qbuf, m->vbuf, m->abuf);
        if (s->kind == RD_SIG_FORCE) { /* u = -r_l */
            rc = rd__block_jacobian(sb, c);
            for (size_t k = 0; k < n && rc == 0; k++) {
                D[k] = -sb->K[s->local * n + k];
                D[n + k] = -sb->C[s->local * n + k];
                D[2 * n + k] = -sb->M[s->local * n + k];
            }
            if (rc == 0 && ni)
                rc = input_jacobian(sb, c, J);
            for (size_t j = 0; j < ni && rc == 0; j++)
                Du[j] = -J[s->local * ni + j];
        } else {
            rc = output_row(sb, c, s->local, D, Du);
        }
        for (size_t k = 0; k < n && rc == 0; k++)
            for (int p = 0; p < 3; p++)
                acc[p * N1 + sb->map[k]] += D[p * n + k];
        if (feeds_through(m, s))
            for (size_t j = 0; j < ni && rc == 0; j++) {
                size_t v = wire_into(m, s->block, j);
                if (v < m->nwires && Du[j] != 0.0)
                    acc_wire(m, &m->wires[v], Du[j], acc);
            }
        free(D);
    }
    for (size_t k = 0; k < wi->ndep; k++)
        for (int p = 0; p < 3; p++)
            wi->grad[3 * k + p] = acc[p * N1 + wi->dep[k]];
    memset(acc, 0, 3 * N1 * sizeof(double));
    return rc;
}

/* For each wire, in order: its gradient, then dr_B/du of its block B; call
 * put(wire, local row k, dep index, d/dq, d/dv, d/da). */
typedef void (*stamp_fn)(rd_model *m, const rd_wire *w, size_t k, size_t di, const double *g,
                         double drdu, void *user);

static int chain(rd_model *m, const rd_ctx *c, stamp_fn put, void *user)
{
    int rc = rd__wires_fill(m, c, m->qbuf, m->vbuf, m->abuf);
    for (size_t w = 0; w < m->nwires && rc == 0; w++) {
        rd_wire *wi = &m->wires[w];
        rc = wire_gradient(m, c, wi);
        if (rc != 0 || wi->ndep == 0)
            continue;
        rd_mblock *mb = &m->blocks[wi->block];
        size_t n = mb->b.ndof, ni = mb->b.ninputs;
        double *J = calloc(n * ni + 1, sizeof(double));
        if (!J)
            return RD_ENOMEM;
        gather(mb, m->qbuf, m->vbuf, m->abuf);
        rc = input_jacobian(mb, c, J);
        for (size_t k = 0; k < n && rc == 0; k++) {
            double f = J[k * ni + wi->input];
            if (f == 0.0 || mb->map[k] == m->ndof)
                continue;
            for (size_t di = 0; di < wi->ndep; di++)
                put(m, wi, k, di, &wi->grad[3 * di], f, user);
        }
        free(J);
    }
    return rc;
}

static void put_csc(rd_model *m, const rd_wire *w, size_t k, size_t di, const double *g, double f,
                    void *user)
{
    double cj = *(const double *)user;
    size_t p = k * w->ndep + di;
    m->jval[w->pos_q[p]] += f * g[0];
    m->jval[w->pos_v[p]] += f * (g[1] + cj * g[2]);
}

int rd__wires_jacobian(rd_model *m, const rd_ctx *c, double cj)
{
    if (m->nwires == 0)
        return 0;
    int rc = chain(m, c, put_csc, &cj);
    m->jval[m->nnz] = 0.0;
    return rc;
}

typedef struct dense_kcm {
    double *K, *C, *M;
} dense_kcm;

static void put_dense(rd_model *m, const rd_wire *w, size_t k, size_t di, const double *g, double f,
                      void *user)
{
    dense_kcm *t = user;
    size_t N = m->ndof, row = m->blocks[w->block].map[k], col = w->dep[di];
    t->K[row * N + col] += f * g[0];
    t->C[row * N + col] += f * g[1];
    t->M[row * N + col] += f * g[2];
}

int rd__wires_linearise(rd_model *m, const rd_ctx *c, double *K, double *C, double *M)
{
    if (m->nwires == 0)
        return 0;
    dense_kcm t = {K, C, M};
    return chain(m, c, put_dense, &t);
}
