/* commands.c - the table of rotordyn commands (cli.h): name, synopsis, help
 * text and main of each. `rotordyn COMMAND --help` prints the synopsis and the
 * help text, and tools/gen_man.c turns them into the man page.
 *
 * The texts follow a small layout convention that gen_man.c relies on:
 *   - a line at column 0 ending in ':' is a section heading ("Options:",
 *     "Exit codes:", "Output:", "Examples:");
 *   - an item of a section is "  TERM  description": two spaces, the term,
 *     at least two spaces, the description; a line indented by four or more
 *     spaces continues the previous item;
 *   - the indented lines of "Examples:" are commands, shown verbatim;
 *   - other lines are running text; an empty line ends a paragraph.
 * Keep the lines under about 92 characters (80-column terminals wrap the
 * rare longer ones). The contract is netlist-schema §1; docs/cli.md is the
 * long form of the same texts. The list of `--kind` values is the table of
 * plot kinds (engine/plot/plot_registry.c; tests/test_cli.c checks it). */
#include <stddef.h>
#include <string.h>

#include "cli/cli.h"

static const char run_text[] =
    "Run the analyses of NETLIST (all of them, or those named by --analysis, in netlist\n"
    "order) and write their result CSVs, figures (PNG) and DIR/summary.json. Errors in the\n"
    "netlist are all reported before anything runs (as `rotordyn check` does).\n"
    "\n"
    "Options:\n"
    "  -o DIR                   output folder [out]; created as needed\n"
    "  --analysis NAME          run only this analysis (repeatable); an unknown name is an\n"
    "                           error with a did-you-mean suggestion\n"
    "  --set NAME=VALUE         override a top-level parameter, e.g. --set I=0.3A or\n"
    "                           --set 'speed=600 rad/s'; every $NAME and like: follows it\n"
    "  --set BLOCK.PARAM=VALUE  override one block parameter, e.g. --set mrd_l.current=0.3A\n"
    "  --report TEMPLATE        fill the {{...}} placeholders of a Markdown template with the\n"
    "                           results and write DIR/REPORT.md\n"
    "  --no-plots               write no figures\n"
    "  --resume                 a study continues from its journal DIR/NAME.journal: the\n"
    "                           points recorded there are not run again\n"
    "  -q, --quiet              no progress and no per-analysis summary on stderr (warnings\n"
    "                           and errors are still printed)\n"
    "  -h, --help               this help\n"
    "\n"
    "Under MPI (`mpirun -n N rotordyn run ...`, or srun) the points of every parameter_sweep\n"
    "and study are shared out over the N processes; process 0 writes the files a run of\n"
    "one process writes (docs/studies.md).\n"
    "\n"
    "Progress goes to stderr: a redrawn bar on a terminal, otherwise a line at every 10 %\n"
    "(or every 5 s). Ctrl-C stops at a safe point: finished results are kept, the\n"
    "interrupted analysis is marked \"partial\" in summary.json; a second Ctrl-C ends at once.\n"
    "\n"
    "Exit codes:\n"
    "  0  every selected analysis finished (ok, or partial after Ctrl-C)\n"
    "  1  an analysis failed (solver failure, I/O error); the others still ran\n"
    "  2  bad input (netlist, option, unknown analysis); nothing was run\n"
    "\n"
    "Examples:\n"
    "  rotordyn run examples/linear/jeffcott.yaml -o out/jeffcott\n"
    "  rotordyn run examples/linear/jeffcott.yaml --set c=500N*s/m --set unb.mass=5kg\n"
    "  rotordyn run examples/paper/rotor_mrd.yaml --analysis steady --set I=0.3A\n"
    "  rotordyn run examples/paper/rotor_mrd.yaml -o out/paper \\\n"
    "      --report examples/paper/REPORT.template.md\n";

static const char check_text[] =
    "Validate NETLIST without running it: YAML syntax, units and dimensions, parameter\n"
    "values and ranges, block types, ports and connections, the solver settings and every\n"
    "analysis entry. Every error of the file is reported in one go, each as\n"
    "FILE:LINE:COL: error: MESSAGE (with notes pointing at related places); warnings do not\n"
    "fail the check. A valid netlist gives one line on stdout: blocks, nets, DOFs, analyses.\n"
    "\n"
    "Options:\n"
    "  --set NAME=VALUE         check with this override (as for run; also BLOCK.PARAM)\n"
    "  --analysis NAME          also check that an analysis of that name exists\n"
    "  -h, --help               this help\n"
    "\n"
    "Exit codes:\n"
    "  0  the netlist is valid\n"
    "  2  errors (on stderr)\n"
    "\n"
    "Examples:\n"
    "  rotordyn check examples/linear/paper_rotor_linear.yaml\n"
    "  rotordyn check examples/paper/rotor_mrd.yaml --set I=2A\n";

