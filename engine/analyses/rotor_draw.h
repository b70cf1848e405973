/* rotor_draw.h - the rotor drawing of a model: its geometry CSV
 * (netlist-schema §9, `rotordyn draw`) and the figure of plot kind `rotor`.
 * `rotordyn draw` and every `--report` run call it. */
#ifndef RD_ROTOR_DRAW_H
#define RD_ROTOR_DRAW_H

#include "base/diag.h"
#include "model/model.h"
#include "plot/plot.h"

/* rd_rotor_geometry_write - the drawable geometry of m (model/geometry.h) as
 * the CSV csv_path, written atomically: one row per shape and per rotor node,
 *     z0[m],z1[m],d_outer[m],d_inner[m],d_outer_b[m],d_inner_b[m],level,level_b,node,kind,block
 * (d_outer_b, d_inner_b: a section's diameters at z1; level: nodes between the shape and the rotor,
 * -1 = ground; node: the rotor node's number, -1 for shapes). A shape whose block reaches no node
 * of known position is left out with a warning to sink. Returns RD_OK, RD_EIO or RD_ENOMEM. */
int rd_rotor_geometry_write(const rd_model *m, const char *csv_path, const rd_sink *sink);

/* rd_rotor_draw - rd_rotor_geometry_write, then its figure (kind `rotor`,
 * beside the CSV or in po->out_dir) with the options po (NULL = defaults).
 * Returns RD_OK or the first error (RD_EIO, RD_ENOMEM, RD_EINVAL: nothing to
 * draw, RD_EUNSUP: no PLplot device). */
int rd_rotor_draw(const rd_model *m, const char *csv_path, const rd_plot_opts *po,
                  const rd_sink *sink);

struct rd_an_env;
struct rd_an_report;

/* rd_an_plot_geometry - the rotor drawing of a run's model for its report:
 * DIR/rotor.csv and DIR/rotor.png (DIR = env->outdir), the figure listed in
 * rep with role "geometry". A failure is a warning to env->sink (the report
 * is still written). Returns RD_OK or the error. */
int rd_an_plot_geometry(const struct rd_an_env *env, struct rd_an_report *rep);

#endif
