/* plot_rotor.c - the rotor drawing (kind `rotor`, `rotordyn draw`, the
 * geometry figure of every report) from a geometry CSV (netlist-schema §9):
 *     z0[m],z1[m],d_outer[m],d_inner[m],level,level_b,node,kind,block
 * one row per shape (kind section, disc, bearing, spring, damper, mrd, mass)
 * and per rotor node (kind node, its number in `node`).
 *
 * Shaft sections and discs are drawn to scale (equal axes: the axial
 * position and the radius in one length unit): a section as a filled tube
 * of its outer diameter with its bore, a disc as its rectangle (a disc given
 * by its mass, without a size, at a nominal size, dashed). Connecting
 * elements are symbols below the rotor between their two nodes: a node of
 * level k (k elements from the rotor) is drawn k rows below the largest
 * radius, ground below the last row with a hatch. Elements at one node sit
 * side by side, sharing a column when their rows do not overlap. Node
 * numbers are written above the shaft. The way ROSS and the classic rotor
 * sketches draw a rotor (Friswell et al., Dynamics of Rotating Machines,
 * Fig. 5.x) guided the symbols; the code is our own.
 */
#include "plot/plot_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"

#define SYM_PTS 96       /* points of one symbol's polyline (with NaN breaks) */
#define MAX_NODE_TEXT 40 /* node numbers written; more are thinned to every k-th */

enum { K_SECTION, K_DISC, K_BEARING, K_SPRING, K_DAMPER, K_MRD, K_MASS, K_NODE, K_COUNT };
static const char *const kind_name[K_COUNT] = {"section", "disc", "bearing", "spring",
                                               "damper",  "mrd",  "mass",    "node"};
static const char *const kind_legend[K_COUNT] = {
    "shaft sections",          "discs",        "bearings", "springs", "dampers",
    "MR squeeze-film dampers", "point masses", NULL};
/* palette colour of each kind's lines (plot.h: 1..9) */
static const int kind_color[K_COUNT] = {1, 9, 3, 4, 5, 2, 6, 9};

typedef struct rotor_item {
    int kind;
    double z0, z1, dout, din; /* display units; diameters at z0 */
    double dout_b, din_b;     /* diameters at z1 (a tapered section's differ) */
    int level, level_b;       /* rows; ground = the row below the last */
    const char *block;
    int node; /* a node's number */
    int col;  /* a symbol's column beside its node (0 = at it) */
    double x; /* the column's z */
} rotor_item;

typedef struct rotor_fig {
    rd_plot_series *s;
    const char **what;
    double **buf; /* x then y of each series (SYM_PTS each) */
    size_t ns, caps;
    rd_plot_rect *r;
    size_t nr, capr;
    rd_plot_text *t;
    char (*tbuf)[16];
    size_t nt;
    char (*wbuf)[RD_PLOT_NAME_MAX];
    bool legend_done[K_COUNT];
} rotor_fig;

typedef struct rotor_scale {
    double span, r0, row, col, pad; /* display units */
    int rows;                       /* levels drawn; ground = rows */
} rotor_scale;

static int kind_of(const char *text)
{
    for (int k = 0; k < K_COUNT; k++)
        if (strcmp(text, kind_name[k]) == 0)
            return k;
    return -1;
}

/* A new series of kind k for block `block` (its legend entry on the first). */
static rd_plot_series *ser_new(rotor_fig *f, int k, const char *block, rd_plot_style st)
{
    if (f->ns >= f->caps)
        return NULL;
    double *b = malloc(2 * SYM_PTS * sizeof(double));
    if (!b)
        return NULL;
    size_t i = f->ns++;
    f->buf[i] = b;
    snprintf(f->wbuf[i], RD_PLOT_NAME_MAX, "%s:%s", kind_name[k], block ? block : "");
    f->what[i] = f->wbuf[i];
    const char *label = f->legend_done[k] ? NULL : kind_legend[k];
    f->legend_done[k] = f->legend_done[k] || label;
    f->s[i] = (rd_plot_series){b, b + SYM_PTS, 0, label, st, kind_color[k]};
    return &f->s[i];
}

