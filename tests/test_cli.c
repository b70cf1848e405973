/* test_cli.c - the `rotordyn` command line as a user sees it (netlist-schema
 * §1, docs/cli.md): the built binary is spawned (fork/exec) with its stdout
 * and stderr in files, and its exit code, messages and output files are
 * checked. Covers --help/--version, exit codes 0/1/2, `check` diagnostics,
 * `--set` on a top-level and a block parameter, progress lines and --quiet,
 * and a real SIGINT during a parameter sweep.
 *
 * Outputs go to BUILD/tests/cli_tmp (the test's working folder). */
#define _POSIX_C_SOURCE 200809L
#define _XOPEN_SOURCE 700 /* nftw */
#include <check.h>

#include "base/fileio.h"
#include "base/rd_status.h"
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli/cli.h"
#include "plot/plot.h"
#include "support/rd_test.h"

#define TMP "cli_tmp"
#define JEFFCOTT RD_SOURCE_DIR "/examples/linear/jeffcott.yaml"
#define MAX_ARGS 32

/* ---- spawning the binary ---- */

typedef struct proc {
    int code;  /* exit status; 128 + signal when killed */
    char *out; /* stdout, malloc'ed */
    char *err; /* stderr, malloc'ed */
} proc;

/* Start rotordyn with args (NULL-ended) in folder cwd (NULL: ours), stdout and
 * stderr to TMP/<tag>.out/.err; returns the pid. */
static pid_t start(const char *cwd, const char *tag, const char *const *args)
{
    char out[256], err[256];
    snprintf(out, sizeof(out), TMP "/%s.out", tag);
    snprintf(err, sizeof(err), TMP "/%s.err", tag);
    return rd_test_spawn(cwd, out, err, args);
}

static proc finish(pid_t pid, const char *tag)
{
    proc p = {.code = rd_test_wait(pid)};
    char path[256];
    snprintf(path, sizeof(path), TMP "/%s.out", tag);
    p.out = rd_file_read(path, NULL);
    snprintf(path, sizeof(path), TMP "/%s.err", tag);
    p.err = rd_file_read(path, NULL);
    ck_assert_ptr_nonnull(p.out);
    ck_assert_ptr_nonnull(p.err);
    return p;
}

/* Run `rotordyn ARGS...` (NULL-ended) in cwd and wait. */
static proc run_in(const char *cwd, const char *tag, ...)
{
    const char *args[MAX_ARGS + 1];
    va_list ap;
    va_start(ap, tag);
    int n = 0;
    while (n < MAX_ARGS && (args[n] = va_arg(ap, const char *)))
        n++;
    args[n] = NULL;
    va_end(ap);
    return finish(start(cwd, tag, args), tag);
}

#define RUN(tag, ...) run_in(NULL, tag, __VA_ARGS__, (const char *)NULL)

static void proc_free(proc *p)
{
    free(p->out);
    free(p->err);
}

static void setup(void)
{
    mkdir(TMP, 0755);
}

static char *read_tmp(const char *rel)
{
    char path[512];
    snprintf(path, sizeof(path), TMP "/%s", rel);
    return rd_file_read(path, NULL);
}

static bool exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* ---- help, version, unknown input ---- */

