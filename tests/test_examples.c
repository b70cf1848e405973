/* test_examples.c - every shipped example runs, with figures: each netlist of
 * examples/linear, examples/paper, examples/control (and any netlist in examples/fit) through
 * `rotordyn run`/`mrd`, each fit spec of examples/fit through `rotordyn fit`
 * and `rotordyn plot`. Checks: exit 0, every analysis ok, every file listed in
 * summary.json exists, every figure is a whole PNG of non-trivial size, every
 * CSV has a header and at least one complete row, no temporary file is left.
 *
 * The examples are found by listing the folders, so a new example is tested
 * without touching this file; `special[]` shortens the slow ones through
 * their parameters. Outputs: BUILD/tests/examples_tmp. */
#define _POSIX_C_SOURCE 200809L
#define _XOPEN_SOURCE 700 /* nftw */
#include <check.h>

#include "base/fileio.h"
#include "support/rd_test.h"
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define TMP "examples_tmp"
#define MAX_ARGS 40
#define MAX_CASES 64

/* A figure below this size is not a drawn figure: PLplot's pngcairo page is
 * 1000 x 750 RGB, and a blank page deflates to about 4 kB (zlib on 750 white
 * rows: 3.9 kB), while the sparsest real figure of the examples (a Poincaré
 * section of a handful of points, with axes, ticks and labels) is 22 kB. */
#define MIN_PNG_BYTES 8192

/* ---- the examples ---- */

typedef struct example {
    char dir[32];   /* under examples/ */
    char file[256]; /* e.g. jeffcott.yaml */
    bool fit;       /* a fit spec (`fit: 1`) rather than a netlist */
} example;

static example cases[MAX_CASES];
static size_t ncases;

/* Runs of one netlist: argument lists (after NETLIST) separated by NULLs,
 * ended by two NULLs; the first word is the command. */
typedef struct special {
    const char *file;
    const char *runs[MAX_ARGS];
} special;

/* rotor_mrd.yaml: `steady` has a literal t_stop of 100 rev (no parameter
 * shortens it), so it runs in full at a looser rtol (half the time; the test
 * checks files, not numbers); the Fig. 12 sweep is shortened through its own
 * parameters to 2 currents x 3 speeds (+ 2 refined + the peak run) of 6 rev; its
 * continuation twin fig12c runs on its own at the netlist's rtol (a continuation at
 * rtol 1e-3 needs many more, smaller steps) at 0 A over 485-497 rad/s (about 11 s).
 * The mrd analyses run through `rotordyn mrd`. */
static const special specials[] = {
    {"rotor_mrd.yaml",
     {"mrd",
      NULL,
      "run",
      "--analysis",
      "steady",
      "--analysis",
      "fig12",
      "--set",
      "rtol=1e-3",
      "--set",
      "I_step=0.6A",
      "--set",
      "sweep_step=250rad/s",
      "--set",
      "refine=125rad/s",
      "--set",
      "settle=4rev",
      "--set",
      "record=2rev",
      NULL,
      "run",
      "--analysis",
      "fig12c",
      "--set",
      "I_step=1A",
      "--set",
      "c_from=485rad/s",
      "--set",
      "c_to=497rad/s",
      NULL,
      NULL}},
    /* the cage comparison: 3 speeds (+ refinement) of 4 rev per current and cage, a section
     * of 4 + 4 rev */
    {"cage_compare.yaml",
     {"run", "--set", "rtol=1e-3", "--set", "sweep_step=150rad/s", "--set", "refine=75rad/s",
      "--set", "settle=2rev", "--set", "record=2rev", "--set", "p_settle=4rev", "--set",
      "p_record=4rev", NULL, NULL}},
    /* the assumptions study: 2 points of 2 speeds (+ refinement) of 4 rev per current */
    {"assumptions_study.yaml",
     {"run", "--set", "samples=2", "--set", "rtol=1e-3", "--set", "sweep_step=175rad/s", "--set",
      "refine=90rad/s", "--set", "settle=2rev", "--set", "record=2rev", NULL, NULL}},
    /* the control study: the schedule and the on-off run-ups (one each) at twice the
     * acceleration; the constant sweep and current_schedule (about 60 run-ups) are left to the
     * full run (docs/control.md) and current_schedule to test_control */
    {"control_mrd.yaml",
     {"run", "--analysis", "schedule", "--analysis", "onoff", "--set", "rate=4000rad/s^2", NULL,
      NULL}},
};

static const char *const default_runs[] = {"run", NULL, NULL};

