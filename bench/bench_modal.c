/* bench_modal.c - timing of 301-speed Campbell diagrams (0..1000 and 0..3000 rad/s) and a
 * 3001-speed unbalance response on the seed rotor (physics-spec §3 Sec. 3.2: 10 elements,
 * disc at node 5, isotropic 1e7 N/m, 1e3 N s/m supports at nodes 0 and 10), against
 * baselines measured in the same run (one full dgeev with every eigenvector, the same
 * Campbell on the full-dgeev reference path, the sweep as dense zgesv solves) and the peer
 * figures of ROSS 2.3 on this kind of machine (4.3 s Campbell, 4.4 s unbalance response).
 * Every figure is the median of REP repetitions.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <math.h>
#include <string.h>
#include <time.h>

#include "bench_util.h"
#include "solvers/modal.h"
#include "base/rd_status.h"
#include "models/timoshenko.h"

#define NNODE 11
#define NDOF (4 * NNODE)

static double M[NDOF * NDOF], K[NDOF * NDOF], C0[NDOF * NDOF], G[NDOF * NDOF];
static rd_modal_dof dofs[NDOF];

/* Assembly in the x, y, tx, ty order with G[x row, y col] = +J (physics-spec §3). */
static int build_seed(void)
{
    rd_timo_section s = {0.06, 0.05, 0.0, 210e9, 0.4, 7850, 0.9, 0.0, 0.0, 0.0};
    rd_timo_element e;
    double md, id, ip;
    if (rd_timoshenko_element(&s, &e) != 0 ||
        rd_disc_properties(0.4, 0.03, 7850, 0.0, &md, &id, &ip) != 0)
        return RD_EINVAL;
    for (int a = 0; a < 10; ++a)
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j) {
                int xi = 4 * a + 4 * (i / 2) + 2 * (i % 2), xj = 4 * a + 4 * (j / 2) + 2 * (j % 2);
                M[xi * NDOF + xj] += e.M[i][j];
                M[(xi + 1) * NDOF + xj + 1] += e.M[i][j];
                K[xi * NDOF + xj] += e.K[i][j];
                K[(xi + 1) * NDOF + xj + 1] += e.K[i][j];
                G[xi * NDOF + xj + 1] += e.J[i][j];
                G[(xi + 1) * NDOF + xj] -= e.J[i][j];
            }
    int b = 4 * 5;
    M[b * NDOF + b] += md;
    M[(b + 1) * NDOF + b + 1] += md;
    M[(b + 2) * NDOF + b + 2] += id;
    M[(b + 3) * NDOF + b + 3] += id;
    G[(b + 2) * NDOF + b + 3] += ip;
    G[(b + 3) * NDOF + b + 2] -= ip;
    for (int n = 0; n <= 10; n += 10) {
        K[4 * n * NDOF + 4 * n] += 1e7;
        K[(4 * n + 1) * NDOF + 4 * n + 1] += 1e7;
        C0[4 * n * NDOF + 4 * n] += 1e3; /* light support damping: a finite peak */
        C0[(4 * n + 1) * NDOF + 4 * n + 1] += 1e3;
    }
    for (int d = 0; d < NDOF; ++d) {
        dofs[d].node = d / 4;
        dofs[d].kind = "xyab"[d % 4];
        dofs[d].z = 0.06 * (d / 4);
    }
    return RD_OK;
}

enum { NC = 301, NU = 3001, MODES = 8, REP = 5 };

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *t, int n)
{
    qsort(t, (size_t)n, sizeof(double), cmp_double);
    return n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
}

/* Median time of REP Campbell runs; *cb keeps the last one. */
static double time_campbell(const rd_modal_system *sys, const double *sp, const rd_modal_opts *o,
                            int reps, rd_campbell *cb)
{
    double t[REP];
    for (int k = 0; k < reps; ++k) {
        if (k > 0)
            rd_campbell_free(cb);
        double t0 = rd_bench_now();
        if (rd_modal_campbell(sys, sp, NC, MODES, o, cb) != RD_OK) {
            fprintf(stderr, "%s\n", rd_campbell_errmsg(cb));
            exit(1);
        }
        t[k] = rd_bench_now() - t0;
    }
    return median(t, reps);
}

/* Largest relative difference of the tracked frequencies and critical speeds of a vs b;
 * *nlabel gets the number of (speed, track) cells whose whirl label differs. */
static double compare(const rd_campbell *a, const rd_campbell *b, int *nlabel)
{
    double worst = 0.0;
    *nlabel = 0;
    for (int i = 0; i < a->nspeeds * a->nmodes; ++i) {
        worst = fmax(worst, fabs(a->track[i].freq / b->track[i].freq - 1.0));
        *nlabel += a->track[i].whirl != b->track[i].whirl;
    }
    for (int k = 0; k < a->ncritical && k < b->ncritical; ++k)
        worst = fmax(worst, fabs(a->critical[k] / b->critical[k] - 1.0));
    return worst;
}

