/* test_plot.c - figures of every result kind from synthetic CSVs (engine/plot/plot.h).
 *
 * Each CSV follows the column layout of netlist-schema §7. A figure passes when the file
 * exists under its final name, carries the format's signature (PNG \x89PNG, SVG <?xml or
 * <svg, PDF %PDF) and is larger than a blank page: MIN_BYTES below is measured, not guessed
 * (test_blank_page_is_small checks it), so a figure without axes, text and curves fails.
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

int rd_cmd_plot(int argc, char **argv);

static const double two_pi = 6.283185307179586476925286766559;

/* A 1000x750 white PNG page with nothing drawn compresses to 3950 bytes (measured; checked
 * in test_blank_page_is_small); the smallest figure of this suite with axes, labels and a
 * curve is over 12 kB (a one-panel PDF), the PNGs over 20 kB. 8 kB separates the two. */
#define MIN_BYTES 8000

#ifndef RD_BINARY_DIR
#define RD_BINARY_DIR "."
#endif
#define OUT RD_BINARY_DIR "/tests/plot_out"

static char *out_path(const char *name)
{
    static char buf[8][512];
    static int k;
    k = (k + 1) % 8;
    snprintf(buf[k], sizeof(buf[k]), "%s/%s", OUT, name);
    return buf[k];
}

static FILE *csv_open(const char *name)
{
    ck_assert_int_eq(rd_mkdirs(OUT, NULL), RD_OK);
    FILE *fp = fopen(out_path(name), "w");
    ck_assert_ptr_nonnull(fp);
    return fp;
}

static long file_size(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 ? (long)st.st_size : -1;
}

static void assert_signature(const char *path, rd_plot_format fmt)
{
    unsigned char head[8] = {0};
    FILE *fp = fopen(path, "rb");
    ck_assert_msg(fp != NULL, "missing figure %s", path);
    size_t n = fread(head, 1, sizeof(head), fp);
    fclose(fp);
    ck_assert_uint_ge(n, 4);
    if (fmt == RD_PLOT_PNG)
        ck_assert_msg(memcmp(head, "\x89PNG", 4) == 0, "%s is not a PNG", path);
    else if (fmt == RD_PLOT_SVG)
        ck_assert_msg(memcmp(head, "<?xml", 5) == 0 || memcmp(head, "<svg", 4) == 0,
                      "%s is not an SVG", path);
    else
        ck_assert_msg(memcmp(head, "%PDF", 4) == 0, "%s is not a PDF", path);
}

static void assert_figure(const char *name, rd_plot_format fmt)
{
    const char *path = out_path(name);
    assert_signature(path, fmt);
    long sz = file_size(path);
    ck_assert_msg(sz > MIN_BYTES, "%s: %ld bytes, expected > %d", path, sz, MIN_BYTES);
}

/* ---- what every line panel must satisfy, from its layout ---------------- */

#define MAX_PANELS 64
typedef struct panel_rec {
    char xlabel[192], ylabel[192], title[256];
    double xlo, xhi, ylo, yhi;
    bool legend, x_given;
    char labels[512];          /* "|label|label|..." of the labelled series */
    char clabel[64];           /* the colour bar's label ("" = none) */
    char tags[512];            /* "|tag|tag|..." of every tagged point */
    double max_turn;           /* polar panels: largest angle about the origin of a drawn segment */
    size_t nline;              /* points of the first series */
    size_t ns;                 /* series drawn */
    double bx0, bx1, by0, by1; /* bounding box of the first series' finite points */
} panel_rec;

static panel_rec g_panels[MAX_PANELS];
static int g_npanels;

/* A label names its quantity (not just "[mm]"), and a unit when it has one:
 * "[...]" ends it, or it is one of the dimensionless quantities of the files
 * below. No PLplot exponent multiplier can appear: tick labels are ours. */
static bool label_ok(const char *l)
{
    static const char *const unitless[] = {"ecc_ratio",  "damping_ratio", "order",
                                           "mode shape", "core fraction", "core_fraction",
                                           "log_dec",    "log decrement", "points"};
    if (!l[0] || l[0] == '[')
        return false;
    size_t n = strlen(l);
    if (l[n - 1] == ']' || strstr(l, "] ("))
        return true;
    for (size_t k = 0; k < sizeof(unitless) / sizeof(unitless[0]); k++)
        if (strstr(l, unitless[k]))
            return true;
    return false;
}

