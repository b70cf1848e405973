/* test_draw.c - the rotor drawing (`rotordyn draw`, plot kind `rotor`,
 * model/geometry.h, analyses/rotor_draw.h) against the netlist it is drawn
 * from: tests/data/draw_rotor.yaml, two shafts chained through a shared net,
 * stepped, hollow and tapered sections, a disc to scale and one given by its mass, a
 * bearing on a ring mass and a squirrel cage, a damper and a spring.
 *
 * The expected geometry is written out below from the netlist's numbers (not
 * read back from the code under test); each drawn rectangle's edges, mapped
 * to pixels through the panel's frame (rd_plot_layout px0..py1), must lie
 * within one pixel of the netlist's value mapped the same way, and the axes
 * must have one scale (equal axes: a drawing to scale).
 */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "analyses/rotor_draw.h"
#include "base/rd_status.h"
#include "cli/cli.h"
#include "cli/cli_out.h"
#include "model/geometry.h"
#include "support/rd_test.h"

#define NETLIST RD_SOURCE_DIR "/tests/data/draw_rotor.yaml"
#define OUT RD_BINARY_DIR "/tests/draw_out"

/* ---- the netlist's geometry [m] ---- */
typedef struct sec {
    double z0, z1, d, di, d_b; /* d_b: the outer diameter at z1 */
} sec;
static const sec g_sec[] = {{0.0, 0.1, 0.040, 0.0, 0.040},
                            {0.1, 0.3, 0.060, 0.020, 0.060},
                            {0.3, 0.4, 0.040, 0.0, 0.030}, /* tapered */
                            /* sb starts at sa.n3 = 0.4 m: two 0.2 m elements */
                            {0.4, 0.6, 0.030, 0.0, 0.030},
                            {0.6, 0.8, 0.030, 0.0, 0.030}};
#define NSEC 5
static const double g_node_z[] = {0.0, 0.1, 0.3, 0.4, 0.6, 0.8};
#define NNODE 6
/* the wheel: 250 mm x 40 mm at sa.n2 (z = 0.3 m) */
static const double g_wheel[3] = {0.3, 0.250, 0.040};

/* ---- what the panel drew ---- */
#define MAXR 64
#define MAXS 64
typedef struct drawn {
    int npanels;
    char xlabel[128], ylabel[128];
    double xlo, xhi, ylo, yhi, px0, px1, py0, py1;
    bool equal, clear;
    size_t nr, ns, nt;
    rd_plot_rect r[MAXR];
    char rwhat[MAXR][64];
    char swhat[MAXS][64];
    double sxmin[MAXS], sxmax[MAXS];
    double tx[MAXS];
    char ttext[MAXS][16];
} drawn;

static drawn g;