/* ---- spawning the binary ---- */

/* Run rotordyn args... with stdout/stderr in TMP/<tag>.out/.err; the exit code
 * (128 + signal when killed) and stderr (malloc'ed) in *err. */
static int run(const char *tag, const char *const *args, char **err)
{
    char out_p[512], err_p[512];
    snprintf(out_p, sizeof(out_p), TMP "/%s.out", tag);
    snprintf(err_p, sizeof(err_p), TMP "/%s.err", tag);
    int code = rd_test_wait(rd_test_spawn(NULL, out_p, err_p, args));
    *err = rd_file_read(err_p, NULL);
    ck_assert_ptr_nonnull(*err);
    return code;
}

/* ---- file checks ---- */

static bool ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), k = strlen(suffix);
    return n >= k && strcmp(s + n - k, suffix) == 0;
}

/* A whole PNG: signature, IHDR first, IEND last (a truncated write loses
 * the end), and a drawn page (MIN_PNG_BYTES). */
static void check_png(const char *path)
{
    size_t n = 0;
    char *b = rd_file_read(path, &n);
    ck_assert_msg(b, "%s: missing", path);
    ck_assert_msg(n > 8 && memcmp(b, "\x89PNG\r\n\x1a\n", 8) == 0, "%s: not a PNG", path);
    ck_assert_msg(n > 33 && memcmp(b + 12, "IHDR", 4) == 0, "%s: no IHDR", path);
    ck_assert_msg(memcmp(b + n - 12, "\0\0\0\0IEND\xae\x42\x60\x82", 12) == 0,
                  "%s: truncated (no IEND)", path);
    ck_assert_msg(n > MIN_PNG_BYTES, "%s: %zu bytes, a blank figure?", path, n);
    free(b);
}

static size_t count_fields(const char *s, size_t len)
{
    size_t f = 1;
    for (size_t i = 0; i < len; i++)
        f += s[i] == ',';
    return f;
}

/* A header (first field not a number), at least one row, and every row
 * complete: as many fields as the header, a numeric first field (but in a
 * table keyed by result name, header `result,...`: a study's _stats.csv).
 * Leading `#` comment lines (state files: engine/model/state_file.h) are
 * skipped, as every CSV reader of the project does. */
static void check_csv(const char *path)
{
    char *buf = rd_file_read(path, NULL);
    ck_assert_msg(buf, "%s: missing", path);
    char *b = buf;
    while (*b == '#' && strchr(b, '\n'))
        b = strchr(b, '\n') + 1;
    char *nl = strchr(b, '\n');
    ck_assert_msg(nl && nl > b, "%s: no header line", path);
    char *end = NULL;
    strtod(b, &end);
    ck_assert_msg(end == b, "%s: the first line is data, not a header", path);
    size_t nf = count_fields(b, (size_t)(nl - b)), rows = 0;
    bool keyed = strncmp(b, "result,", 7) == 0;
    for (char *s = nl + 1; *s; rows++) {
        char *e = strchr(s, '\n');
        ck_assert_msg(e, "%s: row %zu has no end of line", path, rows + 1);
        ck_assert_msg(count_fields(s, (size_t)(e - s)) == nf, "%s: row %zu has %zu fields, not %zu",
                      path, rows + 1, count_fields(s, (size_t)(e - s)), nf);
        strtod(s, &end);
        ck_assert_msg(keyed || end != s, "%s: row %zu starts with no number", path, rows + 1);
        s = e + 1;
    }
    /* a list of events (the bifurcations a continuation detected) may be empty */
    bool event_list = strstr(path, "_bifurcations.csv") != NULL;
    ck_assert_msg(rows >= 1 || event_list, "%s: header only", path);
    free(buf);
}

/* Every PNG and CSV under the output folder (the per-point files of a
 * parameter sweep are not listed in summary.json), and no temporary. */
static size_t walk_png, walk_csv, walk_tmp;

static int walk_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
    (void)st;
    if (flag != FTW_F)
        return 0;
    if (ends_with(path, ".png")) {
        check_png(path);
        walk_png++;
    } else if (ends_with(path, ".csv")) {
        check_csv(path);
        walk_csv++;
    }
    walk_tmp += strstr(path + ftw->base, ".tmp") != NULL;
    return 0;
}

static void check_tree(const char *dir)
{
    walk_png = walk_csv = walk_tmp = 0;
    ck_assert_int_eq(nftw(dir, walk_entry, 16, FTW_PHYS), 0);
    ck_assert_msg(walk_tmp == 0, "%s: %zu temporary files left", dir, walk_tmp);
}