static void check_panel(void *ctx, const rd_plot_layout *l)
{
    (void)ctx;
    ck_assert_msg(label_ok(l->xlabel), "x label '%s' names no quantity or unit", l->xlabel);
    ck_assert_msg(label_ok(l->ylabel), "y label '%s' names no quantity or unit", l->ylabel);
    /* every drawn point inside the ranges (the ranges are from the data) */
    for (size_t k = 0; k < l->ns; k++)
        for (size_t i = 0; i < l->s[k].n; i++) {
            double x = l->s[k].x[i], y = l->s[k].y[i];
            if (!isfinite(x) || !isfinite(y) || (l->logx && x <= 0) || (l->logy && y <= 0))
                continue;
            x = l->logx ? log10(x) : x;
            y = l->logy ? log10(y) : y;
            if ((l->x_given && (x < l->xlo || x > l->xhi)) ||
                (l->y_given && (y < l->ylo || y > l->yhi)))
                continue; /* outside a range asked for: clipped on purpose */
            ck_assert_msg(x >= l->xlo && x <= l->xhi && y >= l->ylo && y <= l->yhi,
                          "'%s': point (%g, %g) outside [%g, %g] x [%g, %g]", l->title, x, y,
                          l->xlo, l->xhi, l->ylo, l->yhi);
        }
    ck_assert_msg(rd_plot_layout_clear(l), "'%s': the legend [%g, %g] x [%g, %g] covers data",
                  l->title, l->lx0, l->lx1, l->ly0, l->ly1);
    if (l->equal) {
        /* equal axes need one unit on both */
        const char *ux = strrchr(l->xlabel, '['), *uy = strrchr(l->ylabel, '[');
        ck_assert_msg(ux && uy && strcmp(ux, uy) == 0, "equal axes in %s and %s", l->xlabel,
                      l->ylabel);
        /* and one scale: the same mm on the page per unit on both axes */
        double mx = (l->vx1 - l->vx0) / (l->xhi - l->xlo),
               my = (l->vy1 - l->vy0) / (l->yhi - l->ylo);
        ck_assert_msg(fabs(mx / my - 1) < 1e-9, "'%s': %g mm per unit on x, %g on y", l->title, mx,
                      my);
    }
    /* a colour scale covers every colour value, and names its quantity */
    const rd_plot_extra *ex = l->extra;
    for (size_t k = 0; ex && ex->cval && k < l->ns; k++)
        for (size_t i = 0; ex->cval[k] && i < l->s[k].n; i++)
            ck_assert_msg(
                !isfinite(ex->cval[k][i]) || (ex->cval[k][i] >= l->clo && ex->cval[k][i] <= l->chi),
                "'%s': colour value %g outside [%g, %g]", l->title, ex->cval[k][i], l->clo, l->chi);
    if (ex && ex->cval)
        ck_assert_msg(ex->clabel && label_ok(ex->clabel), "colour bar label '%s'",
                      ex && ex->clabel ? ex->clabel : "(none)");
    if (g_npanels < MAX_PANELS) {
        panel_rec *r = &g_panels[g_npanels++];
        snprintf(r->clabel, sizeof(r->clabel), "%s", ex && ex->cval ? ex->clabel : "");
        size_t nt = 0;
        r->tags[0] = '\0';
        for (size_t k = 0; ex && ex->tags && k < l->ns; k++)
            for (size_t i = 0; ex->tags[k] && i < l->s[k].n && nt < sizeof(r->tags); i++)
                if (ex->tags[k][i])
                    nt +=
                        (size_t)snprintf(r->tags + nt, sizeof(r->tags) - nt, "|%s", ex->tags[k][i]);
        snprintf(r->xlabel, sizeof(r->xlabel), "%s", l->xlabel);
        snprintf(r->ylabel, sizeof(r->ylabel), "%s", l->ylabel);
        snprintf(r->title, sizeof(r->title), "%s", l->title);
        r->xlo = l->xlo;
        r->xhi = l->xhi;
        r->ylo = l->ylo;
        r->yhi = l->yhi;
        r->legend = l->legend;
        r->x_given = l->x_given;
        r->nline = l->ns ? l->s[0].n : 0;
        r->bx0 = r->by0 = INFINITY;
        r->bx1 = r->by1 = -INFINITY;
        for (size_t i = 0; l->ns && i < l->s[0].n; i++)
            if (isfinite(l->s[0].x[i]) && isfinite(l->s[0].y[i])) {
                r->bx0 = fmin(r->bx0, l->s[0].x[i]);
                r->bx1 = fmax(r->bx1, l->s[0].x[i]);
                r->by0 = fmin(r->by0, l->s[0].y[i]);
                r->by1 = fmax(r->by1, l->s[0].y[i]);
            }
        r->ns = l->ns;
        r->max_turn = 0;
        for (size_t k = 0; strstr(l->title, "polar") && k < l->ns; k++)
            for (size_t i = 1; l->s[k].style != RD_PLOT_POINTS && i < l->s[k].n; i++) {
                double x0 = l->s[k].x[i - 1], y0 = l->s[k].y[i - 1], x1 = l->s[k].x[i],
                       y1 = l->s[k].y[i];
                if (isfinite(x0) && isfinite(x1)) /* a NaN between them is a break */
                    r->max_turn =
                        fmax(r->max_turn, fabs(atan2(x0 * y1 - y0 * x1, x0 * x1 + y0 * y1)));
            }
        size_t used = 0;
        r->labels[0] = '\0';
        for (size_t k = 0; k < l->ns; k++)
            if (l->s[k].label && used < sizeof(r->labels))
                used += (size_t)snprintf(r->labels + used, sizeof(r->labels) - used, "|%s",
                                         l->s[k].label);
        if (used < sizeof(r->labels) - 1)
            strcat(r->labels, "|");
    }
}

