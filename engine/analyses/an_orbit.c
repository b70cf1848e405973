/* an_orbit.c - `about: orbit` of the linear analyses (an_orbit.h). */
#include "analyses/an_orbit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/an_common.h"
#include "base/fileio.h"
#include "base/rd_math.h"
#include "base/rd_status.h"

int rd_an_orbit_parse(const rd_an_env *env, const rd_node *an, double w0, rd_an_orbit *o,
                      rd_diag *d)
{
    memset(o, 0, sizeof(*o));
    double w = w0 > 0 ? w0 : 1.0, v;
    bool rev = true;
    int rc = rd_an_quantity(env, an, "settle", RD_TIME, false, 150, &v, &rev, d);
    o->st.settle_rev = rev ? v : v * w / (2 * M_PI);
    rev = true;
    rc |= rd_an_quantity(env, an, "record", RD_TIME, false, 10, &v, &rev, d);
    o->st.record_rev = rev ? v : v * w / (2 * M_PI);
    rc |= rd_an_settle_parse(env, an, w, &o->st, d);
    rc |= rd_an_count(env, an, "steady.samples_per_rev", 64, &o->st.samples_per_rev, d);
    if (rc == RD_OK && (o->st.record_rev < 1 || o->st.settle_rev < 0)) {
        rd_node_error(d, an, "about: orbit needs record >= 1 rev, settle >= 0");
        rc = RD_EINVAL;
    }
    if (rc == RD_OK)
        rc = rd_an_record_bound(an, o->st.record_rev, o->st.samples_per_rev, d);
    rc |= rd_an_node(env, an, &o->node, &o->nnode, d);
    if (o->node && o->nnode == 2) {
        o->st.node[0] = o->node[0];
        o->st.node[1] = o->node[1];
    }
    o->st.keep_samples = true;
    o->st.keep_states = true;
    return rc ? RD_EINVAL : RD_OK;
}

void rd_an_orbit_free(rd_an_orbit *o)
{
    if (!o)
        return;
    free(o->node);
    memset(o, 0, sizeof(*o));
}

/* One speed's run record (the CSV row). */
typedef struct orb_row {
    double speed, change, used, amp, vib, mx, my;
    bool settled;
    int ndf, nfb;
} orb_row;

/* The steady orbit at w (continued from the previous end state y, t, phi
 * when prev_w > 0) and the linearisation about it into lin. */
static int orbit_point(const rd_an_env *env, const rd_an_orbit *o, double w, double prev_w,
                       double *y, double *yp, double *t, double *phi, rd_linear *lin, orb_row *row,
                       rd_an_report *rep)
{
    size_t N2 = 2 * env->m->ndof;
    rd_steady_opts st = o->st;
    st.speed = w;
    st.init = prev_w > 0 ? RD_INIT_STATE : RD_INIT_REST;
    st.y0 = prev_w > 0 ? y : NULL;
    st.yp0 = prev_w > 0 ? yp : NULL;
    st.t0 = prev_w > 0 ? *t : 0.0;
    st.phi0 = prev_w > 0 ? *phi : 0.0;
    st.from_speed = prev_w;
    rd_steady_result r;
    int rc = rd_steady_run(env->m, &st, &r);
    if (rc != RD_OK) {
        rd_report_fail(rep, "about: orbit: the steady run at %g rad/s failed: %s", w,
                       rc == RD_EINTR ? "interrupted" : rd_steady_errmsg(&r));
        rd_steady_free(&r);
        return rc;
    }
    *row = (orb_row){w,        r.settle_change, r.settle_used, r.amplitude, r.vib_amplitude,
                     r.mean_x, r.mean_y,        r.settled,     0,           0};
    rd_orbit_samples os = {.omega = w,
                           .y = r.states,
                           .ns = r.ns,
                           .dt = r.dt,
                           .t0 = r.t_final - (double)r.ns * r.dt,
                           .phi0 = r.phi_final - w * (double)r.ns * r.dt};
    rc = rd_linearise_orbit(env->m, &os, lin);
    if (rc != RD_OK)
        rd_report_fail(rep, "about: orbit: linearisation at %g rad/s failed: %s", w,
                       rd_linear_errmsg(lin));
    row->ndf = lin->ndf;
    row->nfb = lin->ndf_fallback;
    memcpy(y, r.y_final, N2 * sizeof(double));
    memcpy(yp, r.yp_final, N2 * sizeof(double));
    *t = r.t_final;
    *phi = r.phi_final;
    rd_steady_free(&r);
    return rc;
}

