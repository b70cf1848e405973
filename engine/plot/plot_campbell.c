/* plot_campbell.c - the Campbell diagram of a modal analysis (schema §7
 * `modal`, NAME_campbell.csv): a line per tracked mode named by its whirl and
 * rank, the 1x line and the critical speeds, each marker tagged with its
 * number and speed; and, when the CSV has the tracks' `log_dec`, a second
 * figure BASE_logdec with every eigenvalue's marker coloured by its
 * logarithmic decrement and a colour bar (the stability reading of ROSS's
 * Campbell diagram; API 684 asks for log dec > 0.1 near the operating range).
 */
#include "plot/plot_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_status.h"

#define MAX_TRACKS 40 /* Campbell curves drawn; more tracks are left out with a note */
#define MAX_CRIT 64   /* critical speeds tagged (per whirl) */
#define TAG_LEN 48

/* Majority whirl of a track: 'f' forward, 'b' backward, 'm' mixed/unknown. */
static char track_whirl(const rd_plot_table *t, int wc, const rd_plot_rows *g)
{
    size_t nf = 0, nb = 0;
    for (size_t i = 0; wc >= 0 && i < g->n; i++) {
        const char *w = rd_csv_cell(&t->csv, g->row[i], (size_t)wc);
        nf += strcmp(w, "forward") == 0;
        nb += strcmp(w, "backward") == 0;
    }
    return 2 * nf > g->n ? 'f' : 2 * nb > g->n ? 'b' : 'm';
}

/* Forward 1x crossings f(Ω) = Ω of one track, linear between samples (the
 * resolution of the speed grid; NAME_peaks.csv holds the refined values). */
static size_t crossings(const double *x, const double *y, size_t n, double *cx, size_t cap)
{
    size_t m = 0;
    for (size_t i = 1; i < n && m < cap; i++) {
        double d0 = y[i - 1] - x[i - 1], d1 = y[i] - x[i];
        if (!isfinite(d0) || !isfinite(d1) || d0 * d1 > 0.0 || d0 == d1)
            continue;
        double s = d0 / (d0 - d1);
        cx[m++] = x[i - 1] + s * (x[i] - x[i - 1]);
    }
    return m;
}

/* The critical speeds of one whirl: speeds (display units) and their tags. */
typedef struct crit_set {
    double v[MAX_CRIT];
    char text[MAX_CRIT][TAG_LEN];
    const char *tag[MAX_CRIT];
    size_t n;
} crit_set;

typedef struct campbell_buf {
    rd_plot_series s[MAX_TRACKS + 3];
    char label[MAX_TRACKS][64];
    double *xy[3 * MAX_TRACKS]; /* x, y, log_dec of each track */
    char whirl[MAX_TRACKS];
    double line_x[2], line_y[2];
    crit_set crit[2]; /* forward, backward */
    bool refined;
    size_t ns;
} campbell_buf;

static const char *ordinal(int k)
{
    static const char *const name[] = {"1st", "2nd", "3rd", "4th",  "5th",  "6th",
                                       "7th", "8th", "9th", "10th", "11th", "12th"};
    return k >= 1 && k <= 12 ? name[k - 1] : "higher";
}

/* Rank of track g among the tracks of the same whirl, by frequency at the
 * lowest speed of the file (1 = lowest): the k-th forward / backward mode. */
static int track_rank(const rd_plot_table *t, int wc, const double *y, const rd_plot_rows *g,
                      size_t ig, size_t ng)
{
    char w = track_whirl(t, wc, &g[ig]);
    double f0 = y[g[ig].row[0]];
    int rank = 1;
    for (size_t k = 0; k < ng && k < MAX_TRACKS; k++)
        if (k != ig && track_whirl(t, wc, &g[k]) == w &&
            (y[g[k].row[0]] < f0 || (y[g[k].row[0]] == f0 && k < ig)))
            rank++;
    return rank;
}

static void crit_add(crit_set *cs, double v)
{
    if (cs->n < MAX_CRIT && isfinite(v))
        cs->v[cs->n++] = v;
}

static int campbell_track(const rd_plot_ctx *c, campbell_buf *b, const double *const cols[3],
                          const rd_plot_rows *g, int wc, int rank)
{
    size_t k = b->ns;
    for (int j = 0; j < 3 && cols[j]; j++) {
        if (!(b->xy[3 * k + j] = malloc((g->n + 1) * sizeof(double))))
            return RD_ENOMEM;
        rd_plot_gather(cols[j], g, b->xy[3 * k + j]);
    }
    double *gx = b->xy[3 * k], *gy = b->xy[3 * k + 1];
    char w = b->whirl[k] = track_whirl(c->t, wc, g);
    /* named by mode: the k-th forward or backward whirl mode by frequency at
     * the lowest speed (the track number of the CSV is only an index) */
    snprintf(b->label[k], sizeof(b->label[k]), "%s %s", ordinal(rank),
             w == 'f'   ? "forward"
             : w == 'b' ? "backward"
                        : "mode (mixed whirl)");
    b->s[k] = (rd_plot_series){
        gx, gy, g->n, b->label[k], w == 'b' ? RD_PLOT_DASHED : RD_PLOT_LINE, (int)(k % 8) + 1};
    if (w == 'f') {
        double cx[MAX_CRIT];
        size_t m = crossings(gx, gy, g->n, cx, MAX_CRIT);
        for (size_t i = 0; i < m; i++)
            crit_add(&b->crit[0], cx[i]);
    }
    b->ns++;
    return RD_OK;
}

