/* rd_test_plot.c - the figure tests' shared checks (rd_test_plot.h). */
#define _POSIX_C_SOURCE 200809L
#include "support/rd_test_plot.h"

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "base/fileio.h"
#include "base/rd_status.h"
#include "cli/cli_out.h"
#include "plot/plot_impl.h"

char *rd_test_plot_path(const char *name)
{
    static char buf[8][512];
    static int k;
    k = (k + 1) % 8;
    snprintf(buf[k], sizeof(buf[k]), "%s/%s", rd_test_plot_dir, name);
    return buf[k];
}

FILE *rd_test_plot_csv(const char *name)
{
    ck_assert_int_eq(rd_mkdirs(rd_test_plot_dir, NULL), RD_OK);
    FILE *fp = fopen(rd_test_plot_path(name), "w");
    ck_assert_ptr_nonnull(fp);
    return fp;
}

long rd_test_file_size(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 ? (long)st.st_size : -1;
}

void rd_test_plot_signature(const char *path, rd_plot_format fmt)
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

void rd_test_plot_figure(const char *name, rd_plot_format fmt)
{
    const char *path = rd_test_plot_path(name);
    rd_test_plot_signature(path, fmt);
    long sz = rd_test_file_size(path);
    ck_assert_msg(sz > RD_TEST_MIN_BYTES, "%s: %ld bytes, expected > %d", path, sz,
                  RD_TEST_MIN_BYTES);
}

/* ---- what every panel must satisfy, from its layout ---------------- */

const char *rd_test_plot_dir = RD_TEST_PLOT_OUT;
rd_test_panel rd_test_panels[RD_TEST_MAX_PANELS];
int rd_test_npanels;

/* A label names its quantity (not just "[mm]"), and a unit when it has one:
 * "[...]" ends it, or it is one of the dimensionless quantities of the files
 * below. No PLplot exponent multiplier can appear: tick labels are ours. */
bool rd_test_plot_label_ok(const char *l)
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

/* A contour panel: the ranges span the grid (no margin: the map fills the
 * frame) and its colour levels every finite value; the colour bar names a
 * quantity with its unit. */
static void check_contour(const rd_plot_layout *l)
{
    ck_assert_msg(l->gnx >= 2 && l->gny >= 2, "'%s': a %zu x %zu grid", l->title, l->gnx, l->gny);
    ck_assert_msg(rd_test_plot_label_ok(l->zlabel), "colour bar label '%s'", l->zlabel);
    double tol = 1e-12 * (fabs(l->xhi) + fabs(l->xlo) + fabs(l->yhi) + fabs(l->ylo));
    for (size_t i = 0; i < l->gnx; i++)
        ck_assert_msg(l->gx[i] >= l->xlo - tol && l->gx[i] <= l->xhi + tol,
                      "'%s': grid x %g outside [%g, %g]", l->title, l->gx[i], l->xlo, l->xhi);
    for (size_t j = 0; j < l->gny; j++)
        ck_assert_msg(l->gy[j] >= l->ylo - tol && l->gy[j] <= l->yhi + tol,
                      "'%s': grid y %g outside [%g, %g]", l->title, l->gy[j], l->ylo, l->yhi);
    ck_assert_msg(l->gx[0] <= l->xlo + tol && l->gx[l->gnx - 1] >= l->xhi - tol &&
                      l->gy[0] <= l->ylo + tol && l->gy[l->gny - 1] >= l->yhi - tol,
                  "'%s': [%g, %g] x [%g, %g] wider than the grid", l->title, l->xlo, l->xhi, l->ylo,
                  l->yhi);
    for (size_t k = 0; k < l->gnx * l->gny; k++)
        ck_assert_msg(!isfinite(l->gz[k]) || (l->gz[k] >= l->clo && l->gz[k] <= l->chi),
                      "'%s': value %g outside the colour levels [%g, %g]", l->title, l->gz[k],
                      l->clo, l->chi);
}

void rd_test_plot_check(void *ctx, const rd_plot_layout *l)
{
    (void)ctx;
    if (l->gz)
        check_contour(l);
    ck_assert_msg(rd_test_plot_label_ok(l->xlabel), "x label '%s' names no quantity or unit",
                  l->xlabel);
    ck_assert_msg(rd_test_plot_label_ok(l->ylabel), "y label '%s' names no quantity or unit",
                  l->ylabel);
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
        ck_assert_msg(ex->clabel && rd_test_plot_label_ok(ex->clabel), "colour bar label '%s'",
                      ex && ex->clabel ? ex->clabel : "(none)");
    if (rd_test_npanels < RD_TEST_MAX_PANELS) {
        rd_test_panel *r = &rd_test_panels[rd_test_npanels++];
        snprintf(r->clabel, sizeof(r->clabel), "%s",
                 l->gz            ? l->zlabel
                 : ex && ex->cval ? ex->clabel
                                  : "");
        r->contour = l->gz != NULL;
        r->clo = l->clo;
        r->chi = l->chi;
        r->gnx = l->gnx;
        r->gny = l->gny;
        r->lx0 = l->lx0;
        r->lx1 = l->lx1;
        r->ly0 = l->ly0;
        r->ly1 = l->ly1;
        r->ypoints = 0;
        for (size_t i = 0; l->ns && i < l->s[0].n; i++)
            r->ypoints += isfinite(l->s[0].y[i]) ? l->s[0].y[i] : 0;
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
const rd_test_panel *rd_test_panel_with_ylabel(const char *ylabel)
{
    for (int k = 0; k < rd_test_npanels; k++)
        if (strcmp(rd_test_panels[k].ylabel, ylabel) == 0)
            return &rd_test_panels[k];
    return NULL;
}

rd_plot_opts rd_test_plot_opts(void)
{
    rd_plot_opts o;
    rd_plot_opts_default(&o);
    o.quiet = true;
    o.sink = rd_cli_sink(); /* errors in the test log */
    o.on_panel = rd_test_plot_check;
    o.title = "Test rotor";
    return o;
}

void rd_test_plot_infers(const char *name, const char *kind)
{
    char csv[128];
    snprintf(csv, sizeof(csv), "%s.csv", name);
    rd_plot_table t;
    ck_assert_int_eq(rd_plot_table_read(&t, rd_test_plot_path(csv), NULL), RD_OK);
    const char *names[32];
    for (size_t k = 0; k < t.ncol && k < 32; k++)
        names[k] = t.col[k].name;
    const char *got = rd_plot_infer_kind(names, t.ncol);
    rd_plot_table_free(&t);
    ck_assert_msg(got && strcmp(got, kind) == 0, "%s: inferred %s, expected %s", name,
                  got ? got : "(none)", kind);
}

/* Plot name.csv with the inferred kind, after checking the inference. */
void rd_test_plot_inferred(const char *name, const char *kind)
{
    char csv[128];
    snprintf(csv, sizeof(csv), "%s.csv", name);
    rd_test_plot_infers(name, kind);
    rd_plot_opts o = rd_test_plot_opts();
    rd_test_npanels = 0;
    ck_assert_int_eq(rd_plot_result(rd_test_plot_path(csv), NULL, &o), RD_OK);
    ck_assert_msg(rd_test_npanels > 0, "%s: no panel drawn", name);
    /* the netlist title heads the figure */
    ck_assert_msg(rd_test_npanels == 0 || strncmp(rd_test_panels[0].title, "Test rotor", 10) == 0,
                  "%s: title '%s'", name, rd_test_panels[0].title);
    char png[128];
    snprintf(png, sizeof(png), "%s.png", name);
    rd_test_plot_figure(png, RD_PLOT_PNG);
}