static void on_panel(void *ctx, const rd_plot_layout *l)
{
    (void)ctx;
    g.npanels++;
    snprintf(g.xlabel, sizeof(g.xlabel), "%s", l->xlabel);
    snprintf(g.ylabel, sizeof(g.ylabel), "%s", l->ylabel);
    g.xlo = l->xlo, g.xhi = l->xhi, g.ylo = l->ylo, g.yhi = l->yhi;
    g.px0 = l->px0, g.px1 = l->px1, g.py0 = l->py0, g.py1 = l->py1;
    g.equal = l->equal;
    g.clear = rd_plot_layout_clear(l);
    const rd_plot_extra *ex = l->extra;
    ck_assert_ptr_nonnull(ex);
    for (size_t k = 0; k < ex->nrects && g.nr < MAXR; k++, g.nr++) {
        g.r[g.nr] = ex->rects[k];
        snprintf(g.rwhat[g.nr], 64, "%s", ex->rects[k].what ? ex->rects[k].what : "");
    }
    for (size_t k = 0; k < l->ns && g.ns < MAXS; k++, g.ns++) {
        snprintf(g.swhat[g.ns], 64, "%s", ex->what && ex->what[k] ? ex->what[k] : "");
        g.sxmin[g.ns] = INFINITY;
        g.sxmax[g.ns] = -INFINITY;
        for (size_t i = 0; i < l->s[k].n; i++)
            if (isfinite(l->s[k].x[i])) {
                g.sxmin[g.ns] = fmin(g.sxmin[g.ns], l->s[k].x[i]);
                g.sxmax[g.ns] = fmax(g.sxmax[g.ns], l->s[k].x[i]);
            }
        /* every point inside the ranges */
        for (size_t i = 0; i < l->s[k].n; i++)
            if (isfinite(l->s[k].x[i]) && isfinite(l->s[k].y[i]))
                ck_assert_msg(l->s[k].x[i] >= l->xlo && l->s[k].x[i] <= l->xhi &&
                                  l->s[k].y[i] >= l->ylo && l->s[k].y[i] <= l->yhi,
                              "point (%g, %g) outside the ranges", l->s[k].x[i], l->s[k].y[i]);
    }
    for (size_t k = 0; k < ex->ntexts && g.nt < MAXS; k++, g.nt++) {
        g.tx[g.nt] = ex->texts[k].x;
        snprintf(g.ttext[g.nt], 16, "%s", ex->texts[k].text);
    }
}

/* Pixel column / row of a drawn value (display units). */
static double pxx(double x)
{
    return g.px0 + (x - g.xlo) / (g.xhi - g.xlo) * (g.px1 - g.px0);
}

static double pxy(double y)
{
    return g.py0 + (y - g.ylo) / (g.yhi - g.ylo) * (g.py1 - g.py0);
}

/* The display factor from SI named by the x label's unit. */
static double label_scale(const char *label)
{
    if (strstr(label, "[mm]"))
        return 1e3;
    if (strstr(label, "[um]") || strstr(label, "[\u00b5m]"))
        return 1e6;
    ck_assert_msg(strstr(label, "[m]") != NULL, "no length unit in '%s'", label);
    return 1.0;
}

static void assert_px(double got, double want_si, double k, bool is_x, const char *what)
{
    double pg = is_x ? pxx(got) : pxy(got), pw = is_x ? pxx(want_si * k) : pxy(want_si * k);
    ck_assert_msg(fabs(pg - pw) <= 1.0, "%s: drawn at pixel %.2f, the netlist's value at %.2f",
                  what, pg, pw);
    /* and the drawn coordinate itself is the netlist's (the CSV keeps 10 digits) */
    ck_assert_msg(fabs(got - want_si * k) <= 1e-9 * k, "%s: drawn at %.12g, the netlist says %.12g",
                  what, got, want_si * k);
}

static size_t count_prefix(char (*what)[64], size_t n, const char *prefix)
{
    size_t c = 0;
    for (size_t i = 0; i < n; i++)
        c += strncmp(what[i], prefix, strlen(prefix)) == 0;
    return c;
}

static void assert_png(const char *path)
{
    unsigned char h[24] = {0};
    FILE *fp = fopen(path, "rb");
    ck_assert_msg(fp != NULL, "no figure %s", path);
    size_t n = fread(h, 1, sizeof(h), fp);
    fseek(fp, 0, SEEK_END);
    long size = ftell(fp);
    fclose(fp);
    ck_assert_uint_eq(n, 24);
    ck_assert_msg(memcmp(h, "\x89PNG\r\n\x1a\n", 8) == 0 && memcmp(h + 12, "IHDR", 4) == 0,
                  "%s is not a PNG", path);
    unsigned w = (unsigned)h[16] << 24 | (unsigned)h[17] << 16 | (unsigned)h[18] << 8 | h[19];
    unsigned hh = (unsigned)h[20] << 24 | (unsigned)h[21] << 16 | (unsigned)h[22] << 8 | h[23];
    ck_assert_uint_eq(w, 1000);
    ck_assert_uint_eq(hh, 750);
    ck_assert_msg(size > 8000, "%s: %ld bytes (a blank page is 3950)", path, size);
}

