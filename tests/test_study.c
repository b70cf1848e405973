/* test_study.c - the study analysis and the points of sweeps and studies
 * (docs/studies.md, netlist-schema §9): the generator and the normal quantile
 * against their definitions, Latin hypercube stratification, sample moments,
 * the grid design, check's errors, the restart journal (--resume after a
 * stop, the retry-then-failed rule), MPI runs equal to the serial run bit
 * for bit, and the point processes dying with their parent (issue 19 item 3).
 *
 * The binary is spawned (fork/exec), as a user runs it; outputs go to
 * BUILD/tests/study_tmp. The MPI tests skip, with a message, when the build
 * has no MPI or mpiexec is missing. */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "base/fileio.h"
#include "base/rd_status.h"
#include "base/rd_string.h"
#include "solvers/mpi_ranks.h"
#include "solvers/sampling.h"
#include "support/rd_test.h"

#define TMP "study_tmp"
#define BIN RD_BINARY_DIR "/rotordyn"
#define JEFFCOTT RD_SOURCE_DIR "/examples/linear/jeffcott.yaml"
#ifndef RD_MPIEXEC
#define RD_MPIEXEC ""
#endif

/* ---- the generator, the quantile, the designs --------------------------- */

/* splitmix64 from seed 0 gives 0xe220a8397b1dcdaf, 0x6e789e6aa1b965f4,
 * 0x06c45d188009454f, 0xf88bb8a8724c81ec (its published reference sequence);
 * rd_rng_seed puts exactly these in the state. xoshiro256** from the state
 * {1, 2, 3, 4}: the first output is rotl(2 * 5, 7) * 9 = 11520 by its
 * definition, and the next one 0 (s[1] becomes 0 after the first step's
 * shifts: s1 ^= s2 ^ s0 = 2 ^ 2 ^ 1 ... computed by hand below). */
START_TEST(test_generator)
{
    rd_rng r;
    rd_rng_seed(&r, 0);
    ck_assert(r.s[0] == 0xe220a8397b1dcdafULL);
    ck_assert(r.s[1] == 0x6e789e6aa1b965f4ULL);
    ck_assert(r.s[2] == 0x06c45d188009454fULL);
    ck_assert(r.s[3] == 0xf88bb8a8724c81ecULL);
    r = (rd_rng){{1, 2, 3, 4}};
    ck_assert(rd_rng_next(&r) == 11520);
    /* after one step: t = 2 << 17; s2 = 3^1 = 2; s3 = 4^2 = 6; s1 = 2^2 = 0;
     * s0 = 1^6 = 7; s2 ^= t; s3 = rotl(6, 45): the second output is
     * rotl(0 * 5, 7) * 9 = 0 */
    ck_assert(r.s[0] == 7 && r.s[1] == 0 && r.s[2] == (2 ^ (2ULL << 17)));
    ck_assert(r.s[3] == ((6ULL << 45) | (6ULL >> 19)));
    ck_assert(rd_rng_next(&r) == 0);
    /* uniforms in the open interval; rd_rng_below in range */
    rd_rng_seed(&r, 42);
    for (int i = 0; i < 100000; i++) {
        double u = rd_rng_uniform(&r);
        ck_assert(u > 0 && u < 1);
        ck_assert(rd_rng_below(&r, 7) < 7);
    }
}
END_TEST

/* AS 241 against the normal CDF of the C library, Phi(x) = erfc(-x/sqrt 2)/2:
 * a relative error eps in x moves p by phi(x) x eps, at most (x^2 + 1) eps
 * relative (the Mills ratio bound), i.e. below 2e-13 for |x| <= 38 with eps
 * = 1e-16 (AS 241) plus erfc's few ulps; the tolerance 1e-13 (1 + x^2) holds
 * that with a margin of 5. Known values: Phi^-1(0.975) = 1.959963984540054,
 * Phi^-1(1e-10) = -6.361340902404056 (tables, 16 digits). */
