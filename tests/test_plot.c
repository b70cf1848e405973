/* test_plot.c - figures of every result kind from synthetic CSVs (engine/plot/plot.h).
 *
 * Each CSV follows the column layout of netlist-schema §7. A figure passes when the file
 * exists under its final name, carries the format's signature (PNG \x89PNG, SVG <?xml or
 * <svg, PDF %PDF) and is larger than a blank page: RD_TEST_MIN_BYTES (support/rd_test_plot.h) is
 * measured, not guessed (test_blank_page_is_small checks it), so a figure without axes, text and
 * curves fails. Every panel is checked from its layout by rd_test_plot_check; the kinds not drawn
 * here are in test_plot_kinds.c.
 */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "base/fileio.h"
#include "plot/plot.h"
#include "plot/plot_impl.h"
#include "cli/cli_out.h"
#include "base/rd_status.h"
#include "support/rd_test.h"
#include "support/rd_test_plot.h"

int rd_cmd_plot(int argc, char **argv);

static const double two_pi = 6.283185307179586476925286766559;

/* ---- synthetic results ------------------------------------------------ */

static void write_transient(const char *name)
{
    FILE *fp = rd_test_plot_csv(name);
    fprintf(fp, "# synthetic whirl\ntime[s],disc.x[m],disc.y[m],brg_l.fx[N],mrd_l.ecc_ratio\n");
    for (int i = 0; i <= 400; i++) {
        double t = 1e-4 * i, w = 500.0;
        /* from rest: the radius grows over the first 0.01 s (the run-up the orbit leaves out) */
        double g = 1 - exp(-t / 2e-3);
        fprintf(fp, "%.17g,%.17g,%.17g,%.17g,%.17g\n", t, 1.2e-3 * g * cos(w * t),
                8e-4 * g * sin(w * t), 50 * cos(w * t), 0.3 + 0.1 * sin(w * t));
    }
    fclose(fp);
}

START_TEST(test_transient)
{
    write_transient("tr.csv");
    rd_test_plot_inferred("tr", "transient");
    rd_test_plot_figure("tr_orbit_disc.png", RD_PLOT_PNG); /* disc.x / disc.y pair */
    /* 1.2 mm amplitude in mm, 0.8 mm in µm, a 50 N force in N: prefixes from the data */
    ck_assert_ptr_nonnull(rd_test_panel_with_ylabel("disc.x [mm]"));
    ck_assert_ptr_nonnull(rd_test_panel_with_ylabel("disc.y [µm]"));
    ck_assert_ptr_nonnull(rd_test_panel_with_ylabel("brg_l.fx [N]"));
    /* the orbit (last panel) leaves out the run-up from rest */
    ck_assert_msg(strstr(rd_test_panels[rd_test_npanels - 1].title, "steady window"),
                  "orbit title '%s'", rd_test_panels[rd_test_npanels - 1].title);
}
END_TEST

/* A run-up's time traces (kind runup): the stacked traces and no orbit figure (the
 * speed is never steady). Its waterfall: 12 windows whose 1x line moves with the speed,
 * inferred from the header, drawn as a colour map. */
/* The orbit's steady window on a transient that decays onto an ellipse of semi-axes
 * 1.2 mm (x) and 0.8 mm (y) from a start 3 mm off in x (offset d = 3 mm e^{-t/2 ms},
 * 1250 rad/s, 50 ms): the whole record reaches 4.2 mm, the drawn orbit's bounding box is
 * the ellipse's. Every drawn radius is inside the band of the last quarter, [0.8 - 0.024,
 * 1.2 + 0.024] mm (2 % of the largest radius), so x <= 1.224 mm (the old 10 % band let
 * in 1.25 mm); the window starts after the last revolution whose pass through theta = 0
 * (radius 1.2 mm + d) is above the band: within one revolution (5.03 ms) before d falls
 * to 0.024 mm at 2 ms ln(3 / 0.024) = 9.66 ms. */
START_TEST(test_orbit_steady_window)
{
    FILE *fp = rd_test_plot_csv("orb.csv");
    fprintf(fp, "time[s],disc.x[m],disc.y[m]\n");
    for (int i = 0; i <= 1000; i++) {
        double t = 5e-5 * i, w = 1250.0, d = 3e-3 * exp(-t / 2e-3);
        fprintf(fp, "%.17g,%.17g,%.17g\n", t, 1.2e-3 * cos(w * t) + d, 8e-4 * sin(w * t));
    }
    fclose(fp);
    rd_plot_opts o = rd_test_plot_opts();
    o.length_unit = "mm";
    rd_test_npanels = 0;
    ck_assert_int_eq(rd_plot_result(rd_test_plot_path("orb.csv"), "transient", &o), RD_OK);
    const rd_test_panel *p = &rd_test_panels[rd_test_npanels - 1];
    ck_assert_msg(strstr(p->title, "steady window: t >= "), "orbit title '%s'", p->title);
    double t0 = strtod(strstr(p->title, "t >= ") + 5, NULL);
    fprintf(stderr, "orbit: window from %g s, box [%g, %g] x [%g, %g] mm\n", t0, p->bx0, p->bx1,
            p->by0, p->by1);
    const double t_in = 2e-3 * log(3 / 0.024), rev = two_pi / 1250;
    ck_assert_double_le(t0, t_in);
    ck_assert_double_ge(t0, t_in - rev);
    /* inside the band's box and filling the ellipse's box to a sampling step (0.06 rad) */
    ck_assert_double_le(p->bx1, 1.2 * 1.02 + 1e-9);
    ck_assert_double_ge(p->bx0, -1.2 * 1.02 - 1e-9);
    ck_assert_double_ge(p->bx1, 1.2 * 0.99);
    ck_assert_double_le(p->bx0, -1.2 * 0.99);
    ck_assert_double_le(p->by1, 0.8 * 1.02 + 1e-9);
    ck_assert_double_ge(p->by1, 0.8 * 0.99);
    ck_assert_double_le(p->by0, -0.8 * 0.99);
}
END_TEST

/* The waterfall's order lines (kx: x = k y on the frequency axis, both in rad/s; x = k on
 * the order axis), each of two points inside the map, and on the order axis every
 * window's loudest order within half a bin (35 rad/s / 2 over its speed) plus one order
 * step of 1, where wf.csv puts its line (f = w). g_wf_lines: the lines seen. */
