/* motion_class.c - Poincaré-section classification (motion_class.h).
 *
 * Criteria and thresholds are derived in docs/postprocessing.md §2.
 */
#include "solvers/motion_class.h"

#include <assert.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"

/* M_PI is not in strict C11. */
static const double two_pi = 6.283185307179586476925286766559;

typedef struct section {
    const double *x, *y;
    size_t K;
} section;

typedef struct ranked {
    double theta; /* angle about the centroid [rad] */
    size_t k;     /* revolution index */
} ranked;

static int fail(rd_motion_class *out, int code, const char *msg)
{
    snprintf(out->why, sizeof out->why, "%s", msg);
    return code;
}

static int resolve_opts(const rd_motion_opts *in, rd_motion_opts *o, rd_motion_class *out)
{
    *o = (rd_motion_opts){0.02, 16, 0.5, 2.0};
    if (in) {
        if (in->tol != 0.0)
            o->tol = in->tol;
        if (in->max_period != 0)
            o->max_period = in->max_period;
        if (in->min_rotation != 0.0)
            o->min_rotation = in->min_rotation;
        if (in->max_roughness != 0.0)
            o->max_roughness = in->max_roughness;
    }
    if (!(o->tol > 0.0 && o->tol < 1.0))
        return fail(out, RD_EINVAL, "poincare: tolerance must lie in (0, 1) of the orbit size");
    if (!(o->min_rotation > 0.0 && o->min_rotation < 1.0))
        return fail(out, RD_EINVAL, "poincare: rotation threshold must lie in (0, 1)");
    if (!(o->max_roughness > 1.0 && isfinite(o->max_roughness)))
        return fail(out, RD_EINVAL, "poincare: roughness threshold must be finite and > 1");
    return RD_OK;
}

static int check_input(const section *s, double orbit_size, rd_motion_class *out)
{
    if (!s->x || !s->y)
        return fail(out, RD_EINVAL, "poincare: no samples");
    if (s->K < RD_MOTION_MIN_SAMPLES)
        return fail(out, RD_EINVAL, "poincare: fewer than 16 revolutions in the record window");
    if (!(orbit_size >= 0.0) || !isfinite(orbit_size))
        return fail(out, RD_EINVAL, "poincare: orbit size must be finite and >= 0");
    for (size_t k = 0; k < s->K; k++)
        if (!isfinite(s->x[k]) || !isfinite(s->y[k]))
            return fail(out, RD_EINVAL, "poincare: non-finite sample (NaN or Inf)");
    return RD_OK;
}

/* Orbit size from the samples when the caller has none: radius about the origin (the bearing
 * centre in the engine's frame), or half the bounding-box diagonal if larger. */
static double sample_scale(const section *s)
{
    double rmax = 0.0, x0 = s->x[0], x1 = s->x[0], y0 = s->y[0], y1 = s->y[0];
    for (size_t k = 0; k < s->K; k++) {
        rmax = fmax(rmax, hypot(s->x[k], s->y[k]));
        x0 = fmin(x0, s->x[k]);
        x1 = fmax(x1, s->x[k]);
        y0 = fmin(y0, s->y[k]);
        y1 = fmax(y1, s->y[k]);
    }
    return fmax(rmax, 0.5 * hypot(x1 - x0, y1 - y0));
}

/* Spread for period N: the largest distance of a sample from the centroid of its residue
 * class k mod N. Two passes per class keep it O(K). */
static double period_spread(const section *s, size_t N)
{
    double worst = 0.0;
    for (size_t r = 0; r < N; r++) {
        double cx = 0.0, cy = 0.0;
        size_t m = 0;
        for (size_t k = r; k < s->K; k += N, m++) {
            cx += s->x[k];
            cy += s->y[k];
        }
        assert(m > 0);
        cx /= (double)m;
        cy /= (double)m;
        for (size_t k = r; k < s->K; k += N)
            worst = fmax(worst, hypot(s->x[k] - cx, s->y[k] - cy));
    }
    return worst;
}

static int by_theta(const void *pa, const void *pb)
{
    const ranked *a = pa, *b = pb;
    if (a->theta != b->theta)
        return (a->theta > b->theta) - (a->theta < b->theta);
    return (a->k > b->k) - (a->k < b->k); /* coincident points: stable, reproducible ranks */
}

/* Samples sorted by their angle about the section's centroid. */
static void angular_order(const section *s, ranked *ord)
{
    double cx = 0.0, cy = 0.0;
    for (size_t k = 0; k < s->K; k++) {
        cx += s->x[k];
        cy += s->y[k];
    }
    cx /= (double)s->K;
    cy /= (double)s->K;
    for (size_t k = 0; k < s->K; k++)
        ord[k] = (ranked){atan2(s->y[k] - cy, s->x[k] - cx), k};
    qsort(ord, s->K, sizeof *ord, by_theta);
}

/* Closed polygon length through ord[start], ord[start + step], ... and back to ord[start]. */
static double polygon_length(const section *s, const ranked *ord, size_t start, size_t step)
{
    size_t first = ord[start].k, prev = first;
    double len = 0.0;
    for (size_t i = start + step; i < s->K; i += step) {
        size_t cur = ord[i].k;
        len += hypot(s->x[cur] - s->x[prev], s->y[cur] - s->y[prev]);
        prev = cur;
    }
    return len + hypot(s->x[first] - s->x[prev], s->y[first] - s->y[prev]);
}

