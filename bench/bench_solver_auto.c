/* bench_solver_auto.c - the paper rotor with no `solver:` keys (the settings chosen
 * from the model, model/solver_auto.h) beside the example's tuned settings
 * (examples/paper/rotor_mrd.yaml: rtol 1e-4, its atols, max_order 2), from rest at
 * 0.3 A / 500 rad/s and 0 A / 490 rad/s.
 *
 * For each run: wall time, milliseconds and steps per revolution, the order
 * histogram, the disc's peak radial amplitude over the last 20 revolutions
 * (sampled 64 times a revolution); then the ratios auto / tuned of the same
 * process and the settings chosen. docs/solver-defaults.md quotes the output.
 *
 * Usage: bench_solver_auto [REVOLUTIONS]   (default 200; at least 21)
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_util.h"
#include "base/rd_status.h"
#include "blocks/blocks.h"
#include "model/model.h"
#include "model/rotor_sim.h"
#include "netlist/netlist.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define TUNED RD_SOURCE_DIR "/examples/paper/rotor_mrd.yaml"
#define AUTO RD_SOURCE_DIR "/tests/data/paper_rotor_defaults.yaml"
#define RECORD 20.0 /* revolutions of the amplitude window */

typedef struct result {
    double wall, amplitude;
    rd_sim_stats st;
    rd_solver_auto sa;
    int rc;
} result;

static int run_one(const char *path, const char *current, double w, double nrev, result *r)
{
    memset(r, 0, sizeof(*r));
    rd_override ov[1] = {{"I", current}};
    rd_diag d;
    rd_diag_init(&d);
    rd_netlist *nl = rd_netlist_load(path, rd_blocks_builtin(), NULL, ov, 1, &d);
    rd_model *m = nl ? rd_model_build(nl, &d) : NULL;
    if (!m)
        rd_diag_print(&d, stderr);
    rd_diag_free(&d);
    if (!m)
        return r->rc = RD_EINVAL;
    int disc = rd_model_find_block(m, "disc");
    const double T = 2 * M_PI / w;
    rd_bench_peak p = {.ix = rd_model_port_dof(m, disc, 0, 0),
                       .iy = rd_model_port_dof(m, disc, 0, 1),
                       .t_from = (nrev - RECORD) * T - 0.25 * T / 64};
    rd_speed sp = {.w0 = w};
    rd_rotor_sim *s = NULL;
    double t0 = rd_bench_now();
    int rc = rd_rotor_sim_create(&s, m, &sp, 0.0, RD_INIT_REST, NULL, NULL, false);
    if (rc == RD_OK)
        rc = rd_rotor_sim_run(s, nrev * T, T / 64, false, rd_bench_peak_out, NULL, &p);
    r->wall = rd_bench_now() - t0;
    r->rc = rc;
    r->amplitude = p.peak;
    if (s) {
        rd_rotor_sim_stats(s, &r->st);
        r->sa = *rd_rotor_sim_auto(s);
    }
    if (rc != RD_OK)
        fprintf(stderr, "bench_solver_auto: %s: %s\n", path,
                s ? rd_rotor_sim_errmsg(s) : rd_strerror(rc));
    rd_rotor_sim_free(&s);
    rd_model_free(&m);
    return rc;
}

static void print_row(const char *label, const result *r, double nrev)
{
    const rd_sim_stats *st = &r->st;
    printf("%-14s %8.3f %8.2f %8ld %7.0f  [%ld %ld %ld %ld %ld]  %.9e\n", label, r->wall,
           1e3 * r->wall / nrev, st->steps, (double)st->steps / nrev, st->order_hist[1],
           st->order_hist[2], st->order_hist[3], st->order_hist[4], st->order_hist[5],
           r->amplitude);
}

int main(int argc, char **argv)
{
    double nrev = argc > 1 ? atof(argv[1]) : 200;
    if (!(nrev >= RECORD + 1) || nrev > 1e6) {
        fprintf(stderr, "usage: %s [REVOLUTIONS >= %g] (default 200)\n", argv[0], RECORD + 1);
        return 2;
    }
    static const struct {
        const char *current;
        double w;
    } cases[] = {{"0.3 A", 500.0}, {"0 A", 490.0}};
    int failed = 0;
    printf("bench_solver_auto: the paper rotor, %g revolutions from rest; tuned = "
           "examples/paper/rotor_mrd.yaml, auto = tests/data/paper_rotor_defaults.yaml (no "
           "solver keys)\n",
           nrev);
    printf("%-14s %8s %8s %8s %7s  %-22s  %s\n", "run", "wall[s]", "ms/rev", "steps", "st/rev",
           "order histogram 1..5", "amplitude[m]");
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        result tuned, aut;
        char label[32];
        failed |= run_one(TUNED, cases[i].current, cases[i].w, nrev, &tuned) != RD_OK;
        failed |= run_one(AUTO, cases[i].current, cases[i].w, nrev, &aut) != RD_OK;
        snprintf(label, sizeof label, "tuned %s", cases[i].current);
        print_row(label, &tuned, nrev);
        snprintf(label, sizeof label, "auto %s", cases[i].current);
        print_row(label, &aut, nrev);
        printf("  auto/tuned at %s, %g rad/s: ms/rev x%.3f, steps/rev x%.3f, amplitude %+.2e\n",
               cases[i].current, cases[i].w, aut.wall / tuned.wall,
               (double)aut.st.steps / (double)tuned.st.steps, aut.amplitude / tuned.amplitude - 1);
        const rd_solver_opts *o = &aut.sa.opts;
        printf("  chosen: max_order %d (%s); rtol %g; atol %.3g m, %.3g rad, %.3g m/s, %.3g rad/s "
               "from L = %.3g m (%s)\n",
               o->max_order, aut.sa.order_reason, o->rtol, o->atol_disp, o->atol_rot, o->atol_vel,
               o->atol_angvel, aut.sa.length, aut.sa.length_from);
        fflush(stdout);
    }
    return failed;
}