static int g_wf_lines;
static void wf_hook(void *ctx, const rd_plot_layout *l)
{
    rd_test_plot_check(ctx, l);
    if (!l->gz)
        return;
    bool order = strncmp(l->xlabel, "order", 5) == 0;
    for (size_t k = 0; k < l->ns; k++)
        for (size_t i = 0; i < l->s[k].n; i++) {
            double x = l->s[k].x[i], y = l->s[k].y[i], want = order ? k + 1.0 : (k + 1.0) * y;
            ck_assert_msg(fabs(x - want) <= 1e-9 * fmax(1, fabs(want)),
                          "line %zu point (%g, %g): x should be %g", k, x, y, want);
        }
    g_wf_lines = (int)l->ns;
    for (size_t j = 0; order && j < l->gny; j++) {
        size_t best = 0;
        for (size_t i = 1; i < l->gnx; i++)
            if (l->gz[i * l->gny + j] > l->gz[best * l->gny + j])
                best = i;
        double step = l->gx[1] - l->gx[0];
        ck_assert_msg(fabs(l->gx[best] - 1) <= 17.5 / l->gy[j] + step,
                      "window %zu (%g rad/s): loudest at order %g", j, l->gy[j], l->gx[best]);
    }
}

START_TEST(test_runup_waterfall)
{
    write_transient("ru.csv");
    rd_plot_opts o = rd_test_plot_opts();
    remove(rd_test_plot_path("ru_orbit_disc.png"));
    rd_test_npanels = 0;
    ck_assert_int_eq(rd_plot_result(rd_test_plot_path("ru.csv"), "runup", &o), RD_OK);
    rd_test_plot_figure("ru.png", RD_PLOT_PNG);
    ck_assert_int_eq(rd_test_npanels, 4);
    ck_assert_int_eq(rd_test_file_size(rd_test_plot_path("ru_orbit_disc.png")), -1);
    FILE *fp = rd_test_plot_csv("wf.csv");
    fprintf(fp, "speed[rad/s],time[s],frequency[rad/s],order,amplitude[m]\n");
    for (int k = 0; k < 12; k++) {
        double w = 150 + 20.0 * k;
        for (int b = -64; b < 64; b++) {
            double f = 35.0 * b;
            fprintf(fp, "%.17g,%.17g,%.17g,%.17g,%.17g\n", w, 0.1 * k, f, f / w,
                    1e-9 + 1e-4 * exp(-pow((f - w) / 35, 2)));
        }
    }
    fclose(fp);
    rd_plot_table t;
    ck_assert_int_eq(rd_plot_table_read(&t, rd_test_plot_path("wf.csv"), NULL), RD_OK);
    const char *names[8];
    for (size_t k = 0; k < t.ncol; k++)
        names[k] = t.col[k].name;
    ck_assert_str_eq(rd_plot_infer_kind(names, t.ncol), "waterfall");
    rd_plot_table_free(&t);
    o.on_panel = wf_hook;
    g_wf_lines = 0;
    ck_assert_int_eq(rd_plot_result(rd_test_plot_path("wf.csv"), NULL, &o), RD_OK);
    rd_test_plot_figure("wf.png", RD_PLOT_PNG);
    /* the 1x and 2x lines over the frequency map, clipped to it (the 2x line leaves the
     * band at its top end), and on the order axis the map resampled at orders */
    ck_assert_int_eq(g_wf_lines, 2);
    ck_assert(rd_test_panels[rd_test_npanels - 1].contour);
    o.order_axis = true;
    g_wf_lines = 0;
    ck_assert_int_eq(rd_plot_result(rd_test_plot_path("wf.csv"), NULL, &o), RD_OK);
    /* the orders above the floor: (w -+ 92 rad/s) / w, 0.39..1.61 at 150 rad/s, plus 10 %:
     * the 2x line is outside */
    ck_assert_int_eq(g_wf_lines, 1);
    ck_assert_msg(strncmp(rd_test_panels[rd_test_npanels - 1].xlabel, "order", 5) == 0, "x %s",
                  rd_test_panels[rd_test_npanels - 1].xlabel);
}
END_TEST

START_TEST(test_spectrum_poincare_bifurcation)
{
    FILE *fp = rd_test_plot_csv("sp.csv");
    fprintf(fp, "frequency[rad/s],order,amplitude[m]\n");
    for (int i = -100; i <= 100; i++) {
        double f = 10.0 * i;
        double a = 1e-9 + 1e-4 * exp(-pow((f - 500) / 20, 2)) + 1e-6 * exp(-pow((f + 500) / 20, 2));
        fprintf(fp, "%.17g,%.17g,%.17g\n", f, f / 500, a);
    }
    fclose(fp);
    rd_test_plot_inferred("sp", "spectrum");
    /* the band holding the energy: the lines above 1e-3 of the top on the 10 rad/s grid
     * end at -530 (1e-6 exp(-1.5^2) of the backward line) and 550 (1e-4 exp(-2.5^2)), plus
     * 10 %: [-583, 605]; the rest of +-1000 rad/s is left out */
    ck_assert(rd_test_panels[0].x_given);
    ck_assert_msg(fabs(rd_test_panels[0].xlo + 583) < 1 && fabs(rd_test_panels[0].xhi - 605) < 1,
                  "spectrum band [%g, %g]", rd_test_panels[0].xlo, rd_test_panels[0].xhi);
    fp = rd_test_plot_csv("pc.csv");
    fprintf(fp, "rev,disc.x[m],disc.y[m]\n");
    for (int k = 0; k < 200; k++)
        fprintf(fp, "%d,%.17g,%.17g\n", k, 1e-4 * cos(0.618 * two_pi * k),
                1e-4 * sin(0.618 * two_pi * k));
    fclose(fp);
    rd_test_plot_inferred("pc", "poincare");
    fp = rd_test_plot_csv("bif.csv");
    fprintf(fp, "speed[rad/s],rev,disc.x[m],disc.y[m]\n");
    for (int s = 0; s < 40; s++)
        for (int k = 0; k < (s < 20 ? 1 : 30); k++)
            fprintf(fp, "%d,%d,%.17g,%.17g\n", 300 + 10 * s, k, 1e-5 * s * cos(2.1 * k),
                    1e-5 * s * sin(2.1 * k));
    fclose(fp);
    rd_test_plot_inferred("bif", "bifurcation");
}
END_TEST

