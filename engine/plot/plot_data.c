/* plot_data.c - result tables for plotting: columns, display units, groups.
 *
 * Values stay SI in the table (schema §2); only the plotted copies are scaled
 * to the display units chosen in rd_plot_opts (mm/um/m, rpm or rad/s, MPa,
 * degrees for angles).
 */
#include "plot/plot_impl.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"

#define RD_PI 3.14159265358979323846

/* printable - at most 40 bytes of s with bytes outside printable ASCII as
 * \xHH (a non-UTF-8 cell must not reach the terminal raw). */
static const char *printable(const char *s, char out[168])
{
    size_t n = 0;
    for (size_t i = 0; s[i] && i < 40; i++) {
        unsigned char ch = (unsigned char)s[i];
        if (ch >= 0x20 && ch < 0x7f)
            out[n++] = (char)ch;
        else
            n += (size_t)snprintf(out + n, 5, "\\x%02X", ch);
    }
    out[n] = '\0';
    return out;
}

/* column_numeric - the column's cells as numbers into out; false when one is
 * not a number. A column of numbers with a bad cell (not of text labels: its
 * first cell is a number) is told with the cell's file:line:col, so that a
 * missing curve is never silent (issue 19 item 7). */
static bool column_numeric(const rd_csv *csv, size_t col, double *out, const rd_sink *sink)
{
    for (size_t r = 0; r < csv->nrows; r++)
        if (!rd_csv_try_number(csv, r, col, &out[r])) {
            char buf[168];
            if (r > 0)
                rd_sink_emit(sink, RD_SEV_WARNING, csv->path, csv->line[r],
                             csv->col[r * csv->ncols + col],
                             "column '%s': '%s' is not a number; the column is not plotted",
                             csv->names[col], printable(rd_csv_cell(csv, r, col), buf));
            return false;
        }
    return true;
}

int rd_plot_table_read(rd_plot_table *t, const char *path, const rd_sink *sink)
{
    rd_diag d;
    memset(t, 0, sizeof(*t));
    rd_diag_init(&d);
    int rc = rd_csv_read(path, &t->csv, &d);
    rd_sink_diag(sink, &d);
    rd_diag_free(&d);
    if (sink)
        t->sink = *sink;
    if (rc != RD_OK)
        return rc;
    t->ncol = t->csv.ncols;
    t->nrow = t->csv.nrows;
    t->col = calloc(t->ncol + 1, sizeof(*t->col));
    if (!t->col)
        goto nomem;
    for (size_t k = 0; k < t->ncol; k++) {
        rd_plot_col *c = &t->col[k];
        rd_csv_split_unit(t->csv.names[k], c->name, sizeof(c->name), c->unit, sizeof(c->unit));
        c->v = malloc((t->nrow + 1) * sizeof(double));
        if (!c->v)
            goto nomem;
        if (!column_numeric(&t->csv, k, c->v, sink)) {
            free(c->v);
            c->v = NULL;
        }
    }
    return RD_OK;
nomem:
    rd_plot_table_free(t);
    return RD_ENOMEM;
}

void rd_plot_table_msg(const rd_plot_table *t, rd_severity sev, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    rd_sink_vemit(&t->sink, sev, t->csv.path, 0, 0, fmt, ap);
    va_end(ap);
}

void rd_plot_table_free(rd_plot_table *t)
{
    if (t->col)
        for (size_t k = 0; k < t->ncol; k++)
            free(t->col[k].v);
    free(t->col);
    rd_csv_free(&t->csv);
    memset(t, 0, sizeof(*t));
}

int rd_plot_col_find(const rd_plot_table *t, const char *name)
{
    for (size_t k = 0; k < t->ncol; k++)
        if (strcmp(t->col[k].name, name) == 0)
            return (int)k;
    return -1;
}

int rd_plot_col_suffix(const rd_plot_table *t, const char *suffix, int from)
{
    size_t ls = strlen(suffix);
    for (size_t k = from < 0 ? 0 : (size_t)from; k < t->ncol; k++) {
        size_t ln = strlen(t->col[k].name);
        if (ln > ls && strcmp(t->col[k].name + ln - ls, suffix) == 0)
            return (int)k;
    }
    return -1;
}

int rd_plot_col_need(const rd_plot_table *t, const char *name)
{
    int k = rd_plot_col_find(t, name);
    if (k < 0) {
        rd_plot_table_msg(t, RD_SEV_ERROR, "no column '%s'", name);
        return -1;
    }
    if (!t->col[k].v) {
        /* Report the first bad cell at its line:col. */
        rd_diag d;
        rd_diag_init(&d);
        for (size_t r = 0; r < t->nrow; r++) {
            double v;
            if (rd_csv_number(&t->csv, r, (size_t)k, &v, &d) != RD_OK)
                break;
        }
        rd_sink_diag(&t->sink, &d);
        rd_diag_free(&d);
        return -1;
    }
    return k;
}

double rd_plot_disp_scale(const rd_plot_opts *o, const char *unit, double maxabs,
                          const char **shown)
{
    return rd_plot_unit_choose(o, unit, maxabs, shown);
}

double rd_plot_col_maxabs(const rd_plot_table *t, int col)
{
    return col >= 0 && t->col[col].v ? rd_plot_maxabs(t->col[col].v, t->nrow) : 0.0;
}