static void draw_netlist(const char *csv)
{
    rd_model *m = rd_test_model(NETLIST, NULL, 0);
    rd_plot_opts po;
    rd_plot_opts_default(&po);
    po.quiet = true;
    po.sink = rd_cli_sink();
    po.title = "Drawing test rotor";
    po.on_panel = on_panel;
    memset(&g, 0, sizeof(g));
    rd_sink sink = rd_cli_sink();
    ck_assert_int_eq(rd_rotor_draw(m, csv, &po, &sink), RD_OK);
    rd_model_free(&m);
}

/* The model layer's geometry: chained shafts, levels of the support nets. */
START_TEST(test_geometry_layout)
{
    rd_model *m = rd_test_model(NETLIST, NULL, 0);
    rd_rotor_geom geo;
    ck_assert_int_eq(rd_model_geometry(m, &geo), RD_OK);
    ck_assert_uint_eq(geo.unplaced, 0);
    size_t nsec = 0;
    for (size_t i = 0; i < geo.nitem; i++) {
        const rd_geom_item *it = &geo.item[i];
        if (it->kind == RD_SHAPE_SECTION) {
            ck_assert_uint_lt(nsec, NSEC);
            ck_assert_double_eq_tol(it->z0, g_sec[nsec].z0, 1e-12);
            ck_assert_double_eq_tol(it->z1, g_sec[nsec].z1, 1e-12);
            ck_assert_double_eq_tol(it->d_outer, g_sec[nsec].d, 1e-12);
            ck_assert_double_eq_tol(it->d_inner, g_sec[nsec].di, 1e-12);
            ck_assert_double_eq_tol(it->d_outer_b, g_sec[nsec].d_b, 1e-12);
            nsec++;
        } else if (strcmp(it->block, "cage") == 0) {
            /* the cage hangs from the bearing's outer ring: level 1 to ground */
            ck_assert_int_eq(it->level, 1);
            ck_assert_int_eq(it->level_b, RD_GEOM_GROUND);
            ck_assert_double_eq_tol(it->z0, 0.0, 1e-12);
        } else if (strcmp(it->block, "brg") == 0) {
            ck_assert_int_eq(it->level, 0);
            ck_assert_int_eq(it->level_b, 1);
        } else if (strcmp(it->block, "dmp") == 0) {
            ck_assert_double_eq_tol(it->z0, 0.8, 1e-12);
            ck_assert_int_eq(it->level_b, RD_GEOM_GROUND);
        } else if (strcmp(it->block, "lump") == 0) {
            ck_assert(isnan(it->d_outer)); /* given by its mass: no size */
            ck_assert_double_eq_tol(it->z0, 0.6, 1e-12);
        }
    }
    ck_assert_uint_eq(nsec, NSEC);
    ck_assert_uint_eq(geo.nnode, NNODE);
    for (size_t k = 0; k < NNODE; k++) {
        ck_assert_double_eq_tol(geo.node[k].z, g_node_z[k], 1e-12);
        ck_assert_int_eq(geo.node[k].index, (int)k);
    }
    rd_rotor_geom_free(&geo);
    rd_model_free(&m);
}
END_TEST

/* The figure: every section, the bore, the wheel within a pixel of the
 * netlist's values, one scale on both axes, the supports at their nodes,
 * node numbers, labels with units, the legend off the drawing. */