START_TEST(test_help_every_command)
{
    proc all = RUN("help_all", "--help");
    ck_assert_int_eq(all.code, 0);
    for (const rd_cli_command *h = rd_cli_commands(); h->name; h++) {
        ck_assert_ptr_nonnull(strstr(all.out, h->synopsis));
        /* the man page and docs/cli.md rely on these sections (commands.c) */
        ck_assert_msg(strstr(h->help, "\nExit codes:\n"), "%s: no Exit codes section", h->name);
        ck_assert_msg(strstr(h->help, "\nExamples:\n"), "%s: no Examples section", h->name);
        const char *forms[3][2] = {{h->name, "--help"}, {h->name, "-h"}, {"help", h->name}};
        for (int f = 0; f < 3; f++) {
            proc p = RUN("help_one", forms[f][0], forms[f][1]);
            ck_assert_msg(p.code == 0, "%s %s: exit %d", forms[f][0], forms[f][1], p.code);
            char want[1024];
            snprintf(want, sizeof(want), "usage: %s\n", h->synopsis);
            ck_assert_msg(strncmp(p.out, want, strlen(want)) == 0, "%s %s: %.80s", forms[f][0],
                          forms[f][1], p.out);
            ck_assert_ptr_nonnull(strstr(p.out, h->help));
            proc_free(&p);
        }
    }
    proc_free(&all);
    const char *no_args[] = {NULL};
    proc bare = finish(start(NULL, "bare", no_args), "bare");
    ck_assert_int_eq(bare.code, 2); /* no command: usage on stderr */
    ck_assert_ptr_nonnull(strstr(bare.err, "usage: rotordyn COMMAND"));
    proc_free(&bare);
}
END_TEST

/* [from, to) with every run of spaces and newlines as one space, trimmed. */
static void squeeze(const char *from, const char *to, char *out, size_t len)
{
    size_t n = 0;
    for (; from < to && n + 1 < len; from++)
        if (!strchr(" \n", *from))
            out[n++] = *from;
        else if (n > 0 && out[n - 1] != ' ')
            out[n++] = ' ';
    n -= n > 0 && out[n - 1] == ' ';
    out[n] = '\0';
}

/* The --kind list of `rotordyn plot --help` and of the plot usage is the table
 * of plot kinds, in its order. */
START_TEST(test_plot_kinds_listed)
{
    char help_want[1024] = "", usage_want[1024] = "KIND (default: from the header):", got[1024];
    for (const rd_plot_kind *k = rd_plot_kinds(); k->name; k++) {
        size_t n = strlen(help_want);
        snprintf(help_want + n, sizeof(help_want) - n, "%s%s", k->name,
                 !k[1].name   ? ""
                 : !k[2].name ? " or "
                              : ", ");
        n = strlen(usage_want);
        snprintf(usage_want + n, sizeof(usage_want) - n, " %s", k->name);
    }
    const char *help = rd_cli_command_find("plot")->help;
    const char *from = strstr(help, "--kind KIND"), *to = from ? strstr(from, "--title") : NULL;
    ck_assert_ptr_nonnull(to);
    squeeze(from + strlen("--kind KIND"), to, got, sizeof(got));
    ck_assert_str_eq(got, help_want);
    proc p = RUN("plot_usage", "plot");
    ck_assert_int_eq(p.code, 2);
    from = strstr(p.err, "KIND (default");
    ck_assert_ptr_nonnull(from);
    squeeze(from, from + strlen(from), got, sizeof(got));
    ck_assert_str_eq(got, usage_want);
    proc_free(&p);
}
END_TEST

START_TEST(test_version)
{
    const char *forms[] = {"--version", "version"};
    for (int f = 0; f < 2; f++) {
        proc p = RUN("version", forms[f]);
        ck_assert_int_eq(p.code, 0);
        ck_assert_str_eq(p.out, "rotordyn " RD_VERSION "\n");
        ck_assert_str_eq(p.err, "");
        proc_free(&p);
    }
}
END_TEST

/* Exit code 2 and a message naming the culprit, and nothing written. */
static void expect_bad(const char *what, proc p, const char *msg)
{
    ck_assert_msg(p.code == 2, "%s: exit %d, stderr: %s", what, p.code, p.err);
    ck_assert_msg(strstr(p.err, msg), "%s: '%s' not in stderr: %s", what, msg, p.err);
    proc_free(&p);
}

