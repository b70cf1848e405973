/* main.c - the rotordyn command line: `rotordyn COMMAND ARGS`, dispatched
 * from the table of commands (cli.h, commands.c).
 * Exit codes: 0 success, 1 the run failed, 2 bad input (netlist-schema §1). */
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"

static int usage(FILE *fp)
{
    fprintf(fp, "usage: rotordyn COMMAND [ARGS]\n\ncommands:\n");
    for (const rd_cli_command *c = rd_cli_commands(); c->name; c++)
        fprintf(fp, "  %s\n", c->synopsis);
    fprintf(fp, "\n  rotordyn COMMAND --help   help on one command\n  rotordyn --version\n"
                "\nexit codes: 0 success, 1 run failed, 2 bad input\n");
    return fp == stderr ? 2 : 0;
}

static int unknown(const char *cmd)
{
    fprintf(stderr, "rotordyn: error: unknown command '%s'\n\n", cmd);
    return usage(stderr);
}

static int help_for(const char *cmd)
{
    const rd_cli_command *c = rd_cli_command_find(cmd);
    if (!c)
        return unknown(cmd);
    printf("usage: %s\n\n%s", c->synopsis, c->help);
    return 0;
}

static bool wants_help(int argc, char **argv)
{
    for (int i = 1; i < argc; i++)
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0)
            return true;
    return false;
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
    const rd_cli_command *c = rd_cli_command_find(cmd);
    return c ? c->main(argc - 1, argv + 1) : unknown(cmd);
}
