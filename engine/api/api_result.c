/* api_result.c - results of the embedding API (rd_api.h): the report, the
 * captured outputs, and their CSVs as tables of columns. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/summary.h"
#include "api/api_impl.h"
#include "io/csv.h"
#include "io/json.h"
#include "base/rd_status.h"
#include "base/rd_string.h"

rd_api_result *api_result_new(const char *name, const char *type)
{
    rd_api_result *r = calloc(1, sizeof(*r));
    if (r && rd_report_init(&r->rep, name, type) != RD_OK)
        rd_api_result_free(&r);
    return r;
}

/* Paths of in-memory outputs are written under "." ("./x.csv"): shown as "x.csv". */
static const char *shown_path(const char *path)
{
    return strncmp(path, "./", 2) == 0 ? path + 2 : path;
}

void api_result_capture(void *ctx, const char *path, const char *text, size_t len)
{
    rd_api_result *r = ctx;
    if (r->nfiles == r->capfiles) {
        size_t nc = r->capfiles ? 2 * r->capfiles : 8;
        api_file *nf = realloc(r->files, nc * sizeof(*nf));
        if (!nf)
            return; /* api_result_finish finds the file missing from the report */
        r->files = nf;
        r->capfiles = nc;
    }
    api_file f = {
        .path = rd_strdup(shown_path(path)), .text = rd_strdup_len(text, len), .len = len};
    if (!f.path || !f.text) {
        free(f.path);
        free(f.text);
        return;
    }
    r->files[r->nfiles++] = f;
}

static void table_free(api_table *t)
{
    for (size_t c = 0; c < t->ncols; c++) {
        free(t->cols ? t->cols[c] : NULL);
        free(t->units ? t->units[c] : NULL);
        free(t->data ? t->data[c] : NULL);
    }
    free(t->cols);
    free(t->units);
    free(t->data);
    free(t->numeric);
    rd_csv_free(&t->csv);
    free(t->name);
    memset(t, 0, sizeof(*t));
}

/* The CSV c as columns: names and units split from "name[unit]", values as
 * rd_csv_try_number reads them (the printed digits, nan and inf included). */
static int table_from_csv(api_table *t, const char *name, const rd_csv *c)
{
    size_t nr = c->nrows, nc = c->ncols;
    t->name = rd_strdup(name);
    t->cols = calloc(nc + 1, sizeof(char *));
    t->units = calloc(nc + 1, sizeof(char *));
    t->data = calloc(nc + 1, sizeof(double *));
    t->numeric = calloc(nc + 1, sizeof(bool));
    if (!t->name || !t->cols || !t->units || !t->data || !t->numeric)
        return RD_ENOMEM;
    t->ncols = nc;
    t->nrows = nr;
    for (size_t k = 0; k < nc; k++) {
        char n[256], u[64];
        rd_csv_split_unit(c->names[k], n, sizeof n, u, sizeof u);
        t->cols[k] = rd_strdup(n);
        t->units[k] = rd_strdup(u);
        t->data[k] = malloc((nr + 1) * sizeof(double));
        if (!t->cols[k] || !t->units[k] || !t->data[k])
            return RD_ENOMEM;
        t->numeric[k] = true;
        for (size_t i = 0; i < nr; i++) {
            if (!rd_csv_try_number(c, i, k, &t->data[k][i])) {
                t->data[k][i] = NAN;
                t->numeric[k] = false;
            }
        }
    }
    return RD_OK;
}

static bool is_csv(const char *path)
{
    size_t n = strlen(path);
    return n > 4 && strcmp(path + n - 4, ".csv") == 0;
}

/* File i of r as a table, when it is a CSV. */
static int add_table(rd_api_result *r, size_t i)
{
    if (!is_csv(r->files[i].path))
        return RD_OK;
    rd_csv c;
    rd_diag d;
    rd_diag_init(&d);
    int rc = rd_csv_parse(r->files[i].path, r->files[i].text, r->files[i].len, &c, &d);
    rd_diag_free(&d);
    if (rc != RD_OK) /* not a table: its text stays among the files */
        return rc == RD_ENOMEM ? rc : RD_OK;
    api_table *t = &r->tables[r->ntables++];
    t->csv = c; /* kept for the cells' text */
    return table_from_csv(t, r->files[i].path, &t->csv);
}

/* The tables in the report's order of files (its main CSV first, as
 * {{table:NAME}} of report.h takes it), then any other CSV written. */
