/* main.c - the rotordyn command line.
 * Exit codes: 0 success, 1 the run failed, 2 bad input (netlist-schema §1). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/analysis.h"
#include "blocks/blocks.h"
#include "netlist/block.h"
#include "cli/cli_help.h"
#include "base/rd_status.h"

int rd_cmd_fit(int argc, char **argv);
int rd_cmd_plot(int argc, char **argv);
int rd_cmd_blocks(int argc, char **argv);

static int usage(FILE *fp)
{
    fprintf(fp, "usage: rotordyn COMMAND [ARGS]\n\ncommands:\n");
    for (const rd_cli_help *h = rd_cli_help_table(); h->name; h++)
        fprintf(fp, "  %s\n", h->synopsis);
    fprintf(fp, "\n  rotordyn COMMAND --help   help on one command\n  rotordyn --version\n"
                "\nexit codes: 0 success, 1 run failed, 2 bad input\n");
    return fp == stderr ? 2 : 0;
}

static int help_for(const char *cmd)
{
    for (const rd_cli_help *h = rd_cli_help_table(); h->name; h++)
        if (strcmp(h->name, cmd) == 0) {
            printf("usage: %s\n\n%s", h->synopsis, h->text);
            return 0;
        }
    fprintf(stderr, "rotordyn: error: unknown command '%s'\n\n", cmd);
    return usage(stderr);
}

static bool wants_help(int argc, char **argv)
{
    for (int i = 1; i < argc; i++)
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0)
            return true;
    return false;
}

/* run / check / mrd share one option parser. */
static int cmd_run(int argc, char **argv, const char *mode)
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
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        bool has_next = i + 1 < argc;
        if (strcmp(a, "-o") == 0 && has_next)
            o.outdir = argv[++i];
        else if (strcmp(a, "--analysis") == 0 && has_next)
            only[o.nonly++] = argv[++i];
        else if (strcmp(a, "--set") == 0 && has_next) {
            char *eq = strchr(argv[++i], '=');
            if (!eq || eq == argv[i] || !eq[1]) {
                fprintf(stderr, "rotordyn: error: --set expects NAME=VALUE, got '%s'\n", argv[i]);
                goto out;
            }
            *eq = '\0';
            ov[o.nov].target = argv[i];
            ov[o.nov++].value = eq + 1;
        } else if (strcmp(a, "--report") == 0 && has_next)
            o.report = argv[++i];
        else if (strcmp(a, "--no-plots") == 0)
            o.no_plots = true;
        else if (strcmp(a, "--quiet") == 0 || strcmp(a, "-q") == 0)
            o.quiet = true;
        else if ((strcmp(a, "-o") == 0 || strcmp(a, "--analysis") == 0 || strcmp(a, "--set") == 0 ||
                  strcmp(a, "--report") == 0) &&
                 !has_next) {
            fprintf(stderr, "rotordyn: error: %s: %s needs a value (see rotordyn %s --help)\n",
                    mode, a, mode);
            goto out;
        } else if (a[0] == '-') {
            fprintf(stderr, "rotordyn: error: %s: unknown option '%s' (see rotordyn %s --help)\n",
                    mode, a, mode);
            goto out;
        } else if (!o.netlist_path)
            o.netlist_path = a;
        else {
            fprintf(stderr, "rotordyn: error: %s: one netlist expected, got also '%s'\n", mode, a);
            goto out;
        }
    }
    if (!o.netlist_path) {
        fprintf(stderr, "rotordyn: error: %s: missing NETLIST (see rotordyn %s --help)\n", mode,
                mode);
        goto out;
    }
    code = rd_run(&o);
out:
    free(ov);
    free(only);
    return code;
}

int main(int argc, char **argv)
{
    if (argc < 2)
        return usage(stderr);
    const char *cmd = argv[1];
    if (strcmp(cmd, "--version") == 0 || strcmp(cmd, "version") == 0) {
        printf("rotordyn %s\n", RD_VERSION);
        return 0;
    }
    if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 || strcmp(cmd, "help") == 0)
        return argc > 2 ? help_for(argv[2]) : usage(stdout);
    if (wants_help(argc - 1, argv + 1))
        return help_for(cmd);
    if (strcmp(cmd, "run") == 0 || strcmp(cmd, "check") == 0 || strcmp(cmd, "mrd") == 0)
        return cmd_run(argc - 1, argv + 1, cmd);
    if (strcmp(cmd, "blocks") == 0)
        return rd_cmd_blocks(argc - 1, argv + 1);
    if (strcmp(cmd, "fit") == 0)
        return rd_cmd_fit(argc - 1, argv + 1);
    if (strcmp(cmd, "plot") == 0)
        return rd_cmd_plot(argc - 1, argv + 1);
    fprintf(stderr, "rotordyn: error: unknown command '%s'\n\n", cmd);
    return usage(stderr);
}
