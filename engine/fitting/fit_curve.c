/* fit_curve.c - the fitted models on a fine grid (NAME_curve.csv next to
 * fit_data.csv and fit_compare_data.csv), so that the figures draw each model
 * as the smooth curve it is, not as straight lines between the data points.
 *
 * Flow fits: per field level RD_FIT_CURVE_POINTS shear rates spaced evenly in
 * ln(gdot) from the level's smallest positive to its largest measured shear
 * rate (the figures of flow curves use log axes, and the bi-viscous laws bend
 * at gdot_c = tau_c/eta_c, far below the data). Yield-stress fits: as many
 * fields spaced evenly from the smallest to the largest measured field. The
 * curve stays inside the data: the model is not extrapolated. */
#define _POSIX_C_SOURCE 200809L
#include "fitting/fit_app.h"

#include <math.h>
#include <stdio.h>

#include "base/fileio.h"
#include "base/rd_status.h"

/* Range of the abscissa of level l (flow fits: positive shear rates of its
 * points; yield fits: every field, l ignored). false when empty or a point. */
static bool level_range(const rd_fit_problem *p, size_t l, double *lo, double *hi)
{
    const rd_fit_data *d = &p->data;
    bool yield = p->kind == RD_FIT_YIELD;
    *lo = INFINITY, *hi = -INFINITY;
    for (size_t i = 0; i < d->m; i++) {
        double x = yield ? d->H[i] : d->gdot[i];
        if (!isfinite(x) || (!yield && (p->level_of[i] != l || !(x > 0.0))))
            continue;
        *lo = fmin(*lo, x), *hi = fmax(*hi, x);
    }
    return *hi > *lo;
}

/* The k-th grid point of [lo, hi]: log spacing for shear rates. */
static double grid_at(bool logx, double lo, double hi, int k)
{
    double t = (double)k / (RD_FIT_CURVE_POINTS - 1);
    if (k == RD_FIT_CURVE_POINTS - 1)
        return hi; /* exactly the last data abscissa */
    return logx ? lo * pow(hi / lo, t) : lo + (hi - lo) * t;
}

int rd_fit_write_curve(const char *path, rd_fit_problem *const *probs, const rd_constitutive *laws,
                       size_t n, const rd_sink *sink)
{
    if (n == 0)
        return RD_EINVAL;
    const rd_fit_problem *p0 = probs[0];
    bool yield = p0->kind == RD_FIT_YIELD;
    for (size_t k = 0; k < n; k++)
        rd_fit_apply(probs[k]);
    rd_afile af;
    if (rd_afile_open(&af, path, sink) != RD_OK)
        return RD_EIO;
    fprintf(af.fp, "field[A/m]%s", yield ? "" : ",shear_rate[1/s]");
    for (size_t k = 0; k < n; k++)
        fprintf(af.fp, laws ? ",model_%s[Pa]" : ",model[Pa]", laws ? rd_fit_law_name(laws[k]) : "");
    fputc('\n', af.fp);
    size_t nl = yield ? 1 : p0->nlevels;
    for (size_t l = 0; l < nl; l++) {
        double lo, hi;
        if (!level_range(p0, l, &lo, &hi))
            continue;
        for (int g = 0; g < RD_FIT_CURVE_POINTS; g++) {
            double x = grid_at(!yield, lo, hi, g);
            if (yield)
                fprintf(af.fp, "%.17g", x);
            else
                fprintf(af.fp, "%.17g,%.17g", p0->level_H[l], x);
            for (size_t k = 0; k < n; k++)
                fprintf(af.fp, ",%.17g",
                        yield ? rd_fit_eval(probs[k], 0, x, 0.0)
                              : rd_fit_eval(probs[k], l, 0.0, x));
            fputc('\n', af.fp);
        }
    }
    if (ferror(af.fp)) {
        rd_afile_abort(&af);
        return RD_EIO;
    }
    return rd_afile_commit(&af);
}
