/* source_table.c - `source.table`: a piecewise-linear signal of time or of
 * spin speed (netlist-schema §9, signal blocks).
 *
 * out = y(x) by linear interpolation between the points (x_k, y_k), x
 * strictly increasing, held at y_0 below x_0 and at y_n above x_n; x is the
 * time t (`of: time`) or the speed omega (`of: speed`) of the prescribed
 * spin. Points inline (`points: [[x, y], ...]`, x a quantity in s or rad/s) or
 * from a CSV file (`file: PATH`, relative to the netlist: first column x in
 * SI, second y, e.g. the `speed[rad/s],current[A]` a current_schedule writes).
 * No state and no input: its value depends on the context only.
 */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "netlist/block.h"
#include "blocks/blocks.h"
#include "io/csv.h"
#include "base/rd_status.h"

typedef struct src_table {
    int of_speed; /* 0: time, 1: speed */
    size_t n;
    double *x, *y; /* owned */
} src_table;

static const rd_param_spec params[] = {
    RD_PARAM_CUSTOM_SPEC(.name = "of", .unit = "", .doc = "time or speed: what x is [time]"),
    RD_PARAM_CUSTOM_SPEC(.name = "points", .unit = "",
                         .doc = "[[x, y], ...]: x in s or rad/s (quantities), y plain SI"),
    RD_PARAM_CUSTOM_SPEC(.name = "file", .unit = "",
                         .doc = "CSV of x[SI],y[SI] instead of points (relative to the netlist)"),
    {NULL}};

static const rd_signal_spec signals[] = {{"out", "1", "y(x), piecewise linear"}, {NULL}};

int rd_source_table_set(rd_block *b, const double *x, const double *y, size_t n)
{
    src_table *s = b->inst;
    for (size_t k = 1; k < n; k++)
        if (!(x[k] > x[k - 1]))
            return RD_EINVAL;
    double *nx = malloc((n + 1) * sizeof(double)), *ny = malloc((n + 1) * sizeof(double));
    if (!nx || !ny || n == 0) {
        free(nx);
        free(ny);
        return n == 0 ? RD_EINVAL : RD_ENOMEM;
    }
    memcpy(nx, x, n * sizeof(double));
    memcpy(ny, y, n * sizeof(double));
    free(s->x);
    free(s->y);
    s->x = nx, s->y = ny, s->n = n;
    return RD_OK;
}

static size_t table_get(const rd_block *b, const double **x, const double **y, bool *of_speed)
{
    const src_table *s = b->inst;
    *x = s->x;
    *y = s->y;
    *of_speed = s->of_speed != 0;
    return s->n;
}

static int from_points(rd_block *b, const rd_node *pts, rd_diag *d)
{
    src_table *s = b->inst;
    if (pts->kind != RD_NODE_SEQ || pts->n == 0) {
        rd_node_error(d, pts, "%s.points: expected a list of [x, y] pairs", b->name);
        return RD_EINVAL;
    }
    double *x = calloc(pts->n, sizeof(double)), *y = calloc(pts->n, sizeof(double));
    int rc = x && y ? RD_OK : RD_ENOMEM;
    for (size_t k = 0; k < pts->n && rc != RD_ENOMEM; k++) {
        const rd_node *p = pts->items[k];
        if (p->kind != RD_NODE_SEQ || p->n != 2) {
            rd_node_error(d, p, "%s.points: expected [x, y]", b->name);
            rc = RD_EINVAL;
            continue;
        }
        rd_dim dx = s->of_speed ? RD_ANG_SPEED : RD_TIME;
        if (rd_netlist_quantity_named(b->nl, p->items[0], "x", dx, &x[k], NULL, d) != RD_OK ||
            rd_netlist_quantity_named(b->nl, p->items[1], "y", RD_DIMLESS, &y[k], NULL, d) != RD_OK)
            rc = RD_EINVAL;
        else if (k > 0 && !(x[k] > x[k - 1])) {
            rd_node_error(d, p, "%s.points: x must increase strictly", b->name);
            rc = RD_EINVAL;
        }
    }
    if (rc == RD_OK)
        rc = rd_source_table_set(b, x, y, pts->n);
    free(x);
    free(y);
    return rc;
}

