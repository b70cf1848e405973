/* bench_modal.c - timing of a 301-speed Campbell diagram and a 3001-speed unbalance
 * response on the seed rotor (physics-spec §3 Sec. 3.2: 10 elements, disc at node 5,
 * isotropic 1e7 N/m, 1e3 N s/m supports at nodes 0 and 10), against a baseline measured in the
 * same run (single eigen-solve, single harmonic solve) and the peer figures of
 * ROSS 2.3 on this kind of machine (4.3 s Campbell, 4.4 s unbalance response).
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "modal.h"
#include "rd_status.h"
#include "timoshenko.h"

#define NNODE 11
#define NDOF (4 * NNODE)

static double M[NDOF * NDOF], K[NDOF * NDOF], C0[NDOF * NDOF], G[NDOF * NDOF];
static rd_modal_dof dofs[NDOF];

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* Assembly in the x, y, tx, ty order with G[x row, y col] = +J (physics-spec §3). */
static int build_seed(void)
{
    rd_timo_section s = {0.06, 0.05, 0.0, 210e9, 0.4, 7850, 0.9};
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

int main(void)
{
    enum { NC = 301, NU = 3001, MODES = 8, REP = 20 };
    static double sc[NC], su[NU];
    if (build_seed() != RD_OK)
        return 1;
    rd_modal_system sys = {NDOF, M, K, C0, G, dofs};
    for (int i = 0; i < NC; ++i)
        sc[i] = 1000.0 * i / (NC - 1);
    for (int i = 0; i < NU; ++i)
        su[i] = 1.0 * i; /* 0..3000 rad/s */

    /* baselines: one eigen-solve with vectors, one harmonic solve */
    rd_modal_result r;
    double t0 = now();
    for (int k = 0; k < REP; ++k) {
        if (rd_modal_solve(&sys, 500.0, MODES, NULL, &r) != RD_OK)
            return 1;
        rd_modal_result_free(&r);
    }
    double t_eig = (now() - t0) / REP;
    rd_unbalance_load ld = {20, 21, 29.594, 1.5e-4, 0.0};
    double complex x[NDOF];
    t0 = now();
    for (int k = 0; k < 50 * REP; ++k)
        if (rd_unbalance_solve(&sys, &ld, 1, 500.0, x, NULL, 0) != RD_OK)
            return 1;
    double t_harm = (now() - t0) / (50 * REP);

    rd_campbell cb;
    t0 = now();
    if (rd_modal_campbell(&sys, sc, NC, MODES, NULL, &cb) != RD_OK) {
        fprintf(stderr, "%s\n", cb.err);
        return 1;
    }
    double t_camp = now() - t0;
    int out[2] = {20, 21};
    rd_unbalance_result u;
    t0 = now();
    if (rd_unbalance_sweep(&sys, &ld, 1, su, NU, out, 2, 4, &u) != RD_OK) {
        fprintf(stderr, "%s\n", u.err);
        return 1;
    }
    double t_unb = now() - t0;

    printf("seed rotor: %d DOFs (state size %d), %d modes\n", NDOF, 2 * NDOF, MODES);
    printf("baseline eigen-solve (dgeev + vectors)      %10.6f s\n", t_eig);
    printf("baseline harmonic solve (zgesv)             %10.6f s\n", t_harm);
    printf("campbell %d speeds 0..1000 rad/s            %10.6f s = %.2f x %d eigen-solves; "
           "%d critical speed(s), first %.3f rad/s\n",
           NC, t_camp, t_camp / (NC * t_eig), NC, cb.ncritical,
           cb.ncritical ? cb.critical[0] : 0.0);
    printf("unbalance %d speeds 0..3000 rad/s          %10.6f s = %.2f x %d harmonic solves; "
           "peak %.3f rad/s, %.4e m\n",
           NU, t_unb, t_unb / (NU * t_harm), NU, u.npeaks[0] ? u.peak_speed[0] : 0.0,
           u.npeaks[0] ? u.peak_amp[0] : 0.0);
    printf("speed-up vs ROSS 2.3 (4.3 s Campbell, 4.4 s unbalance): %.0f x, %.0f x\n", 4.3 / t_camp,
           4.4 / t_unb);
    rd_campbell_free(&cb);
    rd_unbalance_result_free(&u);
    return 0;
}