START_TEST(test_sweep_envelope_parameter_sweep)
{
    FILE *fp = rd_test_plot_csv("sw.csv");
    fprintf(fp, "speed[rad/s],amplitude[m],class,mrd_l.fx.peak[N]\n");
    for (int s = 0; s <= 60; s++) {
        double w = 200 + 10 * s, a = 1e-4 / sqrt(pow(1 - pow(w / 520, 2), 2) + 0.01);
        fprintf(fp, "%.17g,%.17g,%s,%.17g\n", w, a,
                s > 30 && s < 40 ? "quasi-periodic" : "period-1", a * 1e5);
    }
    fclose(fp);
    rd_test_plot_inferred("sw", "sweep");
    fp = rd_test_plot_csv("env.csv");
    fprintf(fp, "speed[rad/s],amplitude[m]\n");
    for (int s = 0; s <= 300; s++)
        fprintf(fp, "%.17g,%.17g\n", 2.0 * s, 1e-4 / (1 + pow((2.0 * s - 300) / 30, 2)));
    fclose(fp);
    rd_test_plot_inferred("env", "envelope");
    fp = rd_test_plot_csv("ps.csv");
    fprintf(fp, "current[A],peak_speed[rad/s],peak_amplitude[m],class\n");
    for (int k = 0; k <= 10; k++)
        fprintf(fp, "%.17g,%.17g,%.17g,period-1\n", 0.1 * k, 520 + 8.0 * k, 3e-4 - 2e-5 * k);
    fclose(fp);
    rd_test_plot_inferred("ps", "parameter_sweep");
    /* every numeric column of a parameter sweep over a sweep (the layout of the paper's
     * fig12.csv): 8 numeric results, two text columns; peak speed and amplitude first */
    fp = rd_test_plot_csv("ps8.csv");
    fprintf(fp, "I[A],points,peak_speed[rad/s],peak_amplitude[m],class,dominant_1_frequency[rad/s],"
                "dominant_1_order,dominant_1_amplitude[m],peak_run_amplitude[m],brg_l.fx.peak[N],"
                "status\n");
    for (int k = 0; k <= 6; k++)
        fprintf(fp, "%.17g,5,%.17g,%.17g,period-1,%.17g,1,%.17g,%.17g,%.17g,ok\n", 0.1 * k,
                480 + 20.0 * k, 1.1e-3 - 8e-5 * k, 482 + 20.0 * k, 1.0e-3 - 8e-5 * k,
                1.1e-3 - 7e-5 * k, 300.0 - 10 * k);
    fclose(fp);
    rd_test_plot_inferred("ps8", "parameter_sweep");
    ck_assert_int_eq(rd_test_npanels, 8);
    size_t nseries = 0;
    for (int k = 0; k < rd_test_npanels; k++)
        nseries += rd_test_panels[k].ns;
    ck_assert_uint_eq(nseries, 8);
    ck_assert_str_eq(rd_test_panels[0].ylabel, "peak_speed [rad/s]");
    ck_assert_str_eq(rd_test_panels[1].ylabel, "peak_amplitude [mm]");
    ck_assert_str_eq(rd_test_panels[7].ylabel, "brg_l.fx.peak [N]");
    ck_assert_str_eq(rd_test_panels[0].xlabel, "I [A]");
    rd_test_plot_figure("ps8_2.png", RD_PLOT_PNG); /* 2 x 3 panels a page */
}
END_TEST

START_TEST(test_modal_campbell_modes)
{
    FILE *fp = rd_test_plot_csv("cb.csv");
    fprintf(fp, "speed[rad/s],track,frequency[rad/s],whirl\n");
    for (int s = 0; s <= 20; s++)
        for (int tr = 1; tr <= 4; tr++) {
            double w = 50.0 * s, f0 = 300.0 * tr;
            double f = tr % 2 ? f0 + 0.2 * w : f0 - 0.1 * w;
            fprintf(fp, "%.17g,%d,%.17g,%s\n", w, tr, f, tr % 2 ? "forward" : "backward");
        }
    fclose(fp);
    rd_test_plot_inferred("cb", "campbell");
    /* tracks named by mode (whirl, rank by frequency at rest), not "track N" */
    ck_assert_msg(strstr(rd_test_panels[0].labels, "|1st forward|2nd backward|2nd forward|") ==
                          NULL &&
                      strstr(rd_test_panels[0].labels, "|1st forward|1st backward|2nd forward|2nd "
                                                       "backward|"),
                  "Campbell legend: %s", rd_test_panels[0].labels);
    fp = rd_test_plot_csv("md.csv");
    fprintf(fp, "speed[rad/s],mode,frequency[rad/s],damping_ratio,log_dec,whirl\n");
    for (int s = 0; s <= 20; s++)
        for (int m = 1; m <= 3; m++)
            fprintf(fp, "%d,%d,%.17g,%.17g,%.17g,forward\n", 50 * s, m, 300.0 * m + 2.0 * s,
                    0.01 * m, two_pi * 0.01 * m);
    fclose(fp);
    rd_test_plot_inferred("md", "modal");
    fp = rd_test_plot_csv("ms.csv");
    fprintf(fp, "speed[rad/s],mode,node,z[m],x_re,x_im,y_re,y_im\n");
    for (int s = 0; s < 2; s++)
        for (int m = 1; m <= 3; m++)
            for (int n = 0; n <= 10; n++) {
                double z = 0.06 * n, u = sin(m * 3.14159265358979 * z / 0.6);
                fprintf(fp, "%d,%d,n%d,%.17g,%.17g,0,0,%.17g\n", 100 * s, m, n, z, u, u);
            }
    fclose(fp);
    rd_test_plot_inferred("ms", "modes");
}
END_TEST

/* The Campbell diagram of a modal run (NAME_campbell.csv with the tracks'
 * log_dec, NAME_peaks.csv with forward and backward critical speeds): the
 * critical-speed markers are tagged with their number and the refined speed
 * of the peaks file, and BASE_logdec colours every eigenvalue by its log
 * decrement over a colour bar spanning them all. */
START_TEST(test_campbell_logdec_criticals)
{
    FILE *fp = rd_test_plot_csv("cl_campbell.csv");
    fprintf(fp, "speed[rad/s],track,frequency[rad/s],whirl,log_dec\n");
    for (int s = 0; s <= 20; s++)
        for (int tr = 1; tr <= 2; tr++) {
            double w = 50.0 * s, f = tr == 1 ? 400 + 0.2 * w : 400 - 0.1 * w;
            fprintf(fp, "%.17g,%d,%.17g,%s,%.17g\n", w, tr, f, tr == 1 ? "forward" : "backward",
                    0.05 + 0.01 * s * tr);
        }
    fclose(fp);
    /* f = w on track 1 at w = 500, on track 2 at 400/1.1 = 363.6; refined values */
    fp = rd_test_plot_csv("cl_peaks.csv");
    fprintf(fp, "speed[rad/s],critical,track,whirl\n500.3,1,1,forward\n363.5,1,2,backward\n");
    fclose(fp);
    rd_test_plot_inferred("cl_campbell", "campbell");
    rd_test_plot_figure("cl_campbell_logdec.png", RD_PLOT_PNG);
    ck_assert_int_eq(rd_test_npanels, 2);
    for (int k = 0; k < 2; k++) {
        const rd_test_panel *r = &rd_test_panels[k];
        ck_assert_msg(strstr(r->labels, "|forward critical speeds (refined)|backward critical "
                                        "speeds (refined)|"),
                      "legend %s", r->labels);
        /* the refined speeds tagged, numbered as critical_speed_K / _backward_K */
        ck_assert_msg(strcmp(r->tags, "|1: 500.3 rad/s|B1: 363.5 rad/s") == 0, "tags %s", r->tags);
    }
    ck_assert_str_eq(rd_test_panels[0].clabel, "");
    ck_assert_str_eq(rd_test_panels[1].clabel, "log decrement");
    ck_assert_msg(strstr(rd_test_panels[1].title, "log decrement"), "title %s",
                  rd_test_panels[1].title);
    /* one legend entry per whirl, not per track, in the coloured figure */
    ck_assert_msg(strstr(rd_test_panels[1].labels, "|forward whirl|backward whirl|1x|"),
                  "legend %s", rd_test_panels[1].labels);
}
END_TEST

