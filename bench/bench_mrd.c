/* bench_mrd.c - MRD film force evaluations per second (mrd_film.h).
 *
 * Times the time path (p.nodes = 64) and the table path (p.table_nodes =
 * 400) on a fixed set of journal states at 0.5 A, and the Newtonian short
 * pi-film closed form (physics-spec §2.8) as the baseline measured in the
 * same run. Prints calls/s and the cost ratio to the closed form.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "mrd_film.h"

#define NSTATES 256

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Newtonian short pi-film force for a circular orbit state (baseline). */
static void newtonian(const rd_mrd_params *p, const rd_mrd_state *s, double *fx, double *fy)
{
    double e = hypot(s->x, s->y), eps = e / p->clearance;
    double om = (s->x * s->vy - s->y * s->vx) / (e * e);
    double k = p->viscosity * p->radius * pow(p->length, 3) * om / (p->clearance * p->clearance);
    double fr = -k * 2.0 * eps * eps / pow(1.0 - eps * eps, 2);
    double ft = -k * 3.14159265358979323846 * eps / (2.0 * pow(1.0 - eps * eps, 1.5));
    *fx = (s->x * fr - s->y * ft) / e;
    *fy = (s->y * fr + s->x * ft) / e;
}

static void make_states(rd_mrd_state *st)
{
    for (int i = 0; i < NSTATES; i++) {
        double a = 2.0 * 3.14159265358979323846 * i / NSTATES, e = 6e-4;
        st[i] =
            (rd_mrd_state){e * cos(a), e * sin(a), -e * 350.0 * sin(a), e * 350.0 * cos(a), 0.5};
    }
}

static double time_path(const rd_mrd_film *f, rd_mrd_path path, const rd_mrd_state *st, int reps,
                        double *sink)
{
    double t0 = now();
    for (int r = 0; r < reps; r++)
        for (int i = 0; i < NSTATES; i++) {
            rd_mrd_force out;
            rd_mrd_force_eval(f, path, &st[i], &out);
            *sink += out.fx;
        }
    return (double)reps * NSTATES / (now() - t0);
}

int main(void)
{
    rd_mrd_params p;
    rd_mrd_params_default(&p);
    rd_mrd_film f;
    if (rd_mrd_film_init(&f, &p) != 0) {
        fprintf(stderr, "bench_mrd: film init failed\n");
        return 1;
    }
    static rd_mrd_state st[NSTATES];
    make_states(st);
    double sink = 0.0;
    double t0 = now();
    int reps = 20000;
    for (int r = 0; r < reps; r++)
        for (int i = 0; i < NSTATES; i++) {
            double fx, fy;
            newtonian(&p, &st[i], &fx, &fy);
            sink += fx;
        }
    double base = (double)reps * NSTATES / (now() - t0);
    double time_rate = time_path(&f, RD_MRD_PATH_TIME, st, 40, &sink);
    double table_rate = time_path(&f, RD_MRD_PATH_TABLE, st, 8, &sink);
    printf("bench_mrd (Sec. 3.1 damper, e = 0.6 c, 350 rad/s whirl, 0.5 A)\n");
    printf("  newtonian closed form   : %12.0f calls/s\n", base);
    printf("  time path  (%3d nodes)  : %12.0f calls/s  (%.0fx the closed-form cost)\n", p.nodes,
           time_rate, base / time_rate);
    printf("  table path (%3d nodes)  : %12.0f calls/s  (%.0fx the closed-form cost)\n",
           p.table_nodes, table_rate, base / table_rate);
    printf("  (checksum %g)\n", sink);
    rd_mrd_film_free(&f);
    return 0;
}
