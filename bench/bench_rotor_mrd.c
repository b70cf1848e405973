/* bench_rotor_mrd.c - cost and accuracy of the paper's nonlinear rotor system
 * (examples/paper/rotor_mrd.yaml: Timoshenko shaft, disc, unbalance, ball bearings, outer rings
 * on squirrel cages in parallel with MRDs) at 0.3 A and 500 rad/s from rest.
 *
 * Runs, each measured in this process:
 *   default       the example as written (rtol 1e-4, max_order 2, 64 MRD time-path nodes);
 *   nodes 32/128  the MRDs' time-path node count halved and doubled;
 *   rtol 1e-6, 1e-5, 1e-3;
 *   fast          rtol 1e-3, 32 MRD nodes, absolute tolerances x10;
 *   reference     rtol 1e-7 with max_order 2 (physics-spec §6 item 3: BDF2 is A-stable, the
 *                 undamped high shaft modes hold higher orders at tiny steps).
 * For each: wall time, milliseconds per revolution, steps, order histogram, residual and Jacobian
 * evaluations, calls and wall time spent in the two MRD blocks (their residual and Jacobian
 * wrapped with a timer: the MRD film force and its analytic Jacobian), the disc's peak radial
 * amplitude over the last 20 revolutions (sampled 64 times a revolution) and the largest MRD
 * eccentricity ratio. Ratios against the default run; amplitude changes against the default
 * (node counts) and against the reference (tolerances).
 *
 * Usage: bench_rotor_mrd [REVOLUTIONS]   (default 200; at least 21)
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_util.h"
#include "blocks/blocks.h"
#include "netlist/block.h"
#include "model/rotor_sim.h"
#include "model/model.h"
#include "netlist/netlist.h"
#include "base/rd_status.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define NETLIST RD_SOURCE_DIR "/examples/paper/rotor_mrd.yaml"
#define SPEED 500.0        /* rad/s */
#define RECORD 20.0        /* revolutions of the amplitude window */
#define MRD_CLEARANCE 1e-3 /* m, the example's damper clearance c */

typedef struct cfg {
    const char *label;
    const char *rtol;  /* NULL: the example's */
    const char *nodes; /* NULL: the block default (64) */
    int max_order;     /* 0: the example's */
    double atol_scale; /* 0: the example's absolute tolerances; else all multiplied by this */
} cfg;

typedef struct result {
    double wall, amplitude, ecc_max, mrd_time;
    long mrd_res_calls, mrd_jac_calls;
    rd_sim_stats st;
    int rc;
} result;

static rd_bench_mrd mrd_acc;

/* ------------------------------------------------------------------ the runs */

typedef struct probe {
    size_t ix, iy;  /* disc x, y DOFs */
    size_t ring[4]; /* outer-ring x, y DOFs of both supports (housings grounded) */
    double t_from, peak, ecc;
} probe;

static int on_out(void *user, const rd_ctx *c, const double *y, const double *yp)
{
    (void)yp;
    probe *p = user;
    for (int s = 0; s < 2; s++)
        p->ecc =
            fmax(p->ecc, hypot(y[2 * p->ring[2 * s]], y[2 * p->ring[2 * s + 1]]) / MRD_CLEARANCE);
    if (c->t >= p->t_from)
        p->peak = fmax(p->peak, hypot(y[2 * p->ix], y[2 * p->iy]));
    return 0;
}

static rd_model *build(const cfg *k)
{
    rd_override ov[4] = {{"I", "0.3 A"}};
    size_t nov = 1;
    if (k->rtol)
        ov[nov++] = (rd_override){"rtol", k->rtol};
    if (k->nodes) {
        ov[nov++] = (rd_override){"mrd_l.nodes", k->nodes};
        ov[nov++] = (rd_override){"mrd_r.nodes", k->nodes};
    }
    rd_diag d;
    rd_diag_init(&d);
    rd_netlist *nl = rd_netlist_load(NETLIST, rd_blocks_builtin(), NULL, ov, nov, &d);
    if (nl && k->max_order)
        nl->solver.max_order = k->max_order;
    if (nl && k->atol_scale > 0) {
        nl->solver.atol_disp *= k->atol_scale;
        nl->solver.atol_rot *= k->atol_scale;
        nl->solver.atol_vel *= k->atol_scale;
        nl->solver.atol_angvel *= k->atol_scale;
    }
    rd_model *m = nl ? rd_model_build(nl, &d) : NULL;
    if (!m)
        rd_diag_print(&d, stderr);
    rd_diag_free(&d);
    return m;
}

