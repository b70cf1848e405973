/* cmd_draw.c - `rotordyn draw NETLIST [-o FILE] [--units U] [--title TEXT]
 * [--quiet]`: the rotor drawn to scale from its netlist (shaft sections,
 * discs, bearings, springs, dampers, masses, node numbers), with the geometry
 * table FILE.csv beside the figure (netlist-schema §1, §9; rotor_draw.h).
 * Exit codes: 0 drawn, 1 drawing failed (I/O, PLplot device), 2 bad input. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/analysis.h"
#include "analyses/rotor_draw.h"
#include "base/rd_status.h"
#include "blocks/blocks.h"
#include "cli/cli.h"
#include "cli/cli_out.h"
#include "model/model.h"

typedef struct draw_args {
    const char *netlist, *out, *title;
    rd_plot_opts po;
} draw_args;

static int bad(const char *fmt, const char *arg)
{
    fprintf(stderr, "rotordyn: error: draw: ");
    fprintf(stderr, fmt, arg);
    fprintf(stderr, " (see rotordyn draw --help)\n");
    return 2;
}

/* The format from FILE's extension (png when it has none of the three). */
static int format_of(const char *path, rd_plot_format *fmt)
{
    const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
    if (!dot || (slash && dot < slash))
        return RD_EINVAL;
    return rd_plot_format_parse(dot + 1, fmt);
}

static int parse(int argc, char **argv, draw_args *a)
{
    rd_plot_opts_default(&a->po);
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i];
        bool val = strcmp(o, "-o") == 0 || strcmp(o, "--units") == 0 || strcmp(o, "--title") == 0;
        if (val && i + 1 >= argc)
            return bad("%s needs a value", o);
        if (strcmp(o, "-o") == 0)
            a->out = argv[++i];
        else if (strcmp(o, "--units") == 0)
            a->po.length_unit = argv[++i];
        else if (strcmp(o, "--title") == 0)
            a->title = argv[++i];
        else if (strcmp(o, "-q") == 0 || strcmp(o, "--quiet") == 0)
            a->po.quiet = true;
        else if (o[0] == '-' && o[1])
            return bad("unknown option '%s'", o);
        else if (a->netlist)
            return bad("one NETLIST only, got also '%s'", o);
        else
            a->netlist = o;
    }
    if (!a->netlist)
        return bad("%s", "no NETLIST");
    const char *u = a->po.length_unit;
    if (u && strcmp(u, "auto") && strcmp(u, "mm") && strcmp(u, "um") && strcmp(u, "m"))
        return bad("--units: '%s' is not auto, mm, um or m", u);
    if (!a->out)
        a->out = "out/rotor.png";
    if (format_of(a->out, &a->po.format) != RD_OK)
        return bad("-o '%s': the file name ends in .png, .svg or .pdf", a->out);
    return 0;
}

/* FILE with its extension replaced by .csv (malloc'ed). */
static char *csv_path(const char *out)
{
    const char *dot = strrchr(out, '.');
    size_t n = (size_t)(dot - out);
    char *p = malloc(n + 5);
    if (p)
        snprintf(p, n + 5, "%.*s.csv", (int)n, out);
    return p;
}

int rd_cmd_draw(int argc, char **argv)
{
    draw_args a = {0};
    int code = parse(argc, argv, &a);
    if (code)
        return code;
    rd_diag d;
    rd_diag_init(&d);
    rd_sink sink = rd_cli_sink();
    rd_netlist *nl =
        rd_netlist_load(a.netlist, rd_blocks_builtin(), rd_analysis_names(), NULL, 0, &d);
    rd_model *m = nl ? rd_model_build(nl, &d) : NULL; /* takes nl */
    rd_sink_diag(&sink, &d);
    rd_diag_free(&d);
    if (!m)
        return 2;
    a.po.sink = sink;
    /* the netlist's title up to a " - " when it is a sentence (as the analyses' figures) */
    char title[96];
    const char *t = m->nl->title && *m->nl->title ? m->nl->title : a.netlist;
    const char *cut = strlen(t) > 48 ? strstr(t, " - ") : NULL;
    snprintf(title, sizeof(title), "%.*s", cut ? (int)(cut - t) : 95, t);
    a.po.title = a.title ? a.title : title;
    char *csv = csv_path(a.out);
    int rc = csv ? rd_rotor_draw(m, csv, &a.po, &sink) : RD_ENOMEM;
    code = rc == RD_OK ? 0 : rc == RD_EINVAL ? 2 : 1;
    if (rc == RD_OK && !a.po.quiet)
        fprintf(stderr, "geometry in %s\n", csv);
    free(csv);
    rd_model_free(&m);
    return code;
}
