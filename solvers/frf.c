/* frf.c - frequency response functions of the linearised rotor (modal.h,
 * netlist-schema §9 `frequency_response`).
 *
 * A non-rotating harmonic load f = Re(F e^{i W t}) at excitation frequency W
 * on the rotor spinning at omega: the steady state q = Re(X e^{i W t}) of
 *     M q'' + (C0 + omega G) q' + K q = f
 * solves (K - W^2 M + i W (C0 + omega G)) X = F. Unlike the unbalance
 * response, W and omega are independent. The dynamic stiffness is factored
 * with the banded LU of modal_band.c (the engine's matrices are banded). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"
#include "solvers/modal_impl.h"

struct rd_frf_ws {
    const rd_modal_system *sys;
    rd_band band;
    char *errmsg;
};

int rd_frf_create(rd_frf_ws **out, const rd_modal_system *sys, char **err)
{
    *out = NULL;
    if (err)
        *err = NULL;
    int rc = rd_modal_check_system(sys, err);
    if (rc != RD_OK)
        return rc;
    rd_frf_ws *w = calloc(1, sizeof(*w));
    if (!w || rd_band_alloc(&w->band, sys) != RD_OK) {
        free(w);
        rd_modal_set_err(err, "frequency response: out of memory");
        return RD_ENOMEM;
    }
    w->sys = sys;
    *out = w;
    return RD_OK;
}

int rd_frf_solve(rd_frf_ws *w, double omega, double freq, const double complex *f,
                 double complex *x)
{
    if (!isfinite(omega) || !isfinite(freq)) {
        rd_modal_set_err(&w->errmsg, "frequency response: non-finite speed or frequency");
        return RD_EINVAL;
    }
    if (w->sys->at_speed && w->sys->at_speed(w->sys->user, omega) != RD_OK) {
        rd_modal_set_err(&w->errmsg,
                         "frequency response: the system at speed %.9g rad/s "
                         "cannot be built",
                         omega);
        return RD_ESOLVER;
    }
    rd_band_fill(&w->band, w->sys, omega, -freq * freq, I * freq);
    if (rd_band_factor(&w->band, 0.0) != RD_OK) {
        rd_modal_set_err(&w->errmsg,
                         "frequency response: dynamic stiffness singular at %.9g rad/s and "
                         "speed %.9g rad/s (an undamped resonance, or a free rigid-body motion "
                         "at zero frequency)",
                         freq, omega);
        return RD_ESOLVER;
    }
    memcpy(x, f, sizeof(*x) * (size_t)w->sys->n);
    rd_band_solve(&w->band, x);
    for (int i = 0; i < w->sys->n; i++)
        if (!isfinite(creal(x[i])) || !isfinite(cimag(x[i]))) {
            rd_modal_set_err(&w->errmsg, "frequency response: non-finite response at %.9g rad/s",
                             freq);
            return RD_ESOLVER;
        }
    return RD_OK;
}

const char *rd_frf_errmsg(const rd_frf_ws *w)
{
    return w ? rd_modal_errmsg(w->errmsg) : "";
}

void rd_frf_free(rd_frf_ws **w)
{
    if (!w || !*w)
        return;
    rd_band_free(&(*w)->band);
    free((*w)->errmsg);
    free(*w);
    *w = NULL;
}