/* A single-DOF response 1e-4 r^2 / |1 - r^2 + 2 i zeta r| (r = w / wn, wn = 520 rad/s
 * unless g_wn says otherwise) on the speeds w[n], in the unbalance CSV layout, the
 * second signal 0.3 of the first. */
static double g_wn = 520;
static void write_ub(const char *name, const double *w, int n, double z)
{
    FILE *fp = rd_test_plot_csv(name);
    fprintf(fp, "speed[rad/s],disc.x.amplitude[m],disc.x.phase[rad],brg_l.x.amplitude[m],"
                "brg_l.x.phase[rad]\n");
    for (int s = 0; s < n; s++) {
        double r = w[s] / g_wn;
        double a = 1e-4 * r * r / sqrt(pow(1 - r * r, 2) + pow(2 * z * r, 2));
        double ph = atan2(2 * z * r, 1 - r * r);
        fprintf(fp, "%.17g,%.17g,%.17g,%.17g,%.17g\n", w[s], a, ph, 0.3 * a, ph + 0.1);
    }
    fclose(fp);
}

START_TEST(test_unbalance)
{
    double w[2000];
    for (int s = 0; s < 100; s++)
        w[s] = 10.0 * (s + 1);
    write_ub("ub.csv", w, 100, 0.05);
    rd_test_plot_inferred("ub", "unbalance");
    rd_test_plot_figure("ub_polar.png", RD_PLOT_PNG);
    /* the amplitudes peak near 1e-3 m x Q: shown in one unit named by the quantity */
    ck_assert_msg(rd_test_panel_with_ylabel("amplitude [mm]") ||
                      rd_test_panel_with_ylabel("amplitude [µm]"),
                  "Bode y label: %s", rd_test_panels[0].ylabel);
}
END_TEST

/* The polar plot across a resonance the grid does not resolve: zeta = 0.02 on
 * a 40 rad/s grid turns the lag by 76 deg between 480 and 520 rad/s. Alone,
 * the CSV's line is broken there (no drawn segment turns by more than 30 deg
 * about the origin); with NAME_curve.csv (the analysis's refined curve, here
 * the same response on a 1 rad/s grid) the line follows the curve. Equal axes
 * (one mm per unit on both, rd_test_plot_check), every point inside the ranges, and
 * speed labels. */
START_TEST(test_unbalance_polar)
{
    double w[2000];
    for (int s = 0; s < 25; s++)
        w[s] = 40.0 * (s + 1);
    write_ub("ubp.csv", w, 25, 0.02);
    remove(rd_test_plot_path("ubp_curve.csv")); /* of an earlier run */
    rd_plot_opts o = rd_test_plot_opts();
    rd_test_npanels = 0;
    ck_assert_int_eq(rd_plot_result(rd_test_plot_path("ubp.csv"), "unbalance", &o), RD_OK);
    rd_test_plot_figure("ubp_polar.png", RD_PLOT_PNG);
    const rd_test_panel *p = &rd_test_panels[rd_test_npanels - 1];
    ck_assert_msg(strstr(p->title, "polar"), "last panel '%s'", p->title);
    ck_assert_msg(p->max_turn <= two_pi / 12 + 1e-12, "a chord turning by %g deg",
                  p->max_turn * 360 / two_pi);
    ck_assert_uint_eq(p->ns, 3);     /* the two lines (no curve file) and the labelled points */
    ck_assert_uint_gt(p->nline, 25); /* the breaks (NaN points) are in the line */
    int ntags = 0;
    for (const char *t = p->tags; (t = strchr(t, '|')); t++)
        ntags++;
    ck_assert_msg(ntags >= 3 && strstr(p->tags, "rad/s"), "speed labels '%s'", p->tags);
    /* with the refined curve: the line is the curve's 1000 rows, the grid its markers */
    for (int s = 0; s < 1000; s++)
        w[s] = s + 1.0;
    write_ub("ubp_curve.csv", w, 1000, 0.02);
    rd_test_npanels = 0;
    ck_assert_int_eq(rd_plot_result(rd_test_plot_path("ubp.csv"), "unbalance", &o), RD_OK);
    p = &rd_test_panels[rd_test_npanels - 1];
    ck_assert_uint_eq(p->nline, 1000);
    ck_assert_uint_eq(p->ns, 5);
    ck_assert_msg(p->max_turn < two_pi / 12, "a chord turning by %g deg",
                  p->max_turn * 360 / two_pi);
    remove(rd_test_plot_path("ubp_curve.csv"));
}
END_TEST

/* The Bode plot's drawn peak is the refined one: a resonance at 515 rad/s
 * (zeta = 0.02, half-power band +-10.3 rad/s) on a 40 rad/s grid, whose highest
 * point (520 rad/s) is 9 % under the peak 1e-4 / (2 zeta sqrt(1 - zeta^2)) =
 * 2.5005 mm. With NAME_curve.csv (here the response every 1 rad/s, the grid's
 * speeds among them) both Bode lines are the curve's 1000 points and the
 * amplitude line reaches the peak to the curve's sampling: within 0.5 rad/s of
 * the peak the response is 1 - (0.5 / 10.3)^2 / 2 > 0.998 of it. */
START_TEST(test_bode_refined_peak)
{
    double w[1000];
    const double z = 0.02, peak = 0.1 / (2 * z * sqrt(1 - z * z)); /* mm */
    g_wn = 515;
    for (int s = 0; s < 25; s++)
        w[s] = 40.0 * (s + 1);
    write_ub("ubr.csv", w, 25, z);
    remove(rd_test_plot_path("ubr_curve.csv"));
    rd_plot_opts o = rd_test_plot_opts();
    o.length_unit = "mm";
    rd_test_npanels = 0;
    ck_assert_int_eq(rd_plot_result(rd_test_plot_path("ubr.csv"), "unbalance", &o), RD_OK);
    ck_assert_uint_eq(rd_test_panels[0].nline, 25);
    ck_assert_double_lt(rd_test_panels[0].by1, 0.95 * peak); /* the grid misses it */
    for (int s = 0; s < 1000; s++)
        w[s] = s + 1.0;
    write_ub("ubr_curve.csv", w, 1000, z);
    g_wn = 520;
    rd_test_npanels = 0;
    ck_assert_int_eq(rd_plot_result(rd_test_plot_path("ubr.csv"), "unbalance", &o), RD_OK);
    for (int k = 0; k < 2; k++)
        ck_assert_uint_eq(rd_test_panels[k].nline, 1000);
    ck_assert_msg(rd_test_panels[0].by1 <= peak && rd_test_panels[0].by1 > 0.998 * peak,
                  "drawn peak %g mm, refined %g mm", rd_test_panels[0].by1, peak);
    ck_assert_double_ge(rd_test_panels[0].yhi, peak);
    remove(rd_test_plot_path("ubr_curve.csv"));
}
END_TEST

