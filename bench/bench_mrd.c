/* bench_mrd.c - MRD film force evaluations per second (mrd_film.h).
 *
 * Times, on the time path (p.nodes = 64) and the table path (p.table_nodes =
 * 400), in the same run:
 *  - before: rd_mrd_force_eval_reference (24-point Gauss-Legendre per
 *    station) and its 8-call central-difference Jacobian (the original
 *    algorithm of rd_mrd_force_jacobian);
 *  - after: rd_mrd_force_eval (closed-form stations) and
 *    rd_mrd_force_eval_jac (force plus analytic Jacobian in one pass);
 * plus the Newtonian short pi-film closed form (physics-spec §2.8) as the
 * baseline. Two state sets: the Sec. 3.1 orbit (e = 0.6 c, 350 rad/s, 0.5 A)
 * and random states (|x| < 0.9 c, |v| in 1e-4..1 m/s, 0..3 A).
 */
#define _POSIX_C_SOURCE 200809L
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "bench_util.h"
#include "models/mrd_film.h"

#define NSTATES 256
#define MIN_SECONDS 0.25 /* per timing, long enough to swamp clock overheads */

static const double pi = 3.14159265358979323846;

/* Newtonian short pi-film force for a circular orbit state (baseline). */
static void newtonian(const rd_mrd_params *p, const rd_mrd_state *s, double *fx, double *fy)
{
    double e = hypot(s->x, s->y), eps = e / p->clearance;
    double om = (s->x * s->vy - s->y * s->vx) / (e * e);
    double k = p->viscosity * p->radius * pow(p->length, 3) * om / (p->clearance * p->clearance);
    double fr = -k * 2.0 * eps * eps / pow(1.0 - eps * eps, 2);
    double ft = -k * pi * eps / (2.0 * pow(1.0 - eps * eps, 1.5));
    *fx = (s->x * fr - s->y * ft) / e;
    *fy = (s->y * fr + s->x * ft) / e;
}

static void orbit_states(rd_mrd_state *st)
{
    for (int i = 0; i < NSTATES; i++) {
        double a = 2.0 * pi * i / NSTATES, e = 6e-4;
        st[i] =
            (rd_mrd_state){e * cos(a), e * sin(a), -e * 350.0 * sin(a), e * 350.0 * cos(a), 0.5};
    }
}

/* Deterministic uniform numbers (LCG). */
static double urand(unsigned long *s, double lo, double hi)
{
    *s = *s * 6364136223846793005UL + 1442695040888963407UL;
    return lo + (hi - lo) * (double)(*s >> 11) / 9007199254740992.0;
}

static void random_states(rd_mrd_state *st)
{
    unsigned long s = 2024;
    for (int i = 0; i < NSTATES; i++) {
        double r = urand(&s, 0.0, 0.9e-3), a = urand(&s, 0.0, 2.0 * pi);
        double v = exp(urand(&s, log(1e-4), 0.0)), b = urand(&s, 0.0, 2.0 * pi);
        st[i] = (rd_mrd_state){r * cos(a), r * sin(a), v * cos(b), v * sin(b), urand(&s, 0.0, 3.0)};
    }
}

/* The original Jacobian: central differences of the reference force. */
static void jac_reference(const rd_mrd_film *f, rd_mrd_path path, const rd_mrd_state *st,
                          double jac[2][4])
{
    double d = cbrt(DBL_EPSILON), v = hypot(st->vx, st->vy);
    double vs = v > f->p.clearance ? v : f->p.clearance;
    double step[4] = {d * f->p.clearance, d * f->p.clearance, d * vs, d * vs};
    for (int j = 0; j < 4; j++) {
        rd_mrd_state sp = *st, sm = *st;
        double *vp[4] = {&sp.x, &sp.y, &sp.vx, &sp.vy}, *vm[4] = {&sm.x, &sm.y, &sm.vx, &sm.vy};
        *vp[j] += step[j];
        *vm[j] -= step[j];
        rd_mrd_force fp, fm;
        rd_mrd_force_eval_reference(f, path, &sp, &fp);
        rd_mrd_force_eval_reference(f, path, &sm, &fm);
        jac[0][j] = (fp.fx - fm.fx) / (2.0 * step[j]);
        jac[1][j] = (fp.fy - fm.fy) / (2.0 * step[j]);
    }
}

