/* gen_man.c - print the rotordyn(1) man page in roff (man macros), built from
 * the table of commands (engine/cli/cli.h: synopsis and help text of each), so
 * `--help` and the man page cannot drift apart.
 *
 *   rotordyn_gen_man [OUT]    write the page to OUT (atomically), or to stdout
 *
 * The help texts follow the layout convention described in engine/cli/commands.c
 * (headings ending in ':', "  TERM  description" items, verbatim examples);
 * this program maps headings to bold lines, items to .TP paragraphs and
 * examples to no-fill blocks. Everything else of the page (NAME, EXIT STATUS,
 * ENVIRONMENT, FILES, SEE ALSO) is below. Exit status 0, or 1 when OUT cannot
 * be written. */
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/cli_out.h"
#include "base/fileio.h"
#include "base/rd_status.h"

/* Write n bytes of s with roff escapes: backslash, the minus/option dash (so
 * that options copy and paste as ASCII), and the two non-ASCII characters the
 * texts use; a leading control character is neutralised by \&. */
static void put_escaped(FILE *fp, const char *s, size_t n)
{
    fputs("\\&", fp);
    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)s[i];
        if (c == '\\')
            fputs("\\e", fp);
        else if (c == '-')
            fputs("\\-", fp);
        else if (c == 0xc2 && i + 1 < n && (unsigned char)s[i + 1] == 0xa7) {
            fputs("\\(sc", fp); /* U+00A7 section sign */
            i++;
        } else if (c == 0xc2 && i + 1 < n && (unsigned char)s[i + 1] == 0xb5) {
            fputs("\\(mc", fp); /* U+00B5 micro sign */
            i++;
        } else
            fputc(c, fp);
    }
}

static void put_line(FILE *fp, const char *s, size_t n)
{
    put_escaped(fp, s, n);
    fputc('\n', fp);
}

typedef enum { SEC_TEXT, SEC_ITEMS, SEC_EXAMPLES } sec_kind;

typedef struct emitter {
    FILE *fp;
    sec_kind sec;
    bool nofill;  /* inside an examples block */
    bool new_par; /* an empty line was seen */
} emitter;

static void end_nofill(emitter *e)
{
    if (e->nofill)
        fputs(".fi\n.RE\n", e->fp);
    e->nofill = false;
}

static size_t leading_spaces(const char *s, size_t n)
{
    size_t k = 0;
    while (k < n && s[k] == ' ')
        k++;
    return k;
}

/* "  TERM  description": the term ends at the first run of two spaces. */
static void put_item(emitter *e, const char *s, size_t n)
{
    const char *gap = NULL;
    for (size_t i = 2; i + 1 < n && !gap; i++)
        if (s[i] == ' ' && s[i + 1] == ' ')
            gap = s + i;
    size_t tl = gap ? (size_t)(gap - s) - 2 : n - 2;
    fputs(".TP\n\\fB", e->fp);
    put_escaped(e->fp, s + 2, tl);
    fputs("\\fR\n", e->fp);
    if (gap) {
        size_t k = leading_spaces(gap, n - (size_t)(gap - s));
        put_line(e->fp, gap + k, n - (size_t)(gap - s) - k);
    }
}

static void put_help_line(emitter *e, const char *s, size_t n)
{
    size_t ind = leading_spaces(s, n);
    if (n == 0) {
        end_nofill(e);
        e->new_par = true;
        return;
    }
    if (ind == 0 && s[n - 1] == ':') { /* heading */
        end_nofill(e);
        fputs(".PP\n\\fB", e->fp);
        put_escaped(e->fp, s, n - 1);
        fputs("\\fR\n", e->fp);
        e->sec = strncmp(s, "Example", 7) == 0 ? SEC_EXAMPLES : SEC_ITEMS;
    } else if (ind > 0 && e->sec == SEC_EXAMPLES) {
        if (!e->nofill)
            fputs(".RS 4\n.nf\n", e->fp);
        e->nofill = true;
        put_line(e->fp, s + 2, n - 2);
    } else if (ind >= 4 && e->sec == SEC_ITEMS) { /* continuation of an item */
        put_line(e->fp, s + ind, n - ind);
    } else if (ind == 2 && e->sec == SEC_ITEMS) {
        put_item(e, s, n);
    } else {
        if (e->new_par || e->sec != SEC_TEXT)
            fputs(".PP\n", e->fp);
        e->sec = SEC_TEXT;
        put_line(e->fp, s + ind, n - ind);
    }
    e->new_par = false;
}

static void put_help(FILE *fp, const rd_cli_command *c)
{
    fprintf(fp, ".SS %s\n.PP\n\\fB", c->name);
    put_escaped(fp, c->synopsis, strlen(c->synopsis));
    fputs("\\fR\n", fp);
    emitter e = {.fp = fp, .sec = SEC_TEXT, .new_par = true};
    for (const char *s = c->help; *s;) {
        const char *nl = strchr(s, '\n');
        size_t n = nl ? (size_t)(nl - s) : strlen(s);
        put_help_line(&e, s, n);
        s += n + (nl != NULL);
    }
    end_nofill(&e);
}

