/* bench_continuation.c - continuation of periodic orbits on the paper rotor
 * (tests/data/paper_rotor_averaged.yaml: examples/paper/rotor_mrd.yaml with
 * `cage: averaged`, rtol 1e-4), each figure a ratio of runs of one process.
 *
 * `skip` (default): the 0.3 A branch 350 -> 850 rad/s with the accurate
 * sensitivity run at every point (`skip_accurate: false`, the rule before)
 * and with it skipped far inside the unit circle (`skip_accurate: true`,
 * shooting_sens.h): wall time, integrations, runs skipped, the refined peak
 * and the largest multiplier tolerance of each, and the ratio.
 *
 * `fig12`: Fig. 12 at the FULL resolution (13 currents 0..0.6 A in 0.05 A,
 * 350-850 rad/s) by continuation (a parameter_sweep of 2 jobs), against the
 * time-marching estimate of the same run: a FULL-settings sweep (150 + 50
 * revolutions per speed) over 3 speeds near the peak at 0.3 A is timed, its
 * wall per revolution times the FULL sweep's revolutions per current
 * (issue 13: 22,220) times 13 currents over 2 jobs is the estimate.
 *
 * Usage: bench_continuation [skip|fig12]     (run it under --bench)
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bench_util.h"
#include "base/fileio.h"

#define BIN RD_BINARY_DIR "/rotordyn"
#define OUT RD_BINARY_DIR "/bench/continuation_tmp"
#define NETLIST RD_SOURCE_DIR "/tests/data/paper_rotor_averaged.yaml"
#define FULL_REV_PER_CURRENT 22220.0 /* issue 13: the FULL sweep's revolutions per current */

/* Run argv (stdout to /dev/null, stderr to OUT/last.err); wall time, -1 on failure. */
static double timed(const char *const *argv)
{
    double t0 = rd_bench_now();
    fflush(NULL);
    pid_t pid = fork();
    if (pid == 0) {
        if (!freopen("/dev/null", "w", stdout) || !freopen(OUT "/last.err", "w", stderr))
            _exit(126);
        execv(argv[0], (char *const *)argv);
        _exit(127);
    }
    int st = 0;
    if (pid < 0 || waitpid(pid, &st, 0) < 0 || !WIFEXITED(st) || WEXITSTATUS(st) != 0) {
        fprintf(stderr, "bench_continuation: %s failed (see %s)\n", argv[0], OUT "/last.err");
        return -1;
    }
    return rd_bench_now() - t0;
}

/* The test netlist with its analyses replaced by `analyses` into OUT/name.yaml. */
static int write_netlist(const char *name, const char *analyses)
{
    char *text = rd_file_read(NETLIST, NULL);
    char *an = text ? strstr(text, "\nanalyses:") : NULL;
    char *fl = text ? strstr(text, "../../examples/fluids/") : NULL;
    if (!an || !fl) {
        free(text);
        return -1;
    }
    an[1] = '\0';
    *fl = '\0';
    char path[512];
    snprintf(path, sizeof path, OUT "/%s.yaml", name);
    FILE *fp = fopen(path, "w");
    if (!fp) {
        free(text);
        return -1;
    }
    fprintf(fp, "%s" RD_SOURCE_DIR "/examples/fluids/%sanalyses:\n%s", text,
            fl + strlen("../../examples/fluids/"), analyses);
    free(text);
    return fclose(fp) == 0 ? 0 : -1;
}

/* The number after "key": in DIR/summary.json (the first match), NaN if none. */
static double result(const char *dir, const char *key)
{
    char path[512], pat[128];
    snprintf(path, sizeof path, OUT "/%s/summary.json", dir);
    snprintf(pat, sizeof pat, "\"%s\": ", key);
    char *js = rd_file_read(path, NULL), *at = js ? strstr(js, pat) : NULL;
    double v = at ? strtod(at + strlen(pat), NULL) : 0.0 / 0.0;
    free(js);
    return v;
}

/* The largest multiplier_tolerance (column 10) of a branch CSV. */
static double worst_tol(const char *dir)
{
    char path[512];
    snprintf(path, sizeof path, OUT "/%s/continuation.csv", dir);
    char *t = rd_file_read(path, NULL), *save = NULL;
    double w = 0;
    for (char *l = t ? strtok_r(t, "\n", &save) : NULL; l; l = strtok_r(NULL, "\n", &save)) {
        if (l[0] == '#' || l[0] == 's')
            continue;
        char *c = l;
        for (int i = 0; i < 9 && c; i++)
            c = strchr(c, ',') ? strchr(c, ',') + 1 : NULL;
        if (c && strtod(c, NULL) > w)
            w = strtod(c, NULL);
    }
    free(t);
    return w;
}