START_TEST(test_mrd_midplane_field_yield)
{
    FILE *fp = rd_test_plot_csv("mrd.csv");
    fprintf(fp, "current[A],eccentricity_ratio,core_fraction,full_core_fraction,p_max[Pa],"
                "theta_pmax[rad],tau_y_max[Pa],F_r[N],F_t[N],K_eq[N/m],C_eq[N*s/m]\n");
    for (int i = 0; i <= 8; i++)
        for (int e = 1; e <= 3; e++) {
            double I = 0.1 * i, ec = 0.2 * e;
            fprintf(fp, "%.17g,%.17g,%.17g,%.17g,%.17g,3.1,%.17g,%.17g,%.17g,%.17g,%.17g\n", I, ec,
                    0.1 * I * e, 0.05 * I, 1e6 * (1 + I) * ec, 5e3 * I, -100 * ec, 200 * ec,
                    1e6 * (1 + I), 1e3 * (1 + 2 * I));
        }
    fclose(fp);
    rd_test_plot_inferred("mrd", "mrd");
    fp = rd_test_plot_csv("mrd_midplane.csv");
    FILE *ff = rd_test_plot_csv("mrd_field.csv");
    FILE *fy = rd_test_plot_csv("mrd_yield_surface.csv");
    fprintf(fp, "current[A],eccentricity_ratio,theta[rad],p[Pa]\n");
    fprintf(ff, "current[A],eccentricity_ratio,theta[rad],z[m],p[Pa]\n");
    fprintf(fy, "current[A],eccentricity_ratio,theta[rad],z[m],y_lower[m],y_upper[m]\n");
    for (int i = 0; i < 2; i++)
        for (int k = 0; k <= 36; k++) {
            double th = two_pi * k / 36, p = 1e6 * (1 + i) * sin(th);
            fprintf(fp, "%.17g,0.5,%.17g,%.17g\n", 0.3 * i, th, p);
            for (int j = 0; j <= 10; j++) {
                double z = -0.01 + 0.002 * j, zz = 1 - pow(z / 0.01, 2);
                fprintf(ff, "%.17g,0.5,%.17g,%.17g,%.17g\n", 0.3 * i, th, z, p * zz);
                if (k == 9)
                    fprintf(fy, "%.17g,0.5,%.17g,%.17g,%.17g,%.17g\n", 0.3 * i, th, z,
                            1e-4 * (0.4 - 0.1 * zz), 1e-4 * (0.6 + 0.1 * zz));
            }
        }
    fclose(fp);
    fclose(ff);
    fclose(fy);
    rd_test_plot_inferred("mrd_midplane", "midplane");
    rd_test_plot_inferred("mrd_field", "field");
    rd_test_plot_figure("mrd_field_2.png", RD_PLOT_PNG); /* one map per current */
    /* one map per current over the 37 x 11 (theta, z) grid, p in MPa (up to 2 MPa) */
    ck_assert_int_eq(rd_test_npanels, 2);
    for (int k = 0; k < 2; k++) {
        ck_assert(rd_test_panels[k].contour);
        ck_assert_uint_eq(rd_test_panels[k].gnx, 37);
        ck_assert_uint_eq(rd_test_panels[k].gny, 11);
        ck_assert_str_eq(rd_test_panels[k].clabel, "p [MPa]");
    }
    rd_test_plot_inferred("mrd_yield_surface", "yield_surface");
}
END_TEST

START_TEST(test_fit)
{
    FILE *fp = rd_test_plot_csv("fit_data.csv");
    fprintf(fp, "field[A/m],shear_rate[1/s],shear_stress[Pa],model[Pa],residual[Pa]\n");
    for (int h = 0; h < 3; h++)
        for (int k = 1; k <= 15; k++) {
            double g = 20.0 * k, tau = 1000.0 * (h + 1) + 0.5 * g, d = 30.0 * sin(k);
            fprintf(fp, "%d,%.17g,%.17g,%.17g,%.17g\n", 100000 * h, g, tau + d, tau, d);
        }
    fclose(fp);
    rd_test_plot_inferred("fit_data", "fit");
}
END_TEST

/* Fit figures draw the model as a smooth curve from NAME_curve.csv (the model
 * on a fine grid, fitting/fit_curve.c), not joined at the data points; in
 * fit_compare each law has one colour in both panels and the data are black.
 * The hook records every series of every panel. */
typedef struct series_rec {
    size_t n;
    int color;
    rd_plot_style style;
    char label[32];
} series_rec;
static series_rec g_series[4][80];
static size_t g_nseries[4];
static int g_fpanels;

static void fit_hook(void *ctx, const rd_plot_layout *l)
{
    rd_test_plot_check(ctx, l);
    if (g_fpanels >= 4)
        return;
    g_nseries[g_fpanels] = 0;
    for (size_t k = 0; k < l->ns && k < 80; k++) {
        series_rec *r = &g_series[g_fpanels][g_nseries[g_fpanels]++];
        r->n = l->s[k].n, r->color = l->s[k].color, r->style = l->s[k].style;
        snprintf(r->label, sizeof r->label, "%s", l->s[k].label ? l->s[k].label : "");
    }
    g_fpanels++;
}

/* Flow curves of 3 levels x 15 points and, with curve, the laws on 200. */
static void write_compare(bool curve)
{
    FILE *fp = rd_test_plot_csv("cmp_data.csv");
    fprintf(fp, "field[A/m],shear_rate[1/s],shear_stress[Pa],model_bingham[Pa],model_casson[Pa],"
                "residual_bingham[Pa],residual_casson[Pa]\n");
    for (int h = 0; h < 3; h++)
        for (int k = 0; k < 15; k++) {
            double g = 0.01 * pow(10.0, 4.0 * k / 14.0), ty = 5.0 * (h + 1);
            double b = ty + 0.2 * g, c = pow(sqrt(ty) + sqrt(0.1 * g), 2), d = 0.9 * c;
            fprintf(fp, "%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", 34000 * h, g, d, b, c, b - d,
                    c - d);
        }
    fclose(fp);
    remove(rd_test_plot_path("cmp_data_curve.csv"));
    if (!curve)
        return;
    fp = rd_test_plot_csv("cmp_data_curve.csv");
    fprintf(fp, "field[A/m],shear_rate[1/s],model_bingham[Pa],model_casson[Pa]\n");
    for (int h = 0; h < 3; h++)
        for (int k = 0; k < 200; k++) {
            double g = 0.01 * pow(10.0, 4.0 * k / 199.0), ty = 5.0 * (h + 1);
            fprintf(fp, "%d,%.17g,%.17g,%.17g\n", 34000 * h, g, ty + 0.2 * g,
                    pow(sqrt(ty) + sqrt(0.1 * g), 2));
        }
    fclose(fp);
}

