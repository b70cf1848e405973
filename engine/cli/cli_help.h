/* cli_help.h - the command-line help texts (also turned into the man page). */
#ifndef RD_CLI_HELP_H
#define RD_CLI_HELP_H

typedef struct rd_cli_help {
    const char *name;     /* subcommand */
    const char *synopsis; /* one line */
    const char *text;     /* description, options, examples */
} rd_cli_help;

/* rd_cli_help_table - NULL-ended table of subcommand help texts. */
const rd_cli_help *rd_cli_help_table(void);

#endif