static void pt(rd_plot_series *s, double x, double y)
{
    if (s && s->n < SYM_PTS) {
        ((double *)s->x)[s->n] = x;
        ((double *)s->y)[s->n++] = y;
    }
}

static void gap(rd_plot_series *s)
{
    pt(s, NAN, NAN);
}

static void rect_add(rotor_fig *f, double x0, double x1, double y0, double y1, int color,
                     const char *what)
{
    if (f->nr < f->capr)
        f->r[f->nr++] = (rd_plot_rect){x0, x1, y0, y1, y0, y1, color, what};
}

/* A quadrilateral from [y0, y1] at x0 to [y0b, y1b] at x1 (a tapered tube). */
static void quad_add(rotor_fig *f, double x0, double x1, const double y[4], int color,
                     const char *what)
{
    if (f->nr < f->capr)
        f->r[f->nr++] = (rd_plot_rect){x0, x1, y[0], y[1], y[2], y[3], color, what};
}

static void box_line(rd_plot_series *s, double x0, double x1, double y0, double y1)
{
    pt(s, x0, y0);
    pt(s, x1, y0);
    pt(s, x1, y1);
    pt(s, x0, y1);
    pt(s, x0, y0);
    gap(s);
}

/* ---- the table --------------------------------------------------------- */

static int read_items(rd_plot_ctx *c, rotor_item **out, size_t *n, double *scale, const char **unit)
{
    const rd_plot_table *t = c->t;
    static const char *const names[] = {"z0", "z1", "d_outer", "d_inner", "level", "level_b"};
    int col[8], kc = rd_plot_col_find(t, "kind"), bc = rd_plot_col_find(t, "block");
    int nc = rd_plot_col_find(t, "node");
    bool ok = kc >= 0;
    for (int k = 0; k < 6; k++)
        ok = (col[k] = rd_plot_col_need(t, names[k])) >= 0 && ok;
    if (!ok) {
        rd_plot_table_msg(t, RD_SEV_ERROR,
                          "a rotor geometry needs the columns z0, z1, d_outer, "
                          "d_inner, level, level_b and kind");
        return RD_EINVAL;
    }
    /* the diameters at z1 (a tapered section); without them, those at z0 */
    col[6] = rd_plot_col_find(t, "d_outer_b");
    col[7] = rd_plot_col_find(t, "d_inner_b");
    for (int k = 6; k < 8; k++)
        col[k] = col[k] >= 0 && t->col[col[k]].v ? col[k] : col[k - 4];
    *scale = rd_plot_cols_scale(c, col, 3, unit);
    rotor_item *it = calloc(t->nrow + 1, sizeof(*it));
    if (!it)
        return RD_ENOMEM;
    size_t m = 0;
    for (size_t r = 0; r < t->nrow; r++) {
        int k = kind_of(rd_csv_cell(&t->csv, r, (size_t)kc));
        double v[8];
        for (int j = 0; j < 8; j++)
            v[j] = t->col[col[j]].v[r];
        if (k < 0 || !isfinite(v[0]) || !isfinite(v[1]))
            continue;
        it[m++] = (rotor_item){k,
                               v[0] * *scale,
                               v[1] * *scale,
                               v[2] * *scale,
                               isfinite(v[3]) ? v[3] * *scale : 0.0,
                               isfinite(v[6]) ? v[6] * *scale : v[2] * *scale,
                               isfinite(v[7]) ? v[7] * *scale : 0.0,
                               (int)v[4],
                               (int)v[5],
                               bc >= 0 ? rd_csv_cell(&t->csv, r, (size_t)bc) : "",
                               nc >= 0 && t->col[nc].v ? (int)t->col[nc].v[r] : 0,
                               0,
                               v[0] * *scale};
    }
    *out = it;
    *n = m;
    return RD_OK;
}

