/* an_plot.c - figures for analysis results (plot.h does the drawing). */
#include <stdio.h>
#include <string.h>

#include "analyses/analysis.h"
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

void rd_an_plot(const rd_an_env *env, const rd_node *an, const char *csv, const char *kind,
                rd_an_report *rep)
{
    if (!env->plots || !wanted(an, kind))
        return;
    rd_plot_opts o;
    rd_plot_opts_default(&o);
    /* The netlist's file name and the analysis name: short enough for a plot title
     * (the netlist's `title:` is often a sentence). */
    char title[200];
    const char *base = strrchr(env->nl->path, '/');
    base = base ? base + 1 : env->nl->path;
    snprintf(title, sizeof(title), "%s: %s", base, rd_an_string(an, "name", kind));
    o.title = title;
    o.quiet = true;
    o.sink = env->sink;
    o.on_file = note_file;
    o.on_file_ctx = rep;
    int rc = rd_plot_result(csv, kind, &o);
    if (rc != RD_OK)
        rd_sink_emit(&env->sink, RD_SEV_WARNING, NULL, 0, 0, "no %s plot for %s: %s", kind, csv,
                     rd_strerror(rc));
}