double rd_plot_cols_scale(const rd_plot_ctx *c, const int *cols, size_t n, const char **shown)
{
    double m = 0.0;
    for (size_t k = 0; k < n; k++)
        m = fmax(m, rd_plot_col_maxabs(c->t, cols[k]));
    return rd_plot_disp_scale(c->opts, n ? c->t->col[cols[0]].unit : "", m, shown);
}

void rd_plot_label(const rd_plot_ctx *c, int col, char *label)
{
    const rd_plot_col *pc = &c->t->col[col];
    const char *shown;
    rd_plot_disp_scale(c->opts, pc->unit, rd_plot_col_maxabs(c->t, col), &shown);
    if (*shown)
        snprintf(label, RD_PLOT_LABEL_MAX, "%s [%s]", pc->name, shown);
    else
        snprintf(label, RD_PLOT_LABEL_MAX, "%s", pc->name);
}

double *rd_plot_col_scaled(const rd_plot_ctx *c, int col, double s)
{
    const rd_plot_col *pc = &c->t->col[col];
    double *v = malloc((c->t->nrow + 1) * sizeof(double));
    if (!v)
        return NULL;
    for (size_t r = 0; r < c->t->nrow; r++)
        v[r] = pc->v ? pc->v[r] * s : NAN;
    return v;
}

double *rd_plot_col_disp(const rd_plot_ctx *c, int col, char *label)
{
    const char *shown;
    double s =
        rd_plot_disp_scale(c->opts, c->t->col[col].unit, rd_plot_col_maxabs(c->t, col), &shown);
    if (label)
        rd_plot_label(c, col, label);
    return rd_plot_col_scaled(c, col, s);
}

static bool listed(const char *list, const char *name)
{
    size_t n = strlen(name);
    for (const char *p = list; *p;) {
        size_t len = strcspn(p, ",");
        if (len == n && strncmp(p, name, n) == 0)
            return true;
        p += len;
        p += *p == ',';
    }
    return false;
}

int rd_plot_select_columns(rd_plot_table *t, const char *list)
{
    if (!list || !*list)
        return RD_OK;
    int rc = RD_OK;
    for (const char *p = list; *p;) {
        size_t len = strcspn(p, ",");
        bool found = false;
        for (size_t k = 0; k < t->ncol && !found; k++)
            found = strlen(t->col[k].name) == len && strncmp(t->col[k].name, p, len) == 0;
        if (!found) {
            rd_plot_table_msg(t, RD_SEV_ERROR, "--columns: no column '%.*s'", (int)len, p);
            rc = RD_EINVAL;
        }
        p += len;
        p += *p == ',';
    }
    for (size_t k = 0; k < t->ncol; k++)
        t->col[k].deselected = !listed(list, t->col[k].name);
    return rc;
}

/* Rows are equal when every key cell has the same text: result CSVs are
 * written with %.17g, so equal values print equally. */
static bool same_key(const rd_plot_table *t, const int *keys, size_t nk, size_t a, size_t b)
{
    for (size_t k = 0; k < nk; k++)
        if (strcmp(rd_csv_cell(&t->csv, a, (size_t)keys[k]),
                   rd_csv_cell(&t->csv, b, (size_t)keys[k])) != 0)
            return false;
    return true;
}

static int group_add(rd_plot_rows *g, size_t row, size_t cap)
{
    if (!g->row) {
        g->row = malloc(cap * sizeof(size_t));
        if (!g->row)
            return RD_ENOMEM;
    }
    g->row[g->n++] = row;
    return RD_OK;
}

int rd_plot_group(const rd_plot_table *t, const int *keys, size_t nkeys, rd_plot_rows **groups,
                  size_t *ngroups)
{
    rd_plot_rows *g = calloc(t->nrow + 1, sizeof(*g));
    size_t ng = 0;
    if (!g)
        return RD_ENOMEM;
    for (size_t r = 0; r < t->nrow; r++) {
        size_t k = 0;
        while (k < ng && !same_key(t, keys, nkeys, g[k].row[0], r))
            k++;
        if (k == ng)
            ng++;
        if (group_add(&g[k], r, t->nrow) != RD_OK) {
            rd_plot_rows_free(g, ng);
            return RD_ENOMEM;
        }
    }
    *groups = g;
    *ngroups = ng;
    return RD_OK;
}

void rd_plot_rows_free(rd_plot_rows *groups, size_t ngroups)
{
    if (!groups)
        return;
    for (size_t k = 0; k < ngroups; k++)
        free(groups[k].row);
    free(groups);
}

void rd_plot_gather(const double *v, const rd_plot_rows *rows, double *out)
{
    for (size_t i = 0; i < rows->n; i++)
        out[i] = v[rows->row[i]];
}

void rd_plot_group_label(const rd_plot_ctx *c, const int *keys, size_t nkeys, size_t row,
                         char *label, size_t len)
{
    size_t used = 0;
    label[0] = '\0';
    for (size_t k = 0; k < nkeys && used < len; k++) {
        const rd_plot_col *pc = &c->t->col[keys[k]];
        const char *shown;
        double s = rd_plot_disp_scale(c->opts, pc->unit, rd_plot_col_maxabs(c->t, keys[k]), &shown);
        int w;
        if (pc->v)
            w = snprintf(label + used, len - used, "%s%s = %.4g%s%s", k ? ", " : "", pc->name,
                         pc->v[row] * s, *shown ? " " : "", shown);
        else
            w = snprintf(label + used, len - used, "%s%s", k ? ", " : "",
                         rd_csv_cell(&c->t->csv, row, (size_t)keys[k]));
        if (w < 0)
            break;
        used += (size_t)w;
    }
}
