/* bench_transient.c - transient cost of the paper rotor on linear supports
 * (examples/linear/paper_rotor_linear.yaml) at 500 rad/s from rest, for each
 * linear solver (dense, band, klu) and for IDA's maximum order 5 vs 2
 * (physics-spec §6 item 3: undamped high shaft modes hold high-order BDF at
 * tiny steps; BDF2 is A-stable). Prints wall time, revolutions per second,
 * steps, the order histogram, residual and Jacobian evaluations, and the peak
 * radial disc amplitude over the last revolution (so the accuracy cost of
 * order 2 shows), with ratios against dense / order 5 measured in this run.
 *
 * Usage: bench_transient [REVOLUTIONS]   (default 200)
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "bench_util.h"
#include "blocks/blocks.h"
#include "model/rotor_sim.h"
#include "model/model.h"
#include "base/rd_status.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define NETLIST RD_SOURCE_DIR "/examples/linear/paper_rotor_linear.yaml"
#define SPEED 500.0 /* rad/s */

typedef struct result {
    const char *linear;
    int order;
    double wall, amplitude;
    rd_sim_stats st;
    int rc;
} result;

static int run_one(rd_linear_kind lin, int order, double nrev, result *r)
{
    rd_diag d;
    rd_diag_init(&d);
    rd_netlist *nl = rd_netlist_load(NETLIST, rd_blocks_builtin(), NULL, NULL, 0, &d);
    if (nl) {
        nl->solver.linear = lin;
        nl->solver.max_order = order;
    }
    rd_model *m = nl ? rd_model_build(nl, &d) : NULL;
    if (!m) {
        rd_diag_print(&d, stderr);
        rd_diag_free(&d);
        return RD_EINVAL;
    }
    rd_diag_free(&d);
    int disc = rd_model_find_block(m, "disc");
    double T = 2 * M_PI / SPEED;
    rd_bench_peak p = {.ix = rd_model_port_dof(m, disc, 0, 0),
                       .iy = rd_model_port_dof(m, disc, 0, 1),
                       .t_from = (nrev - 1) * T};
    rd_speed sp = {.w0 = SPEED};
    rd_rotor_sim *s = NULL;
    double t0 = rd_bench_now();
    int rc = rd_rotor_sim_create(&s, m, &sp, 0.0, RD_INIT_REST, NULL, NULL, false);
    if (rc == RD_OK)
        rc = rd_rotor_sim_run(s, nrev * T, T / 64, false, rd_bench_peak_out, NULL, &p);
    r->wall = rd_bench_now() - t0;
    r->rc = rc;
    r->order = order;
    r->amplitude = p.peak;
    if (s)
        rd_rotor_sim_stats(s, &r->st);
    r->linear = r->st.linear ? r->st.linear : "?";
    if (rc != RD_OK)
        fprintf(stderr, "bench_transient: %s order %d: %s\n", r->linear, order,
                s ? rd_rotor_sim_errmsg(s) : rd_strerror(rc));
    rd_rotor_sim_free(&s);
    rd_model_free(&m);
    return rc;
}

static void print_row(const result *r, const result *base, double nrev)
{
    printf("%-6s %5d %9.2f %9.2f %9ld %8.0f %9ld %7ld  [%ld %ld %ld %ld %ld]  %.9e", r->linear,
           r->order, r->wall, nrev / r->wall, r->st.steps, (double)r->st.steps / nrev,
           r->st.res_evals, r->st.jac_evals, r->st.order_hist[1], r->st.order_hist[2],
           r->st.order_hist[3], r->st.order_hist[4], r->st.order_hist[5], r->amplitude);
    printf("   x%.3f  x%.3f  %+.2e\n", r->wall / base->wall,
           (double)r->st.steps / (double)base->st.steps, r->amplitude / base->amplitude - 1);
}

int main(int argc, char **argv)
{
    double nrev = argc > 1 ? atof(argv[1]) : 200;
    if (!(nrev >= 1) || nrev > 1e6) {
        fprintf(stderr, "usage: %s [REVOLUTIONS >= 1] (default 200)\n", argv[0]);
        return 2;
    }
    static const rd_linear_kind lins[] = {RD_LIN_DENSE, RD_LIN_BAND, RD_LIN_KLU};
    static const int orders[] = {5, 2};
    result res[6];
    int n = 0, failed = 0;
    printf("bench_transient: paper rotor on linear supports, %g rad/s, %g revolutions from rest\n",
           SPEED, nrev);
    for (int o = 0; o < 2; o++)
        for (int l = 0; l < 3; l++) {
            result *r = &res[n++];
            failed |= run_one(lins[l], orders[o], nrev, r) != RD_OK;
            fflush(stdout);
        }
    printf("%-6s %5s %9s %9s %9s %8s %9s %7s  %-36s %-15s   %-6s  %-6s  %s\n", "linear", "order",
           "wall[s]", "rev/s", "steps", "steps/rev", "res_evals", "jac", "order histogram 1..5",
           "amplitude[m]", "wall", "steps", "amp vs base");
    for (int i = 0; i < n; i++)
        print_row(&res[i], &res[0], nrev);
    printf("unknowns %zu, Jacobian nnz %zu, half-bandwidth %zu; ratios against dense/order 5\n",
           res[0].st.unknowns, res[0].st.nnz, res[0].st.bandwidth);
    return failed;
}
