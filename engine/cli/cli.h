/* cli.h - the rotordyn commands (netlist-schema §1).
 *
 * One table of commands, rd_cli_commands() (commands.c): main.c dispatches
 * `rotordyn COMMAND ARGS` to the command's main and prints `--help`,
 * `rotordyn COMMAND --help` and `rotordyn help COMMAND` from it, and
 * tools/gen_man.c turns it into the man page. To add a command: write
 * engine/cli/cmd_<name>.c with its main, declare the main below, and add its
 * help text and its line to the table in commands.c.
 */
#ifndef RD_CLI_H
#define RD_CLI_H

typedef struct rd_cli_command {
    const char *name;     /* `rotordyn NAME` */
    const char *synopsis; /* one line, "rotordyn NAME ARGS" */
    const char *help;     /* description, options, exit codes, examples (commands.c layout) */
    /* main - run the command; argv[0] is NAME, argv[argc] NULL. Returns the
     * process exit code: 0 success, 1 the run failed, 2 bad input. */
    int (*main)(int argc, char **argv);
} rd_cli_command;

/* rd_cli_commands - the table, ended by an entry with a NULL name (static;
 * never NULL). Its order is the order of `rotordyn --help` and the man page. */
const rd_cli_command *rd_cli_commands(void);

/* rd_cli_command_find - the command named name, or NULL. */
const rd_cli_command *rd_cli_command_find(const char *name);

/* The commands' mains (rd_cli_command.main). */
int rd_cmd_run(int argc, char **argv);      /* cmd_run.c */
int rd_cmd_check(int argc, char **argv);    /* cmd_run.c */
int rd_cmd_mrd(int argc, char **argv);      /* cmd_run.c */
int rd_cmd_blocks(int argc, char **argv);   /* cmd_blocks.c */
int rd_cmd_analyses(int argc, char **argv); /* cmd_analyses.c */
int rd_cmd_fit(int argc, char **argv);      /* cmd_fit.c */
int rd_cmd_plot(int argc, char **argv);     /* cmd_plot.c */
int rd_cmd_draw(int argc, char **argv);     /* cmd_draw.c */

#endif