static int write_rows(const rd_an_env *env, const char *csv, const orb_row *rows, size_t n)
{
    rd_afile f;
    int rc = rd_afile_open(&f, csv, &env->sink);
    if (rc != RD_OK)
        return rc;
    fprintf(f.fp, "speed[rad/s],settled,settle_revolutions[rev],settle_change,amplitude[m],"
                  "vib_amplitude[m],mean_x[m],mean_y[m],df_blocks,df_fallback\n");
    for (size_t i = 0; i < n; i++)
        fprintf(f.fp, "%.12g,%s,%.6g,%.6g,%.10g,%.10g,%.10g,%.10g,%d,%d\n", rows[i].speed,
                rows[i].settled ? "true" : "false", rows[i].used, rows[i].change, rows[i].amp,
                rows[i].vib, rows[i].mx, rows[i].my, rows[i].ndf, rows[i].nfb);
    return rd_afile_commit(&f);
}

/* summary.json and the sink: unsettled speeds and fallbacks, never silent. */
static void report_rows(const rd_an_env *env, const rd_an_orbit *o, const orb_row *rows, size_t n,
                        rd_an_report *rep)
{
    size_t nu = 0, nfb = 0;
    char list[512] = "";
    for (size_t i = 0; i < n; i++) {
        nfb += rows[i].nfb > 0;
        if (rows[i].settled)
            continue;
        size_t l = strlen(list);
        if (l < sizeof(list) - 32)
            snprintf(list + l, sizeof(list) - l, "%s%g", nu ? ", " : "", rows[i].speed);
        nu++;
    }
    rd_report_str(rep, "about", "orbit");
    rd_report_num(rep, "unsettled_points", (double)nu, NULL);
    rd_report_str(rep, "settled", nu ? "false" : "true");
    if (n)
        rd_report_num(rep, "describing_function_blocks", rows[0].ndf, NULL);
    if (nu)
        rd_report_warn(rep, &env->sink,
                       "about: orbit: %zu of %zu orbits not settled within settle_max = %g rev "
                       "(settle_tol %g); the linearisation about them is used but may be off: "
                       "%s rad/s",
                       nu, n, o->st.settle_max_rev, o->st.settle_tol, list);
    if (nfb)
        rd_report_warn(rep, &env->sink,
                       "about: orbit: at %zu speed(s) a nonlinear block had no first-harmonic "
                       "motion in some direction (or is not a two-port) and took its "
                       "period-averaged tangent instead of the describing function",
                       nfb);
}

int rd_an_orbit_linearise(const rd_an_env *env, const rd_node *an, const rd_an_orbit *o,
                          const double *speeds, size_t nspeeds, rd_linear *lins, const char *csv,
                          rd_an_report *rep)
{
    (void)an;
    size_t N2 = 2 * env->m->ndof;
    double *y = calloc(2 * N2 + 1, sizeof(double)), t = 0, phi = 0;
    orb_row *rows = calloc(nspeeds + 1, sizeof(*rows));
    if (!y || !rows) {
        free(y);
        free(rows);
        rd_report_fail(rep, "out of memory");
        return RD_ENOMEM;
    }
    int rc = RD_OK;
    for (size_t i = 0; i < nspeeds && rc == RD_OK; i++) {
        if (!(speeds[i] > 0)) {
            rd_report_fail(rep, "about: orbit needs speeds > 0 (got %g rad/s)", speeds[i]);
            rc = RD_EINVAL;
            break;
        }
        rc = orbit_point(env, o, speeds[i], i ? speeds[i - 1] : 0.0, y, y + N2, &t, &phi, &lins[i],
                         &rows[i], rep);
    }
    if (rc == RD_OK) {
        rc = write_rows(env, csv, rows, nspeeds);
        if (rc == RD_OK)
            rd_report_add_file(rep, csv, "orbit");
        else
            rd_report_fail(rep, "cannot write %s", csv);
    }
    if (rc == RD_OK)
        report_rows(env, o, rows, nspeeds, rep);
    free(y);
    free(rows);
    return rc;
}