static const char blocks_text[] =
    "Without TYPE, list every block type with a one-line description. With TYPE, document\n"
    "that type: its equations in brief, its ports and their kinds (rotor4, ring2), every\n"
    "parameter with its unit, default (or `required`) and allowed range, and the signals\n"
    "it offers for `outputs:`.\n"
    "\n"
    "Exit codes:\n"
    "  0  listed\n"
    "  2  unknown TYPE (with a did-you-mean suggestion)\n"
    "\n"
    "Examples:\n"
    "  rotordyn blocks\n"
    "  rotordyn blocks bearing.ball\n";

static const char analyses_text[] =
    "Without TYPE, list every analysis type with a one-line description, then the bounds\n"
    "of every count key (a key whose value is a number of modes, samples, points or\n"
    "processes) and the types that read it. With TYPE, document that type: its keys and\n"
    "the bounds of its count keys. `rotordyn check` refuses a count outside its bounds at\n"
    "the value (docs/security.md lists these and every other limit).\n"
    "\n"
    "Exit codes:\n"
    "  0  listed\n"
    "  2  unknown TYPE (with a did-you-mean suggestion)\n"
    "\n"
    "Examples:\n"
    "  rotordyn analyses\n"
    "  rotordyn analyses periodic\n";

static const char mrd_text[] =
    "Run only the `mrd` analyses of NETLIST: the squeeze-film damper alone on a circular\n"
    "centred orbit (pressure, yield surfaces, forces, K_eq and C_eq against the current or\n"
    "the eccentricity ratio); nothing is integrated in time. Same options, outputs and exit\n"
    "codes as `rotordyn run`; --analysis picks among the mrd analyses.\n"
    "\n"
    "Options:\n"
    "  -o DIR                   output folder [out]\n"
    "  --analysis NAME          run only this mrd analysis (repeatable)\n"
    "  --set NAME=VALUE         override a parameter (also BLOCK.PARAM=VALUE)\n"
    "  --report TEMPLATE        write DIR/REPORT.md from a Markdown template\n"
    "  --no-plots               write no figures\n"
    "  -q, --quiet              no progress and no summary on stderr\n"
    "\n"
    "Exit codes:\n"
    "  0  success\n"
    "  1  an analysis failed\n"
    "  2  bad input; nothing was run\n"
    "\n"
    "Examples:\n"
    "  rotordyn mrd examples/paper/mrd_characterisation.yaml -o out/mrd\n"
    "  rotordyn mrd examples/paper/rotor_mrd.yaml --analysis mrd_current --no-plots\n";

static const char fit_text[] =
    "Fit MR-fluid parameters to measured data with Ceres Solver: a yield-stress law\n"
    "(rational, power, saturating) to tau_y against H (or against B through a B-H curve,\n"
    "or against the coil current), or a constitutive law (bilinear, Bingham) to flow\n"
    "curves, or both at once. SPEC is a fit spec (netlist-schema §6, docs/fitting.md); its\n"
    "data paths are relative to the spec's folder.\n"
    "\n"
    "Options:\n"
    "  -o DIR                   output folder [out/fit]\n"
    "  -q, --quiet              no fit report on stdout\n"
    "  -h, --help               this help\n"
    "\n"
    "Output:\n"
    "  FLUID.yaml               the fitted fluid file (the spec's file: [fluid.yaml]) when\n"
    "                           the fit determines a complete fluid\n"
    "  fit_data.csv             data, model and residual per point\n"
    "  fit_summary.json         cost, rms, max_residual, r2, termination, parameters with\n"
    "                           standard errors and units, correlation, unidentifiable\n"
    "  fit.log                  the solver's iteration log\n"
    "\n"
    "Exit codes:\n"
    "  0  the fit converged\n"
    "  1  the fit did not converge, or the outputs could not be written\n"
    "  2  bad spec or data (file:line:col: error: ...)\n"
    "\n"
    "Examples:\n"
    "  rotordyn fit examples/fit/mrx336ag_rational.yaml -o out/fit\n"
    "  rotordyn plot out/fit/fit_data.csv\n";