static void plot_fit_kind(const char *csv, const char *kind)
{
    rd_plot_opts o = rd_test_plot_opts();
    o.on_panel = fit_hook;
    g_fpanels = 0;
    ck_assert_int_eq(rd_plot_result(rd_test_plot_path(csv), kind, &o), RD_OK);
    ck_assert_int_eq(g_fpanels, 2);
}

START_TEST(test_fit_curves)
{
    for (int curve = 1; curve >= 0; curve--) {
        write_compare(curve);
        plot_fit_kind("cmp_data.csv", "fit_compare");
        /* data: one black series of every point; then each law, a curve per level */
        ck_assert_uint_eq(g_nseries[0], 1 + 2 * 3);
        ck_assert_uint_eq(g_series[0][0].n, 45);
        ck_assert_int_eq(g_series[0][0].color, 9);
        ck_assert_int_eq(g_series[0][0].style, RD_PLOT_POINTS);
        ck_assert_str_eq(g_series[0][0].label, "data");
        for (int law = 0; law < 2; law++)
            for (int h = 0; h < 3; h++) {
                const series_rec *r = &g_series[0][1 + 3 * law + h];
                ck_assert_uint_eq(r->n, curve ? 200 : 15); /* smooth, or joined at the data */
                ck_assert_int_eq(r->style, RD_PLOT_LINE);
                ck_assert_int_eq(r->color, g_series[1][law].color); /* as its residuals */
                ck_assert_str_eq(r->label, h ? "" : law ? "casson" : "bingham");
            }
        ck_assert_int_ne(g_series[1][0].color, g_series[1][1].color);
        ck_assert_int_ne(g_series[1][0].color, 9);
    }
    /* fit: each level's markers and its curve in the level's colour */
    FILE *fp = rd_test_plot_csv("one_data.csv");
    fprintf(fp, "field[A/m],shear_rate[1/s],shear_stress[Pa],model[Pa],residual[Pa]\n");
    for (int h = 0; h < 2; h++)
        for (int k = 0; k < 15; k++) {
            double g = 1.0 + k, m = 5.0 * (h + 1) + 2.0 * sqrt(g);
            fprintf(fp, "%d,%.17g,%.17g,%.17g,%.17g\n", 34000 * h, g, m + 0.1, m, -0.1);
        }
    fclose(fp);
    fp = rd_test_plot_csv("one_data_curve.csv");
    fprintf(fp, "field[A/m],shear_rate[1/s],model[Pa]\n");
    for (int h = 1; h >= 0; h--) /* in another order than the data: matched by field */
        for (int k = 0; k < 200; k++) {
            double g = 1.0 + 14.0 * k / 199.0;
            fprintf(fp, "%d,%.17g,%.17g\n", 34000 * h, g, 5.0 * (h + 1) + 2.0 * sqrt(g));
        }
    fclose(fp);
    plot_fit_kind("one_data.csv", "fit");
    ck_assert_uint_eq(g_nseries[0], 4);
    for (int h = 0; h < 2; h++) {
        ck_assert_uint_eq(g_series[0][h].n, 15);
        ck_assert_int_eq(g_series[0][h].style, RD_PLOT_POINTS);
        const series_rec *cv = &g_series[0][2 + (1 - h)];
        ck_assert_uint_eq(cv->n, 200);
        ck_assert_int_eq(cv->style, RD_PLOT_LINE);
        ck_assert_int_eq(cv->color, g_series[0][h].color);
    }
    ck_assert_int_ne(g_series[0][0].color, g_series[0][1].color);
}
END_TEST

/* ---- formats, errors, lower-level calls ------------------------------- */

START_TEST(test_svg_pdf_and_out_dir)
{
    write_transient("fmt.csv");
    rd_plot_opts o = rd_test_plot_opts();
    o.format = RD_PLOT_SVG;
    o.length_unit = "um";
    o.speed_unit = "rpm";
    o.out_dir = RD_TEST_PLOT_OUT "/svgdir";
    ck_assert_int_eq(rd_plot_result(rd_test_plot_path("fmt.csv"), "transient", &o), RD_OK);
    rd_test_plot_figure("svgdir/fmt.svg", RD_PLOT_SVG);
    o.format = RD_PLOT_PDF;
    o.out_dir = NULL;
    ck_assert_int_eq(rd_plot_result(rd_test_plot_path("fmt.csv"), NULL, &o), RD_OK);
    rd_test_plot_figure("fmt.pdf", RD_PLOT_PDF);
}
END_TEST

START_TEST(test_unknown_format_and_device)
{
    rd_plot_format f = RD_PLOT_PNG;
    ck_assert_int_eq(rd_plot_format_parse("gif", &f), RD_EINVAL);
    ck_assert_int_eq(rd_plot_format_parse("svg", &f), RD_OK);
    ck_assert_int_eq(f, RD_PLOT_SVG);
    ck_assert(!rd_plot_device_available("no-such-device"));
    ck_assert(rd_plot_device_available("pngcairo"));
    /* An impossible format must come back as an error: reaching plinit() with a bad device
     * would prompt on stdin and exit(1) (toolchain.md), which would fail this test. */
    write_transient("bad.csv");
    rd_plot_opts o = rd_test_plot_opts();
    o.format = (rd_plot_format)42;
    ck_assert_int_eq(rd_plot_result(rd_test_plot_path("bad.csv"), NULL, &o), RD_EINVAL);
    o = rd_test_plot_opts();
    o.length_unit = "inch";
    ck_assert_int_eq(rd_plot_result(rd_test_plot_path("bad.csv"), NULL, &o), RD_EINVAL);
    ck_assert_int_eq(rd_test_file_size(rd_test_plot_path("bad.png")), -1);
    ck_assert_int_eq(rd_plot_result(rd_test_plot_path("bad.csv"), "no_such_kind", NULL), RD_EINVAL);
    ck_assert_int_eq(rd_plot_result(rd_test_plot_path("bad.csv"), "campbell", &o), RD_EINVAL);
}
END_TEST

