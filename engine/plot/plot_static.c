/* plot_static.c - the figures of the `static` analysis (netlist-schema §9):
 * the deflection line and the shear force and bending moment diagrams along
 * the shaft, one stacked panel per column and one curve per shaft block. */
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>

#include "base/rd_status.h"
#include "plot/plot_impl.h"

/* Stacked panels of the named columns against z, a curve per value of the
 * `shaft` column (several shaft blocks each start at their own z = 0). */
static int along_shaft(rd_plot_ctx *c, const char *const *names, size_t n, const char *what)
{
    int keys[1] = {rd_plot_col_find(c->t, "shaft")}, zc = rd_plot_col_need(c->t, "z");
    int ys[8];
    size_t ny = 0;
    for (size_t k = 0; k < n && k < 8; k++) {
        int col = rd_plot_col_find(c->t, names[k]);
        if (col >= 0 && c->t->col[col].v && !c->t->col[col].deselected)
            ys[ny++] = col;
    }
    if (zc < 0 || ny == 0) {
        rd_plot_table_msg(c->t, RD_SEV_ERROR, "%s needs z and at least one of its columns", what);
        return RD_EINVAL;
    }
    rd_plot_rows *g = NULL;
    size_t ng = 0;
    int rc = keys[0] >= 0 ? rd_plot_group(c->t, keys, 1, &g, &ng) : RD_OK;
    rd_plot_panel_spec p = {.xcol = zc,
                            .groups = g,
                            .ng = ng,
                            .keys = keys[0] >= 0 ? keys : NULL,
                            .nkeys = keys[0] >= 0 ? 1 : 0,
                            .style = RD_PLOT_LINE};
    if (rc == RD_OK)
        rc = rd_plot_stacked(c, &p, ys, ny, what);
    rd_plot_rows_free(g, ng);
    return rc;
}

int rd_plot_draw_deflection(rd_plot_ctx *c)
{
    static const char *const cols[] = {"y", "x", "ty", "tx"};
    return along_shaft(c, cols, 4, "static deflection line");
}

int rd_plot_draw_shear_moment(rd_plot_ctx *c)
{
    static const char *const cols[] = {"shear_y", "moment_y", "shear_x", "moment_x"};
    return along_shaft(c, cols, 4, "shear force and bending moment");
}

/* Drops the groups without a finite value of column col (freed), keeping
 * the order of the rest; *ng becomes their count. */
static void keep_finite_groups(const rd_plot_table *t, int col, rd_plot_rows *g, size_t *ng)
{
    size_t kept = 0;
    for (size_t k = 0; k < *ng; k++) {
        bool any = false;
        for (size_t i = 0; i < g[k].n && !any; i++)
            any = isfinite(t->col[col].v[g[k].row[i]]);
        if (any)
            g[kept++] = g[k];
        else
            free(g[k].row);
    }
    *ng = kept;
}

/* The critical speed map (netlist-schema §9): a curve per value of `curve`
 * (the modes, then the supports' k(omega)), log-log; the intersections as
 * points. */
int rd_plot_draw_critical_speed_map(rd_plot_ctx *c)
{
    int keys[1] = {rd_plot_col_find(c->t, "curve")}, xc = rd_plot_col_need(c->t, "stiffness");
    int yc = rd_plot_col_need(c->t, "frequency"), hc = rd_plot_col_need(c->t, "intersection");
    if (keys[0] < 0 || xc < 0 || yc < 0 || hc < 0) {
        rd_plot_table_msg(c->t, RD_SEV_ERROR,
                          "critical_speed_map needs stiffness, frequency, intersection, curve");
        return RD_EINVAL;
    }
    /* the map's modes and the supports' k(omega) as lines (the intersection
     * rows have no frequency and draw nothing), the intersections as one
     * series of points in the panel's display units */
    rd_plot_rows *g = NULL;
    size_t ng = 0;
    char xl[RD_PLOT_LABEL_MAX];
    const char *shown;
    double ys = rd_plot_cols_scale(c, &yc, 1, &shown);
    double *hx = rd_plot_col_disp(c, xc, xl), *hy = rd_plot_col_scaled(c, hc, ys);
    int rc = hx && hy ? rd_plot_group(c->t, keys, 1, &g, &ng) : RD_ENOMEM;
    if (rc == RD_OK)
        keep_finite_groups(c->t, yc, g, &ng);
    rd_plot_series hits = {hx, hy, c->t->nrow, "critical speeds (intersections)", RD_PLOT_POINTS,
                           1};
    rd_plot_panel_spec p = {.xcol = xc,
                            .ycols = &yc,
                            .nyc = 1,
                            .groups = g,
                            .ng = ng,
                            .keys = keys,
                            .nkeys = 1,
                            .style = RD_PLOT_LINE,
                            .extra = &hits,
                            .nextra = 1,
                            .ax = {.ylabel = "speed, natural frequency [rad/s]",
                                   .logx = true,
                                   .logy = true,
                                   .legend = true}};
    if (rc == RD_OK)
        rc = rd_plot_single(c, NULL, &p, "undamped critical speed map");
    rd_plot_rows_free(g, ng);
    free(hx);
    free(hy);
    return rc;
}