static const char plot_text[] =
    "Re-draw the figures of existing result CSVs without re-running. The kind of figure is\n"
    "inferred from the column header (or given by --kind); figures are written next to each\n"
    "CSV (BASE.png, then BASE_orbit_NODE.png, BASE_2.png, ...) or into DIR. Lengths are\n"
    "shown in mm, pressures in MPa and angles in degrees; the CSVs stay SI.\n"
    "\n"
    "Options:\n"
    "  -o DIR                   write the figures into DIR\n"
    "  --format FMT             png [default], svg or pdf\n"
    "  --units U                length unit of the axes: mm [default], um or m\n"
    "  --speed-units U          speed and frequency unit: rad/s [default] or rpm\n"
    "  --kind KIND              transient, spectrum, poincare, sweep, envelope, runup,\n"
    "                           waterfall, campbell, modal, modes, unbalance, mrd, midplane,\n"
    "                           field, yield_surface,\n"
    "                           parameter_sweep, study, fit, fit_compare, bifurcation,\n"
    "                           continuation, stability_map, deflection, shear_moment, frf,\n"
    "                           control_compare, rotor or critical_speed_map\n"
    "  --title TEXT             figure title\n"
    "  -q, --quiet              do not list the figures written\n"
    "  -h, --help               this help\n"
    "\n"
    "Exit codes:\n"
    "  0  every figure written\n"
    "  1  plotting failed (I/O error, PLplot device missing)\n"
    "  2  bad input (option, unreadable or malformed CSV, unknown kind)\n"
    "\n"
    "Examples:\n"
    "  rotordyn plot out/jeffcott/jeffcott.csv --format svg\n"
    "  rotordyn plot out/paper/rotor/steady.csv --units um --speed-units rpm -o figs\n";

static const char draw_text[] =
    "Draw the rotor of NETLIST to scale, without running anything: shaft sections with\n"
    "their outer and bore diameters, discs, and below the rotor the bearings, springs\n"
    "(squirrel cages), dampers, MR squeeze-film dampers and point masses between their\n"
    "nodes and ground, with the rotor's node numbers (0 at the smallest z). The same figure\n"
    "heads every report of `rotordyn run --report`. The geometry table FILE.csv is written\n"
    "beside the figure (one row per shape; `rotordyn plot FILE.csv` redraws it).\n"
    "\n"
    "Options:\n"
    "  -o FILE                  the figure [out/rotor.png]; .png, .svg or .pdf\n"
    "  --units U                length unit of both axes: auto [default], mm, um or m\n"
    "  --title TEXT             figure title [the netlist's title]\n"
    "  -q, --quiet              do not list the files written\n"
    "  -h, --help               this help\n"
    "\n"
    "Exit codes:\n"
    "  0  drawn\n"
    "  1  drawing failed (I/O error, PLplot device missing)\n"
    "  2  bad input (netlist, option), or nothing to draw\n"
    "\n"
    "Examples:\n"
    "  rotordyn draw examples/paper/rotor_mrd.yaml -o out/paper/rotor.png\n"
    "  rotordyn draw examples/linear/two_bearing_shaft.yaml -o shaft.svg --units m\n";

static const rd_cli_command table[] = {
    {"run",
     "rotordyn run NETLIST [-o DIR] [--analysis NAME]... [--set NAME=VALUE]... "
     "[--report TEMPLATE] [--no-plots] [--resume] [--quiet]",
     run_text, rd_cmd_run},
    {"check", "rotordyn check NETLIST [--set NAME=VALUE]... [--analysis NAME]...", check_text,
     rd_cmd_check},
    {"blocks", "rotordyn blocks [TYPE]", blocks_text, rd_cmd_blocks},
    {"analyses", "rotordyn analyses [TYPE]", analyses_text, rd_cmd_analyses},
    {"mrd",
     "rotordyn mrd NETLIST [-o DIR] [--analysis NAME]... [--set NAME=VALUE]... "
     "[--report TEMPLATE] [--no-plots] [--quiet]",
     mrd_text, rd_cmd_mrd},
    {"fit", "rotordyn fit SPEC [-o DIR] [--quiet]", fit_text, rd_cmd_fit},
    {"plot",
     "rotordyn plot RESULT.csv... [-o DIR] [--format png|svg|pdf] [--units mm|um|m] "
     "[--speed-units rad/s|rpm] [--kind KIND] [--title TEXT] [--quiet]",
     plot_text, rd_cmd_plot},
    {"draw", "rotordyn draw NETLIST [-o FILE] [--units auto|mm|um|m] [--title TEXT] [--quiet]",
     draw_text, rd_cmd_draw},
    {NULL, NULL, NULL, NULL} /* sentinel: keep last */
};

const rd_cli_command *rd_cli_commands(void)
{
    return table;
}

const rd_cli_command *rd_cli_command_find(const char *name)
{
    for (const rd_cli_command *c = table; name && c->name; c++)
        if (strcmp(c->name, name) == 0)
            return c;
    return NULL;
}