/* The outer radius of the shaft at z (the largest of the sections touching it). */
static double shaft_radius(const rotor_item *it, size_t n, double z, double eps)
{
    double r = 0.0;
    for (size_t i = 0; i < n; i++)
        if (it[i].kind == K_SECTION && it[i].z0 - eps <= z && z <= it[i].z1 + eps) {
            double len = it[i].z1 - it[i].z0;
            double t = len > 0 ? fmin(fmax((z - it[i].z0) / len, 0.0), 1.0) : 0.0;
            r = fmax(r, 0.5 * (it[i].dout + t * (it[i].dout_b - it[i].dout)));
        }
    return r;
}

static void find_scale(const rotor_item *it, size_t n, rotor_scale *sc)
{
    double lo = INFINITY, hi = -INFINITY, r0 = 0.0, dmax = 0.0;
    int rows = 0;
    for (size_t i = 0; i < n; i++) {
        lo = fmin(lo, it[i].z0);
        hi = fmax(hi, it[i].z1);
        if ((it[i].kind == K_SECTION || it[i].kind == K_DISC) && isfinite(it[i].dout))
            r0 = fmax(r0, 0.5 * it[i].dout);
        if (it[i].kind == K_SECTION) {
            dmax = fmax(dmax, fmax(it[i].dout, it[i].dout_b));
            r0 = fmax(r0, 0.5 * it[i].dout_b);
        }
        for (int j = 0; j < 2; j++) { /* a level beyond any model's depth is not a row */
            int l = j ? it[i].level_b : it[i].level;
            rows = l > rows && l < 1000 ? l : rows;
        }
    }
    sc->span = hi > lo ? hi - lo : fmax(fabs(hi), 1.0);
    sc->row = 0.12 * sc->span;
    sc->col = 0.06 * sc->span;
    sc->pad = 0.03 * sc->span;
    sc->rows = rows + 1;
    /* a disc given by its mass has no size: nominal, 4 shaft diameters tall */
    double dn = dmax > 0 ? 4.0 * dmax : 0.1 * sc->span;
    r0 = fmax(r0, 0.5 * dn);
    sc->r0 = r0 > 0 ? r0 : 0.05 * sc->span;
}

/* The y of row `level` at z: the shaft surface for the rotor, else rows below
 * the largest radius; ground (negative level) below the last row. */
static double row_y(const rotor_item *it, size_t n, const rotor_scale *sc, int level, double z)
{
    if (level == 0) {
        double r = shaft_radius(it, n, z, 1e-9 * sc->span);
        return -(r > 0 ? r : 0.0);
    }
    int k = level < 0 || level > sc->rows ? sc->rows : level;
    return -(sc->r0 + k * sc->row);
}

static int row_index(const rotor_scale *sc, int level)
{
    return level < 0 || level > sc->rows ? sc->rows : level;
}

/* ---- shapes -------------------------------------------------------------- */

static void draw_section(rotor_fig *f, const rotor_item *it)
{
    rd_plot_series *s = ser_new(f, K_SECTION, it->block, RD_PLOT_LINE);
    if (!s)
        return;
    double ro = 0.5 * it->dout, ri = 0.5 * it->din, rob = 0.5 * it->dout_b, rib = 0.5 * it->din_b;
    quad_add(f, it->z0, it->z1, (double[4]){-ro, ro, -rob, rob}, RD_PLOT_FILL_BLUE,
             f->what[f->ns - 1]);
    pt(s, it->z0, -ro);
    pt(s, it->z1, -rob);
    pt(s, it->z1, rob);
    pt(s, it->z0, ro);
    pt(s, it->z0, -ro);
    gap(s);
    if (ri > 0 || rib > 0) { /* the bore: white inside, its edges drawn */
        quad_add(f, it->z0, it->z1, (double[4]){-ri, ri, -rib, rib}, RD_PLOT_FILL_WHITE, "bore");
        pt(s, it->z0, ri);
        pt(s, it->z1, rib);
        gap(s);
        pt(s, it->z0, -ri);
        pt(s, it->z1, -rib);
    }
}