START_TEST(test_drawing_matches_netlist)
{
    ck_assert_int_eq(mkdir(OUT, 0755) == 0 || access(OUT, F_OK) == 0, 1);
    draw_netlist(OUT "/rotor.csv");
    assert_png(OUT "/rotor.png");
    ck_assert_int_eq(g.npanels, 1);
    ck_assert(g.equal);
    ck_assert_msg(g.clear, "the legend covers the drawing");
    ck_assert_msg(strncmp(g.xlabel, "axial position z [", 18) == 0, "x label %s", g.xlabel);
    ck_assert_msg(strncmp(g.ylabel, "radius [", 8) == 0, "y label %s", g.ylabel);
    ck_assert_str_eq(strrchr(g.xlabel, '['), strrchr(g.ylabel, '['));
    double k = label_scale(g.xlabel);
    /* to scale: pixels per unit the same on both axes (0.2 %: a pixel in 500) */
    double sx = (g.px1 - g.px0) / (g.xhi - g.xlo), sy = (g.py0 - g.py1) / (g.yhi - g.ylo);
    ck_assert_msg(fabs(sx - sy) <= 2e-3 * sx, "scales %g and %g px per unit", sx, sy);
    /* sections: in ascending z, outer diameter to scale */
    size_t is = 0;
    for (size_t i = 0; i < g.nr; i++) {
        if (strncmp(g.rwhat[i], "section:", 8) != 0)
            continue;
        ck_assert_uint_lt(is, NSEC);
        const sec *e = &g_sec[is++];
        assert_px(g.r[i].x0, e->z0, k, true, "section start");
        assert_px(g.r[i].x1, e->z1, k, true, "section end");
        assert_px(g.r[i].y1, 0.5 * e->d, k, false, "section top");
        assert_px(g.r[i].y0, -0.5 * e->d, k, false, "section bottom");
        assert_px(g.r[i].y1b, 0.5 * e->d_b, k, false, "section top at its right end");
        assert_px(g.r[i].y0b, -0.5 * e->d_b, k, false, "section bottom at its right end");
    }
    ck_assert_uint_eq(is, NSEC);
    ck_assert_uint_eq(count_prefix(g.rwhat, g.nr, "bore"), 1);
    for (size_t i = 0; i < g.nr; i++)
        if (strcmp(g.rwhat[i], "bore") == 0) {
            assert_px(g.r[i].y1, 0.5 * g_sec[1].di, k, false, "bore top");
            assert_px(g.r[i].x0, g_sec[1].z0, k, true, "bore start");
        }
    /* discs: the wheel to scale, the lump (mass only) drawn at its node */
    ck_assert_uint_eq(count_prefix(g.rwhat, g.nr, "disc:"), 2);
    for (size_t i = 0; i < g.nr; i++)
        if (strcmp(g.rwhat[i], "disc:wheel") == 0) {
            assert_px(g.r[i].x0, g_wheel[0] - 0.5 * g_wheel[2], k, true, "wheel face");
            assert_px(g.r[i].x1, g_wheel[0] + 0.5 * g_wheel[2], k, true, "wheel face");
            assert_px(g.r[i].y1, 0.5 * g_wheel[1], k, false, "wheel rim");
        } else if (strcmp(g.rwhat[i], "disc:lump") == 0) {
            assert_px(0.5 * (g.r[i].x0 + g.r[i].x1), 0.6, k, true, "lump centre");
        }
    /* supports: one symbol each, drawn at (or beside) its node */
    static const struct {
        const char *what;
        double z;
    } sup[] = {{"bearing:brg", 0.0},
               {"spring:cage", 0.0},
               {"mass:ring", 0.0},
               {"damper:dmp", 0.8},
               {"spring:pin", 0.8}};
    ck_assert_uint_eq(count_prefix(g.swhat, g.ns, "bearing:"), 1);
    ck_assert_uint_eq(count_prefix(g.swhat, g.ns, "spring:"), 2);
    ck_assert_uint_eq(count_prefix(g.swhat, g.ns, "damper:"), 1);
    ck_assert_uint_eq(count_prefix(g.swhat, g.ns, "mass:"), 1);
    for (size_t j = 0; j < sizeof(sup) / sizeof(sup[0]); j++) {
        bool found = false;
        for (size_t i = 0; i < g.ns; i++)
            if (strcmp(g.swhat[i], sup[j].what) == 0) {
                found = true;
                double zk = sup[j].z * k;
                ck_assert_msg(g.sxmin[i] <= zk + 0.1 * k && g.sxmax[i] >= zk - 0.1 * k,
                              "%s drawn over [%g, %g], its node at %g", sup[j].what, g.sxmin[i],
                              g.sxmax[i], zk);
            }
        ck_assert_msg(found, "%s not drawn", sup[j].what);
    }
    /* node numbers 0..5 at the nodes */
    ck_assert_uint_eq(g.nt, NNODE);
    for (size_t i = 0; i < g.nt; i++) {
        char want[8];
        snprintf(want, sizeof(want), "%zu", i);
        ck_assert_str_eq(g.ttext[i], want);
        assert_px(g.tx[i], g_node_z[i], k, true, "node number");
    }
}
END_TEST

