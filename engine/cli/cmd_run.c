/* cmd_run.c - `rotordyn run|check|mrd NETLIST [options]`: one option parser
 * for the three (netlist-schema §1); rd_run (analyses/analysis.h) does the
 * work with the built-in block types. */
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"

#include "analyses/analysis.h"
#include "blocks/blocks.h"
#include "cli/cli.h"
#include "cli/cli_out.h"
#include "solvers/mpi_ranks.h"

/* Whether argv[i] is an option that takes a value. */
static bool takes_value(const char *a)
{
    return strcmp(a, "-o") == 0 || strcmp(a, "--analysis") == 0 || strcmp(a, "--set") == 0 ||
           strcmp(a, "--report") == 0;
}

/* --set NAME=VALUE into ov (NAME and VALUE point into text, which is split). */
static int parse_set(char *text, rd_override *ov)
{
    char *eq = strchr(text, '=');
    if (!eq || eq == text || !eq[1]) {
        fprintf(stderr, "rotordyn: error: --set expects NAME=VALUE, got '%s'\n", text);
        return 2;
    }
    *eq = '\0';
    ov->target = text;
    ov->value = eq + 1;
    return 0;
}

/* One argument argv[*i] of `rotordyn mode` into o. Returns 0, or 2 after a message. */
static int parse_arg(int argc, char **argv, int *i, const char *mode, rd_run_opts *o,
                     rd_override *ov, const char **only)
{
    const char *a = argv[*i];
    bool has_next = *i + 1 < argc;
    if (takes_value(a) && !has_next) {
        fprintf(stderr, "rotordyn: error: %s: %s needs a value (see rotordyn %s --help)\n", mode, a,
                mode);
        return 2;
    }
    if (strcmp(a, "-o") == 0)
        o->outdir = argv[++*i];
    else if (strcmp(a, "--analysis") == 0)
        only[o->nonly++] = argv[++*i];
    else if (strcmp(a, "--set") == 0)
        return parse_set(argv[++*i], &ov[o->nov++]);
    else if (strcmp(a, "--report") == 0)
        o->report = argv[++*i];
    else if (strcmp(a, "--resume") == 0)
        o->resume = true;
    else if (strcmp(a, "--no-plots") == 0)
        o->no_plots = true;
    else if (strcmp(a, "--quiet") == 0 || strcmp(a, "-q") == 0)
        o->quiet = true;
    else if (a[0] == '-') {
        fprintf(stderr, "rotordyn: error: %s: unknown option '%s' (see rotordyn %s --help)\n", mode,
                a, mode);
        return 2;
    } else if (!o->netlist_path)
        o->netlist_path = a;
    else {
        fprintf(stderr, "rotordyn: error: %s: one netlist expected, got also '%s'\n", mode, a);
        return 2;
    }
    return 0;
}

/* run / check / mrd: the same options, mode = "run", "check" or "mrd". */
static int run_mode(int argc, char **argv, const char *mode)
{
    rd_run_opts o = {0};
    rd_override *ov = calloc((size_t)argc, sizeof(*ov));
    const char **only = calloc((size_t)argc, sizeof(*only));
    int code = 2;
    if (!ov || !only)
        goto out;
    o.ov = ov;
    o.only = only;
    o.types = rd_blocks_builtin();
    o.check_only = strcmp(mode, "check") == 0;
    o.only_type = strcmp(mode, "mrd") == 0 ? "mrd" : NULL;
    for (int i = 1; i < argc; i++)
        if (parse_arg(argc, argv, &i, mode, &o, ov, only) != 0)
            goto out;
    if (!o.netlist_path) {
        fprintf(stderr, "rotordyn: error: %s: missing NETLIST (see rotordyn %s --help)\n", mode,
                mode);
        goto out;
    }
    int mrc = rd_ranks_init();
    if (mrc != RD_OK) {
        fprintf(stderr, "rotordyn: error: %s: %s\n", mode,
                mrc == RD_EUNSUP ? "started by mpirun/srun as one of several processes, but this "
                                   "rotordyn was built without MPI (-DRD_MPI, docs/studies.md)"
                                 : "cannot join the MPI job (MPI_Init failed)");
        goto out;
    }
    code = rd_cli_run(&o);
    rd_ranks_finalize();
out:
    free(ov);
    free(only);
    return code;
}

int rd_cmd_run(int argc, char **argv)
{
    return run_mode(argc, argv, "run");
}

int rd_cmd_check(int argc, char **argv)
{
    return run_mode(argc, argv, "check");
}

int rd_cmd_mrd(int argc, char **argv)
{
    return run_mode(argc, argv, "mrd");
}