static void draw_disc(rotor_fig *f, const rotor_item *it, const rotor_scale *sc)
{
    bool nominal = !isfinite(it->dout);
    double zc = 0.5 * (it->z0 + it->z1);
    double hw = it->z1 > it->z0 ? 0.5 * (it->z1 - it->z0) : 0.015 * sc->span;
    double ro = nominal ? sc->r0 : 0.5 * it->dout, ri = nominal ? 0.0 : 0.5 * it->din;
    rd_plot_series *s = ser_new(f, K_DISC, it->block, nominal ? RD_PLOT_DASHED : RD_PLOT_LINE);
    const char *what = f->what[f->ns - 1];
    if (ri > 0) { /* a hollow disc: the shaft shows through its bore */
        rect_add(f, zc - hw, zc + hw, ri, ro, RD_PLOT_FILL_LIGHT, what);
        rect_add(f, zc - hw, zc + hw, -ro, -ri, RD_PLOT_FILL_LIGHT, what);
        box_line(s, zc - hw, zc + hw, ri, ro);
        box_line(s, zc - hw, zc + hw, -ro, -ri);
    } else {
        rect_add(f, zc - hw, zc + hw, -ro, ro, RD_PLOT_FILL_LIGHT, what);
        box_line(s, zc - hw, zc + hw, -ro, ro);
    }
}

/* A vertical symbol of kind k in column x from yt (top) to yb (bottom). */
static void draw_symbol(rotor_fig *f, rd_plot_series *s, int k, double x, double yt, double yb,
                        double hw)
{
    double d = yt - yb, ym = 0.5 * (yt + yb);
    if (k == K_SPRING) {
        pt(s, x, yt);
        pt(s, x, yt - 0.25 * d);
        for (int i = 1; i <= 6; i++)
            pt(s, x + (i % 2 ? hw : -hw), yt - 0.25 * d - 0.5 * d * (i - 0.5) / 6.0);
        pt(s, x, yb + 0.25 * d);
        pt(s, x, yb);
    } else if (k == K_DAMPER || k == K_MRD) {
        double top = ym + 0.12 * d, cup = ym - 0.12 * d;
        pt(s, x, yt);
        pt(s, x, top - 0.05 * d);
        gap(s);
        pt(s, x - 0.7 * hw, top - 0.05 * d);
        pt(s, x + 0.7 * hw, top - 0.05 * d);
        gap(s);
        pt(s, x - hw, top);
        pt(s, x - hw, cup);
        pt(s, x + hw, cup);
        pt(s, x + hw, top);
        gap(s);
        pt(s, x, cup);
        pt(s, x, yb);
        if (k == K_MRD) /* the MR fluid in the cup */
            rect_add(f, x - hw, x + hw, cup, top - 0.08 * d, 2, f->what[f->ns - 1]);
    } else { /* bearing: a housing with a ball */
        double h = fmin(0.4 * d, 2.4 * hw);
        pt(s, x, yt);
        pt(s, x, ym + 0.5 * h);
        gap(s);
        box_line(s, x - hw, x + hw, ym - 0.5 * h, ym + 0.5 * h);
        double rb = 0.45 * fmin(hw, 0.5 * h);
        for (int i = 0; i <= 24; i++)
            pt(s, x + rb * cos(6.283185307179586 * i / 24),
               ym + rb * sin(6.283185307179586 * i / 24));
        gap(s);
        pt(s, x, ym - 0.5 * h);
        pt(s, x, yb);
    }
}

/* The hatch of ground under column x at y. */
static void draw_ground(rd_plot_series *s, double x, double y, double hw)
{
    gap(s);
    pt(s, x - 1.3 * hw, y);
    pt(s, x + 1.3 * hw, y);
    for (int i = 0; i < 4; i++) {
        double x0 = x - 1.3 * hw + 0.85 * hw * i;
        gap(s);
        pt(s, x0 + 0.5 * hw, y);
        pt(s, x0, y - 0.5 * hw);
    }
}

static bool is_connector(int k)
{
    return k >= K_BEARING && k <= K_MRD;
}