START_TEST(test_norm_quantile)
{
    ck_assert_double_eq_tol(rd_norm_quantile(0.975), 1.959963984540054, 2e-15);
    ck_assert_double_eq_tol(rd_norm_quantile(1e-10), -6.361340902404056, 1e-14);
    ck_assert(rd_norm_quantile(0.5) == 0);
    ck_assert(isinf(rd_norm_quantile(0)) && rd_norm_quantile(0) < 0);
    ck_assert(isnan(rd_norm_quantile(1.5)));
    double worst = 0;
    for (int e = -300; e <= 0; e++)
        for (int m = 1; m <= 9; m++) {
            double p = m * pow(10, e);
            if (p >= 1)
                continue;
            double x = rd_norm_quantile(p), back = 0.5 * erfc(-x / sqrt(2.0));
            double rel = fabs(back - p) / p / (1e-13 * (1 + x * x));
            worst = rel > worst ? rel : worst;
            /* symmetry: Phi^-1(1 - p) = -Phi^-1(p) where 1 - p is exact */
            if (p >= 0.25)
                ck_assert_double_eq_tol(rd_norm_quantile(1 - p), -x, 1e-15 * (1 + fabs(x)));
        }
    for (int k = 1; k < 1000; k++) { /* the central region, on a fine grid */
        double p = k / 1000.0, x = rd_norm_quantile(p), back = 0.5 * erfc(-x / sqrt(2.0));
        double rel = fabs(back - p) / p / (1e-13 * (1 + x * x));
        worst = rel > worst ? rel : worst;
    }
    fprintf(stderr, "norm quantile: worst |Phi(x(p)) - p| / bound = %.3g\n", worst);
    ck_assert(worst < 1);
}
END_TEST

/* Every dimension of a Latin hypercube has exactly one point in each of its
 * n strata [k/n, (k+1)/n). */
START_TEST(test_lhs_strata)
{
    static const size_t ns[] = {1, 2, 7, 64, 1000};
    for (size_t a = 0; a < sizeof(ns) / sizeof(ns[0]); a++) {
        size_t n = ns[a], d = 4;
        double *u = malloc(n * d * sizeof(*u));
        int *seen = calloc(n, sizeof(*seen));
        ck_assert(u && seen);
        rd_rng r;
        rd_rng_seed(&r, 1000 + n);
        ck_assert_int_eq(rd_lhs(&r, n, d, u), RD_OK);
        for (size_t j = 0; j < d; j++) {
            memset(seen, 0, n * sizeof(*seen));
            for (size_t i = 0; i < n; i++) {
                double v = u[i * d + j];
                ck_assert(v > 0 && v < 1);
                size_t k = (size_t)(v * (double)n);
                k = k < n ? k : n - 1;
                ck_assert(v >= (double)k / (double)n && v < (double)(k + 1) / (double)n);
                seen[k]++;
            }
            for (size_t k = 0; k < n; k++)
                ck_assert_msg(seen[k] == 1, "n %zu dim %zu stratum %zu: %d points", n, j, k,
                              seen[k]);
        }
        free(u);
        free(seen);
    }
}
END_TEST

/* Normal samples by inverse CDF, N = 20000: the sample mean within 4 standard
 * errors sigma/sqrt(N) of mu, the sample variance within 4 standard errors
 * sigma^2 sqrt(2/(N-1)) of sigma^2 (a false alarm below 1e-4 each); the
 * same for the logarithms of lognormal samples (median m, sigma_log s).
 * Latin hypercube samples (stratified) must be at least as close. */
START_TEST(test_normal_moments)
{
    const size_t n = 20000;
    const double mu = 3, sd = 2, m = 30e-6, s = 0.1;
    double *u = malloc(n * sizeof(*u));
    ck_assert_ptr_nonnull(u);
    for (int design = 0; design < 2; design++) {
        rd_rng r;
        rd_rng_seed(&r, 2024);
        if (design == 0)
            for (size_t i = 0; i < n; i++)
                u[i] = rd_rng_uniform(&r);
        else
            ck_assert_int_eq(rd_lhs(&r, n, 1, u), RD_OK);
        double s1 = 0, s2 = 0, l1 = 0, l2 = 0;
        for (size_t i = 0; i < n; i++) {
            double z = rd_norm_quantile(u[i]), x = mu + sd * z, y = log(m * exp(s * z));
            s1 += x;
            s2 += x * x;
            l1 += y;
            l2 += y * y;
        }
        double mean = s1 / n, var = (s2 - n * mean * mean) / (n - 1);
        double lmean = l1 / n, lvar = (l2 - n * lmean * lmean) / (n - 1);
        fprintf(stderr, "%s: mean %.5f var %.5f; log mean %.6f log var %.6g\n",
                design ? "lhs" : "random", mean, var, lmean, lvar);
        ck_assert(fabs(mean - mu) < 4 * sd / sqrt((double)n));
        ck_assert(fabs(var - sd * sd) < 4 * sd * sd * sqrt(2.0 / (n - 1)));
        ck_assert(fabs(lmean - log(m)) < 4 * s / sqrt((double)n));
        ck_assert(fabs(lvar - s * s) < 4 * s * s * sqrt(2.0 / (n - 1)));
    }
    free(u);
}
END_TEST

