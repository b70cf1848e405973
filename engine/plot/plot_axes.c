/* plot_axes.c - report-grade axes shared by every plot kind (plot.h): unit
 * prefixes chosen from the data, tick steps and labels without exponent
 * multipliers, and legend placement measured from the data.
 *
 * Units: engineering prefixes (powers of 1000) so that the largest magnitude
 * of an axis reads between 1 and 1000, written once in the axis label
 * ("amplitude [µm]"), as ISO 80000-1 recommends instead of a "x10^-2" factor.
 * Legends: the first of the four inside corners whose box holds no point and
 * is crossed by no segment of the drawn curves; when every corner is covered,
 * the y range grows upwards until the top strip is free (the data keep their
 * full resolution in x, and nothing is hidden).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "plot/plot_impl.h"

#define RD_PI 3.14159265358979323846

typedef struct prefix_set {
    const char *si;       /* the CSV's unit */
    const char *shown[4]; /* display units, largest factor first */
    double scale[4];      /* factor from SI of each */
    int base;             /* index of the unprefixed unit */
} prefix_set;

/* Engineering prefixes of the SI units of result CSVs (schema §2). */
static const prefix_set g_sets[] = {
    {"m", {"nm", "µm", "mm", "m"}, {1e9, 1e6, 1e3, 1.0}, 2},
    {"N", {"N", "kN", "MN", NULL}, {1.0, 1e-3, 1e-6, 0}, 0},
    {"Pa", {"Pa", "kPa", "MPa", "GPa"}, {1.0, 1e-3, 1e-6, 1e-9}, 0},
    {"N/m", {"N/m", "kN/m", "MN/m", "GN/m"}, {1.0, 1e-3, 1e-6, 1e-9}, 0},
    {"N*s/m", {"N·s/m", "kN·s/m", "MN·s/m", NULL}, {1.0, 1e-3, 1e-6, 0}, 0},
    {"N*m", {"N·m", "kN·m", "MN·m", NULL}, {1.0, 1e-3, 1e-6, 0}, 0},
    {"A/m", {"A/m", "kA/m", "MA/m", NULL}, {1.0, 1e-3, 1e-6, 0}, 0},
    {"J", {"mJ", "J", "kJ", NULL}, {1e3, 1.0, 1e-3, 0}, 1},
};

static bool length_fixed(const rd_plot_opts *o, const char **shown, double *f)
{
    const char *lu = o ? o->length_unit : NULL;
    if (!lu || strcmp(lu, "auto") == 0)
        return false;
    if (strcmp(lu, "um") == 0) {
        *shown = "µm";
        *f = 1e6;
    } else if (strcmp(lu, "mm") == 0) {
        *shown = "mm";
        *f = 1e3;
    } else {
        *shown = "m";
        *f = 1.0;
    }
    return true;
}

double rd_plot_unit_choose(const rd_plot_opts *o, const char *unit, double maxabs,
                           const char **shown)
{
    double f = 1.0;
    *shown = unit ? unit : "";
    if (!unit)
        return 1.0;
    if (strcmp(unit, "m") == 0 && length_fixed(o, shown, &f))
        return f;
    if (strcmp(unit, "rad/s") == 0) {
        if (o && o->speed_unit && strcmp(o->speed_unit, "rpm") == 0) {
            *shown = "rpm";
            return 60.0 / (2.0 * RD_PI);
        }
        return 1.0;
    }
    if (strcmp(unit, "rad") == 0) {
        *shown = "deg";
        return 180.0 / RD_PI;
    }
    for (size_t k = 0; k < sizeof(g_sets) / sizeof(g_sets[0]); k++) {
        const prefix_set *p = &g_sets[k];
        if (strcmp(unit, p->si) != 0)
            continue;
        int pick = p->base;
        if (isfinite(maxabs) && maxabs > 0.0) {
            /* the largest factor whose display maximum stays below 1000 (so
             * the smallest prefix that still reads >= 1 where the set allows) */
            pick = -1;
            for (int i = 0; i < 4 && p->shown[i]; i++)
                if (maxabs * p->scale[i] < 999.5) {
                    pick = i;
                    break;
                }
            if (pick < 0) /* beyond the largest prefix */
                for (int i = 0; i < 4 && p->shown[i]; i++)
                    pick = i;
        }
        *shown = p->shown[pick];
        return p->scale[pick];
    }
    return 1.0;
}

double rd_plot_maxabs(const double *v, size_t n)
{
    double m = 0.0;
    for (size_t i = 0; v && i < n; i++)
        if (isfinite(v[i]) && fabs(v[i]) > m)
            m = fabs(v[i]);
    return m;
}

double rd_plot_nice_step(double span, int ticks)
{
    if (!(span > 0.0) || !isfinite(span) || ticks < 1)
        return 1.0;
    double raw = span / ticks, mag = pow(10.0, floor(log10(raw))), r = raw / mag;
    double m = r < 1.5 ? 1.0 : r < 3.5 ? 2.0 : r < 7.5 ? 5.0 : 10.0;
    return m * mag;
}