/* The rows [top, bottom] an item spans. */
static void item_rows(const rotor_item *it, const rotor_scale *sc, int *top, int *bot)
{
    int a = row_index(sc, it->level), b = row_index(sc, it->level_b);
    *top = a < b ? a : b;
    *bot = a < b ? b : a;
}

/* Columns of the connectors at one z: the first of 0, +1, -1, +2, ... (in
 * columns either side of the node) taken by no earlier connector there whose
 * rows overlap. */
static void assign_columns(rotor_item *it, size_t n, const rotor_scale *sc)
{
    double eps = 1e-9 * sc->span;
    for (size_t i = 0; i < n; i++) {
        if (!is_connector(it[i].kind))
            continue;
        int top, bot;
        item_rows(&it[i], sc, &top, &bot);
        int off = 0;
        for (int tries = 0; tries < 64; tries++) {
            off = tries % 2 ? (tries + 1) / 2 : -(tries / 2);
            bool taken = false;
            for (size_t j = 0; j < i && !taken; j++) {
                int tj, bj;
                item_rows(&it[j], sc, &tj, &bj);
                taken = is_connector(it[j].kind) && fabs(it[j].z0 - it[i].z0) <= eps &&
                        it[j].col == off && bj > top && tj < bot;
            }
            if (!taken)
                break;
        }
        it[i].col = off;
        it[i].x = it[i].z0 + off * sc->col;
    }
}

static void draw_connector(rotor_fig *f, const rotor_item *all, size_t n, const rotor_item *it,
                           const rotor_scale *sc)
{
    int top, bot;
    item_rows(it, sc, &top, &bot);
    bool a_top = row_index(sc, it->level) == top;
    int lt = a_top ? it->level : it->level_b, lb = a_top ? it->level_b : it->level;
    double yt = row_y(all, n, sc, lt, it->z0), yb = row_y(all, n, sc, lb, it->z0);
    double hw = 0.36 * sc->col;
    rd_plot_series *s = ser_new(f, it->kind, it->block, RD_PLOT_LINE);
    if (!s)
        return;
    if (fabs(it->x - it->z0) > 0) { /* from the node to the column */
        pt(s, it->z0, yt);
        pt(s, it->x, yt);
    }
    draw_symbol(f, s, it->kind, it->x, yt, yb, hw);
    if (bot == sc->rows)
        draw_ground(s, it->x, yb, hw);
    else if (fabs(it->x - it->z0) > 0) {
        pt(s, it->x, yb);
        pt(s, it->z0, yb);
    }
}

static void draw_mass(rotor_fig *f, const rotor_item *all, size_t n, const rotor_item *it,
                      const rotor_scale *sc)
{
    double y = it->level == 0 ? 0.0 : row_y(all, n, sc, it->level, it->z0);
    double h = 0.25 * sc->col;
    rd_plot_series *s = ser_new(f, K_MASS, it->block, RD_PLOT_LINE);
    rect_add(f, it->z0 - h, it->z0 + h, y - h, y + h, 6, f->what[f->ns - 1]);
    box_line(s, it->z0 - h, it->z0 + h, y - h, y + h);
}

/* Node ticks above the shaft and their numbers (every k-th of many). */
static void draw_nodes(rotor_fig *f, const rotor_item *it, size_t n, const rotor_scale *sc)
{
    size_t nn = 0;
    for (size_t i = 0; i < n; i++)
        nn += it[i].kind == K_NODE;
    if (nn == 0)
        return;
    size_t every = (nn + MAX_NODE_TEXT - 1) / MAX_NODE_TEXT;
    rd_plot_series *s = ser_new(f, K_NODE, "nodes", RD_PLOT_LINE);
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        if (it[i].kind != K_NODE)
            continue;
        double r = shaft_radius(it, n, it[i].z0, 1e-9 * sc->span);
        if (k % every == 0 && f->nt < nn) {
            pt(s, it[i].z0, r);
            pt(s, it[i].z0, r + 0.5 * sc->pad);
            gap(s);
            snprintf(f->tbuf[f->nt], sizeof(f->tbuf[0]), "%d", it[i].node);
            f->t[f->nt] = (rd_plot_text){it[i].z0, r + 1.3 * sc->pad, f->tbuf[f->nt]};
            f->nt++;
        }
        k++;
    }
}