/* The refined critical speeds of NAME_peaks.csv (an_modal.c) beside
 * NAME_campbell.csv, by whirl (a file without the `whirl` column holds
 * forward ones only), in display units. False when there is no such file (a
 * Campbell CSV plotted by itself): then the grid's crossings stay. */
static bool refined_criticals(const rd_plot_ctx *c, crit_set crit[2])
{
    static const char tail[] = "_campbell.csv";
    size_t len = c->csv_path ? strlen(c->csv_path) : 0, lt = sizeof(tail) - 1;
    if (len <= lt || strcmp(c->csv_path + len - lt, tail) != 0)
        return false;
    char *path = malloc(len + 1);
    if (!path)
        return false;
    snprintf(path, len + 1, "%.*s_peaks.csv", (int)(len - lt), c->csv_path);
    FILE *fp = fopen(path, "r");
    rd_plot_table t;
    rd_sink quiet = {0};
    bool ok = fp && (fclose(fp), rd_plot_table_read(&t, path, &quiet) == RD_OK);
    free(path);
    if (!ok)
        return false;
    int sc = rd_plot_col_find(&t, "speed"), wc = rd_plot_col_find(&t, "whirl");
    const char *shown;
    double xs = rd_plot_disp_scale(c->opts, "rad/s", 0.0, &shown);
    crit[0].n = crit[1].n = 0;
    for (size_t r = 0; sc >= 0 && t.col[sc].v && r < t.nrow; r++) {
        bool back = wc >= 0 && strcmp(rd_csv_cell(&t.csv, r, (size_t)wc), "backward") == 0;
        crit_add(&crit[back], t.col[sc].v[r] * xs);
    }
    rd_plot_table_free(&t);
    return true;
}

/* Tags "1: 2954 rpm" (forward, numbered as critical_speed_K) and "B1: ..."
 * (backward, critical_speed_backward_K): four significant digits, no exponent. */
static void crit_tags(crit_set crit[2], const char *unit)
{
    for (int w = 0; w < 2; w++)
        for (size_t i = 0; i < crit[w].n; i++) {
            double v = crit[w].v[i];
            int dec = v != 0.0 ? 3 - (int)floor(log10(fabs(v))) : 0;
            snprintf(crit[w].text[i], TAG_LEN, "%s%zu: %.*f %s", w ? "B" : "", i + 1,
                     dec > 0 ? dec : 0, v, unit);
            crit[w].tag[i] = crit[w].text[i];
        }
}

/* A panel's series with their colour values and tags. */
typedef struct campbell_panel {
    rd_plot_series s[MAX_TRACKS + 3];
    const double *cval[MAX_TRACKS + 3];
    const char *const *tags[MAX_TRACKS + 3];
    size_t ns;
} campbell_panel;

/* The 1x line and the critical speeds' series after the tracks' ones. */
static void campbell_marks(campbell_buf *b, campbell_panel *p)
{
    p->s[p->ns++] = (rd_plot_series){b->line_x, b->line_y, 2, "1x", RD_PLOT_DASHED, 9};
    static const char *const names[2][2] = {
        {"forward critical speeds", "forward critical speeds (refined)"},
        {"backward critical speeds", "backward critical speeds (refined)"}};
    for (int w = 0; w < 2; w++)
        if (b->crit[w].n) {
            p->tags[p->ns] = b->crit[w].tag;
            p->s[p->ns++] = (rd_plot_series){b->crit[w].v,         b->crit[w].v,   b->crit[w].n,
                                             names[w][b->refined], RD_PLOT_POINTS, w ? 7 : 9};
        }
}

static int campbell_fig(rd_plot_ctx *c, const char *suffix, const char *what, rd_plot_axes *ax,
                        const campbell_panel *p, const char *clabel)
{
    char title[RD_PLOT_LABEL_MAX];
    rd_plot_fig fig;
    int rc = rd_plot_open_fig(c, &fig, suffix, 1, 1);
    if (rc != RD_OK)
        return rc;
    rd_plot_title(c, what, title, sizeof(title));
    ax->title = title;
    rd_plot_extra ex = {.cval = clabel ? p->cval : NULL, .clabel = clabel, .tags = p->tags};
    rc = rd_plot_fig_panel_ex(&fig, ax, p->s, p->ns, &ex);
    if (rc != RD_OK && rc != RD_EINVAL) {
        rd_plot_fig_abort(&fig);
        return rc;
    }
    return rd_plot_close_fig(c, &fig);
}