static int bench_skip(void)
{
    const char *fmt = "  - {name: co, type: continuation, from: 350 rad/s, to: 850 rad/s, "
                      "node: [disc.x, disc.y], skip_accurate: %s}\n";
    char a[256];
    const char *mode[2] = {"false", "true"};
    double wall[2];
    for (int k = 0; k < 2; k++) {
        snprintf(a, sizeof a, fmt, mode[k]);
        char name[32], out[512];
        snprintf(name, sizeof name, "skip_%s", mode[k]);
        snprintf(out, sizeof out, OUT "/%s", name);
        char nl[512];
        snprintf(nl, sizeof nl, OUT "/%s.yaml", name);
        if (write_netlist(name, a) != 0)
            return 1;
        const char *argv[] = {BIN, "run", nl, "-o", out, "-q", "--no-plots", NULL};
        if ((wall[k] = timed(argv)) < 0)
            return 1;
        printf("skip_accurate %-5s: %6.1f s wall, %4.0f integrations, %3.0f accurate runs "
               "skipped, %3.0f points, peak %.3f rad/s %.5f mm (refined %g), worst "
               "multiplier_tolerance %.4f\n",
               mode[k], wall[k], result(name, "integrations"),
               result(name, "accurate_runs_skipped"), result(name, "points"),
               result(name, "peak_speed"), 1e3 * result(name, "peak_amplitude"),
               result(name, "peak_refined"), worst_tol(name));
    }
    printf("ratio skip/every point: %.3f\n", wall[1] / wall[0]);
    return 0;
}

static int bench_fig12(void)
{
    const char *co = "  - name: fig12\n    type: parameter_sweep\n    parameter: I\n"
                     "    values: {from: 0 A, to: 0.6 A, step: 0.05 A}\n    file: fig12.csv\n"
                     "    analysis: {name: co, type: continuation, from: 350 rad/s, to: 850 "
                     "rad/s, node: [disc.x, disc.y]}\n";
    const char *sw = "  - {name: sw, type: sweep, speed: [515 rad/s, 520 rad/s, 525 rad/s], "
                     "settle: 150 rev, record: 50 rev, node: [disc.x, disc.y]}\n";
    if (write_netlist("fig12_co", co) != 0 || write_netlist("fig12_sw", sw) != 0)
        return 1;
    const char *a1[] = {BIN,          "run", OUT "/fig12_sw.yaml", "-o", OUT "/fig12_sw", "-q",
                        "--no-plots", NULL};
    const char *a2[] = {BIN,          "run", OUT "/fig12_co.yaml", "-o", OUT "/fig12_co", "-q",
                        "--no-plots", NULL};
    double tsw = timed(a1);
    if (tsw < 0)
        return 1;
    double per_rev = tsw / (3 * 200.0);
    double est = per_rev * FULL_REV_PER_CURRENT * 13 / 2;
    printf("time marching: 3 speeds x 200 rev in %.1f s wall: %.2f ms per revolution; FULL "
           "estimate %.0f rev x 13 currents / 2 jobs = %.0f s\n",
           tsw, 1e3 * per_rev, FULL_REV_PER_CURRENT, est);
    double tco = timed(a2);
    if (tco < 0)
        return 1;
    printf("continuation: 13 currents, 350-850 rad/s, 2 jobs: %.1f s wall (ratio to the "
           "time-marching estimate %.3f); OUT/fig12_co/fig12.csv\n",
           tco, tco / est);
    return 0;
}

int main(int argc, char **argv)
{
    if (rd_mkdirs(OUT, NULL) != 0) {
        fprintf(stderr, "bench_continuation: cannot create %s\n", OUT);
        return 1;
    }
    const char *what = argc > 1 ? argv[1] : "skip";
    if (strcmp(what, "skip") == 0)
        return bench_skip();
    if (strcmp(what, "fig12") == 0)
        return bench_fig12();
    fprintf(stderr, "usage: bench_continuation [skip|fig12]\n");
    return 2;
}