START_TEST(test_unknown_command_and_options)
{
    const char *fit = RD_SOURCE_DIR "/examples/fit/mrx336ag_rational.yaml";
    rd_test_rm_rf(TMP "/bad");
    expect_bad("command", RUN("bad", "frobnicate"), "unknown command 'frobnicate'");
    const char *cmds[] = {"run", "check", "mrd"};
    for (int i = 0; i < 3; i++) {
        expect_bad(cmds[i], RUN("bad", cmds[i], JEFFCOTT, "--frobnicate", "-o", TMP "/bad"),
                   "unknown option '--frobnicate'");
        expect_bad(cmds[i], RUN("bad", cmds[i]), "missing NETLIST");
    }
    expect_bad("fit", RUN("bad", "fit", fit, "--frobnicate", "-o", TMP "/bad"), "--frobnicate");
    expect_bad("fit", RUN("bad", "fit"), "usage: rotordyn fit");
    expect_bad("plot", RUN("bad", "plot", JEFFCOTT, "--frobnicate"),
               "unknown option '--frobnicate'");
    expect_bad("blocks", RUN("bad", "blocks", "bearing.bal"), "did you mean 'bearing.ball'");
    expect_bad("--set", RUN("bad", "run", JEFFCOTT, "--set", "c", "-o", TMP "/bad"),
               "--set expects NAME=VALUE");
    expect_bad("--set unknown", RUN("bad", "run", JEFFCOTT, "--set", "cc=1", "-o", TMP "/bad"),
               "unknown parameter 'cc'");
    expect_bad("--set dim", RUN("bad", "run", JEFFCOTT, "--set", "c=5 N", "-o", TMP "/bad"),
               "expected damping [N*s/m]");
    expect_bad("--analysis", RUN("bad", "run", JEFFCOTT, "--analysis", "stedy", "-o", TMP "/bad"),
               "did you mean 'steady'");
    expect_bad("missing file", RUN("bad", "run", TMP "/no_such.yaml", "-o", TMP "/bad"),
               "no_such.yaml");
    ck_assert_msg(!exists(TMP "/bad"), "bad input must not write outputs");
}
END_TEST

/* ---- check ---- */

static size_t list_yaml(const char *dir, char names[][256], size_t cap)
{
    DIR *d = opendir(dir);
    ck_assert_ptr_nonnull(d);
    size_t n = 0;
    for (struct dirent *e; (e = readdir(d)) && n < cap;) {
        size_t l = strlen(e->d_name);
        if (l > 5 && strcmp(e->d_name + l - 5, ".yaml") == 0)
            snprintf(names[n++], 256, "%s", e->d_name);
    }
    closedir(d);
    return n;
}

START_TEST(test_check_good_examples)
{
    const char *dirs[] = {RD_SOURCE_DIR "/examples/linear", RD_SOURCE_DIR "/examples/paper"};
    size_t total = 0;
    for (int k = 0; k < 2; k++) {
        char names[64][256];
        size_t n = list_yaml(dirs[k], names, 64);
        for (size_t i = 0; i < n; i++, total++) {
            proc p = run_in(dirs[k], "check_good", "check", names[i], (const char *)NULL);
            ck_assert_msg(p.code == 0, "%s: exit %d: %s", names[i], p.code, p.err);
            ck_assert_ptr_nonnull(strstr(p.out, ": ok: "));
            ck_assert_ptr_null(strstr(p.err, "error"));
            proc_free(&p);
        }
    }
    ck_assert_uint_ge(total, 4); /* jeffcott, paper_rotor_linear, mrd_characterisation, rotor_mrd */
}
END_TEST

static bool is_local(const char *path)
{
    char *t = rd_file_read(path, NULL);
    bool local = t && strstr(t, "\n# apply:") != NULL; /* test-only block registry */
    free(t);
    return local;
}

/* Error lines of a diagnostic listing, and how many of them start with
 * FILE:LINE:COL: error: */
static size_t count_errors(const char *text, size_t *with_pos)
{
    size_t errors = 0;
    *with_pos = 0;
    for (const char *s = text; (s = strstr(s, ": error: ")); s++) {
        errors++;
        const char *bol = s;
        while (bol > text && bol[-1] != '\n')
            bol--;
        unsigned line, col;
        char f[256];
        *with_pos += sscanf(bol, "%255[^:]:%u:%u: error: ", f, &line, &col) == 3;
    }
    return errors;
}

