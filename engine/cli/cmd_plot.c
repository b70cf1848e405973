/* cmd_plot.c - `rotordyn plot RESULT.csv... [-o DIR] [--format png|svg|pdf]
 * [--units auto|mm|um|m] [--speed-units rad/s|rpm] [--kind KIND] [--title T]
 * [--x-range LO:HI] [--y-range LO:HI] [--columns A,B] [--log-x] [--log-y]
 * [--order] [--quiet]`
 * re-draws the figures of result CSVs (netlist-schema §1, §7).
 * Exit codes (schema §1): 0 success, 1 plotting failed (I/O, missing PLplot
 * device), 2 bad input (options, unreadable or malformed CSV, unknown kind).
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/cli.h"
#include "plot/plot.h"
#include "base/rd_status.h"
#include "cli/cli_out.h"

#define MAX_INPUTS 256

#define USAGE_WIDTH 80 /* columns of the kind list */

static void usage(FILE *fp)
{
    fprintf(fp, "usage: rotordyn plot RESULT.csv... [-o DIR] [--format png|svg|pdf]\n"
                "                     [--units auto|mm|um|m] [--speed-units rad/s|rpm]\n"
                "                     [--kind KIND] [--title TEXT] [--x-range LO:HI]\n"
                "                     [--y-range LO:HI] [--columns NAME,...] [--log-x] [--log-y]\n"
                "                     [--order] [--quiet]\n"
                "Draws the figures of result CSVs next to them (or into DIR). Ranges are in\n"
                "the axis's display unit; an empty bound (\":5\") stays from the data.\n");
    /* the names of the kind table, filled to USAGE_WIDTH columns */
    const char *head = "KIND (default: from the header):";
    fputs(head, fp);
    size_t col = strlen(head);
    for (const rd_plot_kind *k = rd_plot_kinds(); k->name; k++) {
        size_t n = strlen(k->name);
        if (col + 1 + n > USAGE_WIDTH) {
            fputs("\n ", fp);
            col = 1;
        }
        fprintf(fp, " %s", k->name);
        col += 1 + n;
    }
    fputc('\n', fp);
}

/* Value of option `name` given as "--name VALUE" or "--name=VALUE"; NULL when
 * argv[*i] is not this option. Sets *missing when the value is absent. */
static const char *opt_value(int argc, char **argv, int *i, const char *name, bool *missing)
{
    size_t n = strlen(name);
    if (strncmp(argv[*i], name, n) != 0)
        return NULL;
    if (argv[*i][n] == '=')
        return argv[*i] + n + 1;
    if (argv[*i][n] != '\0')
        return NULL;
    if (*i + 1 >= argc) {
        *missing = true;
        return NULL;
    }
    return argv[++*i];
}

typedef struct plot_args {
    rd_plot_opts opts;
    const char *kind;
    const char *inputs[MAX_INPUTS];
    int ninputs;
} plot_args;

/* "LO:HI" with either bound empty (kept NaN = from the data). */
static int parse_range(const char *opt, const char *v, double r[2])
{
    const char *colon = strchr(v, ':');
    char *end;
    if (!colon)
        goto bad;
    r[0] = r[1] = NAN;
    if (colon > v) {
        r[0] = strtod(v, &end);
        if (end != colon || !isfinite(r[0]))
            goto bad;
    }
    if (colon[1]) {
        r[1] = strtod(colon + 1, &end);
        if (*end || !isfinite(r[1]))
            goto bad;
    }
    if (isfinite(r[0]) && isfinite(r[1]) && !(r[1] > r[0]))
        goto bad;
    return RD_OK;
bad:
    fprintf(stderr, "rotordyn plot: error: %s '%s': expected LO:HI with LO < HI\n", opt, v);
    return RD_EINVAL;
}

