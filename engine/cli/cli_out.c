/* cli_out.c - the command line's sinks (cli_out.h). */
#include "cli/cli_out.h"
#include "solvers/mpi_ranks.h"

#include <stdio.h>
#include <stdlib.h>

#include "cli/cli_progress.h"

static void to_stderr(void *ctx, const rd_diag_item *it)
{
    (void)ctx;
    char *s = rd_diag_text(it);
    if (s)
        fprintf(stderr, "%s\n", s);
    free(s);
}

rd_sink rd_cli_sink(void)
{
    return (rd_sink){to_stderr, NULL};
}

/* "rotordyn: TYPE 'NAME': STATUS (1.23 s, 456 steps, dense)", its results,
 * the reason of a failure and the files written. */
static void print_report(void *ctx, const rd_an_report *r)
{
    const rd_run_opts *o = ctx;
    if (o->quiet && r->status[0] != 'f')
        return;
    fprintf(stderr, "rotordyn: %s '%s': %s (%.2f s", r->type, r->name, r->status, r->wall_s);
    if (r->has_stats)
        fprintf(stderr, ", %ld steps, %s", r->stats.steps, r->stats.linear);
    fprintf(stderr, ")\n");
    for (size_t i = 0; i < r->nres; i++) {
        const rd_report_value *v = &r->res[i];
        if (v->is_str)
            fprintf(stderr, "    %s = %s\n", v->key, v->str);
        else
            fprintf(stderr, "    %s = %.6g %s\n", v->key, v->num, v->unit);
    }
    if (r->message && r->message[0])
        fprintf(stderr, "rotordyn: error: %s '%s': %s\n", r->type, r->name, r->message);
    for (size_t i = 0; i < r->nfiles; i++)
        fprintf(stderr, "    wrote %s\n", r->files[i].path);
}

int rd_cli_run(rd_run_opts *o)
{
    rd_cli_progress bar;
    rd_run_counts n = {0};
    o->sink = rd_cli_sink();
    o->progress = rd_cli_progress_sink(&bar, o->quiet ? RD_PROGRESS_QUIET : RD_PROGRESS_AUTO, NULL);
    o->on_report = print_report;
    o->report_ctx = o;
    o->counts = &n;
    int code = rd_run(o);
    o->counts = NULL;
    if (o->check_only && code == 0 && rd_ranks_rank() == 0)
        printf("%s: ok: %zu blocks, %zu nets, %zu DOFs (%zu unknowns), %zu analyses\n",
               o->netlist_path, n.nblocks, n.nnets, n.ndof, 2 * n.ndof, n.nanalyses);
    return code;
}