/* `rotordyn check NAME` in dir: exit 2, stderr = the .expect text (every
 * error of the file) then the count line, nothing on stdout. */
static void check_one_broken(const char *dir, const char *name, const char *expect)
{
    proc p = run_in(dir, "check_bad", "check", name, (const char *)NULL);
    ck_assert_msg(p.code == 2, "%s: exit %d", name, p.code);
    size_t el = strlen(expect), with_pos;
    ck_assert_msg(strncmp(p.err, expect, el) == 0, "%s:\n%s\nexpected:\n%s", name, p.err, expect);
    size_t errors = count_errors(expect, &with_pos);
    /* only an empty document has no position to point at */
    if (strcmp(name, "empty.yaml") != 0)
        ck_assert_msg(with_pos == errors, "%s: an error without file:line:col", name);
    char tail[64];
    snprintf(tail, sizeof(tail), "rotordyn: %zu error%s; nothing was run\n", errors,
             errors == 1 ? "" : "s");
    ck_assert_str_eq(p.err + el, tail);
    ck_assert_str_eq(p.out, "");
    proc_free(&p);
}

/* Every broken netlist of tests/netlists that the real block registry can
 * read (not the `# apply: local` ones, written for a test registry). */
START_TEST(test_check_broken_netlists)
{
    const char *dir = RD_SOURCE_DIR "/tests/netlists";
    char names[128][256];
    size_t n = list_yaml(dir, names, 128), tested = 0;
    for (size_t i = 0; i < n; i++) {
        char path[1024], exp_path[1024];
        snprintf(path, sizeof(path), "%s/%s", dir, names[i]);
        snprintf(exp_path, sizeof(exp_path), "%s/%.*s.expect", dir, (int)strlen(names[i]) - 5,
                 names[i]);
        char *expect = rd_file_read(exp_path, NULL);
        if (expect && !is_local(path)) {
            check_one_broken(dir, names[i], expect);
            tested++;
        }
        free(expect);
    }
    ck_assert_uint_ge(tested, 10);
}
END_TEST

/* Bounded loaders (issue 19 item 2): `balls` has an upper bound (1e9 balls
 * took > 60 s in check) and a signal listed twice in `outputs` is an error
 * (2000 copies wrote 334 PNGs); both reported by check with file:line:col. */
START_TEST(test_check_bounds)
{
    const char *dir = RD_SOURCE_DIR "/tests/data";
    proc p = run_in(dir, "check_balls", "check", "balls_too_many.yaml", (const char *)NULL);
    ck_assert_int_eq(p.code, 2);
    ck_assert_str_eq(p.err, "balls_too_many.yaml:7:53: error: brg.balls: must be in [1, 1000], "
                            "got 1e+09\n"
                            "rotordyn: 1 error; nothing was run\n");
    proc_free(&p);
    p = run_in(dir, "check_outs", "check", "outputs_repeated.yaml", (const char *)NULL);
    ck_assert_int_eq(p.code, 2);
    ck_assert_str_eq(p.err, "outputs_repeated.yaml:32:32: error: 'disc.x' is listed twice in "
                            "'outputs'\n"
                            "outputs_repeated.yaml:32:16: note: first listed here\n"
                            "outputs_repeated.yaml:32:51: error: 'disc.y' is listed twice in "
                            "'outputs'\n"
                            "outputs_repeated.yaml:32:24: note: first listed here\n"
                            "rotordyn: 2 errors; nothing was run\n");
    proc_free(&p);
}
END_TEST

/* An output never follows or replaces a symlink, device or folder at its
 * path (issue 19 item 1): rd_afile_open refuses it and leaves it as it was;
 * a regular file is replaced through the temporary file. */