static int parse_one(int argc, char **argv, int *i, plot_args *a)
{
    const char *v;
    bool miss = false;
    if ((v = opt_value(argc, argv, i, "-o", &miss)))
        a->opts.out_dir = v;
    else if ((v = opt_value(argc, argv, i, "--format", &miss))) {
        if (rd_plot_format_parse(v, &a->opts.format) != RD_OK) {
            fprintf(stderr, "rotordyn plot: error: --format '%s': expected png, svg or pdf\n", v);
            return RD_EINVAL;
        }
    } else if ((v = opt_value(argc, argv, i, "--units", &miss)))
        a->opts.length_unit = v;
    else if ((v = opt_value(argc, argv, i, "--speed-units", &miss)))
        a->opts.speed_unit = v;
    else if ((v = opt_value(argc, argv, i, "--kind", &miss)))
        a->kind = v;
    else if ((v = opt_value(argc, argv, i, "--title", &miss)))
        a->opts.title = v;
    else if ((v = opt_value(argc, argv, i, "--x-range", &miss)))
        return parse_range("--x-range", v, a->opts.x_range);
    else if ((v = opt_value(argc, argv, i, "--y-range", &miss)))
        return parse_range("--y-range", v, a->opts.y_range);
    else if ((v = opt_value(argc, argv, i, "--columns", &miss)))
        a->opts.columns = v;
    else if (miss) {
        fprintf(stderr, "rotordyn plot: error: %s needs a value\n", argv[*i]);
        return RD_EINVAL;
    } else if (strcmp(argv[*i], "--quiet") == 0 || strcmp(argv[*i], "-q") == 0)
        a->opts.quiet = true;
    else if (strcmp(argv[*i], "--log-x") == 0)
        a->opts.log_x = true;
    else if (strcmp(argv[*i], "--log-y") == 0)
        a->opts.log_y = true;
    else if (strcmp(argv[*i], "--order") == 0)
        a->opts.order_axis = true;
    else if (argv[*i][0] == '-' && argv[*i][1] != '\0') {
        fprintf(stderr, "rotordyn plot: error: unknown option '%s'\n", argv[*i]);
        return RD_EINVAL;
    } else if (a->ninputs < MAX_INPUTS)
        a->inputs[a->ninputs++] = argv[*i];
    return RD_OK;
}

static int check_args(const plot_args *a)
{
    const char *lu = a->opts.length_unit, *su = a->opts.speed_unit;
    if (lu && strcmp(lu, "auto") != 0 && strcmp(lu, "mm") != 0 && strcmp(lu, "um") != 0 &&
        strcmp(lu, "m") != 0) {
        fprintf(stderr, "rotordyn plot: error: --units '%s': expected auto, mm, um or m\n", lu);
        return RD_EINVAL;
    }
    if (strcmp(su, "rad/s") != 0 && strcmp(su, "rpm") != 0) {
        fprintf(stderr, "rotordyn plot: error: --speed-units '%s': expected rad/s or rpm\n", su);
        return RD_EINVAL;
    }
    if (a->kind && !rd_plot_kind_known(a->kind)) {
        fprintf(stderr, "rotordyn plot: error: unknown --kind '%s'\n", a->kind);
        return RD_EINVAL;
    }
    if (a->ninputs == 0) {
        fprintf(stderr, "rotordyn plot: error: no result CSV given\n");
        usage(stderr);
        return RD_EINVAL;
    }
    return RD_OK;
}

static int exit_code(int rc)
{
    return rc == RD_OK ? 0 : rc == RD_EINVAL ? 2 : 1;
}

int rd_cmd_plot(int argc, char **argv)
{
    plot_args a;
    memset(&a, 0, sizeof(a));
    rd_plot_opts_default(&a.opts);
    a.opts.sink = rd_cli_sink();
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
            usage(stdout);
            return 0;
        }
        if (parse_one(argc, argv, &i, &a) != RD_OK)
            return 2;
    }
    if (check_args(&a) != RD_OK)
        return 2;
    int worst = 0;
    for (int k = 0; k < a.ninputs; k++) {
        int code;
        if (access(a.inputs[k], R_OK) != 0) {
            fprintf(stderr, "rotordyn plot: error: cannot read '%s'\n", a.inputs[k]);
            code = 2;
        } else {
            code = exit_code(rd_plot_result(a.inputs[k], a.kind, &a.opts));
        }
        worst = code > worst ? code : worst;
    }
    return worst;
}