/* The recorded panel whose y label is ylabel, or NULL. */
static const panel_rec *panel_with_ylabel(const char *ylabel)
{
    for (int k = 0; k < g_npanels; k++)
        if (strcmp(g_panels[k].ylabel, ylabel) == 0)
            return &g_panels[k];
    return NULL;
}

static rd_plot_opts quiet_opts(void)
{
    rd_plot_opts o;
    rd_plot_opts_default(&o);
    o.quiet = true;
    o.sink = rd_cli_sink(); /* errors in the test log */
    o.on_panel = check_panel;
    o.title = "Test rotor";
    return o;
}

/* Plot name.csv with the inferred kind, after checking the inference. */
static void plot_inferred(const char *name, const char *kind)
{
    char csv[128];
    snprintf(csv, sizeof(csv), "%s.csv", name);
    rd_plot_table t;
    ck_assert_int_eq(rd_plot_table_read(&t, out_path(csv), NULL), RD_OK);
    const char *names[32];
    for (size_t k = 0; k < t.ncol && k < 32; k++)
        names[k] = t.col[k].name;
    const char *got = rd_plot_infer_kind(names, t.ncol);
    rd_plot_table_free(&t);
    ck_assert_msg(got && strcmp(got, kind) == 0, "%s: inferred %s, expected %s", name,
                  got ? got : "(none)", kind);
    rd_plot_opts o = quiet_opts();
    g_npanels = 0;
    ck_assert_int_eq(rd_plot_result(out_path(csv), NULL, &o), RD_OK);
    ck_assert_msg(g_npanels > 0 || strcmp(kind, "field") == 0, "%s: no panel drawn", name);
    /* the netlist title heads the figure */
    ck_assert_msg(g_npanels == 0 || strncmp(g_panels[0].title, "Test rotor", 10) == 0,
                  "%s: title '%s'", name, g_panels[0].title);
    char png[128];
    snprintf(png, sizeof(png), "%s.png", name);
    assert_figure(png, RD_PLOT_PNG);
}

/* ---- synthetic results ------------------------------------------------ */

