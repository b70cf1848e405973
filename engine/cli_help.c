/* cli_help.c - help texts of every subcommand (cli_help.h). */
#include <stddef.h>

#include "cli_help.h"

static const rd_cli_help table[] = {
    {"run", "rotordyn run NETLIST [-o DIR] [--analysis NAME]... [--set NAME=VALUE]... [--report TEMPLATE] [--no-plots] [--quiet]",
     "Run the analyses of a netlist (all, or the named ones in netlist order) and write their\n"
     "results, figures and DIR/summary.json (DIR defaults to out/).\n"
     "  -o DIR            output folder\n"
     "  --analysis NAME   run only this analysis (repeatable)\n"
     "  --set NAME=VALUE  set a top-level parameter, e.g. --set I=0.3A\n"
     "  --set BLOCK.PARAM=VALUE  set a block parameter, e.g. --set mrd_l.current=0.3A\n"
     "  --report TEMPLATE fill a Markdown template with the results into DIR/REPORT.md\n"
     "  --no-plots        skip figures\n"
     "  --quiet           no progress or summary on stderr\n"
     "Examples:\n"
     "  rotordyn run examples/linear/jeffcott.yaml -o out/jeffcott\n"
     "  rotordyn run examples/paper/rotor_mrd.yaml --set I=0.3A --analysis steady\n"},
    {"check", "rotordyn check NETLIST [--set NAME=VALUE]...",
     "Validate a netlist (syntax, units, parameters, connections, analyses) without running it;\n"
     "every error of the file is reported as file:line:col: error: ...\n"
     "Example:\n  rotordyn check examples/linear/paper_rotor_linear.yaml\n"},
    {"blocks", "rotordyn blocks [TYPE]",
     "List the block types, or document one: ports, parameters with units, defaults and allowed\n"
     "ranges, and signals.\nExample:\n  rotordyn blocks bearing.ball\n"},
    {"mrd", "rotordyn mrd NETLIST [-o DIR] [--set NAME=VALUE]... [--no-plots] [--quiet]",
     "Run only the `mrd` characterisation analyses of a netlist.\n"
     "Example:\n  rotordyn mrd examples/paper/mrd_characterisation.yaml -o out/mrd\n"},
    {"fit", "rotordyn fit SPEC [-o DIR] [--quiet]",
     "Fit MR-fluid parameters to measured data (Ceres Solver); writes a fluid file, fit_data.csv\n"
     "and fit_summary.json.\nExample:\n  rotordyn fit examples/fit/mrx336ag_rational.yaml -o out/fit\n"},
    {"plot", "rotordyn plot RESULT.csv [-o DIR] [--format png|svg|pdf] [--units mm|um|m] [--speed-units rad/s|rpm]",
     "Re-plot an existing result CSV without re-running; the kind of figure is inferred from the\n"
     "column header.\nExample:\n  rotordyn plot out/jeffcott/steady.csv --format svg\n"},
    {NULL, NULL, NULL},
};

const rd_cli_help *rd_cli_help_table(void)
{
    return table;
}
