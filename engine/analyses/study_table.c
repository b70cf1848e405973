/* study_table.c - a study's table, statistics and figures (study_table.h). */
#include "analyses/study_table.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/fileio.h"
#include "base/rd_status.h"
#include "base/rd_string.h"

double rd_study_percentile(const double *v, size_t n, double p)
{
    if (n == 0)
        return NAN;
    double h = (double)(n - 1) * p;
    size_t lo = (size_t)floor(h);
    if (lo + 1 >= n)
        return v[n - 1];
    return v[lo] + (h - (double)lo) * (v[lo + 1] - v[lo]);
}

/* The result columns: the keys of the first ok point's report. */
static const rd_an_report *first_ok(const rd_study_table *t)
{
    for (size_t i = 0; i < t->n; i++)
        if (t->out[i].state == RD_POINT_DONE && t->out[i].rep.status[0] == 'o')
            return &t->out[i].rep;
    return NULL;
}

static const rd_report_value *value_of(const rd_an_report *r, const char *key)
{
    for (size_t k = 0; k < r->nres; k++)
        if (strcmp(r->res[k].key, key) == 0)
            return &r->res[k];
    return NULL;
}

/* A text cell: commas and line breaks would break the CSV's columns. */
static void put_text(FILE *fp, const char *s)
{
    fputc(',', fp);
    for (; s && *s; s++)
        fputc(*s == ',' || *s == '\n' || *s == '\r' ? ' ' : *s, fp);
}

static int write_rows(const rd_study_table *t, const rd_an_report *cols)
{
    rd_afile f;
    int rc = rd_afile_open(&f, t->file, &t->env->sink);
    if (rc != RD_OK)
        return rc;
    fprintf(f.fp, "point");
    for (size_t j = 0; j < t->npar; j++)
        fprintf(f.fp, ",%s[%s]", t->par_names[j], t->par_units[j]);
    fprintf(f.fp, ",status");
    for (size_t k = 0; cols && k < cols->nres; k++)
        fprintf(f.fp, cols->res[k].is_str || !cols->res[k].unit[0] ? ",%s" : ",%s[%s]",
                cols->res[k].key, cols->res[k].unit);
    fprintf(f.fp, ",message\n");
    for (size_t i = 0; i < t->n; i++) {
        const rd_point_out *o = &t->out[i];
        if (o->state != RD_POINT_DONE && !o->partial)
            continue;
        fprintf(f.fp, "%zu", i);
        for (size_t j = 0; j < t->npar; j++)
            fprintf(f.fp, ",%.17g", t->x[i * t->npar + j]);
        fprintf(f.fp, ",%s", o->rep.status);
        for (size_t k = 0; cols && k < cols->nres; k++) {
            const rd_report_value *v = value_of(&o->rep, cols->res[k].key);
            if ((!v || o->rep.status[0] == 'f') && cols->res[k].is_str)
                fprintf(f.fp, ",");
            else if (!v || o->rep.status[0] == 'f') /* numeric columns stay numeric */
                fprintf(f.fp, ",nan");
            else if (v->is_str)
                put_text(f.fp, v->str);
            else
                fprintf(f.fp, ",%.17g", v->num);
        }
        put_text(f.fp, o->rep.message ? o->rep.message : "");
        fputc('\n', f.fp);
    }
    return rd_afile_commit(&f);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The statistics of every numeric result over the ok points. */
static int write_stats(const rd_study_table *t, const rd_an_report *cols, const char *path,
                       rd_an_report *rep)
{
    rd_afile f;
    int rc = rd_afile_open(&f, path, &t->env->sink);
    if (rc != RD_OK)
        return rc;
    fprintf(f.fp, "result,unit,n,mean,std,min,p05,p25,p50,p75,p95,max\n");
    double *v = malloc((t->n + 1) * sizeof(*v));
    if (!v) {
        rd_afile_abort(&f);
        return RD_ENOMEM;
    }
    for (size_t k = 0; cols && k < cols->nres; k++) {
        if (cols->res[k].is_str)
            continue;
        const char *key = cols->res[k].key, *unit = cols->res[k].unit;
        size_t m = 0;
        for (size_t i = 0; i < t->n; i++) {
            const rd_point_out *o = &t->out[i];
            const rd_report_value *x = o->state == RD_POINT_DONE && o->rep.status[0] == 'o'
                                           ? value_of(&o->rep, key)
                                           : NULL;
            if (x && !x->is_str && isfinite(x->num))
                v[m++] = x->num;
        }
        double mean = 0, ss = 0;
        for (size_t i = 0; i < m; i++)
            mean += v[i];
        mean = m ? mean / (double)m : NAN;
        for (size_t i = 0; i < m; i++)
            ss += (v[i] - mean) * (v[i] - mean);
        double sd = m > 1 ? sqrt(ss / (double)(m - 1)) : NAN;
        qsort(v, m, sizeof(*v), cmp_double);
        static const double ps[7] = {0, 0.05, 0.25, 0.5, 0.75, 0.95, 1};
        double q[7];
        for (int a = 0; a < 7; a++)
            q[a] = rd_study_percentile(v, m, ps[a]);
        fprintf(f.fp, "%s,%s,%zu,%.17g,%.17g", key, unit[0] ? unit : "1", m, mean, sd);
        for (int a = 0; a < 7; a++)
            fprintf(f.fp, ",%.17g", q[a]);
        fputc('\n', f.fp);
        static const char *const sfx[5] = {"mean", "std", "p05", "p50", "p95"};
        double sv[5] = {mean, sd, q[1], q[3], q[5]};
        for (int a = 0; a < 5; a++) {
            char *kk = rd_asprintf("%s.%s", key, sfx[a]);
            if (kk)
                rd_report_num(rep, kk, sv[a], unit);
            free(kk);
        }
    }
    free(v);
    return rd_afile_commit(&f);
}

int rd_study_write(const rd_study_table *t, rd_an_report *rep)
{
    const rd_an_report *cols = first_ok(t);
    size_t done = 0, failed = 0;
    for (size_t i = 0; i < t->n; i++)
        if (t->out[i].state == RD_POINT_DONE) {
            done++;
            failed += t->out[i].rep.status[0] == 'f';
        }
    rd_report_num(rep, "points_total", (double)t->n, "");
    rd_report_num(rep, "points_done", (double)done, "");
    rd_report_num(rep, "points_failed", (double)failed, "");
    if (failed) {
        const char *why = NULL;
        for (size_t i = 0; i < t->n && !why; i++)
            if (t->out[i].state == RD_POINT_DONE && t->out[i].rep.status[0] == 'f')
                why = t->out[i].rep.message;
        rd_report_warn(rep, &t->env->sink,
                       "%zu of %zu points failed (the table's status and message columns); "
                       "the first: %s",
                       failed, t->n, why ? why : "no message");
    }
    int rc = write_rows(t, cols);
    if (rc != RD_OK)
        return rc;
    rd_report_add_file(rep, t->file, "study");
    char *sp = rd_an_sibling(t->file, "_stats");
    rc = sp ? write_stats(t, cols, sp, rep) : RD_ENOMEM;
    if (rc == RD_OK)
        rd_report_add_file(rep, sp, "stats");
    free(sp);
    if (rc == RD_OK && cols)
        rd_an_plot(t->env, t->an, t->file, "study", rep);
    return rc;
}