START_TEST(test_output_not_followed)
{
    char victim[] = TMP "/victim.csv", link[] = TMP "/out/link.csv", reg[] = TMP "/out/reg.csv";
    ck_assert_int_eq(rd_mkdirs(TMP "/out", NULL), RD_OK);
    FILE *fp = fopen(victim, "w");
    ck_assert_ptr_nonnull(fp);
    fputs("keep\n", fp);
    fclose(fp);
    unlink(link);
    ck_assert_int_eq(symlink("../victim.csv", link), 0);
    rd_afile f;
    ck_assert_int_eq(rd_afile_open(&f, link, NULL), RD_EIO);
    ck_assert_int_eq(rd_afile_open(&f, TMP "/out", NULL), RD_EIO); /* a folder */
    struct stat st;
    ck_assert_int_eq(lstat(link, &st), 0);
    ck_assert(S_ISLNK(st.st_mode));
    char *text = rd_file_read(victim, NULL);
    ck_assert_str_eq(text, "keep\n");
    free(text);
    /* a symlink at the temporary name is removed, not written through */
    char tmp[256];
    snprintf(tmp, sizeof(tmp), "%s.tmp%ld", reg, (long)getpid());
    unlink(tmp);
    ck_assert_int_eq(symlink("../victim.csv", tmp), 0);
    ck_assert_int_eq(rd_afile_open(&f, reg, NULL), RD_OK);
    fputs("new\n", f.fp);
    ck_assert_int_eq(rd_afile_commit(&f), RD_OK);
    text = rd_file_read(reg, NULL);
    ck_assert_str_eq(text, "new\n");
    free(text);
    text = rd_file_read(victim, NULL);
    ck_assert_str_eq(text, "keep\n");
    free(text);
}
END_TEST

/* ---- run: --set, solver failure, progress ---- */

/* Largest radial amplitude sqrt(x^2 + y^2) of disc.x/disc.y (columns 1, 2)
 * over rows with time >= t_from. */
static double radial_peak(const char *csv, double t_from)
{
    double peak = -1;
    const char *s = strchr(csv, '\n');
    ck_assert_ptr_nonnull(s);
    for (s++; *s; s = strchr(s, '\n') ? strchr(s, '\n') + 1 : s + strlen(s)) {
        double t, x, y;
        if (sscanf(s, "%lf,%lf,%lf", &t, &x, &y) == 3 && t >= t_from)
            peak = fmax(peak, hypot(x, y));
    }
    ck_assert_double_gt(peak, 0);
    return peak;
}

static double jeffcott_amplitude(const char *tag, const char *set1, const char *set2)
{
    char dir[256];
    snprintf(dir, sizeof(dir), TMP "/%s", tag);
    rd_test_rm_rf(dir);
    const char *args[16] = {"run", JEFFCOTT, "-o", dir, "--no-plots", "-q"};
    int n = 6;
    const char *sets[2] = {set1, set2};
    for (int k = 0; k < 2; k++)
        if (sets[k]) {
            args[n++] = "--set";
            args[n++] = sets[k];
        }
    args[n] = NULL;
    proc p = finish(start(NULL, tag, args), tag);
    ck_assert_msg(p.code == 0, "%s: exit %d: %s", tag, p.code, p.err);
    proc_free(&p);
    char rel[256];
    snprintf(rel, sizeof(rel), "%s/jeffcott.csv", tag);
    char *csv = read_tmp(rel);
    ck_assert_ptr_nonnull(csv);
    /* last 0.5 s: the free vibration from rest has decayed by e^{-c t/(2m)}
     * = e^{-6.25} at c = 50 N s/m, so the orbit is the steady circle */
    double a = radial_peak(csv, 2.5);
    free(csv);
    return a;
}