static int make_tables(rd_api_result *r)
{
    r->tables = calloc(r->nfiles + 1, sizeof(*r->tables));
    bool *done = calloc(r->nfiles + 1, sizeof(bool));
    int rc = r->tables && done ? RD_OK : RD_ENOMEM;
    for (size_t k = 0; rc == RD_OK && k < r->rep.nfiles; k++)
        for (size_t i = 0; rc == RD_OK && i < r->nfiles; i++)
            if (!done[i] && strcmp(r->files[i].path, shown_path(r->rep.files[k].path)) == 0) {
                done[i] = true;
                rc = add_table(r, i);
            }
    for (size_t i = 0; rc == RD_OK && i < r->nfiles; i++)
        if (!done[i])
            rc = add_table(r, i);
    free(done);
    return rc;
}

static int make_json(rd_api_result *r)
{
    size_t len = 0;
    FILE *fp = open_memstream(&r->json, &len);
    if (!fp)
        return RD_ENOMEM;
    rd_json j;
    rd_json_init(&j, fp, 2);
    rd_json_report(&j, &r->rep);
    bool bad = ferror(fp) != 0;
    if (fclose(fp) != 0 || bad || !r->json)
        return RD_ENOMEM;
    return RD_OK;
}

int api_result_finish(rd_api_result *r)
{
    int rc = make_json(r);
    return rc == RD_OK ? make_tables(r) : rc;
}

void rd_api_result_free(rd_api_result **rp)
{
    if (!rp || !*rp)
        return;
    rd_api_result *r = *rp;
    rd_report_free(&r->rep);
    free(r->json);
    for (size_t i = 0; i < r->nfiles; i++) {
        free(r->files[i].path);
        free(r->files[i].text);
    }
    free(r->files);
    for (size_t i = 0; i < r->ntables; i++)
        table_free(&r->tables[i]);
    free(r->tables);
    free(r);
    *rp = NULL;
}

const char *rd_api_result_name(const rd_api_result *r)
{
    return r->rep.name;
}

const char *rd_api_result_type(const rd_api_result *r)
{
    return r->rep.type;
}

const char *rd_api_result_status(const rd_api_result *r)
{
    return r->rep.status;
}

const char *rd_api_result_message(const rd_api_result *r)
{
    return r->rep.message ? r->rep.message : "";
}

const char *rd_api_result_json(const rd_api_result *r)
{
    return r->json ? r->json : "{}";
}

size_t rd_api_result_nvalues(const rd_api_result *r)
{
    return r->rep.nres;
}

int rd_api_result_value(const rd_api_result *r, size_t i, const char **key, double *num,
                        const char **str, const char **unit)
{
    if (i >= r->rep.nres)
        return RD_EINVAL;
    const rd_report_value *v = &r->rep.res[i];
    if (key)
        *key = v->key;
    if (num)
        *num = v->is_str ? NAN : v->num;
    if (str)
        *str = v->is_str ? v->str : NULL;
    if (unit)
        *unit = v->unit ? v->unit : "";
    return RD_OK;
}

size_t rd_api_result_nfiles(const rd_api_result *r)
{
    return r->nfiles;
}

int rd_api_result_file(const rd_api_result *r, size_t i, const char **path, const char **text,
                       size_t *len)
{
    if (i >= r->nfiles)
        return RD_EINVAL;
    if (path)
        *path = r->files[i].path;
    if (text)
        *text = r->files[i].text;
    if (len)
        *len = r->files[i].len;
    return RD_OK;
}

size_t rd_api_result_ntables(const rd_api_result *r)
{
    return r->ntables;
}

static const api_table *table(const rd_api_result *r, size_t i)
{
    return i < r->ntables ? &r->tables[i] : NULL;
}

const char *rd_api_table_name(const rd_api_result *r, size_t i)
{
    return table(r, i) ? r->tables[i].name : NULL;
}

size_t rd_api_table_nrows(const rd_api_result *r, size_t i)
{
    return table(r, i) ? r->tables[i].nrows : 0;
}

size_t rd_api_table_ncols(const rd_api_result *r, size_t i)
{
    return table(r, i) ? r->tables[i].ncols : 0;
}

const char *rd_api_table_col_name(const rd_api_result *r, size_t i, size_t c)
{
    const api_table *t = table(r, i);
    return t && c < t->ncols ? t->cols[c] : NULL;
}

const char *rd_api_table_col_unit(const rd_api_result *r, size_t i, size_t c)
{
    const api_table *t = table(r, i);
    return t && c < t->ncols ? t->units[c] : NULL;
}

const double *rd_api_table_column(const rd_api_result *r, size_t i, size_t c)
{
    const api_table *t = table(r, i);
    return t && c < t->ncols ? t->data[c] : NULL;
}

bool rd_api_table_col_numeric(const rd_api_result *r, size_t i, size_t c)
{
    const api_table *t = table(r, i);
    return t && c < t->ncols && t->numeric[c];
}

const char *rd_api_table_cell(const rd_api_result *r, size_t i, size_t row, size_t c)
{
    const api_table *t = table(r, i);
    return t && c < t->ncols && row < t->nrows ? rd_csv_cell(&t->csv, row, c) : NULL;
}
