/* bench_march.c - time-marching cost of the paper rotor at the settings a user
 * gets and at the tuned example's, against the previous defaults in the same
 * process (docs/time-marching.md).
 *
 * Runs, from rest, at 0.3 A / 500 rad/s and 0 A / 490 rad/s:
 *   defaults  tests/data/paper_rotor_defaults.yaml (no solver keys: solver_auto)
 *   tuned     examples/paper/rotor_mrd.yaml (rtol 1e-4, its atols, max_order 2)
 * each as "before" (the MRD stations solved exactly, `stations: exact`, and,
 * for the defaults, the velocity atols of the previous rule, displacement
 * atol x the excitation frequency) and as "now" (the station table and the
 * velocity atols at the highest natural frequency, docs/solver-defaults.md).
 * For each: CPU ms per revolution (CLOCK_PROCESS_CPUTIME_ID), steps per
 * revolution, the MRD film's share of the run (its residual and Jacobian
 * wrapped with a timer, bench_util), the disc's peak radius over the last 20
 * revolutions; ratios now / before of the same case. With --reference also a
 * tight run (the defaults netlist at rtol 1e-7 with every atol of the
 * previous rule at that rtol, exact stations) and each amplitude's relative
 * difference to it (slow: ~1 s per revolution).
 *
 * Usage: bench_march [REVOLUTIONS] [--reference]   (default 200; at least 21)
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_util.h"
#include "base/rd_status.h"
#include "blocks/blocks.h"
#include "model/model.h"
#include "model/rotor_sim.h"
#include "model/solver_auto.h"
#include "netlist/netlist.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define TUNED RD_SOURCE_DIR "/examples/paper/rotor_mrd.yaml"
#define DEFAULTS RD_SOURCE_DIR "/tests/data/paper_rotor_defaults.yaml"
#define RECORD 20.0 /* revolutions of the amplitude window */

typedef struct result {
    double cpu, wall, amplitude;
    rd_bench_mrd mrd;
    rd_sim_stats st;
    int rc;
} result;

typedef enum { NOW, BEFORE, REFERENCE } run_kind;

/* The previous rule's atols (velocities at displacement atol x the
 * excitation) at rtol (<= 0: the chosen one), written into the netlist as
 * given keys. */
static void previous_atols(rd_model *m, double w, double rtol)
{
    rd_solver_auto a;
    rd_solver_auto_choose(m, w, &a);
    rd_solver_opts *o = &m->nl->solver;
    rtol = rtol > 0 ? rtol : a.opts.rtol;
    double k = rtol / a.opts.rtol;
    o->rtol = rtol;
    o->atol_disp = k * a.opts.atol_disp, o->atol_rot = k * a.opts.atol_rot;
    o->atol_vel = o->atol_disp * a.excitation, o->atol_angvel = o->atol_rot * a.excitation;
    o->given |= RD_SOLVER_GIVEN_RTOL | RD_SOLVER_GIVEN_ATOL_DISP | RD_SOLVER_GIVEN_ATOL_ROT |
                RD_SOLVER_GIVEN_ATOL_VEL | RD_SOLVER_GIVEN_ATOL_ANGVEL;
}

static int run_one(const char *path, const char *current, double w, double nrev, run_kind kind,
                   result *r)
{
    memset(r, 0, sizeof(*r));
    rd_override ov[3] = {{"I", current}, {"mrd_l.stations", "exact"}, {"mrd_r.stations", "exact"}};
    rd_diag d;
    rd_diag_init(&d);
    rd_netlist *nl = rd_netlist_load(path, rd_blocks_builtin(), NULL, ov, kind == NOW ? 1 : 3, &d);
    rd_model *m = nl ? rd_model_build(nl, &d) : NULL;
    if (!m)
        rd_diag_print(&d, stderr);
    rd_diag_free(&d);
    if (!m)
        return r->rc = RD_EINVAL;
    bool given = m->nl->solver.given & RD_SOLVER_GIVEN_ATOL_VEL;
    if (kind == REFERENCE) {
        previous_atols(m, w, 1e-7);
        m->nl->solver.max_steps = 100000000;
    } else if (kind == BEFORE && !given)
        previous_atols(m, w, 0);
    rd_solver_auto a; /* the linearisation at rest, cached in m, outside every run's timing */
    rd_solver_auto_choose(m, w, &a);
    int disc = rd_model_find_block(m, "disc");
    const double T = 2 * M_PI / w;
    rd_bench_peak p = {.ix = rd_model_port_dof(m, disc, 0, 0),
                       .iy = rd_model_port_dof(m, disc, 0, 1),
                       .t_from = (nrev - RECORD) * T - 0.25 * T / 64};
    rd_bench_wrap_mrd(m, &r->mrd);
    rd_speed sp = {.w0 = w};
    rd_rotor_sim *s = NULL;
    double c0 = rd_bench_cpu(), t0 = rd_bench_now();
    int rc = rd_rotor_sim_create(&s, m, &sp, 0.0, RD_INIT_REST, NULL, NULL, false);
    if (rc == RD_OK)
        rc = rd_rotor_sim_run(s, nrev * T, T / 64, false, rd_bench_peak_out, NULL, &p);
    r->cpu = rd_bench_cpu() - c0;
    r->wall = rd_bench_now() - t0;
    r->rc = rc;
    r->amplitude = p.peak;
    if (s)
        rd_rotor_sim_stats(s, &r->st);
    if (rc != RD_OK)
        fprintf(stderr, "bench_march: %s: %s\n", path,
                s ? rd_rotor_sim_errmsg(s) : rd_strerror(rc));
    rd_rotor_sim_free(&s);
    rd_model_free(&m);
    return rc;
}