static int run_one(const cfg *k, double nrev, result *r)
{
    memset(r, 0, sizeof(*r));
    rd_model *m = build(k);
    if (!m)
        return r->rc = RD_EINVAL;
    int disc = rd_model_find_block(m, "disc");
    int ring_l = rd_model_find_block(m, "ring_l"), ring_r = rd_model_find_block(m, "ring_r");
    if (disc < 0 || ring_l < 0 || ring_r < 0) {
        fprintf(stderr, "bench_rotor_mrd: the example lacks disc, ring_l or ring_r\n");
        rd_model_free(&m);
        return r->rc = RD_EINVAL;
    }
    const double T = 2 * M_PI / SPEED;
    probe p = {.ix = rd_model_port_dof(m, disc, 0, 0),
               .iy = rd_model_port_dof(m, disc, 0, 1),
               .ring = {rd_model_port_dof(m, ring_l, 0, 0), rd_model_port_dof(m, ring_l, 0, 1),
                        rd_model_port_dof(m, ring_r, 0, 0), rd_model_port_dof(m, ring_r, 0, 1)},
               .t_from = (nrev - RECORD) * T - 0.25 * T / 64};
    rd_bench_wrap_mrd(m, &mrd_acc);
    rd_speed sp = {.w0 = SPEED};
    rd_rotor_sim *s = NULL;
    double t0 = rd_bench_now();
    int rc = rd_rotor_sim_create(&s, m, &sp, 0.0, RD_INIT_REST, NULL, NULL, false);
    if (rc == RD_OK)
        rc = rd_rotor_sim_run(s, nrev * T, T / 64, false, on_out, NULL, &p);
    r->wall = rd_bench_now() - t0;
    r->rc = rc;
    r->amplitude = p.peak;
    r->ecc_max = p.ecc;
    r->mrd_time = mrd_acc.time;
    r->mrd_res_calls = mrd_acc.res_calls;
    r->mrd_jac_calls = mrd_acc.jac_calls;
    if (s)
        rd_rotor_sim_stats(s, &r->st);
    if (rc != RD_OK)
        fprintf(stderr, "bench_rotor_mrd: %s: %s\n", k->label,
                s ? rd_rotor_sim_errmsg(s) : rd_strerror(rc));
    rd_rotor_sim_free(&s);
    rd_model_free(&m);
    return rc;
}

/* Cost of the timer itself: two clock_gettime calls per wrapped call. */
static double timer_overhead(void)
{
    const int n = 200000;
    double acc = 0, t0 = rd_bench_now();
    for (int i = 0; i < n; i++) {
        double a = rd_bench_now();
        acc += rd_bench_now() - a;
    }
    (void)acc;
    return (rd_bench_now() - t0) / n;
}

static void print_row(const cfg *k, const result *r, const result *base, const result *ref,
                      double nrev)
{
    const rd_sim_stats *st = &r->st;
    printf("%-10s %8.3f %8.2f %8ld %7.0f  [%ld %ld %ld %ld %ld] %8ld %6ld %8ld %6.1f%%  "
           "%.9e %6.4f",
           k->label, r->wall, 1e3 * r->wall / nrev, st->steps, (double)st->steps / nrev,
           st->order_hist[1], st->order_hist[2], st->order_hist[3], st->order_hist[4],
           st->order_hist[5], st->res_evals, st->jac_evals, r->mrd_res_calls + r->mrd_jac_calls,
           100 * r->mrd_time / r->wall, r->amplitude, r->ecc_max);
    printf("  x%.3f  %+.2e  %+.2e\n", r->wall / base->wall, r->amplitude / base->amplitude - 1,
           r->amplitude / ref->amplitude - 1);
}

int main(int argc, char **argv)
{
    double nrev = argc > 1 ? atof(argv[1]) : 200;
    if (!(nrev >= RECORD + 1) || nrev > 1e6) {
        fprintf(stderr, "usage: %s [REVOLUTIONS >= %g] (default 200)\n", argv[0], RECORD + 1);
        return 2;
    }
    static const cfg runs[] = {
        {"default", NULL, NULL, 0, 0.0},
        {"nodes 32", NULL, "32", 0, 0.0},
        {"nodes 128", NULL, "128", 0, 0.0},
        {"rtol 1e-6", "1e-6", NULL, 0, 0.0},
        {"rtol 1e-5", "1e-5", NULL, 0, 0.0},
        {"rtol 1e-3", "1e-3", NULL, 0, 0.0},
        /* the cheapest setting that stays within the 0.5 % of the reference */
        {"fast", "1e-3", "32", 0, 10.0},
        {"reference", "1e-7", NULL, 2, 0.0},
    };
    const int n = (int)(sizeof runs / sizeof runs[0]);
    result res[sizeof runs / sizeof runs[0]];
    int failed = 0;
    printf("bench_rotor_mrd: %s at 0.3 A, %g rad/s, %g revolutions from rest; amplitude = peak "
           "disc radius over the last %g revolutions\n",
           "examples/paper/rotor_mrd.yaml", SPEED, nrev, RECORD);
    fflush(stdout);
    for (int i = 0; i < n; i++) {
        failed |= run_one(&runs[i], nrev, &res[i]) != RD_OK;
        fprintf(stderr, "  %s: %.2f s\n", runs[i].label, res[i].wall);
    }
    printf("%-10s %8s %8s %8s %7s  %-26s %8s %6s %8s %7s  %-15s %6s  %-6s  %-9s  %s\n", "run",
           "wall[s]", "ms/rev", "steps", "st/rev", "order histogram 1..5", "res", "jac", "mrd_call",
           "mrd_t", "amplitude[m]", "ecc", "wall", "amp-dflt", "amp-ref");
    for (int i = 0; i < n; i++)
        print_row(&runs[i], &res[i], &res[0], &res[n - 1], nrev);
    double ov = timer_overhead();
    printf("unknowns %zu, Jacobian nnz %zu, half-bandwidth %zu, linear solver %s\n",
           res[0].st.unknowns, res[0].st.nnz, res[0].st.bandwidth,
           res[0].st.linear ? res[0].st.linear : "?");
    printf("MRD share of the default run: %.1f%% (%ld force + %ld Jacobian calls, %.2f us a call;"
           " timer overhead %.0f ns a call, %.1f%% of the run, included)\n",
           100 * res[0].mrd_time / res[0].wall, res[0].mrd_res_calls, res[0].mrd_jac_calls,
           1e6 * res[0].mrd_time / (double)(res[0].mrd_res_calls + res[0].mrd_jac_calls), 1e9 * ov,
           100 * ov * (double)(res[0].mrd_res_calls + res[0].mrd_jac_calls) / res[0].wall);
    printf("ratios: wall against default; amp-dflt against default; amp-ref against the "
           "reference (rtol 1e-7, max_order 2)\n");
    return failed;
}
