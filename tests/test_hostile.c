/* test_hostile.c - hostile input and faults (issue 19, docs/security.md): a
 * netlist is untrusted input, and a run is stopped, starved or lied to.
 * Each test is the regression test of one defect the issue reproduced:
 *   item 1  outputs never go through a symbolic link to a folder inside -o;
 *           --report's template is checked before anything runs;
 *   item 2  nesting depth and node count are bounded while parsing (100k
 *           levels refused in well under a second), the "after alias
 *           expansion" message only with aliases, a FIFO as the netlist is
 *           refused instead of blocking open(2);
 *   item 3  SIGTERM and SIGHUP stop a run like Ctrl-C: results kept, status
 *           partial, summary.json written, no NAME.tmpPID left;
 *   item 4  with a 20 KB file-size limit (a full disk without root: RLIMIT_FSIZE
 *           in the child, SIGXFSZ ignored) a CSV that cannot be written is not
 *           told as written nor listed, a truncated PNG is found (run: a
 *           warning in summary.json; plot: exit 1) and removed; a second
 *           run with --analysis keeps the other analyses' records;
 *   item 7  `plot` names a bad cell with file:line:col (a column silently
 *           vanished); a 200,000-row noisy CSV plots in seconds (18.8 s),
 *           its lines decimated for drawing with a note;
 *   item 5  a transient without outputs on a model without a rotor node says
 *           why instead of exiting 2 in silence; a fit spec without
 *           data.file and a NUL byte in a CSV are located (file:line:col);
 *   item 9  `outputs: []` leaks nothing (seen by LeakSanitizer in the
 *           sanitizer build).
 * Outputs go to BUILD/tests/hostile_tmp. */
#define _POSIX_C_SOURCE 200809L
#define _XOPEN_SOURCE 700 /* nftw */
#include <check.h>

#include <ftw.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "base/fileio.h"
#include "base/rd_status.h"
#include "io/node.h"
#include "support/rd_test.h"

#define TMP "hostile_tmp"
#define JEFFCOTT RD_SOURCE_DIR "/examples/linear/jeffcott.yaml"

static void setup(void)
{
    mkdir(TMP, 0755);
}

/* The limit on the time a step that is supposed to be instant may take:
 * 1 s, times the sanitizer build's slow-down (CK_TIMEOUT_MULTIPLIER). */
static double instant_s(void)
{
    const char *m = getenv("CK_TIMEOUT_MULTIPLIER");
    return m && atof(m) >= 1 ? atof(m) : 1;
}

/* Wait for pid at most limit seconds; its exit code, or -1 after killing it
 * (its process group) when it did not end in time. */