static void print_row(const char *label, const result *r, const result *ref, double nrev)
{
    printf("%-24s %8.2f %8.0f %6.1f%%  %.9e", label, 1e3 * r->cpu / nrev,
           (double)r->st.steps / nrev, 100 * r->mrd.time / r->wall, r->amplitude);
    if (ref)
        printf("  %+.2e", r->amplitude / ref->amplitude - 1);
    printf("\n");
}

int main(int argc, char **argv)
{
    double nrev = 200;
    bool reference = false;
    for (int i = 1; i < argc; i++)
        if (strcmp(argv[i], "--reference") == 0)
            reference = true;
        else
            nrev = atof(argv[i]);
    if (!(nrev >= RECORD + 1) || nrev > 1e6) {
        fprintf(stderr, "usage: %s [REVOLUTIONS >= %g] [--reference] (default 200)\n", argv[0],
                RECORD + 1);
        return 2;
    }
    static const struct {
        const char *current;
        double w;
    } cases[] = {{"0.3 A", 500.0}, {"0 A", 490.0}};
    static const struct {
        const char *name, *path;
    } nets[] = {{"defaults", DEFAULTS}, {"tuned", TUNED}};
    int failed = 0;
    printf("bench_march: the paper rotor, %g revolutions from rest; defaults = "
           "tests/data/paper_rotor_defaults.yaml (no solver keys), tuned = "
           "examples/paper/rotor_mrd.yaml; before = exact MRD stations and (defaults) the "
           "previous velocity atols, now = as shipped\n",
           nrev);
    printf("%-24s %8s %8s %7s  %-15s  %s\n", "run", "cpu ms/r", "steps/r", "mrd", "amplitude[m]",
           reference ? "vs rtol 1e-7" : "");
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        result ref, *pref = NULL;
        if (reference) {
            failed |= run_one(DEFAULTS, cases[i].current, cases[i].w, nrev, REFERENCE, &ref);
            pref = &ref;
        }
        for (size_t k = 0; k < sizeof nets / sizeof nets[0]; k++) {
            result before, now;
            char label[64];
            failed |= run_one(nets[k].path, cases[i].current, cases[i].w, nrev, BEFORE, &before);
            failed |= run_one(nets[k].path, cases[i].current, cases[i].w, nrev, NOW, &now);
            snprintf(label, sizeof label, "%s %s before", nets[k].name, cases[i].current);
            print_row(label, &before, pref, nrev);
            snprintf(label, sizeof label, "%s %s now", nets[k].name, cases[i].current);
            print_row(label, &now, pref, nrev);
            printf("  now/before: cpu x%.3f, steps x%.3f, mrd time x%.3f, amplitude %+.2e\n",
                   now.cpu / before.cpu, (double)now.st.steps / (double)before.st.steps,
                   now.mrd.time / before.mrd.time, now.amplitude / before.amplitude - 1);
            fflush(stdout);
        }
        if (pref)
            print_row("reference rtol 1e-7", &ref, NULL, nrev);
    }
    printf("references of this model on this machine kind (issue 13): SciPy solve_ivp BDF "
           "3280 ms/rev, a compiled fixed-step BDF2 57 ms/rev\n");
    return failed;
}