static int from_file(rd_block *b, const rd_node *fn, rd_diag *d)
{
    if (fn->kind != RD_NODE_SCALAR || !fn->text[0]) {
        rd_node_error(d, fn, "%s.file: expected a file name", b->name);
        return RD_EINVAL;
    }
    char *path = rd_netlist_path(b->nl, fn->text);
    if (!path)
        return RD_ENOMEM;
    rd_csv c = {0};
    size_t e0 = d->nerrors;
    int rc = rd_csv_read(path, &c, d);
    double *x = NULL, *y = NULL;
    if (rc == RD_OK && (c.ncols < 2 || c.nrows == 0)) {
        rd_node_error(d, fn, "%s.file: '%s' needs two columns x,y and at least one row", b->name,
                      path);
        rc = RD_EINVAL;
    }
    if (rc == RD_OK) {
        x = calloc(c.nrows, sizeof(double)), y = calloc(c.nrows, sizeof(double));
        rc = x && y ? RD_OK : RD_ENOMEM;
    }
    if (rc == RD_OK && (rd_csv_column(&c, 0, x, d) != RD_OK || rd_csv_column(&c, 1, y, d) != RD_OK))
        rc = RD_EINVAL;
    if (rc == RD_OK && rd_source_table_set(b, x, y, c.nrows) != RD_OK) {
        rd_node_error(d, fn, "%s.file: '%s': x must increase strictly", b->name, path);
        rc = RD_EINVAL;
    }
    if (rc != RD_OK && d->nerrors == e0)
        rd_node_error(d, fn, "%s.file: cannot read '%s'", b->name, path);
    rd_csv_free(&c);
    free(x);
    free(y);
    free(path);
    return rc;
}

static int setup(rd_block *b, const rd_node *pn, rd_diag *d)
{
    src_table *s = b->inst;
    const rd_node *of = rd_node_get(pn, "of"), *pts = rd_node_get(pn, "points");
    const rd_node *file = rd_node_get(pn, "file");
    if (of && (of->kind != RD_NODE_SCALAR ||
               (strcmp(of->text, "time") != 0 && strcmp(of->text, "speed") != 0))) {
        rd_node_error(d, of, "%s.of: expected time or speed", b->name);
        return RD_EINVAL;
    }
    s->of_speed = of && strcmp(of->text, "speed") == 0;
    if (!pts == !file) {
        rd_node_error(d, pn, "%s: give either points or file", b->name);
        return RD_EINVAL;
    }
    return pts ? from_points(b, pts, d) : from_file(b, file, d);
}

static void destroy(rd_block *b)
{
    src_table *s = b->inst;
    free(s->x);
    free(s->y);
    s->x = s->y = NULL;
}

double rd_source_table_eval(const rd_block *b, double x)
{
    const src_table *s = b->inst;
    if (x <= s->x[0])
        return s->y[0];
    if (x >= s->x[s->n - 1])
        return s->y[s->n - 1];
    size_t lo = 0, hi = s->n - 1; /* x[lo] < x < x[hi] */
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (s->x[mid] <= x)
            lo = mid;
        else
            hi = mid;
    }
    double w = (x - s->x[lo]) / (s->x[hi] - s->x[lo]);
    return s->y[lo] + w * (s->y[hi] - s->y[lo]);
}

static int residual(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *r)
{
    (void)b, (void)c, (void)q, (void)v, (void)a, (void)r;
    return 0;
}

static int output(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                  const double *a, double *out)
{
    const src_table *s = b->inst;
    (void)q, (void)v, (void)a;
    out[0] = rd_source_table_eval(b, s->of_speed ? c->omega : c->t);
    return 0;
}

static int output_jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                           const double *a, double *Dq, double *Dv, double *Da, double *Du)
{
    (void)b, (void)c, (void)q, (void)v, (void)a, (void)Dq, (void)Dv, (void)Da, (void)Du;
    return 0;
}

const rd_block_type rd_block_source_table = {
    .abi = RD_BLOCK_ABI,
    .name = "source.table",
    .doc = "Signal source: piecewise-linear y of time or spin speed (of: time|speed) from "
           "points: [[x, y], ...] or file: CSV x,y (held constant outside the table).",
    .params = params,
    .ports = (const rd_port_spec[]){{NULL}},
    .signals = signals,
    .inst_size = sizeof(src_table),
    .setup = setup,
    .residual = residual,
    .output = output,
    .destroy = destroy,
    .output_jacobian = output_jacobian,
    .table_get = table_get,
    .table_set = rd_source_table_set,
};
