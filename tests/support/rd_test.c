/* rd_test.c - helpers shared by the tests (rd_test.h). */
#define _POSIX_C_SOURCE 200809L
#define _XOPEN_SOURCE 700 /* nftw */
#include "support/rd_test.h"

#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "analyses/analysis.h"
#include "base/fileio.h"
#include "base/rd_status.h"
#include "blocks/blocks.h"
#include "cli/cli_out.h"

#ifndef RD_BINARY_DIR
#error "RD_BINARY_DIR: the build folder (tests/CMakeLists.txt)"
#endif

double rd_test_urand(uint64_t *state, double lo, double hi)
{
    *state = *state * 6364136223846793005u + 1442695040888963407u;
    return lo + (hi - lo) * ((double)(*state >> 11) / 9007199254740992.0); /* 2^53 */
}

void rd_test_random_state(uint64_t *state, size_t n, double dscale, const double *rel, double *q,
                          double *v, double *a)
{
    for (size_t i = 0; i < n; i++) {
        const double s = rel ? dscale * rel[i] : dscale;
        q[i] = s * rd_test_urand(state, -1.0, 1.0);
        v[i] = 1e3 * s * rd_test_urand(state, -1.0, 1.0);
        a[i] = 1e6 * s * rd_test_urand(state, -1.0, 1.0);
    }
}

double rd_test_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

const char *rd_test_write(const char *dir, const char *name, const char *text)
{
    static char path[1024];
    ck_assert_int_eq(rd_mkdirs(dir, NULL), RD_OK);
    snprintf(path, sizeof(path), "%s/%s", dir, name);
    FILE *fp = fopen(path, "w");
    ck_assert_msg(fp != NULL, "cannot write %s", path);
    fputs(text, fp);
    ck_assert_int_eq(fclose(fp), 0);
    return path;
}

static int rm_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
    (void)st, (void)flag, (void)ftw;
    return remove(path);
}