START_TEST(test_set_changes_result)
{
    double base = jeffcott_amplitude("set_base", NULL, NULL);
    double c_top = jeffcott_amplitude("set_c", "c=5000 N*s/m", NULL);
    double c_blk = jeffcott_amplitude("set_blk", "damper.cxx=5000N*s/m", "damper.cyy=5000N*s/m");
    double e2 = jeffcott_amplitude("set_ecc", "unb.eccentricity=0.2mm", NULL);
    /* Closed form (docs/testing.md, physics-spec §3) with the netlist's numbers:
     * 1/k = L^3/(48 E I) + L/(4 kappa G A) + 1/(2 k_pin), Cowper's kappa,
     * |X| = m_u e w^2 / |k - m w^2 + i c w|, m = the disc (the shaft's 1.6e-4 kg
     * moves |X| by < 2e-5). */
    const double E = 210e9, nu = 0.3, L = 0.5, d = 0.02, kpin = 1e10, m = 10, w = 200;
    const double A = M_PI * d * d / 4, I = M_PI * pow(d, 4) / 64, G = E / (2 * (1 + nu));
    const double kappa = 6 * (1 + nu) / (7 + 6 * nu);
    const double k = 1 / (pow(L, 3) / (48 * E * I) + L / (4 * kappa * G * A) + 1 / (2 * kpin));
    const double f = 10 * 1e-4 * w * w; /* m_u e w^2 [N] */
    const double x50 = f / hypot(k - m * w * w, 50 * w), x5000 = f / hypot(k - m * w * w, 5000 * w);
    /* c = 50 N s/m: the free vibration from rest is left with (1 + w/w_n)
     * e^{-c t/(2m)} = 0.35 % of |X| at t = 2.5 s; the integration error is at
     * most the local error (rtol + atol/|X| = 7e-7) times the steps per decay
     * time 2m/c (1.2e4 steps/s x 0.4 s): 0.33 %. */
    ck_assert_double_eq_tol(base, x50, 7e-3 * x50);
    /* c = 5000 N s/m: no remnant (e^{-625}); local error 2.7e-6 times about
     * 40 steps per decay time: 1.1e-4. */
    ck_assert_double_eq_tol(c_top, x5000, 2e-4 * x5000);
    /* The top-level $c and the two block parameters set the same model: the
     * same arithmetic, so the same numbers up to the CSV's 12 digits. */
    ck_assert_double_eq_tol(c_blk, c_top, 1e-11 * c_top);
    /* The response from rest is linear in the unbalance: twice e, twice the
     * amplitude (remnant included), up to both runs' integration errors. */
    ck_assert_double_eq_tol(e2 / base, 2.0, 2 * 2 * 3.3e-3);
    char *js = read_tmp("set_c/summary.json");
    ck_assert_ptr_nonnull(js);
    ck_assert_ptr_nonnull(strstr(js, "\"c\": \"5000 N*s/m\""));
    free(js);
}
END_TEST

START_TEST(test_solver_failure_exit_1)
{
    /* An oscillator that needs far more than 5 IDA steps for 1 s. */
    FILE *fp = fopen(TMP "/max_steps.yaml", "w");
    ck_assert_ptr_nonnull(fp);
    fputs("netlist: 1\nblocks:\n"
          "  - {name: m, type: mass.point2, params: {mass: 1 kg}}\n"
          "  - {name: k, type: spring.linear, params: {kxx: 1e4 N/m, kyy: 1e4 N/m}}\n"
          "connections:\n  - [m.p, k.a]\n  - [ground, k.b]\n"
          "environment: {gravity: [0, -9.81 m/s^2]}\n"
          "solver: {max_steps: 5}\n"
          "analyses:\n  - {name: short, type: transient, speed: 100 rad/s, t_stop: 1 s,\n"
          "     dt_out: 1 ms, outputs: [m.x, m.y], file: short.csv}\n",
          fp);
    ck_assert_int_eq(fclose(fp), 0);
    rd_test_rm_rf(TMP "/max_steps");
    proc p = RUN("max_steps", "run", TMP "/max_steps.yaml", "-o", TMP "/max_steps", "--no-plots");
    ck_assert_msg(p.code == 1, "exit %d: %s", p.code, p.err);
    ck_assert_ptr_nonnull(strstr(p.err, "rotordyn: error: transient 'short'"));
    ck_assert_ptr_nonnull(strstr(p.err, "max_steps"));
    proc_free(&p);
    char *js = read_tmp("max_steps/summary.json");
    ck_assert_ptr_nonnull(js);
    ck_assert_ptr_nonnull(strstr(js, "\"status\": \"failed\""));
    free(js);
}
END_TEST