START_TEST(test_bad_csv)
{
    rd_plot_opts o = rd_test_plot_opts();
    FILE *fp = rd_test_plot_csv("junk.csv");
    fprintf(fp, "alpha,beta\n1,2\n");
    fclose(fp);
    ck_assert_int_eq(rd_plot_result(rd_test_plot_path("junk.csv"), NULL, &o), RD_EINVAL);
    fp = rd_test_plot_csv("text.csv");
    fprintf(fp, "time[s],disc.x[m]\n0,1\nzero,2\n");
    fclose(fp);
    ck_assert_int_eq(rd_plot_result(rd_test_plot_path("text.csv"), NULL, &o), RD_EINVAL);
    fp = rd_test_plot_csv("empty.csv");
    fprintf(fp, "time[s],disc.x[m]\n");
    fclose(fp);
    ck_assert_int_eq(rd_plot_result(rd_test_plot_path("empty.csv"), NULL, &o), RD_EINVAL);
    ck_assert_int_ne(rd_plot_result(rd_test_plot_path("missing.csv"), NULL, &o), RD_OK);
}
END_TEST

START_TEST(test_nan_values_and_no_tmp_left)
{
    FILE *fp = rd_test_plot_csv("gap.csv");
    fprintf(fp, "time[s],disc.x[m],disc.y[m]\n");
    for (int i = 0; i < 100; i++)
        fprintf(fp, "%d,%s,%g\n", i, i % 10 == 3 ? "nan" : "1e-4", 1e-5 * i);
    fclose(fp);
    rd_plot_opts o = rd_test_plot_opts();
    ck_assert_int_eq(rd_plot_result(rd_test_plot_path("gap.csv"), NULL, &o), RD_OK);
    rd_test_plot_figure("gap.png", RD_PLOT_PNG);
    DIR *d = opendir(RD_TEST_PLOT_OUT);
    ck_assert_ptr_nonnull(d);
    for (struct dirent *e; (e = readdir(d));)
        ck_assert_msg(strstr(e->d_name, ".tmp") == NULL, "temporary left: %s", e->d_name);
    closedir(d);
}
END_TEST

START_TEST(test_blank_page_is_small)
{
    /* Justifies RD_TEST_MIN_BYTES: a page with no panel at all is below it. */
    rd_plot_fig fig;
    ck_assert_int_eq(rd_plot_fig_open(&fig, rd_test_plot_path("white.png"), NULL, 1, 1), RD_OK);
    ck_assert_int_eq(rd_plot_fig_close(&fig), RD_OK);
    long sz = rd_test_file_size(rd_test_plot_path("white.png"));
    ck_assert_int_gt(sz, 0);
    ck_assert_msg(sz < RD_TEST_MIN_BYTES, "white page %ld bytes", sz);
    /* A panel without one finite point is reported, and its frame still drawn. */
    double x[1] = {NAN}, y[1] = {NAN};
    rd_plot_series s = {x, y, 1, NULL, RD_PLOT_LINE, 0};
    rd_plot_axes ax = {0};
    ck_assert_int_eq(rd_plot_fig_open(&fig, rd_test_plot_path("empty_panel.png"), NULL, 1, 1),
                     RD_OK);
    ck_assert_int_eq(rd_plot_fig_panel(&fig, &ax, &s, 1), RD_EINVAL);
    ck_assert_int_eq(rd_plot_fig_close(&fig), RD_OK);
    rd_test_plot_signature(rd_test_plot_path("empty_panel.png"), RD_PLOT_PNG);
}
END_TEST

START_TEST(test_lower_level_calls)
{
    enum { N = 200, NX = 30, NY = 20 };
    double x[N], y[N], gx[NX], gy[NY], z[NX * NY];
    for (int i = 0; i < N; i++) {
        x[i] = 0.01 * i;
        y[i] = sin(10 * x[i]);
    }
    for (int i = 0; i < NX; i++)
        gx[i] = i;
    for (int j = 0; j < NY; j++)
        gy[j] = 0.5 * j;
    for (int i = 0; i < NX; i++)
        for (int j = 0; j < NY; j++)
            z[i * NY + j] = sin(0.2 * gx[i]) * cos(0.3 * gy[j]);
    rd_plot_series s[2] = {{x, y, N, "sin", RD_PLOT_LINE, 0},
                           {y, x, N, "inverse", RD_PLOT_DASHED, 0}};
    rd_plot_axes ax = {"x [-]", "y [-]", "lines", false, false, false, true};
    ck_assert_int_eq(rd_plot_lines(rd_test_plot_path("lines.png"), NULL, &ax, s, 2), RD_OK);
    rd_test_plot_figure("lines.png", RD_PLOT_PNG);
    ck_assert_int_eq(rd_plot_scatter(rd_test_plot_path("scatter.png"), NULL, &ax, s, 1), RD_OK);
    rd_test_plot_figure("scatter.png", RD_PLOT_PNG);
    ck_assert_int_eq(
        rd_plot_contour(rd_test_plot_path("contour.png"), NULL, &ax, gx, NX, gy, NY, z, "z"),
        RD_OK);
    rd_test_plot_figure("contour.png", RD_PLOT_PNG);
    /* A folder that cannot be created is an error, not a PLplot file prompt. */
    ck_assert_int_ne(rd_plot_lines("/proc/rotordyn_no/x.png", NULL, &ax, s, 1), RD_OK);
}
END_TEST

START_TEST(test_display_units)
{
    rd_plot_opts o;
    rd_plot_opts_default(&o);
    const char *u;
    o.length_unit = "um";
    ck_assert_double_eq(rd_plot_disp_scale(&o, "m", 1.0, &u), 1e6);
    ck_assert_str_eq(u, "µm");
    o.speed_unit = "rpm";
    /* 60/(2 pi) to round-off: both sides are the same double expression. */
    ck_assert_double_eq_tol(rd_plot_disp_scale(&o, "rad/s", 100, &u), 60.0 / two_pi, 1e-12);
    ck_assert_double_eq(rd_plot_disp_scale(&o, "Pa", 2e6, &u), 1e-6);
    ck_assert_str_eq(u, "MPa");
    ck_assert_double_eq(rd_plot_disp_scale(&o, "N", 50, &u), 1.0);
    /* auto prefixes: the largest magnitude reads in [1, 1000) */
    rd_plot_opts_default(&o);
    static const struct {
        const char *si;
        double maxabs, scale;
        const char *shown;
    } cases[] = {{"m", 1e-5, 1e6, "µm"},
                 {"m", 5.16e-4, 1e6, "µm"},
                 {"m", 2e-3, 1e3, "mm"},
                 {"m", 0.6, 1e3, "mm"},
                 {"m", 3.0, 1.0, "m"},
                 {"m", 2e-9, 1e9, "nm"},
                 {"m", 0.0, 1e3, "mm"},
                 {"N", 50, 1.0, "N"},
                 {"N", 4.2e3, 1e-3, "kN"},
                 {"Pa", 8.3e6, 1e-6, "MPa"},
                 {"Pa", 954, 1.0, "Pa"},
                 {"Pa", 2.5e4, 1e-3, "kPa"},
                 {"N/m", 3e7, 1e-6, "MN/m"},
                 {"A/m", 2e5, 1e-3, "kA/m"},
                 {"rad", 1, 180 / 3.14159265358979323846, "deg"},
                 {"1/s", 1e4, 1.0, "1/s"}};
    for (size_t k = 0; k < sizeof(cases) / sizeof(cases[0]); k++) {
        double f = rd_plot_unit_choose(&o, cases[k].si, cases[k].maxabs, &u);
        ck_assert_msg(fabs(f - cases[k].scale) <= 1e-12 * cases[k].scale &&
                          strcmp(u, cases[k].shown) == 0,
                      "%s at %g: got %g %s, expected %g %s", cases[k].si, cases[k].maxabs, f, u,
                      cases[k].scale, cases[k].shown);
    }
    /* ticks: 1-2-5 steps and labels with the decimals of the step */
    ck_assert_double_eq_tol(rd_plot_nice_step(9600, 6), 2000, 1e-9);
    ck_assert_double_eq_tol(rd_plot_nice_step(0.012, 6), 0.002, 1e-15);
    char lab[32];
    rd_plot_format_tick(0.004, 0.002, lab, sizeof(lab));
    ck_assert_str_eq(lab, "0.004");
    rd_plot_format_tick(-1e-17, 0.002, lab, sizeof(lab));
    ck_assert_str_eq(lab, "0.000");
    rd_plot_format_tick(9600, 2000, lab, sizeof(lab));
    ck_assert_str_eq(lab, "9600");
    rd_plot_format_tick(-2.5, 0.5, lab, sizeof(lab));
    ck_assert_str_eq(lab, "-2.5");
}
END_TEST

