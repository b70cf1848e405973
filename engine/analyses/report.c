/* report.c - Markdown report from a template (report.h). */
#include "analyses/report.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/fileio.h"
#include "base/rd_status.h"

static const rd_an_report *find(const rd_an_report *reps, size_t n, const char *name)
{
    for (size_t i = 0; i < n; i++)
        if (strcmp(reps[i].name, name) == 0)
            return &reps[i];
    return NULL;
}

/* Display conversions: factor from SI and the unit shown. */
static bool convert(const char *u, double *f, const char **shown)
{
    static const struct {
        const char *u;
        double f;
    } t[] = {{"mm", 1e3},   {"um", 1e6},  {"MPa", 1e-6},
             {"kPa", 1e-3}, {"kN", 1e-3}, {"rpm", 60.0 / (2 * 3.14159265358979323846)},
             {"%", 100}};
    for (size_t i = 0; i < sizeof(t) / sizeof(t[0]); i++)
        if (strcmp(u, t[i].u) == 0) {
            *f = t[i].f;
            *shown = t[i].u;
            return true;
        }
    return false;
}

static const char *rel_path(const char *path, const char *outdir)
{
    size_t n = strlen(outdir);
    if (strncmp(path, outdir, n) == 0 && path[n] == '/')
        return path + n + 1;
    return path;
}

static bool put_value(FILE *out, const rd_an_report *r, const char *key, const char *unit)
{
    if (strcmp(key, "status") == 0) {
        fputs(r->status, out);
        return true;
    }
    if (strcmp(key, "wall_s") == 0) {
        fprintf(out, "%.1f s", r->wall_s);
        return true;
    }
    for (size_t i = 0; i < r->nres; i++) {
        const rd_report_value *v = &r->res[i];
        if (strcmp(v->key, key) != 0)
            continue;
        if (v->is_str) {
            fputs(v->str, out);
            return true;
        }
        double f = 1;
        const char *shown = strcmp(v->unit, "1") == 0 ? "" : v->unit; /* dimensionless */
        if (unit && !convert(unit, &f, &shown))
            return false;
        fprintf(out, "%.4g%s%s", v->num * f, shown[0] ? " " : "", shown);
        return true;
    }
    return false;
}

static bool put_table(FILE *out, const rd_an_report *r)
{
    if (r->nfiles == 0)
        return false;
    char *text = rd_file_read(r->files[0].path, NULL);
    if (!text)
        return false;
    int row = 0;
    for (char *line = strtok(text, "\n"); line && row <= 60; line = strtok(NULL, "\n"), row++) {
        if (line[0] == '#')
            continue;
        fputs("| ", out);
        for (char *c = line; *c; c++)
            fputs(*c == ',' ? " | " : (char[2]){*c, 0}, out);
        fputs(" |\n", out);
        if (row == 0) {
            fputs("|", out);
            for (char *c = line; *c; c++)
                if (*c == ',')
                    fputs("---|", out);
            fputs("---|\n", out);
        }
    }
    free(text);
    return true;
}

static bool put_figure(FILE *out, const rd_an_report *r, const char *role, const char *outdir)
{
    for (size_t i = 0; i < r->nfiles; i++) {
        const char *base = strrchr(r->files[i].path, '/');
        base = base ? base + 1 : r->files[i].path;
        if (strcmp(r->files[i].role, role) == 0 || strstr(base, role)) {
            fputs(rel_path(r->files[i].path, outdir), out);
            return true;
        }
    }
    return false;
}

/* One placeholder body (between the braces); false when it cannot be filled. */
static bool fill(FILE *out, const char *body, const char *outdir, const rd_an_report *reps,
                 size_t n)
{
    char buf[256], *unit = NULL;
    snprintf(buf, sizeof(buf), "%s", body);
    if (strncmp(buf, "fig:", 4) == 0 || strncmp(buf, "table:", 6) == 0) {
        bool fig = buf[0] == 'f';
        char *name = buf + (fig ? 4 : 6), *role = strchr(name, ':');
        if (role)
            *role++ = '\0';
        const rd_an_report *r = find(reps, n, name);
        if (!r)
            return false;
        return fig ? (role && put_figure(out, r, role, outdir)) : put_table(out, r);
    }
    char *bar = strchr(buf, '|');
    if (bar) {
        *bar = '\0';
        unit = bar + 1;
    }
    char *dot = strchr(buf, '.');
    if (!dot)
        return false;
    *dot = '\0';
    const rd_an_report *r = find(reps, n, buf);
    return r && put_value(out, r, dot + 1, unit);
}

int rd_report_write(const char *tmpl, const char *outdir, const rd_an_report *reps, size_t n,
                    const rd_sink *sink)
{
    char *text = rd_file_read(tmpl, NULL);
    if (!text) {
        rd_sink_emit(sink, RD_SEV_ERROR, NULL, 0, 0, "cannot read report template '%s'", tmpl);
        return RD_EIO;
    }
    char *path = rd_path_join(outdir, "REPORT.md");
    rd_afile f;
    int rc = path ? rd_afile_open(&f, path, sink) : RD_ENOMEM;
    if (rc != RD_OK) {
        free(text);
        free(path);
        return rc;
    }
    char *p = text;
    const rd_an_report *geo = find(reps, n, "geometry");
    if (geo && geo->nfiles && !strstr(text, "{{fig:geometry:")) {
        /* every report shows the rotor: after the template's first line
         * unless the template places it ({{fig:geometry:rotor}}) */
        char *nl = strchr(text, '\n');
        size_t head = nl ? (size_t)(nl - text) + 1 : strlen(text);
        fwrite(text, 1, head, f.fp);
        fprintf(f.fp, "\n![The rotor: shaft sections, discs, supports and node numbers](%s)\n",
                rel_path(geo->files[0].path, outdir));
        p = text + head;
    }
    while (*p) {
        char *open = strstr(p, "{{"), *close = open ? strstr(open + 2, "}}") : NULL;
        if (!open || !close) {
            fputs(p, f.fp);
            break;
        }
        fwrite(p, 1, (size_t)(open - p), f.fp);
        char body[256];
        size_t len = (size_t)(close - open - 2);
        snprintf(body, sizeof(body), "%.*s", (int)(len < 255 ? len : 255), open + 2);
        if (!fill(f.fp, body, outdir, reps, n)) {
            rd_sink_emit(sink, RD_SEV_WARNING, NULL, 0, 0, "report: cannot fill {{%s}}", body);
            fprintf(f.fp, "{{%s}}", body);
        }
        p = close + 2;
    }
    rc = rd_afile_commit(&f);
    if (rc == RD_OK)
        rd_sink_emit(sink, RD_SEV_INFO, NULL, 0, 0, "report in %s", path);
    free(text);
    free(path);
    return rc;
}
