/* hertz_ball.c - Hertzian ball-bearing force sum (physics-spec §4). */
#include "models/hertz_ball.h"

#include <assert.h>
#include <math.h>
#include <stddef.h>

#include "models/quadrature.h"

#define RD_PI 3.14159265358979323846

double rd_hertz_ball_cage_ratio(double r_inner, double r_outer)
{
    if (!(r_inner > 0.0 && r_outer > 0.0 && isfinite(r_inner) && isfinite(r_outer)))
        return NAN;
    return r_inner / (r_inner + r_outer);
}

static int bearing_ok(const rd_hertz_ball *p)
{
    return p->balls >= 1 && isfinite(p->stiffness) && p->stiffness > 0.0 &&
           isfinite(p->clearance) && p->clearance >= 0.0 && isfinite(p->contact_angle);
}

int rd_hertz_ball_force(const rd_hertz_ball *p, double dx, double dy, double theta_cage,
                        double F[2], double dF[2][2], int *contacts)
{
    assert(p != NULL && F != NULL);
    if (!bearing_ok(p))
        return -1;
    const double ca = cos(p->contact_angle);
    double fx = 0.0, fy = 0.0, kxx = 0.0, kxy = 0.0, kyy = 0.0;
    int n = 0;
    for (int i = 0; i < p->balls; i++) {
        const double th = 2.0 * RD_PI * i / p->balls + theta_cage;
        const double c = cos(th), s = sin(th);
        const double delta = (dx * c + dy * s) * ca - p->clearance;
        if (!(delta > 0.0))
            continue;
        const double sq = sqrt(delta);
        /* F_i = C_b delta^1.5 (c, s); dF_i/d(dx, dy) = 1.5 C_b delta^0.5 cos(alpha) (c, s)(c, s)^T
         */
        const double k = 1.5 * p->stiffness * sq * ca;
        fx += p->stiffness * delta * sq * c;
        fy += p->stiffness * delta * sq * s;
        kxx += k * c * c;
        kxy += k * c * s;
        kyy += k * s * s;
        n++;
    }
    F[0] = fx;
    F[1] = fy;
    if (dF) {
        dF[0][0] = kxx;
        dF[0][1] = kxy;
        dF[1][0] = kxy;
        dF[1][1] = kyy;
    }
    if (contacts)
        *contacts = n;
    return 0;
}

void rd_hertz_avg_init(rd_hertz_avg *q)
{
    rd_gauss_legendre01(q->t, q->w, RD_HERTZ_AVG_NODES);
}

int rd_hertz_ball_force_avg(const rd_hertz_ball *p, const rd_hertz_avg *q, double dx, double dy,
                            double F[2], double dF[2][2], int *contacts)
{
    assert(p != NULL && q != NULL && F != NULL);
    if (!bearing_ok(p))
        return -1;
    const double ca = cos(p->contact_angle), rho = hypot(dx, dy), a = rho * ca;
    double fr = 0.0, kr = 0.0, phi0 = 0.0;
    if (a > p->clearance) {
        /* 1 - cos(phi_0) = (a - r_0) / a without the cancellation of acos(r_0 / a) */
        phi0 = 2.0 * asin(sqrt(0.5 * (a - p->clearance) / a));
        for (int k = 0; k < RD_HERTZ_AVG_NODES; k++) {
            const double t = q->t[k], phi = phi0 * (1.0 - t * t), c = cos(phi);
            /* a cos(phi) - r_0 = a (cos(phi) - cos(phi_0)) as a product of sines */
            const double delta = 2.0 * a * sin(0.5 * (phi0 + phi)) * sin(0.5 * (phi0 - phi));
            const double sq = sqrt(delta), jac = q->w[k] * 2.0 * phi0 * t;
            fr += jac * delta * sq * c;
            kr += jac * 1.5 * ca * sq * c * c;
        }
        const double scale = p->balls * p->stiffness / RD_PI;
        fr *= scale;
        kr *= scale;
    }
    const double nx = rho > 0.0 ? dx / rho : 1.0, ny = rho > 0.0 ? dy / rho : 0.0;
    const double kt = rho > 0.0 ? fr / rho : 0.0;
    F[0] = fr * nx;
    F[1] = fr * ny;
    if (dF) {
        dF[0][0] = kr * nx * nx + kt * (1.0 - nx * nx);
        dF[0][1] = (kr - kt) * nx * ny;
        dF[1][0] = dF[0][1];
        dF[1][1] = kr * ny * ny + kt * (1.0 - ny * ny);
    }
    if (contacts)
        *contacts = (int)lround(p->balls * phi0 / RD_PI);
    return 0;
}
