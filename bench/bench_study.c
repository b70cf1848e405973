/* bench_study.c - a 64-point study of the paper rotor (examples/paper/rotor_mrd.yaml, each point
 * a short transient from rest: REV revolutions at 500 rad/s, the MRD current of both dampers an
 * LHS sample of uniform 0 .. 0.6 A) run four ways on this machine: 1 and 2 local jobs, and 1 and
 * 2 MPI ranks (mpiexec -n N rotordyn run; one point per rank at a time, rank 0 included).
 *
 * Printed: wall time of each, speed-up and efficiency against 1 local job, the mean point time
 * (1 job: wall / 64), the start-up of each launch (`rotordyn check` of the same netlist: load and
 * MPI_Init, no points), and the per-point MPI dispatch overhead
 *   ((T_mpi2 - S_mpi2) - (T_jobs2 - S_jobs2)) x 2 / 64
 * (the extra wall time a rank spends per point it runs, compared with a local forked job) against
 * the point's run time. The four tables are compared byte for byte (determinism).
 * docs/studies.md quotes the output. Needs a build with MPI (RD_MPI) for the MPI rows.
 *
 * Usage: bench_study [REV]   (default 10 revolutions per point) */
#define _POSIX_C_SOURCE 200809L
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "base/fileio.h"
#include "base/rd_string.h"
#include "bench_util.h"
#include "solvers/mpi_ranks.h"

#define BIN RD_BINARY_DIR "/rotordyn"
#define OUT RD_BINARY_DIR "/bench/study_tmp"
#define POINTS 64

/* Run argv with stdout and stderr to /dev/null; the wall time, -1 on failure. */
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
        fprintf(stderr, "bench_study: %s failed (see %s)\n", argv[0], OUT "/last.err");
        return -1;
    }
    return rd_bench_now() - t0;
}

/* The netlist: the paper rotor with the study instead of its analyses. */
static int write_netlist(int rev, int jobs)
{
    char *text = rd_file_read(RD_SOURCE_DIR "/examples/paper/rotor_mrd.yaml", NULL);
    char *an = text ? strstr(text, "\nanalyses:") : NULL;
    char *fl = text ? strstr(text, "../fluids/sg_mrf2035.yaml") : NULL;
    if (!an || !fl) {
        free(text);
        return -1;
    }
    an[1] = '\0';
    *fl = '\0';
    char path[256];
    snprintf(path, sizeof(path), OUT "/study_j%d.yaml", jobs);
    FILE *fp = fopen(path, "w");
    if (!fp) {
        free(text);
        return -1;
    }
    fprintf(fp,
            "%s" RD_SOURCE_DIR "/examples/fluids/sg_mrf2035.yaml%s"
            "analyses:\n  - name: st\n    type: study\n"
            "    parameters: {I: {distribution: uniform, low: 0 A, high: 0.6 A}}\n"
            "    design: lhs\n    samples: %d\n    seed: 3\n    jobs: %d\n    file: st.csv\n"
            "    analysis: {type: transient, speed: 500 rad/s, t_stop: %d rev, dt_out: 1 ms,\n"
            "               outputs: [disc.x, disc.y]}\n",
            text, fl + strlen("../fluids/sg_mrf2035.yaml"), POINTS, jobs, rev);
    free(text);
    return fclose(fp) == 0 ? 0 : -1;
}

static bool same_tables(const char *a, const char *b)
{
    char *x = rd_file_read(a, NULL), *y = rd_file_read(b, NULL);
    bool same = x && y && strcmp(x, y) == 0;
    free(x);
    free(y);
    return same;
}

int main(int argc, char **argv)
{
    int rev = argc > 1 ? atoi(argv[1]) : 10;
    if (rev < 1)
        rev = 10;
    if (rd_mkdirs(OUT, NULL) != 0 || write_netlist(rev, 1) != 0 || write_netlist(rev, 2) != 0) {
        fprintf(stderr, "bench_study: cannot write %s\n", OUT);
        return 1;
    }
    const char *mpiexec = RD_MPIEXEC;
    bool mpi = rd_ranks_built() && mpiexec[0] && access(mpiexec, X_OK) == 0;
    const char *j1[] = {BIN,       "run", OUT "/study_j1.yaml", "-o",
                        OUT "/j1", "-q",  "--no-plots",         NULL};
    const char *j2[] = {BIN,       "run", OUT "/study_j2.yaml", "-o",
                        OUT "/j2", "-q",  "--no-plots",         NULL};
    const char *c1[] = {BIN, "check", OUT "/study_j1.yaml", NULL};
    const char *m1[] = {mpiexec,
                        "--allow-run-as-root",
                        "--oversubscribe",
                        "-n",
                        "1",
                        BIN,
                        "run",
                        OUT "/study_j1.yaml",
                        "-o",
                        OUT "/m1",
                        "-q",
                        "--no-plots",
                        NULL};
    const char *m2[] = {mpiexec,
                        "--allow-run-as-root",
                        "--oversubscribe",
                        "-n",
                        "2",
                        BIN,
                        "run",
                        OUT "/study_j1.yaml",
                        "-o",
                        OUT "/m2",
                        "-q",
                        "--no-plots",
                        NULL};
    const char *mc[] = {mpiexec,
                        "--allow-run-as-root",
                        "--oversubscribe",
                        "-n",
                        "2",
                        BIN,
                        "check",
                        OUT "/study_j1.yaml",
                        NULL};
    double s1 = timed(c1), t1 = timed(j1), t2 = timed(j2);
    double sm = mpi ? timed(mc) : -1, tm1 = mpi ? timed(m1) : -1, tm2 = mpi ? timed(m2) : -1;
    if (t1 <= 0 || t2 <= 0)
        return 1;
    double point = (t1 - s1) / POINTS;
    printf("%d-point study of the paper rotor, %d rev at 500 rad/s per point (LHS of I)\n", POINTS,
           rev);
    printf("start-up (check): serial %.3f s%s", s1, mpi ? "" : "\n");
    if (mpi)
        printf(", mpiexec -n 2 %.3f s\n", sm);
    printf("%-22s %9s %9s %11s\n", "run", "wall [s]", "speed-up", "efficiency");
    printf("%-22s %9.2f %9.2f %10.0f%%\n", "1 local job", t1, 1.0, 100.0);
    printf("%-22s %9.2f %9.2f %10.0f%%\n", "2 local jobs", t2, t1 / t2, 100 * t1 / t2 / 2);
    if (mpi && tm1 > 0 && tm2 > 0) {
        printf("%-22s %9.2f %9.2f %10.0f%%\n", "mpiexec -n 1", tm1, t1 / tm1, 100 * t1 / tm1);
        printf("%-22s %9.2f %9.2f %10.0f%%\n", "mpiexec -n 2", tm2, t1 / tm2, 100 * t1 / tm2 / 2);
        double over = ((tm2 - sm) - (t2 - s1)) * 2 / POINTS;
        printf(
            "point run time %.3f s; MPI dispatch overhead %.4f s per point (%.2f%% of a point)\n",
            point, over, 100 * over / point);
    } else {
        printf("point run time %.3f s; no MPI in this build or no mpiexec: MPI rows skipped\n",
               point);
    }
    bool same = same_tables(OUT "/j1/st.csv", OUT "/j2/st.csv") &&
                (!mpi || (same_tables(OUT "/j1/st.csv", OUT "/m1/st.csv") &&
                          same_tables(OUT "/j1/st.csv", OUT "/m2/st.csv")));
    printf("tables identical: %s\n", same ? "yes" : "NO");
    return same ? 0 : 1;
}