/* Roughness L1/L4: on a smooth closed curve both polygons approach its length (ratio -> 1);
 * in a cloud successive points in angle are independent, every step has the same mean length,
 * and the full polygon is 4 times the decimated one (ratio -> 4). L4 averages the 4 phases. */
static double roughness(const section *s, const ranked *ord)
{
    double l1 = polygon_length(s, ord, 0, 1), l4 = 0.0;
    for (size_t p = 0; p < 4; p++)
        l4 += 0.25 * polygon_length(s, ord, p, 4);
    return l4 > 0.0 ? l1 / l4 : 1.0;
}

/* Coherence of the lag-m rank steps: R_m = |mean exp(2 pi i (s_{k+m} - s_k))|. */
static double lag_coherence(const size_t *rank, size_t K, size_t m)
{
    double c = 0.0, sn = 0.0;
    for (size_t k = 0; k + m < K; k++) {
        double step = two_pi * ((double)rank[k + m] - (double)rank[k]) / (double)K;
        c += cos(step);
        sn += sin(step);
    }
    return hypot(c, sn) / (double)(K - m);
}

/* Rotation coherence: the rank along the curve, s_k = rank(k)/K, is the empirical conjugacy of
 * a circle map to a rigid rotation (its invariant-measure coordinate), so for a quasi-periodic
 * section s_{k+m} - s_k mod 1 is m times the rotation number up to twice the discrepancy,
 * O(log K/K), at every lag m. A mixing map spreads these steps over the circle, faster with the
 * lag: the logistic map at r = 4 (tent map in s) has R_1 = 4/(3 pi) = 0.42 but R_2 ~ 0.1.
 * R = min over m = 1..RD_LAGS of R_m. */
#define RD_LAGS 4
static double rotation_coherence(const section *s, const ranked *ord, size_t *rank)
{
    for (size_t i = 0; i < s->K; i++)
        rank[ord[i].k] = i;
    double r = 1.0;
    for (size_t m = 1; m <= RD_LAGS; m++)
        r = fmin(r, lag_coherence(rank, s->K, m));
    return r;
}

static double clamp01(double v)
{
    return v < 0.0 ? 0.0 : (v > 1.0 ? 1.0 : v);
}

static void set_periodic(rd_motion_class *out, unsigned N, double spread)
{
    out->kind = RD_MOTION_PERIODIC;
    out->period = N;
    out->spread = spread;
    snprintf(out->label, sizeof out->label, "period-%u", N);
    out->confidence = out->tolerance > 0.0 ? clamp01(1.0 - spread / out->tolerance) : 1.0;
}

/* Smallest N whose spread is within the tolerance; 0 if none. Each class needs >= 3 samples
 * so that a repeat is seen at least twice. */
static unsigned find_period(const section *s, const rd_motion_opts *o, rd_motion_class *out)
{
    size_t nmax = s->K / 3 < o->max_period ? s->K / 3 : o->max_period;
    for (size_t N = 1; N <= nmax; N++) {
        double sp = period_spread(s, N);
        if (sp <= out->tolerance) {
            set_periodic(out, (unsigned)N, sp);
            return (unsigned)N;
        }
    }
    return 0;
}

/* Quasi-periodic vs chaotic, with the margin to the threshold that decided. */
static void classify_aperiodic(const rd_motion_opts *o, rd_motion_class *out)
{
    double mr = (out->rotation - o->min_rotation) / (1.0 - o->min_rotation);
    double mg = (o->max_roughness - out->roughness) / (o->max_roughness - 1.0);
    if (mr >= 0.0 && mg >= 0.0) {
        out->kind = RD_MOTION_QUASI_PERIODIC;
        snprintf(out->label, sizeof out->label, "quasi-periodic");
        out->confidence = clamp01(fmin(mr, mg));
        return;
    }
    out->kind = RD_MOTION_CHAOTIC;
    snprintf(out->label, sizeof out->label, "chaotic");
    double cr = (o->min_rotation - out->rotation) / o->min_rotation;
    double cg = (out->roughness - o->max_roughness) / o->max_roughness;
    out->confidence = clamp01(fmax(cr, cg));
}

int rd_motion_classify(const double *x, const double *y, size_t K, double orbit_size,
                       const rd_motion_opts *opts, rd_motion_class *out)
{
    assert(out);
    memset(out, 0, sizeof *out);
    section s = {x, y, K};
    rd_motion_opts o;
    int rc = resolve_opts(opts, &o, out);
    if (rc == RD_OK)
        rc = check_input(&s, orbit_size, out);
    if (rc != RD_OK)
        return rc;
    out->scale = orbit_size > 0.0 ? orbit_size : sample_scale(&s);
    out->tolerance = o.tol * out->scale;
    if (find_period(&s, &o, out) == 0) {
        ranked *ord = malloc(K * sizeof *ord);
        size_t *rank = malloc(K * sizeof *rank);
        if (!ord || !rank) {
            free(ord);
            free(rank);
            return fail(out, RD_ENOMEM, "poincare: out of memory");
        }
        angular_order(&s, ord);
        out->roughness = roughness(&s, ord);
        out->rotation = rotation_coherence(&s, ord, rank);
        out->spread = period_spread(&s, 1);
        classify_aperiodic(&o, out);
        free(ord);
        free(rank);
    }
    out->rel_spread = out->scale > 0.0 ? out->spread / out->scale : 0.0;
    return RD_OK;
}