void rd_test_rm_rf(const char *path)
{
    nftw(path, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
}

void rd_test_tmpdir(char *dir, size_t len, const char *name)
{
    int n = snprintf(dir, len, "/tmp/rd_test_%s_XXXXXX", name);
    ck_assert_msg(n > 0 && (size_t)n < len, "tmpdir name too long");
    ck_assert_ptr_nonnull(mkdtemp(dir));
}

pid_t rd_test_spawn(const char *cwd, const char *out, const char *err, const char *const *args)
{
    static const char bin[] = RD_BINARY_DIR "/rotordyn";
    size_t n = 0;
    while (args[n])
        n++;
    const char **argv = calloc(n + 2, sizeof(*argv));
    ck_assert_ptr_nonnull(argv);
    argv[0] = bin;
    memcpy(argv + 1, args, n * sizeof(*argv));
    fflush(NULL);
    pid_t pid = fork();
    ck_assert_int_ge(pid, 0);
    if (pid == 0) {
        int fo = open(out, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        int fe = open(err, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fo < 0 || fe < 0 || dup2(fo, 1) < 0 || dup2(fe, 2) < 0 || (cwd && chdir(cwd) != 0))
            _exit(126);
        setpgid(0, 0);
        execv(bin, (char *const *)argv);
        _exit(127);
    }
    free(argv);
    return pid;
}

int rd_test_wait(pid_t pid)
{
    int st = 0;
    while (waitpid(pid, &st, 0) < 0 && errno == EINTR)
        ;
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

bool rd_test_diag_has(const rd_diag *d, const char *msg)
{
    for (size_t k = 0; k < d->n; k++)
        if (strstr(d->items[k].msg, msg))
            return true;
    rd_diag_print(d, stderr);
    return false;
}

rd_model *rd_test_model(const char *path, const rd_override *ov, size_t nov)
{
    rd_diag d;
    rd_diag_init(&d);
    rd_netlist *nl = rd_netlist_load(path, rd_blocks_builtin(), rd_analysis_names(), ov, nov, &d);
    rd_model *m = nl ? rd_model_build(nl, &d) : NULL;
    if (!m)
        rd_diag_print(&d, stderr);
    rd_diag_free(&d);
    ck_assert_msg(m != NULL, "%s does not build", path);
    return m;
}

rd_model *rd_test_model_tight(const char *dir, const char *text)
{
    char *buf = malloc(strlen(text) + sizeof(RD_TEST_SOLVER_TIGHT));
    ck_assert_ptr_nonnull(buf);
    strcpy(buf, text);
    strcat(buf, RD_TEST_SOLVER_TIGHT);
    rd_model *m = rd_test_model(rd_test_write(dir, "n.yaml", buf), NULL, 0);
    free(buf);
    return m;
}

int rd_test_run(Suite *s, enum fork_status fork)
{
    SRunner *sr = srunner_create(s);
    srunner_set_fork_status(sr, fork);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed;
}

double rd_test_timo_pinned(double k, double dia, double kappa, double rho, double nu)
{
    const double pi = 3.14159265358979323846;
    double E = 210e9, G = E / (2 * (1 + nu)), A = pi * dia * dia / 4, Ia = pi * pow(dia, 4) / 64;
    double kg = kappa * G * A;
    double a2 = rho * A * rho * Ia;
    double a1 = -(rho * A * (E * Ia * k * k + kg) + kg * k * k * rho * Ia);
    double a0 = kg * k * k * (E * Ia * k * k + kg) - kg * kg * k * k;
    double big = (-a1 + sqrt(a1 * a1 - 4 * a2 * a0)) / (2 * a2); /* shear branch */
    return sqrt(a0 / (a2 * big)); /* bending branch = small root, without cancellation */
}

double rd_test_fe_tol(double kh)
{
    return 2.0 * pow(kh, 4) / 1440.0 + 1e-10;
}

int rd_test_run_netlist(const char *src, const char *dir, const char *name, const char *const *subs,
                        const char *analyses)
{
    char *text = rd_file_read(src, NULL);
    ck_assert_ptr_nonnull(text);
    for (size_t i = 0; subs && subs[i]; i += 2) {
        const char *at = strstr(text, subs[i]);
        ck_assert_msg(at != NULL, "no %s in %s", subs[i], src);
        char *t = malloc(strlen(text) + strlen(subs[i + 1]) + 1);
        ck_assert_ptr_nonnull(t);
        sprintf(t, "%.*s%s%s", (int)(at - text), text, subs[i + 1], at + strlen(subs[i]));
        free(text);
        text = t;
    }
    char *full = malloc(strlen(text) + strlen(analyses) + 16);
    ck_assert_ptr_nonnull(full);
    sprintf(full, "%sanalyses:\n%s", text, analyses);
    char file[256], out[1024];
    snprintf(file, sizeof file, "%s.yaml", name);
    const char *path = rd_test_write(dir, file, full);
    snprintf(out, sizeof out, "%s/%s", dir, name);
    rd_run_opts o = {.types = rd_blocks_builtin(),
                     .netlist_path = path,
                     .outdir = out,
                     .no_plots = true,
                     .quiet = true};
    free(text);
    free(full);
    return rd_cli_run(&o);
}

char *rd_test_read_out(const char *dir, const char *name, const char *file)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s/%s", dir, name, file);
    char *s = rd_file_read(path, NULL);
    ck_assert_msg(s != NULL, "no %s", path);
    return s;
}

const char *rd_test_json_at(const char *json, const char *key)
{
    char pat[256];
    snprintf(pat, sizeof pat, "\"%s\": ", key);
    const char *p = strstr(json, pat);
    ck_assert_msg(p != NULL, "no %s in summary.json", key);
    return p + strlen(pat);
}

rd_test_csv rd_test_csv_read(const char *dir, const char *name, const char *file)
{
    char *text = rd_test_read_out(dir, name, file);
    rd_test_csv c = {0};
    char *save = NULL, *line = strtok_r(text, "\n", &save);
    ck_assert_msg(line != NULL, "%s/%s/%s is empty", dir, name, file);
    snprintf(c.header, sizeof(c.header), "%s", line);
    c.cols = 1;
    for (const char *p = line; *p; p++)
        c.cols += *p == ',';
    size_t cap = 64;
    c.v = malloc(cap * c.cols * sizeof(double));
    ck_assert_ptr_nonnull(c.v);
    while ((line = strtok_r(NULL, "\n", &save)) != NULL) {
        if (c.rows == cap) {
            cap *= 2;
            c.v = realloc(c.v, cap * c.cols * sizeof(double));
            ck_assert_ptr_nonnull(c.v);
        }
        char *p = line;
        for (size_t k = 0; k < c.cols; k++) {
            char *end = NULL;
            double x = strtod(p, &end);
            c.v[c.rows * c.cols + k] = end == p ? NAN : x;
            char *comma = strchr(p, ',');
            p = comma ? comma + 1 : p + strlen(p);
        }
        c.rows++;
    }
    free(text);
    return c;
}

size_t rd_test_csv_col(const rd_test_csv *c, const char *col)
{
    size_t k = 0, n = strlen(col);
    for (const char *p = c->header; *p; k++) {
        const char *e = strchr(p, ',');
        size_t len = e ? (size_t)(e - p) : strlen(p);
        if (len == n && strncmp(p, col, n) == 0)
            return k;
        p += len + (e ? 1 : 0);
    }
    ck_abort_msg("no column %s in %s", col, c->header);
    return 0;
}

void rd_test_csv_free(rd_test_csv *c)
{
    if (!c)
        return;
    free(c->v);
    c->v = NULL;
}