/* Value of the JSON string after `key` at s (no escapes in these values
 * but \" and \\, which are undone). */
static const char *json_str(const char *s, const char *key, char *out, size_t len)
{
    const char *p = strstr(s, key);
    if (!p)
        return NULL;
    p += strlen(key);
    size_t n = 0;
    for (; *p && *p != '"' && n + 1 < len; p++)
        out[n++] = (*p == '\\' && p[1]) ? *++p : *p;
    out[n] = '\0';
    return p;
}

/* One analysis of summary.json: its name, and the figures and CSVs seen. */
typedef struct an_seen {
    char name[512];
    size_t figs, csvs;
} an_seen;

static void an_done(const char *path, const an_seen *a)
{
    ck_assert_msg(a->figs >= 1 && a->csvs >= 1, "%s: analysis '%s' has %zu figures, %zu CSVs", path,
                  a->name, a->figs, a->csvs);
}

/* One line of the "analyses" array (keys of an analysis at 6 spaces). */
static void summary_line(const char *line, an_seen *a, size_t *nan, const char *path)
{
    char val[512];
    if (json_str(line, "      \"name\": \"", val, sizeof(val)) && line[6] == '"') {
        if (*nan > 0)
            an_done(path, a);
        (*nan)++;
        snprintf(a->name, sizeof(a->name), "%s", val);
        a->figs = a->csvs = 0;
    } else if (json_str(line, "\"status\": \"", val, sizeof(val))) {
        ck_assert_msg(strcmp(val, "ok") == 0, "%s: analysis '%s' is %s", path, a->name, val);
    } else if (json_str(line, "\"path\": \"", val, sizeof(val))) {
        ck_assert_msg(access(val, R_OK) == 0, "%s: listed file %s is missing", a->name, val);
        if (ends_with(val, ".png")) {
            check_png(val);
            a->figs++;
        } else if (ends_with(val, ".csv")) {
            check_csv(val);
            a->csvs++;
        }
    }
}

/* summary.json: every analysis ok, with >= 1 figure and >= 1 CSV, each
 * existing and valid. Returns the number of analyses. */
static size_t check_summary(const char *outdir)
{
    char path[512];
    snprintf(path, sizeof(path), "%s/summary.json", outdir);
    char *js = rd_file_read(path, NULL);
    ck_assert_msg(js, "%s: missing", path);
    char *s = strstr(js, "\n  \"analyses\": ["); /* top level, after "resolved" */
    ck_assert_msg(s, "%s: no analyses", path);
    an_seen a = {"", 0, 0};
    size_t nan = 0;
    for (char *line = s + 1; *line;) {
        char *eol = strchr(line, '\n');
        if (eol)
            *eol = '\0';
        summary_line(line, &a, &nan, path);
        line = eol ? eol + 1 : line + strlen(line);
    }
    if (nan > 0)
        an_done(path, &a);
    free(js);
    return nan;
}

/* ---- the test ---- */

static void run_netlist(const example *ex, const char *src, const char *outdir)
{
    const char *const *runs = default_runs;
    for (size_t i = 0; i < sizeof(specials) / sizeof(specials[0]); i++)
        if (strcmp(specials[i].file, ex->file) == 0)
            runs = specials[i].runs;
    for (int r = 0; runs[0]; r++) {
        char dir[1024], tag[320];
        snprintf(dir, sizeof(dir), "%s/run%d", outdir, r);
        snprintf(tag, sizeof(tag), "%s_%d", ex->file, r);
        const char *args[MAX_ARGS + 8] = {runs[0], src, "-o", dir, "-q"};
        size_t n = 5, k = 1;
        for (; runs[k] && n < MAX_ARGS; k++)
            args[n++] = runs[k];
        args[n] = NULL;
        char *err = NULL;
        int code = run(tag, args, &err);
        ck_assert_msg(code == 0, "%s %s: exit %d:\n%s", runs[0], ex->file, code, err);
        free(err);
        ck_assert_uint_ge(check_summary(dir), 1);
        check_tree(dir);
        ck_assert_uint_ge(walk_png, 1);
        runs += k + 1;
    }
}