int main(void)
{
    static double sc[NC], sc3[NC], su[NU];
    double t[REP];
    if (build_seed() != RD_OK)
        return 1;
    rd_modal_system sys = {.n = NDOF, .M = M, .K = K, .C0 = C0, .G = G, .dofs = dofs};
    for (int i = 0; i < NC; ++i) {
        sc[i] = 1000.0 * i / (NC - 1);
        sc3[i] = 3000.0 * i / (NC - 1);
    }
    for (int i = 0; i < NU; ++i)
        su[i] = 1.0 * i; /* 0..3000 rad/s */
    rd_modal_opts ref = rd_modal_opts_default(), fast = rd_modal_opts_default();
    ref.reference = true;

    /* baselines: one full eigen-solve with every vector; one fast solve */
    rd_modal_result r;
    double t_ref = 0.0, t_fast = 0.0;
    for (int pass = 0; pass < 2; ++pass) {
        for (int k = 0; k < REP; ++k) {
            double t0 = rd_bench_now();
            for (int q = 0; q < 20; ++q) {
                if (rd_modal_solve(&sys, 500.0, MODES, pass ? &fast : &ref, &r) != RD_OK)
                    return 1;
                rd_modal_result_free(&r);
            }
            t[k] = (rd_bench_now() - t0) / 20;
        }
        *(pass ? &t_fast : &t_ref) = median(t, REP);
    }
    rd_campbell cr, cf, cr3, cf3;
    double t_cr = time_campbell(&sys, sc, &ref, 1, &cr); /* slow: once */
    double t_cf = time_campbell(&sys, sc, &fast, REP, &cf);
    double t_cr3 = time_campbell(&sys, sc3, &ref, 1, &cr3);
    double t_cf3 = time_campbell(&sys, sc3, &fast, REP, &cf3);
    int lab1, lab3;
    double d1 = compare(&cf, &cr, &lab1), d3 = compare(&cf3, &cr3, &lab3);

    rd_unbalance_load ld = {20, 21, 29.594, 1.5e-4, 0.0};
    int out[2] = {20, 21};
    rd_unbalance_result u;
    double complex x[NDOF];
    for (int k = 0; k < REP; ++k) {
        double t0 = rd_bench_now();
        for (int i = 0; i < NU; ++i)
            if (rd_unbalance_solve(&sys, &ld, 1, su[i], x, NULL) != RD_OK)
                return 1;
        t[k] = rd_bench_now() - t0;
    }
    double t_dense = median(t, REP), dmax = 0.0;
    for (int k = 0; k < REP; ++k) {
        if (k > 0)
            rd_unbalance_result_free(&u);
        double t0 = rd_bench_now();
        if (rd_unbalance_sweep(&sys, &ld, 1, su, NU, out, 2, 4, &u) != RD_OK) {
            fprintf(stderr, "%s\n", rd_unbalance_result_errmsg(&u));
            return 1;
        }
        t[k] = rd_bench_now() - t0;
    }
    double t_unb = median(t, REP);
    for (int i = 0; i < NU; i += 7) { /* banded sweep vs the dense zgesv reference */
        if (rd_unbalance_solve(&sys, &ld, 1, su[i], x, NULL) != RD_OK)
            return 1;
        for (int o = 0; o < 2; ++o)
            if (cabs(x[out[o]]) > 0.0)
                dmax = fmax(dmax, cabs(u.amp[i * 2 + o] - x[out[o]]) / cabs(x[out[o]]));
    }

    printf("seed rotor: %d DOFs (state size %d), %d modes; medians of %d runs\n", NDOF, 2 * NDOF,
           MODES, REP);
    printf("one eigen-solve: full dgeev + vectors %.6f s, fast %.6f s (%.1f x)\n", t_ref, t_fast,
           t_ref / t_fast);
    printf("campbell %d speeds 0..1000 rad/s: reference %.3f s, fast %.4f s (%.1f x); max rel "
           "diff %.1e, %d label diffs; critical %.6f rad/s\n",
           NC, t_cr, t_cf, t_cr / t_cf, d1, lab1, cf.ncritical ? cf.critical[0] : 0.0);
    printf("campbell %d speeds 0..3000 rad/s: reference %.3f s, fast %.4f s (%.1f x); max rel "
           "diff %.1e, %d label diffs; %d critical speed(s)\n",
           NC, t_cr3, t_cf3, t_cr3 / t_cf3, d3, lab3, cf3.ncritical);
    printf("unbalance %d speeds 0..3000 rad/s: dense zgesv loop %.4f s, sweep %.4f s (%.1f x); "
           "max rel diff %.1e; peak %.3f rad/s, %.4e m\n",
           NU, t_dense, t_unb, t_dense / t_unb, dmax, u.npeaks[0] ? u.peak_speed[0] : 0.0,
           u.npeaks[0] ? u.peak_amp[0] : 0.0);
    printf("speed-up vs ROSS 2.3 (4.3 s Campbell, 4.4 s unbalance): %.0f x, %.0f x\n", 4.3 / t_cf,
           4.4 / t_unb);
    rd_campbell_free(&cr);
    rd_campbell_free(&cf);
    rd_campbell_free(&cr3);
    rd_campbell_free(&cf3);
    rd_unbalance_result_free(&u);
    return 0;
}