START_TEST(test_progress_and_quiet)
{
    rd_test_rm_rf(TMP "/progress");
    proc p = RUN("progress", "run", JEFFCOTT, "-o", TMP "/progress", "--no-plots");
    ck_assert_int_eq(p.code, 0);
    /* stderr is a file: plain lines at every 10 % of the 3 s, no bar */
    size_t n = strlen(p.err);
    char *lines = malloc(n + 2); /* "\n" + stderr: every line starts after a newline */
    ck_assert_ptr_nonnull(lines);
    lines[0] = '\n';
    memcpy(lines + 1, p.err, n + 1);
    for (int pc = 10; pc <= 100; pc += 10) {
        char want[32];
        snprintf(want, sizeof(want), "\nsteady: %3d%% (", pc);
        ck_assert_msg(strstr(lines, want), "no %d %% line in:\n%s", pc, p.err);
    }
    free(lines);
    ck_assert_ptr_nonnull(strstr(p.err, "steady: done 3/3 s"));
    ck_assert_ptr_null(strchr(p.err, '\r'));
    ck_assert_ptr_nonnull(strstr(p.err, "rotordyn: transient 'steady': ok"));
    proc_free(&p);
    rd_test_rm_rf(TMP "/quiet");
    proc q = RUN("quiet", "run", JEFFCOTT, "-o", TMP "/quiet", "--no-plots", "--quiet");
    ck_assert_int_eq(q.code, 0);
    ck_assert_str_eq(q.err, "");
    ck_assert_str_eq(q.out, "");
    ck_assert(exists(TMP "/quiet/jeffcott.csv"));
    proc_free(&q);
}
END_TEST

/* ---- a real Ctrl-C during a parameter sweep ---- */

static int tmp_files;

static int find_tmp(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
    (void)st;
    (void)flag;
    tmp_files += strstr(path + ftw->base, ".tmp") != NULL;
    return 0;
}

/* Jeffcott, four damping values, one point at a time; each point a 20 s
 * transient (about 0.5 s in a Debug build), so the sweep is still running
 * when the first point's folder appears. */
static void write_sweep_netlist(void)
{
    char *j = rd_file_read(JEFFCOTT, NULL);
    ck_assert_ptr_nonnull(j);
    char *an = strstr(j, "\nanalyses:");
    ck_assert_ptr_nonnull(an);
    an[1] = '\0';
    FILE *fp = fopen(TMP "/sweep.yaml", "w");
    ck_assert_ptr_nonnull(fp);
    fprintf(fp,
            "%sanalyses:\n  - name: sweep_c\n    type: parameter_sweep\n    parameter: c\n"
            "    values: [50 N*s/m, 100 N*s/m, 200 N*s/m, 400 N*s/m]\n    jobs: 1\n"
            "    file: sweep.csv\n"
            "    analysis: {name: point, type: transient, speed: $speed, t_stop: 20 s,\n"
            "               dt_out: 10 ms, outputs: [disc.x, disc.y], file: point.csv}\n",
            j);
    ck_assert_int_eq(fclose(fp), 0);
    free(j);
}

/* Poll for path; false after a timeout that only guards a hang: 3/4 of the
 * test's own timeout (60 s times CK_TIMEOUT_MULTIPLIER, 10 under sanitizers). */
static bool wait_for(const char *path)
{
    const char *mult = getenv("CK_TIMEOUT_MULTIPLIER");
    double limit = 45 * (mult && atof(mult) >= 1 ? atof(mult) : 1), t0 = rd_test_now_s();
    while (!exists(path)) {
        if (rd_test_now_s() - t0 > limit)
            return false;
        nanosleep(&(struct timespec){0, 5000000}, NULL);
    }
    return true;
}