/* The figure coloured by log decrement: every track grey (forward solid,
 * backward dashed, one legend entry per whirl), its markers from the scale. */
static int campbell_logdec(rd_plot_ctx *c, campbell_buf *b, const char *xl, const char *yl)
{
    campbell_panel *p = calloc(1, sizeof(*p));
    if (!p)
        return RD_ENOMEM;
    bool named[3] = {false, false, false};
    static const char *const whirl_name[3] = {"forward whirl", "backward whirl", "mixed whirl"};
    for (size_t k = 0; k < b->ns; k++) {
        int w = b->whirl[k] == 'f' ? 0 : b->whirl[k] == 'b' ? 1 : 2;
        p->s[k] = b->s[k];
        p->s[k].color = 7;
        p->s[k].label = named[w] ? NULL : whirl_name[w];
        p->cval[k] = b->xy[3 * k + 2];
        named[w] = true;
    }
    p->ns = b->ns;
    campbell_marks(b, p);
    rd_plot_axes ax = {xl, yl, NULL, false, false, false, true};
    int rc = campbell_fig(c, "logdec", "Campbell diagram coloured by log decrement", &ax, p,
                          "log decrement");
    free(p);
    return rc;
}

static int campbell_build(rd_plot_ctx *c, campbell_buf *b, const double *const cols[3], int tc,
                          int wc, const char *xl, const char *yl)
{
    rd_plot_rows *g = NULL;
    size_t ng = 0;
    int rc = rd_plot_group(c->t, &tc, 1, &g, &ng);
    if (rc == RD_OK && ng > MAX_TRACKS)
        rd_plot_table_msg(c->t, RD_SEV_NOTE, "only the first %d of %zu tracks are drawn",
                          MAX_TRACKS, ng);
    for (size_t k = 0; rc == RD_OK && k < ng && k < MAX_TRACKS; k++)
        rc = campbell_track(c, b, cols, &g[k], wc, track_rank(c->t, wc, cols[1], g, k, ng));
    rd_plot_rows_free(g, ng);
    if (rc != RD_OK)
        return rc;
    /* 1x line: frequency = speed; both columns are rad/s, shown in the same unit. */
    double lo = INFINITY, hi = -INFINITY;
    for (size_t r = 0; r < c->t->nrow; r++)
        if (isfinite(cols[0][r]))
            lo = fmin(lo, cols[0][r]), hi = fmax(hi, cols[0][r]);
    b->line_x[0] = b->line_y[0] = lo;
    b->line_x[1] = b->line_y[1] = hi;
    /* the modal analysis's refined values when they are beside the CSV, else the
     * crossings of the grid's tracks */
    b->refined = refined_criticals(c, b->crit);
    const char *unit = strrchr(xl, '[');
    char u[32];
    snprintf(u, sizeof(u), "%s", unit ? unit + 1 : "");
    u[strcspn(u, "]")] = '\0';
    crit_tags(b->crit, u);
    campbell_panel *p = calloc(1, sizeof(*p));
    if (!p)
        return RD_ENOMEM;
    memcpy(p->s, b->s, b->ns * sizeof(p->s[0]));
    p->ns = b->ns;
    campbell_marks(b, p);
    rd_plot_axes ax = {xl, yl, NULL, false, false, false, true};
    rc = campbell_fig(c, NULL, "Campbell diagram", &ax, p, NULL);
    free(p);
    if (rc == RD_OK && cols[2])
        rc = campbell_logdec(c, b, xl, yl);
    return rc;
}

int rd_plot_draw_campbell(rd_plot_ctx *c)
{
    int sc = rd_plot_col_need(c->t, "speed"), fc = rd_plot_col_need(c->t, "frequency");
    int tc = rd_plot_col_find(c->t, "track"), wc = rd_plot_col_find(c->t, "whirl");
    int lc = rd_plot_col_find(c->t, "log_dec");
    if (tc < 0)
        rd_plot_table_msg(c->t, RD_SEV_ERROR, "no column 'track'");
    if (sc < 0 || fc < 0 || tc < 0)
        return RD_EINVAL;
    char xl[RD_PLOT_LABEL_MAX], yl[RD_PLOT_LABEL_MAX];
    campbell_buf *b = calloc(1, sizeof(*b));
    double *x = rd_plot_col_disp(c, sc, xl), *y = rd_plot_col_disp(c, fc, yl);
    const double *cols[3] = {x, y, lc >= 0 ? c->t->col[lc].v : NULL};
    int rc = b && x && y ? campbell_build(c, b, cols, tc, wc, xl, yl) : RD_ENOMEM;
    for (size_t k = 0; b && k < 3 * MAX_TRACKS; k++)
        free(b->xy[k]);
    free(b);
    free(x);
    free(y);
    return rc;
}