/* Text of the page outside the per-command help, in roff (already escaped). */
static const char head[] =
    ".SH NAME\n"
    "rotordyn \\- rotor dynamics with magnetorheological squeeze\\-film dampers\n"
    ".SH SYNOPSIS\n"
    "\\fBrotordyn\\fR \\fICOMMAND\\fR [\\fIARGS\\fR]\n"
    ".br\n"
    "\\fBrotordyn\\fR \\fICOMMAND\\fR \\fB\\-\\-help\\fR\n"
    ".br\n"
    "\\fBrotordyn help\\fR [\\fICOMMAND\\fR]\n"
    ".br\n"
    "\\fBrotordyn \\-\\-version\\fR\n"
    ".SH DESCRIPTION\n"
    "\\fBrotordyn\\fR simulates rotors described by a YAML netlist of blocks (Timoshenko\n"
    "shafts, rigid discs, ball bearings, springs, dampers, MR squeeze\\-film dampers)\n"
    "joined by connection sets: time integration (SUNDIALS IDA), modal and unbalance\n"
    "response analyses, speed sweeps with motion classification, parameter sweeps, and\n"
    "the characterisation of the damper alone. It also fits MR\\-fluid laws to measured\n"
    "data and re\\-draws figures from result CSVs. Quantities are written with units\n"
    "(\\(lq0.3 A\\(rq, \\(lq150 rev\\(rq); everything inside and every output CSV is SI,\n"
    "with the unit in each column header.\n"
    ".SH COMMANDS\n";

static const char tail[] =
    ".SH EXIT STATUS\n"
    ".TP\n0\nsuccess (also a run stopped by Ctrl\\-C: its results are marked partial)\n"
    ".TP\n1\nthe run failed: solver failure, I/O error, a fit that did not converge\n"
    ".TP\n2\nbad input: netlist, fit spec, data file or command\\-line option; nothing was run\n"
    ".SH ENVIRONMENT\n"
    ".TP\n.B RD_PSWEEP_STOP_AFTER\n"
    "Test hook: a \\fBparameter_sweep\\fR stops after this many points, as if Ctrl\\-C had\n"
    "been pressed (the sweep is marked partial and keeps the finished points).\n"
    ".SH FILES\n"
    "Outputs go to the folder given by \\fB\\-o\\fR (default \\fIout/\\fR); every file is\n"
    "written under a temporary name and renamed into place, so an interrupted run never\n"
    "leaves a half\\-written result.\n"
    ".TP\n.I DIR/summary.json\n"
    "the version, the netlist path, the \\fB\\-\\-set\\fR overrides, the resolved netlist\n"
    "(every block parameter in SI), and per analysis its status (ok, failed, partial),\n"
    "files with roles, solver statistics, results with units, and wall time\n"
    ".TP\n.I DIR/FILE.csv\n"
    "the main table of each analysis (its \\fBfile:\\fR key), with sibling tables\n"
    "\\fIFILE_campbell.csv\\fR, \\fIFILE_envelope.csv\\fR, \\fIFILE_peak_orbit.csv\\fR, ...\n"
    ".TP\n.I DIR/FILE.png\n"
    "the figures of each table (\\fIFILE_2.png\\fR, \\fIFILE_orbit_NODE.png\\fR, ...)\n"
    ".TP\n.I DIR/NAME/PARAM=VALUE/\n"
    "the files of each point of the parameter sweep \\fINAME\\fR\n"
    ".TP\n.I DIR/REPORT.md\n"
    "the filled report template (\\fB\\-\\-report\\fR)\n"
    ".SH EXAMPLES\n"
    ".RS 4\n.nf\n"
    "rotordyn check examples/paper/rotor_mrd.yaml\n"
    "rotordyn run examples/linear/jeffcott.yaml \\-o out/jeffcott\n"
    "rotordyn run examples/paper/rotor_mrd.yaml \\-\\-analysis steady \\-\\-set I=0.3A\n"
    "rotordyn fit examples/fit/mrx336ag_rational.yaml \\-o out/fit\n"
    "rotordyn plot out/jeffcott/jeffcott.csv \\-\\-format svg\n"
    ".fi\n.RE\n"
    ".SH SEE ALSO\n"
    "\\fIdocs/cli.md\\fR (this page in long form), \\fIdocs/netlist\\-schema.md\\fR (the\n"
    "netlist and output contract), \\fIdocs/netlist.md\\fR, \\fIdocs/blocks.md\\fR,\n"
    "\\fIdocs/fitting.md\\fR, \\fIdocs/plots.md\\fR in the rotordyn sources.\n";

/* The whole page on fp. */
static void put_page(FILE *fp)
{
    fprintf(fp, ".\\\" Generated by tools/gen_man.c from engine/cli/commands.c; do not edit.\n");
    fprintf(fp, ".TH ROTORDYN 1 \"\" \"rotordyn %s\" \"User Commands\"\n", RD_VERSION);
    fputs(".ad l\n.nh\n", fp); /* left-aligned, unhyphenated: options stay whole */
    fputs(head, fp);
    for (const rd_cli_command *c = rd_cli_commands(); c->name; c++)
        put_help(fp, c);
    fputs(tail, fp);
}

int main(int argc, char **argv)
{
    if (argc > 2 || (argc == 2 && argv[1][0] == '-')) {
        fprintf(stderr, "usage: rotordyn_gen_man [OUT]\n");
        return 2;
    }
    if (argc == 1) {
        put_page(stdout);
        return fflush(stdout) == 0 ? 0 : 1;
    }
    rd_afile f;
    rd_sink msg = rd_cli_sink();
    if (rd_afile_open(&f, argv[1], &msg) != RD_OK)
        return 1;
    put_page(f.fp);
    return rd_afile_commit(&f) == RD_OK ? 0 : 1;
}