/* The sweep's CSV: its header, then only whole rows, each ending with the
 * status of its point; returns the number of rows. */
static size_t check_sweep_rows(char *csv)
{
    ck_assert_ptr_nonnull(csv);
    ck_assert(strncmp(csv, "c[N*s/m],status\n", 16) == 0);
    size_t rows = 0;
    for (char *s = csv + 16; *s; rows++) {
        char *nl = strchr(s, '\n');
        ck_assert_msg(nl, "a row without its end: '%s'", s);
        *nl = '\0';
        const char *st = strrchr(s, ',');
        ck_assert_ptr_nonnull(st);
        ck_assert_msg(strcmp(st, ",ok") == 0 || strcmp(st, ",partial") == 0, "row '%s'", s);
        s = nl + 1;
    }
    return rows;
}

START_TEST(test_sigint_parameter_sweep)
{
    write_sweep_netlist();
    rd_test_rm_rf(TMP "/sigint");
    const char *args[] = {"run", TMP "/sweep.yaml", "-o", TMP "/sigint", "--no-plots", NULL};
    pid_t pid = start(NULL, "sigint", args);
    /* The first point's folder appears when its transient opens its CSV: the
     * sweep is then under way, with three points to go. */
    bool seen = wait_for(TMP "/sigint/sweep_c/c=50");
    if (!seen)
        kill(-pid, SIGKILL);
    ck_assert_msg(seen, "the first point's folder never appeared");
    ck_assert_int_eq(kill(-pid, SIGINT), 0); /* the whole group, as a terminal's Ctrl-C */
    proc p = finish(pid, "sigint");
    /* An interrupted run keeps its results and exits normally: 0, with the
     * analysis marked partial (docs/cli.md, exit codes). */
    ck_assert_msg(p.code == 0, "exit %d: %s", p.code, p.err);
    ck_assert_ptr_nonnull(strstr(p.err, "interrupted; results so far are kept"));
    proc_free(&p);
    char *js = read_tmp("sigint/summary.json");
    ck_assert_ptr_nonnull(js);
    const char *an = strstr(js, "\"name\": \"sweep_c\",\n      \"type\": \"parameter_sweep\"");
    ck_assert_ptr_nonnull(an);
    ck_assert_ptr_nonnull(strstr(an, "\"status\": \"partial\""));
    free(js);
    char *csv = read_tmp("sigint/sweep.csv");
    size_t rows = check_sweep_rows(csv);
    free(csv);
    ck_assert_uint_ge(rows, 1);
    ck_assert_uint_lt(rows, 4); /* stopped before the end */
    tmp_files = 0;
    ck_assert_int_eq(nftw(TMP "/sigint", find_tmp, 16, FTW_PHYS), 0);
    ck_assert_int_eq(tmp_files, 0);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("cli");
    TCase *tc = tcase_create("cli");
    tcase_set_timeout(tc, 60);
    tcase_add_unchecked_fixture(tc, setup, NULL);
    tcase_add_test(tc, test_help_every_command);
    tcase_add_test(tc, test_plot_kinds_listed);
    tcase_add_test(tc, test_version);
    tcase_add_test(tc, test_unknown_command_and_options);
    tcase_add_test(tc, test_check_good_examples);
    tcase_add_test(tc, test_check_bounds);
    tcase_add_test(tc, test_output_not_followed);
    tcase_add_test(tc, test_check_broken_netlists);
    tcase_add_test(tc, test_set_changes_result);
    tcase_add_test(tc, test_solver_failure_exit_1);
    tcase_add_test(tc, test_progress_and_quiet);
    tcase_add_test(tc, test_sigint_parameter_sweep);
    suite_add_tcase(s, tc);
    int failed = rd_test_run(s, CK_FORK_GETENV);
    return failed != 0;
}