/* `rotordyn draw`: exit 0 with the figure and its CSV, which `rotordyn plot`
 * infers as a rotor; 2 for a bad option or a netlist with errors. */
START_TEST(test_cmd_draw)
{
    ck_assert_int_eq(mkdir(OUT, 0755) == 0 || access(OUT, F_OK) == 0, 1);
    char *ok[] = {"draw", NETLIST, "-o", OUT "/cmd.png", "-q", NULL};
    ck_assert_int_eq(rd_cmd_draw(5, ok), 0);
    assert_png(OUT "/cmd.png");
    char *text = rd_test_read_out(OUT, "", "cmd.csv");
    ck_assert_msg(
        strncmp(text,
                "z0[m],z1[m],d_outer[m],d_inner[m],d_outer_b[m],d_inner_b[m],level,level_b,"
                "node,kind,block\n",
                90) == 0,
        "header %.100s", text);
    free(text);
    char *badext[] = {"draw", NETLIST, "-o", OUT "/cmd.jpg", NULL};
    ck_assert_int_eq(rd_cmd_draw(4, badext), 2);
    char *badopt[] = {"draw", NETLIST, "--frobnicate", NULL};
    ck_assert_int_eq(rd_cmd_draw(3, badopt), 2);
    char *missing[] = {"draw", RD_SOURCE_DIR "/tests/netlists/unknown_type.yaml", "-o",
                       OUT "/bad.png", NULL};
    ck_assert_int_eq(rd_cmd_draw(4, missing), 2);
    ck_assert_int_eq(access(OUT "/bad.png", F_OK), -1);
}
END_TEST

/* Every report shows the rotor: a template without a placeholder for it gets
 * the figure after its first line. */
START_TEST(test_report_has_rotor)
{
    const char *dir = rd_test_write(OUT, "tmpl.md", "# A report\n\nno figure placeholders\n");
    (void)dir;
    const char *const args[] = {"run",      NETLIST,    "-q",           "-o",
                                OUT "/rep", "--report", OUT "/tmpl.md", NULL};
    pid_t pid = rd_test_spawn(NULL, OUT "/rep.out", OUT "/rep.err", args);
    ck_assert_int_eq(rd_test_wait(pid), 0);
    char *md = rd_test_read_out(OUT, "rep", "REPORT.md");
    ck_assert_msg(strstr(md, "# A report\n\n![The rotor") == md, "REPORT.md: %.200s", md);
    ck_assert_msg(strstr(md, "](rotor.png)"), "REPORT.md: %.200s", md);
    free(md);
    assert_png(OUT "/rep/rotor.png");
}
END_TEST

static Suite *draw_suite(void)
{
    Suite *s = suite_create("draw");
    TCase *tc = tcase_create("draw");
    tcase_add_test(tc, test_geometry_layout);
    tcase_add_test(tc, test_drawing_matches_netlist);
    tcase_add_test(tc, test_cmd_draw);
    tcase_add_test(tc, test_report_has_rotor);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    return rd_test_run(draw_suite(), CK_FORK_GETENV) ? EXIT_FAILURE : EXIT_SUCCESS;
}