static void run_fit(const example *ex, const char *src, const char *outdir)
{
    char *err = NULL;
    const char *fit[] = {"fit", src, "-o", outdir, "-q", NULL};
    int code = run(ex->file, fit, &err);
    ck_assert_msg(code == 0, "fit %s: exit %d:\n%s", ex->file, code, err);
    free(err);
    char data[512], sum[512];
    char *spec = rd_file_read(src, NULL), fluid[256] = "";
    ck_assert_ptr_nonnull(spec);
    bool compare = strstr(spec, "compare:") != NULL; /* model selection: its own files */
    snprintf(data, sizeof(data), "%s/%s", outdir,
             compare ? "fit_compare_data.csv" : "fit_data.csv");
    snprintf(sum, sizeof(sum), "%s/fit_summary.json", outdir);
    char *js = rd_file_read(sum, NULL);
    ck_assert_msg(js, "%s: missing", sum);
    ck_assert_msg(strstr(js, "\"converged\": true") && !strstr(js, "\"converged\": false"),
                  "%s: not converged", sum);
    free(js);
    const char *fk = strstr(spec, "\nfile: "); /* the fluid file to write */
    if (fk)
        sscanf(fk, "\nfile: %255s", fluid);
    free(spec);
    if (fluid[0]) {
        char fp[1024];
        snprintf(fp, sizeof(fp), "%s/%s", outdir, fluid);
        char *ft = rd_file_read(fp, NULL);
        ck_assert_msg(ft && strstr(ft, "yield"), "%s: no fluid file with a yield law", fp);
        free(ft);
    }
    /* `rotordyn fit` draws nothing itself: its figure comes from `plot` */
    const char *plot[] = {"plot", data, "-q", NULL};
    code = run(ex->file, plot, &err);
    ck_assert_msg(code == 0, "plot %s: exit %d:\n%s", data, code, err);
    free(err);
    check_tree(outdir);
    ck_assert_uint_eq(walk_png, 1); /* fit_data.png or fit_compare_data.png */
    ck_assert_uint_ge(walk_csv, 1);
}

START_TEST(test_example)
{
    const example *ex = &cases[_i];
    char src[512], outdir[512];
    snprintf(src, sizeof(src), RD_SOURCE_DIR "/examples/%s/%s", ex->dir, ex->file);
    snprintf(outdir, sizeof(outdir), TMP "/%s_%.*s", ex->dir, (int)strlen(ex->file) - 5, ex->file);
    rd_test_rm_rf(outdir);
    double t0 = rd_test_now_s();
    if (ex->fit)
        run_fit(ex, src, outdir);
    else
        run_netlist(ex, src, outdir);
    printf("example %s/%s: %.2f s\n", ex->dir, ex->file, rd_test_now_s() - t0);
}
END_TEST

/* The first key of the document says what it is: `netlist: 1` or `fit: 1`. */
static void add_cases(const char *dir)
{
    char path[512];
    snprintf(path, sizeof(path), RD_SOURCE_DIR "/examples/%s", dir);
    DIR *d = opendir(path);
    if (!d)
        return;
    for (struct dirent *e; (e = readdir(d)) && ncases < MAX_CASES;) {
        if (!ends_with(e->d_name, ".yaml"))
            continue;
        char file[1024];
        snprintf(file, sizeof(file), "%s/%s", path, e->d_name);
        char *text = rd_file_read(file, NULL);
        bool is_fit = text && (strncmp(text, "fit:", 4) == 0 || strstr(text, "\nfit:"));
        bool is_netlist = text && (strncmp(text, "netlist:", 8) == 0 || strstr(text, "\nnetlist:"));
        free(text);
        if (!is_fit && !is_netlist)
            continue;
        example *ex = &cases[ncases++];
        snprintf(ex->dir, sizeof(ex->dir), "%s", dir);
        snprintf(ex->file, sizeof(ex->file), "%s", e->d_name);
        ex->fit = is_fit;
    }
    closedir(d);
}

int main(void)
{
    mkdir(TMP, 0755);
    add_cases("linear");
    add_cases("paper");
    add_cases("control");
    add_cases("fit");
    Suite *s = suite_create("examples");
    TCase *tc = tcase_create("examples");
    /* per example; rotor_mrd.yaml (three runs) is the heaviest and timed out at 60 s
     * on a loaded machine */
    tcase_set_timeout(tc, 150);
    tcase_add_loop_test(tc, test_example, 0, (int)ncases);
    suite_add_tcase(s, tc);
    int failed = rd_test_run(s, CK_FORK_GETENV);
    /* at least jeffcott, paper_rotor_linear, mrd_characterisation, rotor_mrd
     * and the six fit specs: a missing folder must not pass silently */
    return failed != 0 || ncases < 10;
}