typedef enum { OLD_F, OLD_FJ, NEW_F, NEW_FJ } variant;

static double one_call(const rd_mrd_film *f, rd_mrd_path path, const rd_mrd_state *s, variant v)
{
    rd_mrd_force out;
    double j[2][4] = {{0.0}};
    switch (v) {
    case OLD_F: rd_mrd_force_eval_reference(f, path, s, &out); break;
    case OLD_FJ:
        rd_mrd_force_eval_reference(f, path, s, &out);
        jac_reference(f, path, s, j);
        break;
    case NEW_F: rd_mrd_force_eval(f, path, s, &out); break;
    case NEW_FJ: rd_mrd_force_eval_jac(f, path, s, &out, j); break;
    }
    return out.fx + j[0][0];
}

/* Calls per second, repeating the state set until MIN_SECONDS have passed. */
static double rate(const rd_mrd_film *f, rd_mrd_path path, const rd_mrd_state *st, variant v,
                   double *sink)
{
    long calls = 0;
    double t0 = rd_bench_now(), t;
    do {
        for (int i = 0; i < NSTATES; i++)
            *sink += one_call(f, path, &st[i], v);
        calls += NSTATES;
    } while ((t = rd_bench_now() - t0) < MIN_SECONDS);
    return (double)calls / t;
}

static double baseline(const rd_mrd_params *p, const rd_mrd_state *st, double *sink)
{
    long calls = 0;
    double t0 = rd_bench_now(), t;
    do {
        for (int r = 0; r < 100; r++)
            for (int i = 0; i < NSTATES; i++) {
                double fx, fy;
                newtonian(p, &st[i], &fx, &fy);
                *sink += fx + fy;
            }
        calls += 100 * NSTATES;
    } while ((t = rd_bench_now() - t0) < MIN_SECONDS);
    return (double)calls / t;
}

static void report(const rd_mrd_film *f, const char *name, const rd_mrd_state *st, double base,
                   double *sink)
{
    const rd_mrd_path paths[2] = {RD_MRD_PATH_TIME, RD_MRD_PATH_TABLE};
    const int nodes[2] = {f->p.nodes, f->p.table_nodes};
    printf("%s\n", name);
    printf("  %-22s %13s %10s %13s %10s %8s\n", "", "before /s", "x newt", "after /s", "x newt",
           "speedup");
    for (int k = 0; k < 2; k++)
        for (int fj = 0; fj < 2; fj++) {
            double before = rate(f, paths[k], st, fj ? OLD_FJ : OLD_F, sink);
            double after = rate(f, paths[k], st, fj ? NEW_FJ : NEW_F, sink);
            char label[64];
            snprintf(label, sizeof label, "%s %3d nodes %s", k ? "table" : "time ", nodes[k],
                     fj ? "F+J" : "F  ");
            printf("  %-22s %13.0f %10.0f %13.0f %10.0f %7.1fx\n", label, before, base / before,
                   after, base / after, after / before);
        }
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
    static rd_mrd_state orbit[NSTATES], rnd[NSTATES];
    orbit_states(orbit);
    random_states(rnd);
    double sink = 0.0, base = baseline(&p, orbit, &sink);
    printf("bench_mrd: calls/s (F = force, F+J = force and Jacobian); x newt = cost ratio to\n"
           "the Newtonian closed form, %.0f calls/s in this run\n",
           base);
    report(&f, "Sec. 3.1 orbit (e = 0.6 c, 350 rad/s, 0.5 A)", orbit, base, &sink);
    report(&f, "random states (|x| < 0.9 c, |v| 1e-4..1 m/s, 0..3 A)", rnd, base, &sink);
    printf("  (checksum %g)\n", sink);
    rd_mrd_film_free(&f);
    return 0;
}