/* ---- runs of the binary ----------------------------------------------------- */

/* Run argv (argv[0] a path) with stdout/stderr to TMP/tag.out/.err and the
 * extra environment entries env (NULL-ended "K=V", may be NULL); the exit code. */
static int run_argv(const char *tag, const char *const *env, const char *const *argv)
{
    char out[256], err[256];
    snprintf(out, sizeof(out), TMP "/%s.out", tag);
    snprintf(err, sizeof(err), TMP "/%s.err", tag);
    fflush(NULL);
    pid_t pid = fork();
    ck_assert_int_ge(pid, 0);
    if (pid == 0) {
        int fo = open(out, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        int fe = open(err, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fo < 0 || fe < 0 || dup2(fo, 1) < 0 || dup2(fe, 2) < 0)
            _exit(126);
        for (size_t i = 0; env && env[i]; i++) {
            char kv[256];
            snprintf(kv, sizeof(kv), "%s", env[i]);
            char *eq = strchr(kv, '=');
            if (eq) {
                *eq = '\0';
                setenv(kv, eq + 1, 1);
            }
        }
        execv(argv[0], (char *const *)argv);
        _exit(127);
    }
    return rd_test_wait(pid);
}

static char *slurp(const char *fmt, const char *a, const char *b)
{
    char path[512];
    snprintf(path, sizeof(path), fmt, a, b);
    return rd_file_read(path, NULL);
}

/* A study of the Jeffcott rotor: c uniform and the speed normal, LHS of 12
 * points, the refined unbalance-response peak at each. */
static const char study_text[] =
    "  - name: st\n    type: study\n    parameters:\n"
    "      c: {distribution: uniform, low: 50 N*s/m, high: 400 N*s/m}\n"
    "      speed: {distribution: normal, mean: 240 rad/s, std: 10 rad/s}\n"
    "    design: lhs\n    samples: 12\n    seed: 7\n    jobs: 2\n    file: st.csv\n"
    "    analysis: {type: unbalance_response, speed: {from: 200 rad/s, to: 300 rad/s, "
    "step: 5 rad/s}, outputs: [disc.at.x]}\n";

/* Write the study netlist TMP/name.yaml (Jeffcott with `analyses` instead). */
static void write_netlist(const char *name, const char *analyses)
{
    char *j = rd_file_read(JEFFCOTT, NULL);
    ck_assert_ptr_nonnull(j);
    char *an = strstr(j, "\nanalyses:");
    ck_assert_ptr_nonnull(an);
    an[1] = '\0';
    char file[128], *text = rd_asprintf("%sanalyses:\n%s", j, analyses);
    ck_assert_ptr_nonnull(text);
    snprintf(file, sizeof(file), "%s.yaml", name);
    rd_test_write(TMP, file, text);
    free(text);
    free(j);
}

/* rotordyn run TMP/nl.yaml -o TMP/out -q --no-plots [--resume] */
static int run_study(const char *nl, const char *out, bool resume, const char *const *env)
{
    char y[256], o[256];
    snprintf(y, sizeof(y), TMP "/%s.yaml", nl);
    snprintf(o, sizeof(o), TMP "/%s", out);
    const char *argv[] = {BIN, "run", y, "-o", o, "-q", "--no-plots", resume ? "--resume" : NULL,
                          NULL};
    return run_argv(out, env, argv);
}

static void assert_same_file(const char *out1, const char *out2, const char *file)
{
    char *a = slurp(TMP "/%s/%s", out1, file), *b = slurp(TMP "/%s/%s", out2, file);
    ck_assert_msg(a && b, "missing %s in %s or %s", file, out1, out2);
    ck_assert_msg(strcmp(a, b) == 0, "%s/%s and %s/%s differ:\n%s\n---\n%s", out1, file, out2, file,
                  a, b);
    free(a);
    free(b);
}

static size_t count_lines(const char *text, const char *prefix)
{
    size_t n = 0;
    for (const char *p = text; p && *p;) {
        n += strncmp(p, prefix, strlen(prefix)) == 0;
        const char *nl = strchr(p, '\n');
        p = nl ? nl + 1 : NULL;
    }
    return n;
}

static void setup(void)
{
    rd_test_rm_rf(TMP);
    mkdir(TMP, 0755);
    write_netlist("st", study_text);
    ck_assert_int_eq(run_study("st", "serial", false, NULL), 0);
}

/* The serial table: 12 rows by index, inputs inside their distributions'
 * support, and each row's peak amplitude that of the Jeffcott closed form at
 * its c: A = (m_u e/m)/(2 zeta sqrt(1 - zeta^2)), zeta = c/(2 sqrt(k m)),
 * m_u e/m = 1e-4 m, k = 6.311e5 N/m (examples/linear/jeffcott.yaml, 4 digits:
 * zeta to 1e-4, hence the tolerance 1e-3). The speed, which the unbalance
 * response does not use, exercises the normal distribution's column. */
START_TEST(test_study_table)
{
    char *csv = slurp(TMP "/%s/%s", "serial", "st.csv");
    ck_assert_ptr_nonnull(csv);
    static const char head[] = "point,c[N*s/m],speed[rad/s],status,disc.at.x.peak_speed_1[rad/s],"
                               "disc.at.x.peak_amplitude_1[m],";
    ck_assert_msg(strncmp(csv, head, strlen(head)) == 0, "header %.200s", csv);
    ck_assert_ptr_nonnull(strstr(csv, ",message\n"));
    ck_assert_uint_eq(count_lines(csv, ""), 13);
    double lo_c = 1e9, hi_c = 0;
    const char *row = strchr(csv, '\n') + 1;
    for (int i = 0; i < 12; i++) {
        int idx;
        double c, w, ws, as;
        ck_assert_int_eq(sscanf(row, "%d,%lf,%lf,ok,%lf,%lf,", &idx, &c, &w, &ws, &as), 5);
        ck_assert_int_eq(idx, i);
        ck_assert(c > 50 && c < 400 && isfinite(w));
        lo_c = c < lo_c ? c : lo_c;
        hi_c = c > hi_c ? c : hi_c;
        double z = c / (2 * sqrt(6.311e5 * 10)), a = 1e-4 / (2 * z * sqrt(1 - z * z));
        ck_assert_msg(fabs(as / a - 1) < 1e-3, "row %d: %g against %g", i, as, a);
        row = strchr(row, '\n') + 1;
    }
    /* LHS over 12 strata of [50, 400]: the extreme strata are both used */
    ck_assert(lo_c < 50 + 350.0 / 12 && hi_c > 400 - 350.0 / 12);
    free(csv);
    char *st = slurp(TMP "/%s/%s", "serial", "st_stats.csv");
    ck_assert_ptr_nonnull(st);
    ck_assert_ptr_nonnull(strstr(st, "disc.at.x.peak_amplitude_1,m,12,"));
    free(st);
    char *js = slurp(TMP "/%s/%s", "serial", "summary.json");
    ck_assert_double_eq(strtod(rd_test_json_at(js, "points_done"), NULL), 12);
    ck_assert_double_eq(strtod(rd_test_json_at(js, "points_failed"), NULL), 0);
    rd_test_json_at(js, "disc.at.x.peak_amplitude_1.p95");
    free(js);
}
END_TEST

/* A run stopped after 5 points (RD_PSWEEP_STOP_AFTER), then --resume: the
 * journal had the finished points, the resumed run computes only the rest
 * and its table and statistics equal the uninterrupted run's bit for bit. */
START_TEST(test_study_resume)
{
    const char *stop[] = {"RD_PSWEEP_STOP_AFTER=5", NULL};
    ck_assert_int_eq(run_study("st", "resume", false, stop), 0);
    char *js = slurp(TMP "/%s/%s", "resume", "summary.json");
    ck_assert_ptr_nonnull(strstr(js, "\"status\": \"partial\""));
    free(js);
    char *jr = slurp(TMP "/%s/%s", "resume", "st.journal");
    size_t done = count_lines(jr, "done\t");
    free(jr);
    ck_assert_uint_ge(done, 5);
    ck_assert_uint_lt(done, 12);
    ck_assert_int_eq(run_study("st", "resume", true, NULL), 0);
    char *err = slurp(TMP "/%s.err", "resume", "");
    ck_assert_ptr_nonnull(err);
    free(err);
    jr = slurp(TMP "/%s/%s", "resume", "st.journal");
    ck_assert_uint_eq(count_lines(jr, "done\t"), 12); /* no point ran twice */
    free(jr);
    assert_same_file("serial", "resume", "st.csv");
    assert_same_file("serial", "resume", "st_stats.csv");
    /* a journal of another study is refused, not mixed in */
    write_netlist("st2", "  - name: st\n    type: study\n    parameters:\n"
                         "      c: {distribution: uniform, low: 50 N*s/m, high: 300 N*s/m}\n"
                         "    samples: 12\n    file: st.csv\n"
                         "    analysis: {type: unbalance_response, speed: {from: 200 rad/s, "
                         "to: 300 rad/s, step: 5 rad/s}, outputs: [disc.at.x]}\n");
    ck_assert_int_eq(run_study("st2", "resume", true, NULL), 1);
    err = slurp(TMP "/%s.err", "resume", "");
    ck_assert_ptr_nonnull(strstr(err, "belongs to another study"));
    free(err);
}
END_TEST

/* The retry rule. RD_POINT_CRASH=3: point 3's process ends without a result
 * each time; it is started twice, then recorded failed with the reason, and
 * the study goes on (the other 11 points ok, exit 0, a warning). A journal
 * whose point 5 was started once and never finished (a killed job) has it
 * run again on --resume; started twice and never finished: recorded failed
 * without running. */
START_TEST(test_study_retry_then_failed)
{
    const char *crash[] = {"RD_POINT_CRASH=3", NULL};
    ck_assert_int_eq(run_study("st", "crash", false, crash), 0);
    char *err = slurp(TMP "/%s.err", "crash", "");
    ck_assert_ptr_nonnull(strstr(err, "1 of 12 points failed"));
    free(err);
    char *csv = slurp(TMP "/%s/%s", "crash", "st.csv");
    const char *r3 = strstr(csv, "\n3,");
    ck_assert_ptr_nonnull(r3);
    ck_assert_ptr_nonnull(strstr(r3, ",failed,nan,nan,"));
    ck_assert_ptr_nonnull(
        strstr(r3, ",the point's process ended without a result (started 2 times)\n"));
    ck_assert_uint_eq(count_lines(csv, ""), 13);
    free(csv);
    char *jr = slurp(TMP "/%s/%s", "crash", "st.journal");
    ck_assert_uint_eq(count_lines(jr, "start\t3\n"), 2);
    free(jr);
    /* the serial run's journal without point 5's done line: started once */
    char *full = slurp(TMP "/%s/%s", "serial", "st.journal");
    ck_assert_ptr_nonnull(full);
    char *d5 = strstr(full, "\ndone\t5\t");
    ck_assert_ptr_nonnull(d5);
    char *end = strchr(d5 + 1, '\n');
    memmove(d5 + 1, end + 1, strlen(end + 1) + 1);
    mkdir(TMP "/killed", 0755);
    rd_test_write(TMP "/killed", "st.journal", full);
    ck_assert_int_eq(run_study("st", "killed", true, NULL), 0);
    assert_same_file("serial", "killed", "st.csv");
    char *kj = slurp(TMP "/%s/%s", "killed", "st.journal");
    ck_assert_uint_eq(count_lines(kj, "start\t5\n"), 2);
    ck_assert_uint_eq(count_lines(kj, "start\t"), 13); /* only point 5 ran */
    free(kj);
    /* started twice, never finished: failed without a third start */
    char *twice = rd_asprintf("%sstart\t5\n", full);
    mkdir(TMP "/twice", 0755);
    rd_test_write(TMP "/twice", "st.journal", twice);
    ck_assert_int_eq(run_study("st", "twice", true, NULL), 0);
    char *tj = slurp(TMP "/%s/%s", "twice", "st.journal");
    ck_assert_uint_eq(count_lines(tj, "start\t5\n"), 2);
    free(tj);
    csv = slurp(TMP "/%s/%s", "twice", "st.csv");
    ck_assert_ptr_nonnull(strstr(csv, "\n5,"));
    ck_assert_ptr_nonnull(strstr(strstr(csv, "\n5,"), ",failed,"));
    free(csv);
    free(twice);
    free(full);
}
END_TEST

/* A study of parameter_sweeps: the study's point overrides reach the inner
 * sweep's points (each row's peak amplitude is the closed form at its c, as
 * in test_study_table), and point_results name the inner results. */
START_TEST(test_study_nested)
{
    write_netlist("nest", "  - name: n\n    type: study\n    parameters:\n"
                          "      c: [100 N*s/m, 400 N*s/m]\n    file: n.csv\n"
                          "    analysis:\n      name: inner\n      type: parameter_sweep\n"
                          "      parameter: speed\n      values: [200 rad/s]\n      jobs: 1\n"
                          "      point_results: [disc.at.x.peak_amplitude_1]\n"
                          "      analysis: {type: unbalance_response, speed: {from: 200 rad/s, "
                          "to: 300 rad/s, step: 5 rad/s}, outputs: [disc.at.x]}\n");
    ck_assert_int_eq(run_study("nest", "nest", false, NULL), 0);
    char *csv = slurp(TMP "/%s/%s", "nest", "n.csv");
    ck_assert_ptr_nonnull(csv);
    ck_assert_ptr_nonnull(strstr(csv, "disc.at.x.peak_amplitude_1@speed=200[m]"));
    const char *row = strchr(csv, '\n') + 1;
    for (int i = 0; i < 2; i++) {
        int idx, done;
        double c, a;
        ck_assert_int_eq(sscanf(row, "%d,%lf,ok,%d,%lf,", &idx, &c, &done, &a), 4);
        double z = c / (2 * sqrt(6.311e5 * 10)), want = 1e-4 / (2 * z * sqrt(1 - z * z));
        ck_assert_msg(fabs(a / want - 1) < 1e-3, "c %g: %g against %g", c, a, want);
        row = strchr(row, '\n') + 1;
    }
    free(csv);
}
END_TEST

/* design: grid (the default for lists): the product of the lists, the first
 * parameter slowest; seed and design do not matter to it. */
START_TEST(test_study_grid)
{
    write_netlist("grid", "  - name: g\n    type: study\n    parameters:\n"
                          "      c: [100 N*s/m, 200 N*s/m]\n"
                          "      speed: {from: 200 rad/s, to: 220 rad/s, step: 10 rad/s}\n"
                          "    file: g.csv\n"
                          "    analysis: {type: unbalance_response, speed: {from: 200 rad/s, "
                          "to: 300 rad/s, step: 10 rad/s}, outputs: [disc.at.x]}\n");
    ck_assert_int_eq(run_study("grid", "grid", false, NULL), 0);
    char *csv = slurp(TMP "/%s/%s", "grid", "g.csv");
    ck_assert_ptr_nonnull(csv);
    static const double c[6] = {100, 100, 100, 200, 200, 200},
                        w[6] = {200, 210, 220, 200, 210, 220};
    const char *row = strchr(csv, '\n') + 1;
    for (int i = 0; i < 6; i++) {
        int idx;
        double ci, wi;
        ck_assert_int_eq(sscanf(row, "%d,%lf,%lf,ok,", &idx, &ci, &wi), 3);
        ck_assert_int_eq(idx, i);
        ck_assert_double_eq(ci, c[i]);
        ck_assert_double_eq_tol(wi, w[i], 1e-9 * w[i]);
        row = strchr(row, '\n') + 1;
    }
    ck_assert(*row == '\0');
    free(csv);
}
END_TEST

/* Errors in a study entry are netlist errors that `check` reports, all at once. */
START_TEST(test_study_check_errors)
{
    write_netlist("bad", "  - name: b\n    type: study\n    parameters:\n"
                         "      cc: [1 N*s/m]\n"
                         "      speed: {distribution: normal, mean: 240 rad/s, std: -1 rad/s}\n"
                         "      c: {distribution: weibull, low: 1 N*s/m, high: 2 N*s/m}\n"
                         "    design: grid\n"
                         "    analysis: {type: study}\n");
    const char *argv[] = {BIN, "check", TMP "/bad.yaml", NULL};
    ck_assert_int_eq(run_argv("bad", NULL, argv), 2);
    char *err = slurp(TMP "/%s.err", "bad", "");
    ck_assert_ptr_nonnull(err);
    fprintf(stderr, "%s", err);
    ck_assert_ptr_nonnull(strstr(err, "bad.yaml:"));
    ck_assert_ptr_nonnull(strstr(err, "'cc' is not a top-level parameter; did you mean 'c'?"));
    ck_assert_ptr_nonnull(strstr(err, "std must be > 0"));
    ck_assert_ptr_nonnull(strstr(err, "'distribution' must be one of: uniform, normal, lognormal"));
    ck_assert_ptr_nonnull(strstr(err, "a type other than study"));
    free(err);
}
END_TEST

/* ---- MPI ------------------------------------------------------------------ */

static bool mpi_usable(void)
{
    if (!rd_ranks_built() || !RD_MPIEXEC[0] || access(RD_MPIEXEC, X_OK) != 0) {
        fprintf(stderr, "test_study: MPI tests skipped: %s\n",
                rd_ranks_built() ? "no mpiexec found at configure"
                                 : "this build has no MPI (RD_MPI, libopenmpi-dev)");
        return false;
    }
    return true;
}

/* mpiexec -n 3 rotordyn run ...; leak checks off for the MPI runtime's own
 * allocations (a sanitizer build), the serial runs keep them. */
static int mpi_run(const char *nl, const char *out, bool resume, const char *stop_after)
{
    char y[256], o[256], stop[64];
    snprintf(y, sizeof(y), TMP "/%s.yaml", nl);
    snprintf(o, sizeof(o), TMP "/%s", out);
    snprintf(stop, sizeof(stop), "RD_PSWEEP_STOP_AFTER=%s", stop_after ? stop_after : "-1");
    const char *env[] = {"ASAN_OPTIONS=detect_leaks=0", "OMPI_MCA_rmaps_base_oversubscribe=1", stop,
                         NULL};
    const char *argv[] = {RD_MPIEXEC,
                          "--allow-run-as-root",
                          "--oversubscribe",
                          "-n",
                          "3",
                          BIN,
                          "run",
                          y,
                          "-o",
                          o,
                          "-q",
                          "--no-plots",
                          resume ? "--resume" : NULL,
                          NULL};
    return run_argv(out, env, argv);
}

/* Every file below dir, relative names sorted into one text. */
static void list_tree(const char *dir, const char *rel, char *buf, size_t len)
{
    char path[1024];
    snprintf(path, sizeof(path), "%s/%s", dir, rel);
    DIR *d = opendir(path);
    ck_assert_ptr_nonnull(d);
    char names[256][256];
    size_t n = 0;
    for (struct dirent *e; (e = readdir(d)) && n < 256;)
        if (e->d_name[0] != '.')
            snprintf(names[n++], 256, "%s", e->d_name);
    closedir(d);
    qsort(names, n, 256, (int (*)(const void *, const void *))strcmp);
    for (size_t i = 0; i < n; i++) {
        char sub[1024];
        snprintf(sub, sizeof(sub), "%s%s%s", rel, rel[0] ? "/" : "", names[i]);
        snprintf(path, sizeof(path), "%s/%s", dir, sub);
        struct stat st;
        ck_assert_int_eq(stat(path, &st), 0);
        size_t k = strlen(buf);
        snprintf(buf + k, len - k, "%s\n", sub);
        if (S_ISDIR(st.st_mode))
            list_tree(dir, sub, buf, len);
    }
}

/* mpiexec -n 3: the table and statistics equal the serial run's bit for bit,
 * and the same files exist (ranks > 0 wrote nothing of their own). Then a run
 * of 3 ranks stopped after 4 points is completed by a serial --resume to the
 * same table. */
START_TEST(test_study_mpi)
{
    if (!mpi_usable())
        return;
    int code = mpi_run("st", "mpi", false, NULL);
    char *err = slurp(TMP "/%s.err", "mpi", "");
    ck_assert_msg(code == 0, "mpiexec exit %d: %s", code, err ? err : "");
    free(err);
    assert_same_file("serial", "mpi", "st.csv");
    assert_same_file("serial", "mpi", "st_stats.csv");
    static char a[1 << 16], b[1 << 16];
    a[0] = b[0] = '\0';
    list_tree(TMP "/serial", "", a, sizeof(a));
    list_tree(TMP "/mpi", "", b, sizeof(b));
    ck_assert_str_eq(a, b);
    ck_assert_int_eq(mpi_run("st", "mpi_stop", false, "4"), 0);
    char *jr = slurp(TMP "/%s/%s", "mpi_stop", "st.journal");
    size_t done = count_lines(jr, "done\t");
    free(jr);
    ck_assert_uint_ge(done, 4);
    ck_assert_uint_lt(done, 12);
    ck_assert_int_eq(run_study("st", "mpi_stop", true, NULL), 0);
    assert_same_file("serial", "mpi_stop", "st.csv");
}
END_TEST

/* ---- point processes die with their parent (issue 19 item 3) --------------- */

/* Jeffcott, six damping values, 2 at a time, each point a 400 s transient
 * (seconds of work): the sweep is under way for a while. */
static const char slow_sweep[] =
    "  - name: sw\n    type: parameter_sweep\n    parameter: c\n"
    "    values: [50 N*s/m, 100 N*s/m, 200 N*s/m, 400 N*s/m, 800 N*s/m, 1600 N*s/m]\n"
    "    jobs: 2\n    file: sw.csv\n"
    "    analysis: {name: p, type: transient, speed: $speed, t_stop: 400 s, dt_out: 50 ms,\n"
    "               outputs: [disc.x], file: p.csv}\n";

/* The children of pid (from /proc), at most cap. */
static size_t children_of(pid_t pid, pid_t *out, size_t cap)
{
    DIR *d = opendir("/proc");
    ck_assert_ptr_nonnull(d);
    size_t n = 0;
    for (struct dirent *e; (e = readdir(d)) && n < cap;) {
        if (e->d_name[0] < '0' || e->d_name[0] > '9')
            continue;
        char path[300], buf[512];
        snprintf(path, sizeof(path), "/proc/%s/stat", e->d_name);
        FILE *fp = fopen(path, "r");
        if (!fp)
            continue;
        size_t got = fread(buf, 1, sizeof(buf) - 1, fp);
        fclose(fp);
        buf[got] = '\0';
        const char *rp = strrchr(buf, ')'); /* after the command name */
        char state;
        int ppid;
        if (rp && sscanf(rp + 1, " %c %d", &state, &ppid) == 2 && ppid == pid)
            out[n++] = (pid_t)atoi(e->d_name);
    }
    closedir(d);
    return n;
}

/* Gone: no such process, or a zombie waiting for whoever adopted it. */
static bool gone(pid_t pid)
{
    char path[64], buf[512];
    snprintf(path, sizeof(path), "/proc/%d/stat", (int)pid);
    FILE *fp = fopen(path, "r");
    if (!fp)
        return true;
    size_t got = fread(buf, 1, sizeof(buf) - 1, fp);
    fclose(fp);
    buf[got] = '\0';
    const char *rp = strrchr(buf, ')');
    return rp && (rp[2] == 'Z' || rp[2] == 'X');
}

/* Start the slow sweep, wait until two point processes run, send sig to the
 * parent alone; both must be gone within 10 s (the grace period of points.h
 * is 5 s). Returns the parent's exit code. */
static int signal_parent(int sig, const char *out)
{
    char o[256];
    snprintf(o, sizeof(o), TMP "/%s", out);
    const char *args[] = {"run", TMP "/slow.yaml", "-o", o, "-q", "--no-plots", NULL};
    char fo[256], fe[256];
    snprintf(fo, sizeof(fo), TMP "/%s.out", out);
    snprintf(fe, sizeof(fe), TMP "/%s.err", out);
    pid_t pid = rd_test_spawn(NULL, fo, fe, args);
    pid_t kids[8];
    size_t nk = 0;
    double t0 = rd_test_now_s();
    while ((nk = children_of(pid, kids, 8)) < 2 && rd_test_now_s() - t0 < 60)
        nanosleep(&(struct timespec){0, 10000000}, NULL);
    ck_assert_uint_eq(nk, 2);
    nanosleep(&(struct timespec){0, 300000000}, NULL); /* inside their transients */
    ck_assert_int_eq(kill(pid, sig), 0);
    int code = rd_test_wait(pid);
    t0 = rd_test_now_s();
    bool all = false;
    while (!all && rd_test_now_s() - t0 < 10) {
        all = true;
        for (size_t k = 0; k < nk; k++)
            all &= gone(kids[k]);
        if (!all)
            nanosleep(&(struct timespec){0, 20000000}, NULL);
    }
    for (size_t k = 0; !all && k < nk; k++)
        if (!gone(kids[k]))
            kill(kids[k], SIGKILL); /* do not leave them to the next test */
    ck_assert_msg(all, "point processes still running 10 s after signal %d to the parent", sig);
    return code;
}

START_TEST(test_points_die_with_parent)
{
    write_netlist("slow", slow_sweep);
    /* SIGINT to the parent alone (not its group): it stops the points, keeps
     * what finished and marks the sweep partial */
    ck_assert_int_eq(signal_parent(SIGINT, "sig_int"), 0);
    char *js = slurp(TMP "/%s/%s", "sig_int", "summary.json");
    ck_assert_ptr_nonnull(js);
    ck_assert_ptr_nonnull(strstr(js, "\"status\": \"partial\""));
    free(js);
    /* SIGTERM and SIGKILL to the parent: the points notice and end */
    int code = signal_parent(SIGTERM, "sig_term");
    ck_assert(code == 0 || code == 128 + SIGTERM);
    ck_assert_int_eq(signal_parent(SIGKILL, "sig_kill"), 128 + SIGKILL);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("study");
    TCase *tc = tcase_create("study");
    tcase_set_timeout(tc, 120);
    tcase_add_unchecked_fixture(tc, setup, NULL);
    tcase_add_test(tc, test_generator);
    tcase_add_test(tc, test_norm_quantile);
    tcase_add_test(tc, test_lhs_strata);
    tcase_add_test(tc, test_normal_moments);
    tcase_add_test(tc, test_study_table);
    tcase_add_test(tc, test_study_resume);
    tcase_add_test(tc, test_study_retry_then_failed);
    tcase_add_test(tc, test_study_grid);
    tcase_add_test(tc, test_study_nested);
    tcase_add_test(tc, test_study_check_errors);
    tcase_add_test(tc, test_study_mpi);
    tcase_add_test(tc, test_points_die_with_parent);
    suite_add_tcase(s, tc);
    return rd_test_run(s, CK_FORK_GETENV) ? EXIT_FAILURE : EXIT_SUCCESS;
}