static int wait_limited(pid_t pid, double limit)
{
    double t0 = rd_test_now_s();
    int st;
    while (waitpid(pid, &st, WNOHANG) == 0) {
        if (rd_test_now_s() - t0 > limit) {
            kill(-pid, SIGKILL);
            waitpid(pid, &st, 0);
            return -1;
        }
        nanosleep(&(struct timespec){0, 5000000}, NULL);
    }
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

static int tmp_files;

static int find_tmp(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
    (void)st;
    (void)flag;
    tmp_files += strstr(path + ftw->base, ".tmp") != NULL;
    return 0;
}

/* Jeffcott with its transient made long (t_stop) into TMP/name.yaml. */
static const char *jeffcott_with(const char *name, const char *from, const char *to)
{
    char *j = rd_file_read(JEFFCOTT, NULL);
    ck_assert_ptr_nonnull(j);
    char *at = strstr(j, from);
    ck_assert_ptr_nonnull(at);
    char *t = malloc(strlen(j) + strlen(to) + 1);
    ck_assert_ptr_nonnull(t);
    sprintf(t, "%.*s%s%s", (int)(at - j), j, to, at + strlen(from));
    char file[128];
    snprintf(file, sizeof(file), "%s.yaml", name);
    const char *path = rd_test_write(TMP, file, t);
    free(j);
    free(t);
    return path;
}

/* ---- item 2: bounded loaders ---- */

/* 100,000 nested flow sequences (a 200 KB file) took 195 s: the depth was
 * checked only after libyaml had built the whole document. */
START_TEST(test_deep_nesting_refused_fast)
{
    size_t levels = 100000, len = 0;
    char *text = malloc(2 * levels + 64);
    ck_assert_ptr_nonnull(text);
    len += (size_t)sprintf(text, "netlist: 1\nblocks: ");
    memset(text + len, '[', levels);
    memset(text + len + levels, ']', levels);
    len += 2 * levels;
    text[len] = '\0';
    rd_diag d;
    rd_diag_init(&d);
    double t0 = rd_test_now_s();
    rd_node *root = rd_yaml_load_string("deep.yaml", text, len, &d);
    double dt = rd_test_now_s() - t0;
    ck_assert_ptr_null(root);
    ck_assert(rd_test_diag_has(&d, "nested too deeply (more than 200 levels)"));
    ck_assert_int_eq(d.items[0].line, 2);
    ck_assert_int_eq(d.items[0].col, 8 + 200); /* the 201st '[' */
    ck_assert_msg(dt < 0.1 * instant_s(), "refused after %.3f s", dt);
    rd_diag_free(&d);
    free(text);
}
END_TEST

/* More than 100,000 nodes as written: refused while reading, and the message
 * speaks of alias expansion only when there are aliases. */
START_TEST(test_node_count_message)
{
    size_t n = 100001;
    char *text = malloc(2 * n + 64);
    ck_assert_ptr_nonnull(text);
    size_t len = (size_t)sprintf(text, "netlist: 1\nblocks: [");
    for (size_t i = 0; i < n; i++)
        len += (size_t)sprintf(text + len, "%s1", i ? "," : "");
    len += (size_t)sprintf(text + len, "]\n");
    rd_diag d;
    rd_diag_init(&d);
    ck_assert_ptr_null(rd_yaml_load_string("big.yaml", text, len, &d));
    ck_assert(rd_test_diag_has(&d, "document too large: more than 100000 nodes"));
    ck_assert_ptr_null(strstr(d.items[0].msg, "alias"));
    rd_diag_free(&d);
    free(text);
    /* with aliases the expansion is what is too large */
    const char *bomb = "netlist: 1\na: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n"
                       "b: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a, *a]\n"
                       "c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b, *b]\n"
                       "e: &e [*c, *c, *c, *c, *c, *c, *c, *c, *c, *c]\n"
                       "f: [*e, *e, *e, *e, *e, *e, *e, *e, *e, *e, *e]\n";
    rd_diag_init(&d);
    ck_assert_ptr_null(rd_yaml_load_string("bomb.yaml", bomb, strlen(bomb), &d));
    ck_assert(rd_test_diag_has(&d, "more than 100000 nodes after alias expansion"));
    rd_diag_free(&d);
}
END_TEST

/* A FIFO given as the netlist blocked in open(2) for ever; now it is
 * refused at once, as is a folder. */
START_TEST(test_fifo_netlist_refused)
{
    const char *fifo = TMP "/fifo.yaml";
    unlink(fifo);
    ck_assert_int_eq(mkfifo(fifo, 0600), 0);
    const char *args[] = {"check", fifo, NULL};
    pid_t pid = rd_test_spawn(NULL, TMP "/fifo.out", TMP "/fifo.err", args);
    int code = wait_limited(pid, 5 * instant_s());
    ck_assert_msg(code != -1, "check blocked on a FIFO");
    ck_assert_int_eq(code, 2);
    char *err = rd_file_read(TMP "/fifo.err", NULL);
    ck_assert_ptr_nonnull(err);
    ck_assert_ptr_nonnull(strstr(err, "fifo.yaml: error: cannot open: not a regular file"));
    free(err);
    ck_assert_ptr_null(rd_file_read(fifo, NULL));
    ck_assert_ptr_null(rd_file_read(TMP, NULL)); /* a folder */
    unlink(fifo);
}
END_TEST

/* ---- item 1: outputs stay inside -o ---- */

/* A symbolic link to a folder elsewhere, planted inside the output folder:
 * `file: sub/x.csv` wrote through it; now nothing is written below it. */
START_TEST(test_linked_folder_not_followed)
{
    rd_test_rm_rf(TMP "/linked");
    rd_test_rm_rf(TMP "/elsewhere");
    ck_assert_int_eq(rd_mkdirs(TMP "/linked", NULL), RD_OK);
    ck_assert_int_eq(rd_mkdirs(TMP "/elsewhere", NULL), RD_OK);
    ck_assert_int_eq(symlink("../elsewhere", TMP "/linked/sub"), 0);
    const char *nl = jeffcott_with("linked", "file: jeffcott.csv", "file: sub/deeper/j.csv");
    const char *args[] = {"run", nl, "-o", TMP "/linked", "--no-plots", NULL};
    pid_t pid = rd_test_spawn(NULL, TMP "/linked.out", TMP "/linked.err", args);
    ck_assert_int_eq(rd_test_wait(pid), 1);
    char *err = rd_file_read(TMP "/linked.err", NULL);
    ck_assert_ptr_nonnull(err);
    ck_assert_msg(strstr(err, "cannot write below '" TMP "/linked/sub': it is a symbolic link"),
                  "%s", err);
    free(err);
    struct stat st;
    ck_assert_int_ne(stat(TMP "/elsewhere/deeper", &st), 0);
    /* the library call, for a file directly in the linked folder */
    ck_assert_int_eq(rd_out_confine(TMP "/linked/"), RD_OK);
    rd_afile f;
    ck_assert_int_eq(rd_afile_open(&f, TMP "/linked/sub/x.csv", NULL), RD_EIO);
    ck_assert_int_ne(stat(TMP "/elsewhere/x.csv", &st), 0);
    ck_assert_int_eq(rd_afile_open(&f, TMP "/linked/real/x.csv", NULL), RD_OK);
    fputs("x\n", f.fp);
    ck_assert_int_eq(rd_afile_commit(&f), RD_OK);
    ck_assert_int_eq(rd_out_confine(NULL), RD_OK);
}
END_TEST

/* --report names a template on the command line: one that cannot be read
 * is an input error before the run (it failed after the whole run). */
START_TEST(test_report_template_checked)
{
    const char *args[] = {"check", JEFFCOTT, "--report", TMP, NULL};
    pid_t pid = rd_test_spawn(NULL, TMP "/rep.out", TMP "/rep.err", args);
    ck_assert_int_eq(rd_test_wait(pid), 2);
    char *err = rd_file_read(TMP "/rep.err", NULL);
    ck_assert_ptr_nonnull(err);
    ck_assert_ptr_nonnull(strstr(err, TMP ": error: --report: cannot read the template: it is a "
                                          "folder"));
    free(err);
}
END_TEST

/* ---- item 3: SIGTERM and SIGHUP ---- */

/* A 200 s transient (tens of seconds of work) is stopped by sig once its
 * temporary CSV exists: exit 0, "partial" in summary.json, no .tmp file. */
static void stop_with(int sig, const char *tag)
{
    char dir[128], out[160], err[160], csvtmp[192];
    snprintf(dir, sizeof(dir), TMP "/%s", tag);
    snprintf(out, sizeof(out), "%s.out", dir);
    snprintf(err, sizeof(err), "%s.err", dir);
    rd_test_rm_rf(dir);
    const char *nl = jeffcott_with(tag, "t_stop: 3 s", "t_stop: 200 s");
    const char *args[] = {"run", nl, "-o", dir, "--no-plots", NULL};
    pid_t pid = rd_test_spawn(NULL, out, err, args);
    snprintf(csvtmp, sizeof(csvtmp), "%s/jeffcott.csv.tmp%ld", dir, (long)pid);
    double t0 = rd_test_now_s();
    struct stat st;
    while (stat(csvtmp, &st) != 0 && rd_test_now_s() - t0 < 30 * instant_s())
        nanosleep(&(struct timespec){0, 5000000}, NULL);
    ck_assert_msg(stat(csvtmp, &st) == 0, "%s never appeared", csvtmp);
    ck_assert_int_eq(kill(pid, sig), 0);
    int code = wait_limited(pid, 30 * instant_s());
    char *e = rd_file_read(err, NULL);
    ck_assert_ptr_nonnull(e);
    ck_assert_msg(code == 0, "%s: exit %d: %s", tag, code, e);
    ck_assert_ptr_nonnull(strstr(e, "interrupted; results so far are kept"));
    free(e);
    char path[256];
    snprintf(path, sizeof(path), "%s/summary.json", dir);
    char *js = rd_file_read(path, NULL);
    ck_assert_ptr_nonnull(js);
    ck_assert_ptr_nonnull(strstr(js, "\"status\": \"partial\""));
    free(js);
    snprintf(path, sizeof(path), "%s/jeffcott.csv", dir);
    ck_assert_int_eq(stat(path, &st), 0);
    tmp_files = 0;
    ck_assert_int_eq(nftw(dir, find_tmp, 16, FTW_PHYS), 0);
    ck_assert_int_eq(tmp_files, 0);
}

START_TEST(test_sigterm_like_sigint)
{
    stop_with(SIGTERM, "sigterm");
}
END_TEST

START_TEST(test_sighup_like_sigint)
{
    stop_with(SIGHUP, "sighup");
}
END_TEST

/* ---- item 4: files reported written only when they are ---- */

/* Run rotordyn ARGS with files limited to limit bytes (the disk is "full"
 * there: write(2) fails with EFBIG), stderr to err; its exit code. */
static int run_fsize_limited(rlim_t limit, const char *err, const char *const *args)
{
    pid_t pid = fork();
    ck_assert_int_ge(pid, 0);
    if (pid == 0) {
        int fd = open(err, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        int nul = open("/dev/null", O_WRONLY);
        if (fd < 0 || nul < 0 || dup2(fd, 2) < 0 || dup2(nul, 1) < 0)
            _exit(127);
        signal(SIGXFSZ, SIG_IGN); /* stays ignored across exec */
        struct rlimit rl = {limit, limit};
        if (setrlimit(RLIMIT_FSIZE, &rl) != 0)
            _exit(127);
        const char *argv[16] = {"rotordyn"};
        for (int i = 0; args[i] && i < 14; i++)
            argv[i + 1] = args[i];
        execv(RD_BINARY_DIR "/rotordyn", (char *const *)argv);
        _exit(127);
    }
    return rd_test_wait(pid);
}

START_TEST(test_full_disk_not_reported)
{
    /* the 3 s transient's CSV (6000 rows, ~400 KB) does not fit: the run
     * fails, and the CSV is neither told as written nor in summary.json */
    rd_test_rm_rf(TMP "/full");
    const char *a1[] = {"run", JEFFCOTT, "-o", TMP "/full", "--no-plots", "-q", NULL};
    ck_assert_int_eq(run_fsize_limited(20000, TMP "/full.err", a1), 1);
    char *err = rd_file_read(TMP "/full.err", NULL),
         *js = rd_file_read(TMP "/full/summary.json", NULL);
    ck_assert_ptr_nonnull(err);
    ck_assert_ptr_nonnull(js);
    ck_assert_msg(strstr(err, "cannot write '" TMP "/full/jeffcott.csv': File too large"), "%s",
                  err);
    ck_assert_ptr_null(strstr(err, "wrote " TMP "/full/jeffcott.csv"));
    ck_assert_ptr_null(strstr(js, "\"path\": \"" TMP "/full/jeffcott.csv\""));
    ck_assert_ptr_nonnull(strstr(js, "\"status\": \"failed\""));
    free(err);
    free(js);
    struct stat st;
    ck_assert_int_ne(stat(TMP "/full/jeffcott.csv", &st), 0);
    /* 0.05 s: the CSV (6 KB) fits, its figure (> 20 KB) does not */
    rd_test_rm_rf(TMP "/fullfig");
    const char *nl = jeffcott_with("fullfig", "t_stop: 3 s", "t_stop: 0.05 s");
    const char *a2[] = {"run", nl, "-o", TMP "/fullfig", NULL};
    ck_assert_int_eq(run_fsize_limited(20000, TMP "/fullfig.err", a2), 0);
    err = rd_file_read(TMP "/fullfig.err", NULL);
    js = rd_file_read(TMP "/fullfig/summary.json", NULL);
    ck_assert_ptr_nonnull(err);
    ck_assert_ptr_nonnull(js);
    ck_assert_msg(strstr(err, "cannot write '" TMP "/fullfig/jeffcott.png': the png file is "
                              "incomplete"),
                  "%s", err);
    ck_assert_ptr_nonnull(strstr(err, "wrote " TMP "/fullfig/jeffcott.csv"));
    ck_assert_ptr_null(strstr(err, "wrote " TMP "/fullfig/jeffcott.png"));
    ck_assert_ptr_null(strstr(js, "jeffcott.png"));
    ck_assert_ptr_nonnull(strstr(js, "no transient plot for " TMP "/fullfig/jeffcott.csv"));
    free(err);
    free(js);
    ck_assert_int_ne(stat(TMP "/fullfig/jeffcott.png", &st), 0);
    /* `plot` of that CSV exits 1 (it exited 0 with a truncated PNG) */
    const char *a3[] = {"plot", TMP "/fullfig/jeffcott.csv", "-q", NULL};
    ck_assert_int_eq(run_fsize_limited(20000, TMP "/fullplot.err", a3), 1);
    ck_assert_int_ne(stat(TMP "/fullfig/jeffcott.png", &st), 0);
}
END_TEST

/* `run --analysis b` into a folder with the files of analyses a and b: the
 * new summary.json has b's new record and a's old one (it had only b's). */
START_TEST(test_summary_keeps_earlier_records)
{
    const char *nl = rd_test_write(
        TMP, "two.yaml",
        "netlist: 1\nblocks:\n"
        "  - {name: m, type: mass.point2, params: {mass: 1 kg}}\n"
        "  - {name: k, type: spring.linear, params: {kxx: 1e4 N/m, kyy: 1e4 N/m}}\n"
        "  - {name: c, type: damper.linear, params: {cxx: 1 N*s/m, cyy: 1 N*s/m}}\n"
        "connections: [[m.p, k.a, c.a], [ground, k.b, c.b]]\nanalyses:\n"
        "  - {name: a, type: transient, speed: 0 rad/s, t_stop: 0.01 s, outputs: [m.p.x], "
        "file: a.csv}\n"
        "  - {name: b, type: transient, speed: 0 rad/s, t_stop: 0.01 s, outputs: [m.p.y], "
        "file: b.csv}\n");
    rd_test_rm_rf(TMP "/two");
    const char *all[] = {"run", nl, "-o", TMP "/two", "--no-plots", "-q", NULL};
    ck_assert_int_eq(rd_test_wait(rd_test_spawn(NULL, TMP "/two.out", TMP "/two.err", all)), 0);
    const char *only_b[] = {"run", nl,           "-o", TMP "/two", "--no-plots",
                            "-q",  "--analysis", "b",  NULL};
    for (int k = 0; k < 2; k++) /* twice: a's record is kept once, marked once */
        ck_assert_int_eq(rd_test_wait(rd_test_spawn(NULL, TMP "/two.out", TMP "/two.err", only_b)),
                         0);
    char *js = rd_file_read(TMP "/two/summary.json", NULL);
    ck_assert_ptr_nonnull(js);
    const char *b = strstr(js, "\n      \"name\": \"b\"");
    const char *a = strstr(js, "\n      \"earlier_run\": true,\n      \"name\": \"a\"");
    ck_assert_msg(b && a && b < a, "%s", js);
    ck_assert_ptr_null(strstr(a + 40, "\"name\": \"a\",\n      \"type\""));
    ck_assert_ptr_null(strstr(b + 1, "\n      \"name\": \"b\""));
    ck_assert_ptr_nonnull(strstr(a, "\"path\": \"" TMP "/two/a.csv\""));
    const char *e = strstr(js, "earlier_run");
    ck_assert_ptr_null(strstr(e + 1, "earlier_run"));
    free(js);
}
END_TEST

/* ---- item 7: plot ---- */

START_TEST(test_plot_bad_cell_and_big_csv)
{
    rd_test_write(TMP, "badcell.csv",
                  "time[s],disc.x[m],disc.y[m]\n0,1e-4,2e-4\n1e-3,4e-4,3e-4\n2e-3,\xff\xfe,5e-4\n");
    const char *a1[] = {"plot", TMP "/badcell.csv", "-o", TMP "/badplot", NULL};
    ck_assert_int_eq(rd_test_wait(rd_test_spawn(NULL, TMP "/bad.out", TMP "/bad.err", a1)), 0);
    char *err = rd_file_read(TMP "/bad.err", NULL);
    ck_assert_ptr_nonnull(err);
    ck_assert_msg(strstr(err, TMP "/badcell.csv:4:6: warning: column 'disc.x[m]': '\\xFF\\xFE' "
                                  "is not a number; the column is not plotted"),
                  "%s", err);
    free(err);
    /* 200,000 rows of noise: every segment crosses others, the worst case of
     * the cairo driver (18.8 s before decimation on this machine) */
    FILE *fp = fopen(TMP "/noise.csv", "w");
    ck_assert_ptr_nonnull(fp);
    fputs("time[s],disc.x[m],disc.y[m]\n", fp);
    uint64_t st = 1;
    for (int i = 0; i < 200000; i++)
        fprintf(fp, "%.6g,%.6g,%.6g\n", i * 1e-5, rd_test_urand(&st, -1e-4, 1e-4),
                rd_test_urand(&st, -1e-4, 1e-4));
    ck_assert_int_eq(fclose(fp), 0);
    const char *a2[] = {"plot", TMP "/noise.csv", "-o", TMP "/noiseplot", NULL};
    double t0 = rd_test_now_s();
    ck_assert_int_eq(rd_test_wait(rd_test_spawn(NULL, TMP "/noise.out", TMP "/noise.err", a2)), 0);
    double dt = rd_test_now_s() - t0;
    ck_assert_msg(dt < 6 * instant_s(), "200,000 rows plotted in %.1f s", dt);
    err = rd_file_read(TMP "/noise.err", NULL);
    ck_assert_ptr_nonnull(err);
    ck_assert_msg(strstr(err, "noise.png: 200000 points drawn as 4000 (lines decimated"), "%s",
                  err);
    ck_assert_msg(strstr(err, "noise_orbit_disc.png: 200000 points drawn as 8001"), "%s", err);
    free(err);
}
END_TEST

/* ---- items 5 and 9: default outputs ---- */

/* `outputs: []` means the default outputs (and leaked the empty array); on a
 * model without a rotor node there is no default: an error says so at the
 * analysis (exit 2 printed nothing). */
START_TEST(test_default_outputs)
{
    const char *an = "  - {name: t, type: transient, speed: 100 rad/s, t_stop: 0.01 s, "
                     "outputs: []}\n";
    ck_assert_int_eq(rd_test_run_netlist(RD_SOURCE_DIR "/tests/data/jeffcott.yaml", TMP,
                                         "empty_outputs", NULL, an),
                     0);
    char *csv = rd_test_read_out(TMP, "empty_outputs", "transient.csv");
    ck_assert(strncmp(csv, "time[s],unb.at.x[m],unb.at.y[m]\n", 32) == 0);
    free(csv);
    const char *nl = rd_test_write(TMP, "no_rotor.yaml",
                                   "netlist: 1\nblocks:\n"
                                   "  - {name: m, type: mass.point2, params: {mass: 1 kg}}\n"
                                   "  - {name: k, type: spring.linear, params: {kxx: 1e4 N/m, "
                                   "kyy: 1e4 N/m}}\n"
                                   "connections: [[m.p, k.a], [ground, k.b]]\n"
                                   "analyses:\n"
                                   "  - {name: t, type: transient, speed: 0 rad/s, t_stop: 1 s}\n");
    const char *args[] = {"check", nl, NULL};
    pid_t pid = rd_test_spawn(NULL, TMP "/norotor.out", TMP "/norotor.err", args);
    ck_assert_int_eq(rd_test_wait(pid), 2);
    char *err = rd_file_read(TMP "/norotor.err", NULL);
    ck_assert_ptr_nonnull(err);
    ck_assert_msg(strstr(err, "no_rotor.yaml:7:5: error: analysis 't': no outputs given and the "
                              "model has no rotor node"),
                  "%s", err);
    free(err);
}
END_TEST

/* Item 5: errors of fit specs and their CSV data carry their place: a fit
 * spec without data.file ("data.file must be a scalar" had none) and a NUL
 * byte in a CSV (file only before) at its line and column. */
START_TEST(test_fit_errors_located)
{
    rd_test_write(TMP, "fitnofile.yaml",
                  "fit: 1\nname: x\ndata:\n  columns: {flux_density: B, yield_stress: t}\n"
                  "  units: {flux_density: T, yield_stress: kPa}\n"
                  "model: {yield_stress: rational, constitutive: none}\n");
    const char *a1[] = {"fit", TMP "/fitnofile.yaml", "-o", TMP "/fitout", NULL};
    ck_assert_int_eq(rd_test_wait(rd_test_spawn(NULL, TMP "/fit1.out", TMP "/fit1.err", a1)), 2);
    char *err = rd_file_read(TMP "/fit1.err", NULL);
    ck_assert_ptr_nonnull(err);
    ck_assert_msg(strstr(err, "fitnofile.yaml:4:3: error: data.file is required"), "%s", err);
    free(err);
    FILE *fp = fopen(TMP "/nul.csv", "wb");
    ck_assert_ptr_nonnull(fp);
    fwrite("B,t\n0.1,2\n0.2,\0003\n", 1, 18, fp);
    fclose(fp);
    rd_test_write(TMP, "fitnul.yaml",
                  "fit: 1\nname: x\ndata:\n  file: nul.csv\n"
                  "  columns: {flux_density: B, yield_stress: t}\n"
                  "  units: {flux_density: T, yield_stress: kPa}\n"
                  "model: {yield_stress: rational, constitutive: none}\n");
    const char *a2[] = {"fit", TMP "/fitnul.yaml", "-o", TMP "/fitout", NULL};
    ck_assert_int_eq(rd_test_wait(rd_test_spawn(NULL, TMP "/fit2.out", TMP "/fit2.err", a2)), 2);
    err = rd_file_read(TMP "/fit2.err", NULL);
    ck_assert_ptr_nonnull(err);
    ck_assert_msg(strstr(err, "nul.csv:3:5: error: binary data (NUL byte) in a CSV file"), "%s",
                  err);
    free(err);
}
END_TEST

/* Item 8: physically absurd runs are not `ok`. An unbalance of 1e6 kg x 1 m
 * on ball bearings ran `ok` with disc.x = 14,350 m after 5 ms: it stops as a
 * runaway (exit 1) naming the net, the time and why. A speed of 1e300 rad/s
 * failed IDA's initial condition naming neither block nor time. A rotor
 * without stiffness and damping to ground is warned about at build time. */
START_TEST(test_absurd_runs)
{
    const char *ball = RD_SOURCE_DIR "/tests/data/ball_rotor.yaml";
    const char *subs[] = {"mass: 29.594 kg, eccentricity: 0.15 mm",
                          "mass: 1e6 kg, eccentricity: 1 m", NULL};
    const char *tr = "  - {name: t, type: transient, speed: 500 rad/s, t_stop: 5 ms, dt_out: "
                     "0.05 ms, outputs: [disc.x]}\n";
    ck_assert_int_eq(rd_test_run_netlist(ball, TMP, "runaway", subs, tr), 1);
    char *js = rd_test_read_out(TMP, "runaway", "summary.json");
    const char *why = strstr(js, "runaway at t = ");
    ck_assert_msg(why && strstr(why, "of net 'shaft.n") && strstr(why, ", beyond "), "%.2000s", js);
    free(js);
    const char *fast = "  - {name: t, type: transient, speed: 1e300 rad/s, t_stop: 1 ms}\n";
    ck_assert_int_eq(rd_test_run_netlist(ball, TMP, "ic_fail", NULL, fast), 1);
    js = rd_test_read_out(TMP, "ic_fail", "summary.json");
    const char *ic = strstr(js, "IDACalcIC");
    ck_assert_msg(ic && strstr(ic, "; block '") &&
                      strstr(ic, "returned a non-finite residual at t = 0 s"),
                  "%.2000s", js);
    free(js);
    const char *args[] = {"check",       JEFFCOTT,    "--set",       "pin_l.kxx=0", "--set",
                          "pin_l.kyy=0", "--set",     "pin_r.kxx=0", "--set",       "pin_r.kyy=0",
                          "--set",       "c=0 N*s/m", NULL};
    ck_assert_int_eq(rd_test_wait(rd_test_spawn(NULL, TMP "/free.out", TMP "/free.err", args)), 0);
    char *err = rd_file_read(TMP "/free.err", NULL);
    ck_assert_ptr_nonnull(err);
    ck_assert_msg(strstr(err, "jeffcott.yaml:") && strstr(err, ": warning: net '") &&
                      strstr(err, "and the nets joined to it have neither stiffness nor damping "
                                  "to ground in x: a free rigid-body mode"),
                  "%s", err);
    free(err);
}
END_TEST

/* Item 8: the free rigid-body warning of the model build is in summary.json
 * (top-level `warnings`, the line as printed), not only on stderr: a free
 * point mass with no load stays at rest, so the run is `ok` and the warning
 * is the only sign of the missing support. */
START_TEST(test_rigid_warning_in_summary)
{
    const char *nl = rd_test_write(TMP, "free_mass.yaml",
                                   "netlist: 1\nblocks:\n"
                                   "  - {name: m, type: mass.point2, params: {mass: 1 kg}}\n"
                                   "analyses:\n"
                                   "  - {name: t, type: transient, speed: 0 rad/s, t_stop: 1 ms, "
                                   "dt_out: 0.5 ms, outputs: [m.x]}\n");
    const char *args[] = {"run", "-q", "--no-plots", nl, "-o", TMP "/free_mass", NULL};
    ck_assert_int_eq(rd_test_wait(rd_test_spawn(NULL, TMP "/fm.out", TMP "/fm.err", args)), 0);
    char *js = rd_test_read_out(TMP, "free_mass", "summary.json");
    const char *w = rd_test_json_at(js, "warnings");
    const char *want = "[\n    \"" TMP "/free_mass.yaml:3:5: warning: net 'm.p' and the nets "
                       "joined to it have neither stiffness nor damping to ground in x: a free "
                       "rigid-body mode";
    ck_assert_msg(strncmp(w, want, strlen(want)) == 0, "%.1500s", js);
    ck_assert_ptr_nonnull(strstr(js, "\"status\": \"ok\""));
    free(js);
}
END_TEST

/* Item 8: a failed IDACalcIC for a finite reason names the force balance
 * with the largest residual, its net, the block contributing most and the
 * time. A massless node damped by c = 10 N s/m has the algebraic velocity
 * equation 1 N + c v - c v = 0 when an actuator pushes it with 1 N + c v
 * (the signal c.a.vx fed back through a sum): it has no solution for any v,
 * every residual is finite (1 N), and the message must say where. */
START_TEST(test_ic_failure_largest_residual)
{
    const char *nl = rd_test_write(TMP, "ic_finite.yaml",
                                   "netlist: 1\nblocks:\n"
                                   "  - {name: c, type: damper.linear, params: {cxx: 10 N*s/m, "
                                   "cyy: 10 N*s/m}}\n"
                                   "  - {name: one, type: constant, params: {value: 1}}\n"
                                   "  - {name: fb, type: sum, params: {ka: 1, kb: 10}}\n"
                                   "  - {name: act, type: actuator.force}\n"
                                   "connections: [[c.a, act.p], [ground, c.b]]\n"
                                   "signals: [[one.out, fb.a], [c.a.vx, fb.b], [fb.out, act.fx]]\n"
                                   "analyses:\n"
                                   "  - {name: t, type: transient, speed: 0 rad/s, t_stop: 1 ms, "
                                   "outputs: [c.x]}\n");
    const char *args[] = {"run", "-q", "--no-plots", nl, "-o", TMP "/ic_finite", NULL};
    ck_assert_int_eq(rd_test_wait(rd_test_spawn(NULL, TMP "/icf.out", TMP "/icf.err", args)), 1);
    char *js = rd_test_read_out(TMP, "ic_finite", "summary.json");
    const char *ic = strstr(js, "IDACalcIC");
    ck_assert_msg(ic && strstr(ic, "; the largest residual at t = 0 s is 1 N in x of net 'c.a', "
                                   "mostly from block 'act' (actuator.force)"),
                  "%.2000s", js);
    free(js);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("hostile");
    TCase *tc = tcase_create("hostile");
    tcase_set_timeout(tc, 60);
    tcase_add_unchecked_fixture(tc, setup, NULL);
    tcase_add_test(tc, test_deep_nesting_refused_fast);
    tcase_add_test(tc, test_node_count_message);
    tcase_add_test(tc, test_fifo_netlist_refused);
    tcase_add_test(tc, test_linked_folder_not_followed);
    tcase_add_test(tc, test_report_template_checked);
    tcase_add_test(tc, test_sigterm_like_sigint);
    tcase_add_test(tc, test_sighup_like_sigint);
    tcase_add_test(tc, test_default_outputs);
    tcase_add_test(tc, test_full_disk_not_reported);
    tcase_add_test(tc, test_summary_keeps_earlier_records);
    tcase_add_test(tc, test_plot_bad_cell_and_big_csv);
    tcase_add_test(tc, test_fit_errors_located);
    tcase_add_test(tc, test_absurd_runs);
    tcase_add_test(tc, test_rigid_warning_in_summary);
    tcase_add_test(tc, test_ic_failure_largest_residual);
    suite_add_tcase(s, tc);
    int failed = rd_test_run(s, CK_FORK_GETENV);
    return failed != 0;
}