START_TEST(test_legend_placement)
{
    /* A curve through the top right: the legend goes to another corner; data in
     * every corner: the y range grows and the legend sits above the data. */
    enum { N = 101 };
    double x[N], up[N], flat[N];
    for (int i = 0; i < N; i++) {
        x[i] = i;
        up[i] = i;
        flat[i] = (i % 2) ? 100 : 0; /* a zigzag that fills every corner */
    }
    rd_plot_series s1 = {x, up, N, "rising", RD_PLOT_LINE, 0};
    int c = rd_plot_legend_corner(&s1, 1, false, false, 0, 100, 0, 100, 0.3, 0.2);
    ck_assert_int_eq(c, 1); /* top left is free of the diagonal */
    rd_plot_series s2 = {x, flat, N, "zigzag", RD_PLOT_LINE, 0};
    ck_assert_int_eq(rd_plot_legend_corner(&s2, 1, false, false, 0, 100, 0, 100, 0.3, 0.2), -1);
    double top = rd_plot_legend_headroom(0, 100, 0.2);
    ck_assert_int_eq(rd_plot_legend_corner(&s2, 1, false, false, 0, 100, 0, top, 0.3, 0.2), 0);
    /* drawn: the layout's box is clear of both */
    rd_plot_series both[2] = {s1, s2};
    rd_plot_axes ax = {"x [s]", "y [m]", "legend", false, false, false, true};
    rd_plot_opts o = rd_test_plot_opts();
    rd_test_npanels = 0;
    ck_assert_int_eq(rd_plot_lines(rd_test_plot_path("legend.png"), &o, &ax, both, 2), RD_OK);
    ck_assert_int_eq(rd_test_npanels, 1);
    ck_assert(rd_test_panels[0].legend);
    ck_assert(rd_test_panels[0].yhi > 100.0 * 1.1);
}
END_TEST

static int run_cmd(int n, const char **args)
{
    return rd_cmd_plot(n, (char **)args);
}

START_TEST(test_cmd_plot)
{
    write_transient("cmd.csv");
    const char *ok[] = {"plot", rd_test_plot_path("cmd.csv"), "--format", "svg", "--units=um",
                        "-q"};
    ck_assert_int_eq(run_cmd(6, ok), 0);
    rd_test_plot_figure("cmd.svg", RD_PLOT_SVG);
    const char *badfmt[] = {"plot", rd_test_plot_path("cmd.csv"), "--format", "gif"};
    ck_assert_int_eq(run_cmd(4, badfmt), 2);
    const char *missing[] = {"plot", rd_test_plot_path("nope.csv")};
    ck_assert_int_eq(run_cmd(2, missing), 2);
    const char *noval[] = {"plot", rd_test_plot_path("cmd.csv"), "-o"};
    ck_assert_int_eq(run_cmd(3, noval), 2);
    const char *unk[] = {"plot", "--bogus", rd_test_plot_path("cmd.csv")};
    ck_assert_int_eq(run_cmd(3, unk), 2);
    const char *none[] = {"plot"};
    ck_assert_int_eq(run_cmd(1, none), 2);
    const char *dir[] = {"plot",
                         rd_test_plot_path("cmd.csv"),
                         "-o",
                         RD_TEST_PLOT_OUT "/cmd_dir",
                         "--speed-units",
                         "rpm",
                         "--quiet"};
    ck_assert_int_eq(run_cmd(7, dir), 0);
    rd_test_plot_figure("cmd_dir/cmd.png", RD_PLOT_PNG);
}
END_TEST

static Suite *plot_suite(void)
{
    Suite *s = suite_create("plot");
    TCase *tc = tcase_create("kinds");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_transient);
    tcase_add_test(tc, test_runup_waterfall);
    tcase_add_test(tc, test_orbit_steady_window);
    tcase_add_test(tc, test_spectrum_poincare_bifurcation);
    tcase_add_test(tc, test_sweep_envelope_parameter_sweep);
    tcase_add_test(tc, test_modal_campbell_modes);
    tcase_add_test(tc, test_campbell_logdec_criticals);
    tcase_add_test(tc, test_unbalance);
    tcase_add_test(tc, test_unbalance_polar);
    tcase_add_test(tc, test_bode_refined_peak);
    tcase_add_test(tc, test_mrd_midplane_field_yield);
    tcase_add_test(tc, test_fit);
    tcase_add_test(tc, test_fit_curves);
    suite_add_tcase(s, tc);
    TCase *te = tcase_create("api");
    tcase_set_timeout(te, 60);
    tcase_add_test(te, test_svg_pdf_and_out_dir);
    tcase_add_test(te, test_unknown_format_and_device);
    tcase_add_test(te, test_bad_csv);
    tcase_add_test(te, test_nan_values_and_no_tmp_left);
    tcase_add_test(te, test_blank_page_is_small);
    tcase_add_test(te, test_lower_level_calls);
    tcase_add_test(te, test_display_units);
    tcase_add_test(te, test_legend_placement);
    tcase_add_test(te, test_cmd_plot);
    suite_add_tcase(s, te);
    return s;
}

int main(void)
{
    int failed = rd_test_run(plot_suite(), CK_FORK_GETENV);
    return failed != 0;
}