static void write_transient(const char *name)
{
    FILE *fp = csv_open(name);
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
    plot_inferred("tr", "transient");
    assert_figure("tr_orbit_disc.png", RD_PLOT_PNG); /* disc.x / disc.y pair */
    /* 1.2 mm amplitude in mm, 0.8 mm in µm, a 50 N force in N: prefixes from the data */
    ck_assert_ptr_nonnull(panel_with_ylabel("disc.x [mm]"));
    ck_assert_ptr_nonnull(panel_with_ylabel("disc.y [µm]"));
    ck_assert_ptr_nonnull(panel_with_ylabel("brg_l.fx [N]"));
    /* the orbit (last panel) leaves out the run-up from rest */
    ck_assert_msg(strstr(g_panels[g_npanels - 1].title, "steady window"), "orbit title '%s'",
                  g_panels[g_npanels - 1].title);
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
    FILE *fp = csv_open("orb.csv");
    fprintf(fp, "time[s],disc.x[m],disc.y[m]\n");
    for (int i = 0; i <= 1000; i++) {
        double t = 5e-5 * i, w = 1250.0, d = 3e-3 * exp(-t / 2e-3);
        fprintf(fp, "%.17g,%.17g,%.17g\n", t, 1.2e-3 * cos(w * t) + d, 8e-4 * sin(w * t));
    }
    fclose(fp);
    rd_plot_opts o = quiet_opts();
    o.length_unit = "mm";
    g_npanels = 0;
    ck_assert_int_eq(rd_plot_result(out_path("orb.csv"), "transient", &o), RD_OK);
    const panel_rec *p = &g_panels[g_npanels - 1];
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

START_TEST(test_runup_waterfall)
{
    write_transient("ru.csv");
    rd_plot_opts o = quiet_opts();
    remove(out_path("ru_orbit_disc.png"));
    g_npanels = 0;
    ck_assert_int_eq(rd_plot_result(out_path("ru.csv"), "runup", &o), RD_OK);
    assert_figure("ru.png", RD_PLOT_PNG);
    ck_assert_int_eq(g_npanels, 4);
    ck_assert_int_eq(file_size(out_path("ru_orbit_disc.png")), -1);
    FILE *fp = csv_open("wf.csv");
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
    ck_assert_int_eq(rd_plot_table_read(&t, out_path("wf.csv"), NULL), RD_OK);
    const char *names[8];
    for (size_t k = 0; k < t.ncol; k++)
        names[k] = t.col[k].name;
    ck_assert_str_eq(rd_plot_infer_kind(names, t.ncol), "waterfall");
    rd_plot_table_free(&t);
    ck_assert_int_eq(rd_plot_result(out_path("wf.csv"), NULL, &o), RD_OK);
    assert_figure("wf.png", RD_PLOT_PNG);
}
END_TEST

START_TEST(test_spectrum_poincare_bifurcation)
{
    FILE *fp = csv_open("sp.csv");
    fprintf(fp, "frequency[rad/s],order,amplitude[m]\n");
    for (int i = -100; i <= 100; i++) {
        double f = 10.0 * i;
        double a = 1e-9 + 1e-4 * exp(-pow((f - 500) / 20, 2)) + 1e-6 * exp(-pow((f + 500) / 20, 2));
        fprintf(fp, "%.17g,%.17g,%.17g\n", f, f / 500, a);
    }
    fclose(fp);
    plot_inferred("sp", "spectrum");
    /* the band holding the energy: the lines above 1e-3 of the top on the 10 rad/s grid
     * end at -530 (1e-6 exp(-1.5^2) of the backward line) and 550 (1e-4 exp(-2.5^2)), plus
     * 10 %: [-583, 605]; the rest of +-1000 rad/s is left out */
    ck_assert(g_panels[0].x_given);
    ck_assert_msg(fabs(g_panels[0].xlo + 583) < 1 && fabs(g_panels[0].xhi - 605) < 1,
                  "spectrum band [%g, %g]", g_panels[0].xlo, g_panels[0].xhi);
    fp = csv_open("pc.csv");
    fprintf(fp, "rev,disc.x[m],disc.y[m]\n");
    for (int k = 0; k < 200; k++)
        fprintf(fp, "%d,%.17g,%.17g\n", k, 1e-4 * cos(0.618 * two_pi * k),
                1e-4 * sin(0.618 * two_pi * k));
    fclose(fp);
    plot_inferred("pc", "poincare");
    fp = csv_open("bif.csv");
    fprintf(fp, "speed[rad/s],rev,disc.x[m],disc.y[m]\n");
    for (int s = 0; s < 40; s++)
        for (int k = 0; k < (s < 20 ? 1 : 30); k++)
            fprintf(fp, "%d,%d,%.17g,%.17g\n", 300 + 10 * s, k, 1e-5 * s * cos(2.1 * k),
                    1e-5 * s * sin(2.1 * k));
    fclose(fp);
    plot_inferred("bif", "bifurcation");
}
END_TEST

START_TEST(test_sweep_envelope_parameter_sweep)
{
    FILE *fp = csv_open("sw.csv");
    fprintf(fp, "speed[rad/s],amplitude[m],class,mrd_l.fx.peak[N]\n");
    for (int s = 0; s <= 60; s++) {
        double w = 200 + 10 * s, a = 1e-4 / sqrt(pow(1 - pow(w / 520, 2), 2) + 0.01);
        fprintf(fp, "%.17g,%.17g,%s,%.17g\n", w, a,
                s > 30 && s < 40 ? "quasi-periodic" : "period-1", a * 1e5);
    }
    fclose(fp);
    plot_inferred("sw", "sweep");
    fp = csv_open("env.csv");
    fprintf(fp, "speed[rad/s],amplitude[m]\n");
    for (int s = 0; s <= 300; s++)
        fprintf(fp, "%.17g,%.17g\n", 2.0 * s, 1e-4 / (1 + pow((2.0 * s - 300) / 30, 2)));
    fclose(fp);
    plot_inferred("env", "envelope");
    fp = csv_open("ps.csv");
    fprintf(fp, "current[A],peak_speed[rad/s],peak_amplitude[m],class\n");
    for (int k = 0; k <= 10; k++)
        fprintf(fp, "%.17g,%.17g,%.17g,period-1\n", 0.1 * k, 520 + 8.0 * k, 3e-4 - 2e-5 * k);
    fclose(fp);
    plot_inferred("ps", "parameter_sweep");
    /* every numeric column of a parameter sweep over a sweep (the layout of the paper's
     * fig12.csv): 8 numeric results, two text columns; peak speed and amplitude first */
    fp = csv_open("ps8.csv");
    fprintf(fp, "I[A],points,peak_speed[rad/s],peak_amplitude[m],class,dominant_1_frequency[rad/s],"
                "dominant_1_order,dominant_1_amplitude[m],peak_run_amplitude[m],brg_l.fx.peak[N],"
                "status\n");
    for (int k = 0; k <= 6; k++)
        fprintf(fp, "%.17g,5,%.17g,%.17g,period-1,%.17g,1,%.17g,%.17g,%.17g,ok\n", 0.1 * k,
                480 + 20.0 * k, 1.1e-3 - 8e-5 * k, 482 + 20.0 * k, 1.0e-3 - 8e-5 * k,
                1.1e-3 - 7e-5 * k, 300.0 - 10 * k);
    fclose(fp);
    plot_inferred("ps8", "parameter_sweep");
    ck_assert_int_eq(g_npanels, 8);
    size_t nseries = 0;
    for (int k = 0; k < g_npanels; k++)
        nseries += g_panels[k].ns;
    ck_assert_uint_eq(nseries, 8);
    ck_assert_str_eq(g_panels[0].ylabel, "peak_speed [rad/s]");
    ck_assert_str_eq(g_panels[1].ylabel, "peak_amplitude [mm]");
    ck_assert_str_eq(g_panels[7].ylabel, "brg_l.fx.peak [N]");
    ck_assert_str_eq(g_panels[0].xlabel, "I [A]");
    assert_figure("ps8_2.png", RD_PLOT_PNG); /* 2 x 3 panels a page */
}
END_TEST

START_TEST(test_modal_campbell_modes)
{
    FILE *fp = csv_open("cb.csv");
    fprintf(fp, "speed[rad/s],track,frequency[rad/s],whirl\n");
    for (int s = 0; s <= 20; s++)
        for (int tr = 1; tr <= 4; tr++) {
            double w = 50.0 * s, f0 = 300.0 * tr;
            double f = tr % 2 ? f0 + 0.2 * w : f0 - 0.1 * w;
            fprintf(fp, "%.17g,%d,%.17g,%s\n", w, tr, f, tr % 2 ? "forward" : "backward");
        }
    fclose(fp);
    plot_inferred("cb", "campbell");
    /* tracks named by mode (whirl, rank by frequency at rest), not "track N" */
    ck_assert_msg(strstr(g_panels[0].labels, "|1st forward|2nd backward|2nd forward|") == NULL &&
                      strstr(g_panels[0].labels, "|1st forward|1st backward|2nd forward|2nd "
                                                 "backward|"),
                  "Campbell legend: %s", g_panels[0].labels);
    fp = csv_open("md.csv");
    fprintf(fp, "speed[rad/s],mode,frequency[rad/s],damping_ratio,log_dec,whirl\n");
    for (int s = 0; s <= 20; s++)
        for (int m = 1; m <= 3; m++)
            fprintf(fp, "%d,%d,%.17g,%.17g,%.17g,forward\n", 50 * s, m, 300.0 * m + 2.0 * s,
                    0.01 * m, two_pi * 0.01 * m);
    fclose(fp);
    plot_inferred("md", "modal");
    fp = csv_open("ms.csv");
    fprintf(fp, "speed[rad/s],mode,node,z[m],x_re,x_im,y_re,y_im\n");
    for (int s = 0; s < 2; s++)
        for (int m = 1; m <= 3; m++)
            for (int n = 0; n <= 10; n++) {
                double z = 0.06 * n, u = sin(m * 3.14159265358979 * z / 0.6);
                fprintf(fp, "%d,%d,n%d,%.17g,%.17g,0,0,%.17g\n", 100 * s, m, n, z, u, u);
            }
    fclose(fp);
    plot_inferred("ms", "modes");
}
END_TEST

/* The Campbell diagram of a modal run (NAME_campbell.csv with the tracks'
 * log_dec, NAME_peaks.csv with forward and backward critical speeds): the
 * critical-speed markers are tagged with their number and the refined speed
 * of the peaks file, and BASE_logdec colours every eigenvalue by its log
 * decrement over a colour bar spanning them all. */
START_TEST(test_campbell_logdec_criticals)
{
    FILE *fp = csv_open("cl_campbell.csv");
    fprintf(fp, "speed[rad/s],track,frequency[rad/s],whirl,log_dec\n");
    for (int s = 0; s <= 20; s++)
        for (int tr = 1; tr <= 2; tr++) {
            double w = 50.0 * s, f = tr == 1 ? 400 + 0.2 * w : 400 - 0.1 * w;
            fprintf(fp, "%.17g,%d,%.17g,%s,%.17g\n", w, tr, f, tr == 1 ? "forward" : "backward",
                    0.05 + 0.01 * s * tr);
        }
    fclose(fp);
    /* f = w on track 1 at w = 500, on track 2 at 400/1.1 = 363.6; refined values */
    fp = csv_open("cl_peaks.csv");
    fprintf(fp, "speed[rad/s],critical,track,whirl\n500.3,1,1,forward\n363.5,1,2,backward\n");
    fclose(fp);
    plot_inferred("cl_campbell", "campbell");
    assert_figure("cl_campbell_logdec.png", RD_PLOT_PNG);
    ck_assert_int_eq(g_npanels, 2);
    for (int k = 0; k < 2; k++) {
        const panel_rec *r = &g_panels[k];
        ck_assert_msg(strstr(r->labels, "|forward critical speeds (refined)|backward critical "
                                        "speeds (refined)|"),
                      "legend %s", r->labels);
        /* the refined speeds tagged, numbered as critical_speed_K / _backward_K */
        ck_assert_msg(strcmp(r->tags, "|1: 500.3 rad/s|B1: 363.5 rad/s") == 0, "tags %s", r->tags);
    }
    ck_assert_str_eq(g_panels[0].clabel, "");
    ck_assert_str_eq(g_panels[1].clabel, "log decrement");
    ck_assert_msg(strstr(g_panels[1].title, "log decrement"), "title %s", g_panels[1].title);
    /* one legend entry per whirl, not per track, in the coloured figure */
    ck_assert_msg(strstr(g_panels[1].labels, "|forward whirl|backward whirl|1x|"), "legend %s",
                  g_panels[1].labels);
}
END_TEST

/* A single-DOF response 1e-4 r^2 / |1 - r^2 + 2 i zeta r| (r = w / 520 rad/s) on
 * the speeds w[n], in the unbalance CSV layout, the second signal 0.3 of the first. */
static void write_ub(const char *name, const double *w, int n, double z)
{
    FILE *fp = csv_open(name);
    fprintf(fp, "speed[rad/s],disc.x.amplitude[m],disc.x.phase[rad],brg_l.x.amplitude[m],"
                "brg_l.x.phase[rad]\n");
    for (int s = 0; s < n; s++) {
        double r = w[s] / 520;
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
    plot_inferred("ub", "unbalance");
    assert_figure("ub_polar.png", RD_PLOT_PNG);
    /* the amplitudes peak near 1e-3 m x Q: shown in one unit named by the quantity */
    ck_assert_msg(panel_with_ylabel("amplitude [mm]") || panel_with_ylabel("amplitude [µm]"),
                  "Bode y label: %s", g_panels[0].ylabel);
}
END_TEST

/* The polar plot across a resonance the grid does not resolve: zeta = 0.02 on
 * a 40 rad/s grid turns the lag by 76 deg between 480 and 520 rad/s. Alone,
 * the CSV's line is broken there (no drawn segment turns by more than 30 deg
 * about the origin); with NAME_curve.csv (the analysis's refined curve, here
 * the same response on a 1 rad/s grid) the line follows the curve. Equal axes
 * (one mm per unit on both, check_panel), every point inside the ranges, and
 * speed labels. */
START_TEST(test_unbalance_polar)
{
    double w[2000];
    for (int s = 0; s < 25; s++)
        w[s] = 40.0 * (s + 1);
    write_ub("ubp.csv", w, 25, 0.02);
    remove(out_path("ubp_curve.csv")); /* of an earlier run */
    rd_plot_opts o = quiet_opts();
    g_npanels = 0;
    ck_assert_int_eq(rd_plot_result(out_path("ubp.csv"), "unbalance", &o), RD_OK);
    assert_figure("ubp_polar.png", RD_PLOT_PNG);
    const panel_rec *p = &g_panels[g_npanels - 1];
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
    g_npanels = 0;
    ck_assert_int_eq(rd_plot_result(out_path("ubp.csv"), "unbalance", &o), RD_OK);
    p = &g_panels[g_npanels - 1];
    ck_assert_uint_eq(p->nline, 1000);
    ck_assert_uint_eq(p->ns, 5);
    ck_assert_msg(p->max_turn < two_pi / 12, "a chord turning by %g deg",
                  p->max_turn * 360 / two_pi);
    remove(out_path("ubp_curve.csv"));
}
END_TEST

START_TEST(test_mrd_midplane_field_yield)
{
    FILE *fp = csv_open("mrd.csv");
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
    plot_inferred("mrd", "mrd");
    fp = csv_open("mrd_midplane.csv");
    FILE *ff = csv_open("mrd_field.csv");
    FILE *fy = csv_open("mrd_yield_surface.csv");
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
    plot_inferred("mrd_midplane", "midplane");
    plot_inferred("mrd_field", "field");
    assert_figure("mrd_field_2.png", RD_PLOT_PNG); /* one map per current */
    plot_inferred("mrd_yield_surface", "yield_surface");
}
END_TEST

START_TEST(test_fit)
{
    FILE *fp = csv_open("fit_data.csv");
    fprintf(fp, "field[A/m],shear_rate[1/s],shear_stress[Pa],model[Pa],residual[Pa]\n");
    for (int h = 0; h < 3; h++)
        for (int k = 1; k <= 15; k++) {
            double g = 20.0 * k, tau = 1000.0 * (h + 1) + 0.5 * g, d = 30.0 * sin(k);
            fprintf(fp, "%d,%.17g,%.17g,%.17g,%.17g\n", 100000 * h, g, tau + d, tau, d);
        }
    fclose(fp);
    plot_inferred("fit_data", "fit");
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
    check_panel(ctx, l);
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
    FILE *fp = csv_open("cmp_data.csv");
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
    remove(out_path("cmp_data_curve.csv"));
    if (!curve)
        return;
    fp = csv_open("cmp_data_curve.csv");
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
    rd_plot_opts o = quiet_opts();
    o.on_panel = fit_hook;
    g_fpanels = 0;
    ck_assert_int_eq(rd_plot_result(out_path(csv), kind, &o), RD_OK);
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
    FILE *fp = csv_open("one_data.csv");
    fprintf(fp, "field[A/m],shear_rate[1/s],shear_stress[Pa],model[Pa],residual[Pa]\n");
    for (int h = 0; h < 2; h++)
        for (int k = 0; k < 15; k++) {
            double g = 1.0 + k, m = 5.0 * (h + 1) + 2.0 * sqrt(g);
            fprintf(fp, "%d,%.17g,%.17g,%.17g,%.17g\n", 34000 * h, g, m + 0.1, m, -0.1);
        }
    fclose(fp);
    fp = csv_open("one_data_curve.csv");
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
    rd_plot_opts o = quiet_opts();
    o.format = RD_PLOT_SVG;
    o.length_unit = "um";
    o.speed_unit = "rpm";
    o.out_dir = OUT "/svgdir";
    ck_assert_int_eq(rd_plot_result(out_path("fmt.csv"), "transient", &o), RD_OK);
    assert_figure("svgdir/fmt.svg", RD_PLOT_SVG);
    o.format = RD_PLOT_PDF;
    o.out_dir = NULL;
    ck_assert_int_eq(rd_plot_result(out_path("fmt.csv"), NULL, &o), RD_OK);
    assert_figure("fmt.pdf", RD_PLOT_PDF);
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
    rd_plot_opts o = quiet_opts();
    o.format = (rd_plot_format)42;
    ck_assert_int_eq(rd_plot_result(out_path("bad.csv"), NULL, &o), RD_EINVAL);
    o = quiet_opts();
    o.length_unit = "inch";
    ck_assert_int_eq(rd_plot_result(out_path("bad.csv"), NULL, &o), RD_EINVAL);
    ck_assert_int_eq(file_size(out_path("bad.png")), -1);
    ck_assert_int_eq(rd_plot_result(out_path("bad.csv"), "no_such_kind", NULL), RD_EINVAL);
    ck_assert_int_eq(rd_plot_result(out_path("bad.csv"), "campbell", &o), RD_EINVAL);
}
END_TEST

START_TEST(test_bad_csv)
{
    rd_plot_opts o = quiet_opts();
    FILE *fp = csv_open("junk.csv");
    fprintf(fp, "alpha,beta\n1,2\n");
    fclose(fp);
    ck_assert_int_eq(rd_plot_result(out_path("junk.csv"), NULL, &o), RD_EINVAL);
    fp = csv_open("text.csv");
    fprintf(fp, "time[s],disc.x[m]\n0,1\nzero,2\n");
    fclose(fp);
    ck_assert_int_eq(rd_plot_result(out_path("text.csv"), NULL, &o), RD_EINVAL);
    fp = csv_open("empty.csv");
    fprintf(fp, "time[s],disc.x[m]\n");
    fclose(fp);
    ck_assert_int_eq(rd_plot_result(out_path("empty.csv"), NULL, &o), RD_EINVAL);
    ck_assert_int_ne(rd_plot_result(out_path("missing.csv"), NULL, &o), RD_OK);
}
END_TEST

START_TEST(test_nan_values_and_no_tmp_left)
{
    FILE *fp = csv_open("gap.csv");
    fprintf(fp, "time[s],disc.x[m],disc.y[m]\n");
    for (int i = 0; i < 100; i++)
        fprintf(fp, "%d,%s,%g\n", i, i % 10 == 3 ? "nan" : "1e-4", 1e-5 * i);
    fclose(fp);
    rd_plot_opts o = quiet_opts();
    ck_assert_int_eq(rd_plot_result(out_path("gap.csv"), NULL, &o), RD_OK);
    assert_figure("gap.png", RD_PLOT_PNG);
    DIR *d = opendir(OUT);
    ck_assert_ptr_nonnull(d);
    for (struct dirent *e; (e = readdir(d));)
        ck_assert_msg(strstr(e->d_name, ".tmp") == NULL, "temporary left: %s", e->d_name);
    closedir(d);
}
END_TEST

START_TEST(test_blank_page_is_small)
{
    /* Justifies MIN_BYTES: a page with no panel at all is below it. */
    rd_plot_fig fig;
    ck_assert_int_eq(rd_plot_fig_open(&fig, out_path("white.png"), NULL, 1, 1), RD_OK);
    ck_assert_int_eq(rd_plot_fig_close(&fig), RD_OK);
    long sz = file_size(out_path("white.png"));
    ck_assert_int_gt(sz, 0);
    ck_assert_msg(sz < MIN_BYTES, "white page %ld bytes", sz);
    /* A panel without one finite point is reported, and its frame still drawn. */
    double x[1] = {NAN}, y[1] = {NAN};
    rd_plot_series s = {x, y, 1, NULL, RD_PLOT_LINE, 0};
    rd_plot_axes ax = {0};
    ck_assert_int_eq(rd_plot_fig_open(&fig, out_path("empty_panel.png"), NULL, 1, 1), RD_OK);
    ck_assert_int_eq(rd_plot_fig_panel(&fig, &ax, &s, 1), RD_EINVAL);
    ck_assert_int_eq(rd_plot_fig_close(&fig), RD_OK);
    assert_signature(out_path("empty_panel.png"), RD_PLOT_PNG);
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
    ck_assert_int_eq(rd_plot_lines(out_path("lines.png"), NULL, &ax, s, 2), RD_OK);
    assert_figure("lines.png", RD_PLOT_PNG);
    ck_assert_int_eq(rd_plot_scatter(out_path("scatter.png"), NULL, &ax, s, 1), RD_OK);
    assert_figure("scatter.png", RD_PLOT_PNG);
    ck_assert_int_eq(rd_plot_contour(out_path("contour.png"), NULL, &ax, gx, NX, gy, NY, z, "z"),
                     RD_OK);
    assert_figure("contour.png", RD_PLOT_PNG);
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
    rd_plot_opts o = quiet_opts();
    g_npanels = 0;
    ck_assert_int_eq(rd_plot_lines(out_path("legend.png"), &o, &ax, both, 2), RD_OK);
    ck_assert_int_eq(g_npanels, 1);
    ck_assert(g_panels[0].legend);
    ck_assert(g_panels[0].yhi > 100.0 * 1.1);
}
END_TEST

static int run_cmd(int n, const char **args)
{
    return rd_cmd_plot(n, (char **)args);
}

START_TEST(test_cmd_plot)
{
    write_transient("cmd.csv");
    const char *ok[] = {"plot", out_path("cmd.csv"), "--format", "svg", "--units=um", "-q"};
    ck_assert_int_eq(run_cmd(6, ok), 0);
    assert_figure("cmd.svg", RD_PLOT_SVG);
    const char *badfmt[] = {"plot", out_path("cmd.csv"), "--format", "gif"};
    ck_assert_int_eq(run_cmd(4, badfmt), 2);
    const char *missing[] = {"plot", out_path("nope.csv")};
    ck_assert_int_eq(run_cmd(2, missing), 2);
    const char *noval[] = {"plot", out_path("cmd.csv"), "-o"};
    ck_assert_int_eq(run_cmd(3, noval), 2);
    const char *unk[] = {"plot", "--bogus", out_path("cmd.csv")};
    ck_assert_int_eq(run_cmd(3, unk), 2);
    const char *none[] = {"plot"};
    ck_assert_int_eq(run_cmd(1, none), 2);
    const char *dir[] = {
        "plot", out_path("cmd.csv"), "-o", OUT "/cmd_dir", "--speed-units", "rpm", "--quiet"};
    ck_assert_int_eq(run_cmd(7, dir), 0);
    assert_figure("cmd_dir/cmd.png", RD_PLOT_PNG);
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