void rd_plot_format_tick(double value, double step, char *out, size_t len)
{
    int dec = 0;
    if (step > 0.0 && isfinite(step)) {
        double d = -floor(log10(step) + 1e-9);
        dec = d > 0 ? (int)d : 0;
        /* a 2.5-type step is not produced by rd_plot_nice_step; 1, 2, 5 need
         * exactly -floor(log10(step)) decimals */
        dec = dec > 12 ? 12 : dec;
    }
    /* ticks sit on multiples of step: a value within 1e-9 steps of zero is 0 */
    if (fabs(value) < 1e-9 * (step > 0 ? step : 1.0))
        value = 0.0;
    snprintf(out, len, "%.*f", dec, value);
    if (strcmp(out, "-0") == 0 || (out[0] == '-' && strspn(out + 1, "0.") == strlen(out + 1)))
        memmove(out, out + 1, strlen(out));
}

/* ---- legend placement ---------------------------------------------------- */

typedef struct box {
    double x0, x1, y0, y1;
} box;

static bool pt_ok(double x, double y, bool logx, bool logy)
{
    return isfinite(x) && isfinite(y) && (!logx || x > 0) && (!logy || y > 0);
}

static bool in_box(const box *b, double x, double y)
{
    return x >= b->x0 && x <= b->x1 && y >= b->y0 && y <= b->y1;
}

/* Segment (ax,ay)-(bx,by) meets box b (Liang-Barsky clipping, the parametric
 * form of Liang & Barsky 1984: the segment meets b iff the entry parameter
 * does not pass the exit parameter). */
static bool seg_hits(const box *b, double ax, double ay, double bx, double by)
{
    double t0 = 0.0, t1 = 1.0, dx = bx - ax, dy = by - ay;
    const double p[4] = {-dx, dx, -dy, dy};
    const double q[4] = {ax - b->x0, b->x1 - ax, ay - b->y0, b->y1 - ay};
    for (int i = 0; i < 4; i++) {
        if (p[i] == 0.0) {
            if (q[i] < 0.0)
                return false;
            continue;
        }
        double r = q[i] / p[i];
        if (p[i] < 0.0)
            t0 = r > t0 ? r : t0;
        else
            t1 = r < t1 ? r : t1;
        if (t0 > t1)
            return false;
    }
    return true;
}

static double tr(double v, bool logv)
{
    return logv ? log10(v) : v;
}

/* Number of points of s in b plus the segments of its drawn runs crossing b. */
static size_t hits(const box *b, const rd_plot_series *s, size_t ns, bool logx, bool logy)
{
    size_t n = 0;
    for (size_t k = 0; k < ns; k++) {
        bool line = s[k].style != RD_PLOT_POINTS, prev = false;
        double px = 0, py = 0;
        for (size_t i = 0; i < s[k].n; i++) {
            if (!pt_ok(s[k].x[i], s[k].y[i], logx, logy)) {
                prev = false;
                continue;
            }
            double x = tr(s[k].x[i], logx), y = tr(s[k].y[i], logy);
            n += in_box(b, x, y);
            if (line && prev)
                n += seg_hits(b, px, py, x, y);
            px = x;
            py = y;
            prev = true;
        }
    }
    return n;
}

/* Corner c's box in world coordinates, pad = the fraction PLplot's offset
 * leaves between the box and the frame (draw_legend in plot_draw.c). */
static box corner_box(int c, double xlo, double xhi, double ylo, double yhi, double w, double h)
{
    const double pad = 0.02;
    double sx = xhi - xlo, sy = yhi - ylo;
    box b;
    bool right = c == 0 || c == 2, top = c == 0 || c == 1;
    b.x0 = right ? xhi - sx * (pad + w) : xlo + sx * pad;
    b.x1 = b.x0 + sx * w;
    b.y0 = top ? yhi - sy * (pad + h) : ylo + sy * pad;
    b.y1 = b.y0 + sy * h;
    return b;
}

int rd_plot_legend_corner(const rd_plot_series *s, size_t ns, bool logx, bool logy, double xlo,
                          double xhi, double ylo, double yhi, double w, double h)
{
    for (int c = 0; c < 4; c++) {
        box b = corner_box(c, xlo, xhi, ylo, yhi, w, h);
        if (hits(&b, s, ns, logx, logy) == 0)
            return c;
    }
    return -1;
}

double rd_plot_legend_headroom(double ylo, double yhi, double h)
{
    /* the data's top at 1 - h - 2 pads of the new span */
    double keep = 1.0 - h - 0.05;
    keep = keep < 0.3 ? 0.3 : keep;
    return ylo + (yhi - ylo) / keep;
}

bool rd_plot_layout_clear(const rd_plot_layout *l)
{
    if (!l->legend)
        return true;
    box b = {l->lx0, l->lx1, l->ly0, l->ly1};
    return hits(&b, l->s, l->ns, l->logx, l->logy) == 0;
}

void rd_plot_corner_box(int c, double xlo, double xhi, double ylo, double yhi, double w, double h,
                        double *out)
{
    box b = corner_box(c, xlo, xhi, ylo, yhi, w, h);
    out[0] = b.x0;
    out[1] = b.x1;
    out[2] = b.y0;
    out[3] = b.y1;
}