static int rotor_fig_alloc(rotor_fig *f, size_t n)
{
    f->caps = n + 8;
    f->capr = 3 * n + 8;
    f->s = calloc(f->caps, sizeof(*f->s));
    f->what = calloc(f->caps, sizeof(*f->what));
    f->buf = calloc(f->caps, sizeof(*f->buf));
    f->wbuf = calloc(f->caps, sizeof(*f->wbuf));
    f->r = calloc(f->capr, sizeof(*f->r));
    f->t = calloc(n + 1, sizeof(*f->t));
    f->tbuf = calloc(n + 1, sizeof(*f->tbuf));
    return f->s && f->what && f->buf && f->wbuf && f->r && f->t && f->tbuf ? RD_OK : RD_ENOMEM;
}

static void rotor_fig_free(rotor_fig *f)
{
    for (size_t i = 0; f->buf && i < f->ns; i++)
        free(f->buf[i]);
    free(f->s);
    free(f->what);
    free(f->buf);
    free(f->wbuf);
    free(f->r);
    free(f->t);
    free(f->tbuf);
}

static int rotor_draw(rd_plot_ctx *c, rotor_fig *f, rotor_item *it, size_t n, const char *unit)
{
    rotor_scale sc;
    find_scale(it, n, &sc);
    assign_columns(it, n, &sc);
    for (int pass = 0; pass < 3; pass++) /* sections under discs under symbols */
        for (size_t i = 0; i < n; i++) {
            int k = it[i].kind;
            if (pass == 0 && k == K_SECTION)
                draw_section(f, &it[i]);
            else if (pass == 1 && k == K_DISC)
                draw_disc(f, &it[i], &sc);
            else if (pass == 2 && k >= K_BEARING && k <= K_MRD)
                draw_connector(f, it, n, &it[i], &sc);
            else if (pass == 2 && k == K_MASS)
                draw_mass(f, it, n, &it[i], &sc);
        }
    draw_nodes(f, it, n, &sc);
    if (f->ns == 0) {
        rd_plot_table_msg(c->t, RD_SEV_ERROR, "nothing to draw: no shaft, disc or support");
        return RD_EINVAL;
    }
    char xl[RD_PLOT_LABEL_MAX], yl[RD_PLOT_LABEL_MAX], title[RD_PLOT_LABEL_MAX];
    snprintf(xl, sizeof(xl), "axial position z [%s]", unit);
    snprintf(yl, sizeof(yl), "radius [%s]", unit);
    rd_plot_title(c, "rotor geometry", title, sizeof(title));
    rd_plot_axes ax = {xl, yl, title, false, false, true, true};
    rd_plot_extra ex = {
        .rects = f->r, .nrects = f->nr, .texts = f->t, .ntexts = f->nt, .what = f->what};
    rd_plot_fig fig;
    int rc = rd_plot_open_fig(c, &fig, NULL, 1, 1);
    if (rc != RD_OK)
        return rc;
    rc = rd_plot_fig_panel_ex(&fig, &ax, f->s, f->ns, &ex);
    if (rc != RD_OK) {
        rd_plot_fig_abort(&fig);
        return rc;
    }
    return rd_plot_close_fig(c, &fig);
}

int rd_plot_draw_rotor(rd_plot_ctx *c)
{
    rotor_item *it = NULL;
    size_t n = 0;
    double scale;
    const char *unit;
    int rc = read_items(c, &it, &n, &scale, &unit);
    if (rc != RD_OK)
        return rc;
    rotor_fig f = {0};
    rc = rotor_fig_alloc(&f, n);
    if (rc == RD_OK)
        rc = rotor_draw(c, &f, it, n, unit);
    rotor_fig_free(&f);
    free(it);
    return rc;
}
