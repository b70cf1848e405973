/* rotor_draw.c - the rotor drawing of a model (rotor_draw.h). */
#include "analyses/rotor_draw.h"

#include <stdio.h>

#include "base/fileio.h"
#include "base/rd_status.h"
#include "model/geometry.h"

static const char *const g_kind[RD_SHAPE_COUNT] = {"section", "disc", "bearing", "spring",
                                                   "damper",  "mrd",  "mass"};

static void write_rows(FILE *fp, const rd_rotor_geom *g)
{
    fprintf(fp, "z0[m],z1[m],d_outer[m],d_inner[m],d_outer_b[m],d_inner_b[m],level,level_b,node,"
                "kind,block\n");
    for (size_t i = 0; i < g->nitem; i++) {
        const rd_geom_item *it = &g->item[i];
        bool sec = it->kind == RD_SHAPE_SECTION;
        fprintf(fp, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%d,%d,-1,%s,%s\n", it->z0, it->z1,
                it->d_outer, it->d_inner, sec ? it->d_outer_b : it->d_outer,
                sec ? it->d_inner_b : it->d_inner, it->level, it->level_b,
                (unsigned)it->kind < RD_SHAPE_COUNT ? g_kind[it->kind] : "other", it->block);
    }
    for (size_t k = 0; k < g->nnode; k++)
        fprintf(fp, "%.10g,%.10g,nan,nan,nan,nan,0,0,%d,node,%s\n", g->node[k].z, g->node[k].z,
                g->node[k].index, g->node[k].label);
}

int rd_rotor_geometry_write(const rd_model *m, const char *csv_path, const rd_sink *sink)
{
    rd_rotor_geom g;
    int rc = rd_model_geometry(m, &g);
    if (rc != RD_OK)
        return rc;
    if (g.unplaced)
        rd_sink_emit(sink, RD_SEV_WARNING, NULL, 0, 0,
                     "%s: %zu shape%s not drawn: %s block reaches no shaft node", csv_path,
                     g.unplaced, g.unplaced == 1 ? "" : "s", g.unplaced == 1 ? "its" : "their");
    rd_afile f;
    rc = rd_afile_open(&f, csv_path, sink);
    if (rc == RD_OK) {
        write_rows(f.fp, &g);
        rc = rd_afile_commit(&f);
    }
    rd_rotor_geom_free(&g);
    return rc;
}

int rd_rotor_draw(const rd_model *m, const char *csv_path, const rd_plot_opts *po,
                  const rd_sink *sink)
{
    int rc = rd_rotor_geometry_write(m, csv_path, sink);
    return rc == RD_OK ? rd_plot_result(csv_path, "rotor", po) : rc;
}
