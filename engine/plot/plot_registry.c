/* plot_registry.c - the static table of plot kinds (plot.h), like the command
 * table of engine/cli/commands.c: `rotordyn plot --kind`, the analyses'
 * rd_plot_result(csv, kind) and `plots: [KINDS]` name an entry. To add a
 * kind: write its drawer (a plot_*.c file; declare it in plot_impl.h), list it
 * here, and teach rd_plot_infer_kind (plot.c) its header when it has one of
 * its own. The order is the order `rotordyn plot` lists them in. */
#include <string.h>

#include "plot/plot_impl.h"

static const rd_plot_kind table[] = {
    {"transient", "stacked time traces; an orbit per NODE.x/NODE.y pair", rd_plot_draw_transient},
    {"spectrum", "amplitude against frequency, log y; negative = backward whirl",
     rd_plot_draw_spectrum},
    {"poincare", "once-per-revolution samples X, Y, equal axes", rd_plot_draw_poincare},
    {"sweep", "amplitude against speed coloured by motion class; the .peak columns",
     rd_plot_draw_sweep},
    {"envelope", "run-up envelope: amplitude against speed", rd_plot_draw_envelope},
    {"runup", "stacked time traces of a run-up (no orbit: the speed is never steady)",
     rd_plot_draw_runup},
    {"waterfall", "run-up spectra of successive windows: frequency against speed, colour in dB",
     rd_plot_draw_waterfall},
    {"campbell", "whirl frequencies per track against speed, the 1x line and its crossings",
     rd_plot_draw_campbell},
    {"modal", "frequency and damping ratio against speed, a curve per mode", rd_plot_draw_modal},
    {"modes", "mode shapes along the shaft at the first speed", rd_plot_draw_modes},
    {"unbalance", "Bode plot (amplitude, phase lag) and a polar plot", rd_plot_draw_unbalance},
    {"mrd", "p_max, core fractions, K_eq, C_eq against current or eccentricity ratio",
     rd_plot_draw_mrd},
    {"midplane", "mid-plane pressure against theta, a curve per case", rd_plot_draw_midplane},
    {"field", "pressure over (theta, z) as a filled contour map per case", rd_plot_draw_field},
    {"yield_surface", "yield surfaces y_lower, y_upper against z per case",
     rd_plot_draw_yield_surface},
    {"parameter_sweep", "each numeric result against the swept parameter",
     rd_plot_draw_parameter_sweep},
    {"study", "per result: against each input of a study, and its histogram", rd_plot_draw_study},
    {"fit", "data and model of a fit, and the residuals", rd_plot_draw_fit},
    {"fit_compare", "flow curves against every compared law, and their residuals",
     rd_plot_draw_fit_compare},
    {"bifurcation", "Poincare samples against the swept parameter", rd_plot_draw_bifurcation},
    {"continuation", "a branch of periodic orbits: stable solid, unstable dashed, bifurcations",
     rd_plot_draw_continuation},
    {"stability_map", "stability of the periodic orbit over (speed, parameter) by kind",
     rd_plot_draw_stability_map},
    {"deflection", "static deflection line along the shaft, a curve per shaft block",
     rd_plot_draw_deflection},
    {"shear_moment", "shear force and bending moment diagrams along the shaft",
     rd_plot_draw_shear_moment},
    {"frf", "frequency response: Bode (receptance, phase lag) and polar, a curve per speed",
     rd_plot_draw_frf},
    {"control_compare", "envelopes and currents of control strategies against the run-up speed",
     rd_plot_draw_control_compare},
    {"rotor", "the rotor to scale: shaft sections, discs, supports, node numbers",
     rd_plot_draw_rotor},
    {"critical_speed_map",
     "undamped critical speeds against support stiffness, log-log, with the supports' k(omega) "
     "curves and the intersections",
     rd_plot_draw_critical_speed_map},
    {NULL, NULL, NULL} /* sentinel: keep last */
};

const rd_plot_kind *rd_plot_kinds(void)
{
    return table;
}

const rd_plot_kind *rd_plot_kind_find(const char *name)
{
    for (const rd_plot_kind *k = table; name && k->name; k++)
        if (strcmp(k->name, name) == 0)
            return k;
    return NULL;
}

bool rd_plot_kind_known(const char *kind)
{
    return rd_plot_kind_find(kind) != NULL;
}
