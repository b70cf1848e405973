/* test_state_file.c - `transient` writes its final state; `initial: FILE`
 * continues from it in time and phase (engine/model/state_file.h). */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "blocks/blocks.h"
#include "analyses/analysis.h"
#include "cli/cli_out.h"
#include "base/fileio.h"
#include "base/rd_status.h"
#include "model/state_file.h"
#include "support/rd_test.h"

#define TMP RD_BINARY_DIR "/tests/state_tmp"

/* The Jeffcott rotor of examples/linear/jeffcott.yaml without its analyses. */
static char *base_netlist(void)
{
    static char *buf;
    free(buf);
    buf = rd_file_read(RD_SOURCE_DIR "/examples/linear/jeffcott.yaml", NULL);
    ck_assert_ptr_nonnull(buf);
    char *cut = strstr(buf, "analyses:");
    ck_assert_ptr_nonnull(cut);
    *cut = '\0';
    return buf;
}

static void write_netlist(const char *name, const char *analysis)
{
    char path[512];
    snprintf(path, sizeof(path), "%s/%s", TMP, name);
    FILE *fp = fopen(path, "w");
    ck_assert_ptr_nonnull(fp);
    fprintf(fp, "%sanalyses:\n%s", base_netlist(), analysis);
    fclose(fp);
}

static int run(const char *name)
{
    char path[512];
    snprintf(path, sizeof(path), "%s/%s", TMP, name);
    rd_run_opts o = {.types = rd_blocks_builtin(),
                     .netlist_path = path,
                     .outdir = TMP "/out",
                     .no_plots = true,
                     .quiet = true};
    return rd_cli_run(&o);
}

/* last row of a CSV: time, x, y */
static void last_row(const char *file, double v[3])
{
    char path[512], line[512], last[512] = "";
    snprintf(path, sizeof(path), "%s/out/%s", TMP, file);
    FILE *fp = fopen(path, "r");
    ck_assert_ptr_nonnull(fp);
    while (fgets(line, sizeof(line), fp))
        memcpy(last, line, sizeof(line));
    fclose(fp);
    ck_assert_int_eq(sscanf(last, "%lf,%lf,%lf", &v[0], &v[1], &v[2]), 3);
}

/* 1.5 s + 1.5 s continued must equal one 3 s run. Both integrate at rtol 1e-7
 * over about 100 periods of the 251 rad/s mode; the global error grows about
 * linearly, ~100 x 1e-7 = 1e-5 of the amplitude, and the restart adds a fresh
 * low-order BDF start: 5e-5 of the amplitude bounds the difference. A restart
 * from rest or with a wrong phase would differ by O(1). */
START_TEST(test_continue)
{
    ck_assert_int_eq(rd_mkdirs(TMP, NULL), RD_OK);
    write_netlist("a.yaml", "  - {name: a, type: transient, speed: 200 rad/s, t_stop: 1.5 s,"
                            " dt_out: 0.5 ms, outputs: [disc.x, disc.y], file: a.csv}\n");
    write_netlist("b.yaml", "  - {name: b, type: transient, speed: 200 rad/s, t_stop: 1.5 s,"
                            " dt_out: 0.5 ms, initial: out/a_state.csv, outputs: [disc.x, disc.y],"
                            " file: b.csv}\n");
    write_netlist("c.yaml", "  - {name: c, type: transient, speed: 200 rad/s, t_stop: 3 s,"
                            " dt_out: 0.5 ms, outputs: [disc.x, disc.y], file: c.csv}\n");
    ck_assert_int_eq(run("a.yaml"), 0);
    ck_assert_int_eq(run("b.yaml"), 0);
    ck_assert_int_eq(run("c.yaml"), 0);
    double b[3], c[3];
    last_row("b.csv", b);
    last_row("c.csv", c);
    ck_assert_double_eq_tol(b[0], 3.0, 1e-9);
    double amp = hypot(c[1], c[2]), diff = hypot(b[1] - c[1], b[2] - c[2]);
    fprintf(stderr, "continued vs one run: %.3e of the amplitude %.6e m\n", diff / amp, amp);
    ck_assert_double_le(diff, 5e-5 * amp);
}
END_TEST

/* A state of another model is rejected with the reason, at the `initial:` line. */
START_TEST(test_wrong_model)
{
    ck_assert_int_eq(rd_mkdirs(TMP, NULL), RD_OK);
    char path[512];
    snprintf(path, sizeof(path), "%s/other_state.csv", TMP);
    FILE *fp = fopen(path, "w");
    ck_assert_ptr_nonnull(fp);
    fprintf(fp, "# rotordyn state 1: t=0 s, phi=0 rad, omega=0 rad/s, unknowns=4\n"
                "unknown,net,dof,y,yp\n0,m.p,x,0,0\n1,m.p,vx,0,0\n2,m.p,y,0,0\n3,m.p,vy,0,0\n");
    fclose(fp);
    write_netlist("w.yaml", "  - {name: w, type: transient, speed: 200 rad/s, t_stop: 0.1 s,"
                            " initial: other_state.csv, file: w.csv}\n");
    ck_assert_int_eq(run("w.yaml"), 2);
    fp = fopen(path, "w");
    ck_assert_ptr_nonnull(fp);
    fprintf(fp, "not a state\n");
    fclose(fp);
    ck_assert_int_eq(run("w.yaml"), 2);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("state_file");
    TCase *tc = tcase_create("state_file");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_continue);
    tcase_add_test(tc, test_wrong_model);
    suite_add_tcase(s, tc);
    int nf = rd_test_run(s, CK_FORK_GETENV);
    return nf == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
