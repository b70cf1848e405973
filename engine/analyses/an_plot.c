/* an_plot.c - figures for analysis results (plot.h does the drawing). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/analysis.h"
#include "analyses/rotor_draw.h"
#include "base/fileio.h"
#include "plot/plot.h"
#include "base/rd_status.h"

static void note_file(void *ctx, const char *path)
{
    rd_report_add_file(ctx, path, "figure");
}

/* `plots: all|none|[KINDS]` decides whether this kind of figure is drawn. */
static bool wanted(const rd_node *an, const char *kind)
{
    const rd_node *p = rd_node_get(an, "plots");
    if (!p)
        return true;
    if (p->kind == RD_NODE_SCALAR)
        return strcmp(p->text, "none") != 0;
    for (size_t i = 0; p->kind == RD_NODE_SEQ && i < p->n; i++)
        if (p->items[i]->kind == RD_NODE_SCALAR &&
            (strcmp(p->items[i]->text, kind) == 0 || strcmp(p->items[i]->text, "all") == 0))
            return true;
    return false;
}

/* The figure title's head: the netlist's `title:` up to its first " - ",
 * " (" or ", " when it is longer than a figure title can show (titles are
 * often a sentence: "Jeffcott rotor - disc at mid-span ..." -> "Jeffcott
 * rotor"), cut at len with "..."; the file name when there is no title. */
static void short_title(const rd_netlist *nl, char *out, size_t len)
{
    const char *t = nl->title, *base = strrchr(nl->path, '/');
    if (!t || !*t) {
        snprintf(out, len, "%s", base ? base + 1 : nl->path);
        return;
    }
    size_t n = strlen(t);
    if (n > 48) {
        static const char *const cuts[] = {" - ", " (", ", ", ": "};
        for (size_t k = 0; k < sizeof(cuts) / sizeof(cuts[0]); k++) {
            const char *c = strstr(t, cuts[k]);
            if (c && (size_t)(c - t) >= 8 && (size_t)(c - t) < n)
                n = (size_t)(c - t);
        }
    }
    if (n + 1 > len && len > 4)
        snprintf(out, len, "%.*s...", (int)(len - 4), t);
    else
        snprintf(out, len, "%.*s", (int)n, t);
}

void rd_an_plot(const rd_an_env *env, const rd_node *an, const char *csv, const char *kind,
                rd_an_report *rep)
{
    if (!env->plots || !wanted(an, kind))
        return;
    rd_plot_opts o;
    rd_plot_opts_default(&o);
    char title[200], head[96];
    short_title(env->nl, head, sizeof(head));
    snprintf(title, sizeof(title), "%s: %s", head, rd_an_string(an, "name", kind));
    o.title = title;
    o.quiet = true;
    o.sink = env->sink;
    o.on_file = note_file;
    o.on_file_ctx = rep;
    int rc = rd_plot_result(csv, kind, &o);
    /* a warning, kept in summary.json too: a missing or truncated figure is
     * never silent (issue 19 item 4) */
    if (rc != RD_OK)
        rd_report_warn(rep, &env->sink, "no %s plot for %s: %s", kind, csv, rd_strerror(rc));
}

/* The figure goes into the report; the geometry CSV stays beside it
 * unlisted (the HTML report would chart it as a result). */
static void note_figure(void *ctx, const char *path)
{
    rd_report_add_file(ctx, path, "geometry");
}

int rd_an_plot_geometry(const rd_an_env *env, rd_an_report *rep)
{
    rd_plot_opts o;
    rd_plot_opts_default(&o);
    char head[96];
    short_title(env->nl, head, sizeof(head));
    o.title = head;
    o.quiet = true;
    o.sink = env->sink;
    o.on_file = note_figure;
    o.on_file_ctx = rep;
    char *csv = rd_path_join(env->outdir, "rotor.csv");
    int rc = csv ? rd_rotor_draw(env->m, csv, &o, &env->sink) : RD_ENOMEM;
    if (rc != RD_OK)
        rd_sink_emit(&env->sink, RD_SEV_WARNING, NULL, 0, 0, "report: no rotor drawing: %s",
                     rd_strerror(rc));
    free(csv);
    return rc;
}
