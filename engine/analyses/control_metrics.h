/* control_metrics.h - the control metrics of a time-domain run (runup,
 * transient; netlist-schema §9, control metrics): peak vibration amplitude
 * and the speed where it occurs, time above a limit, max and RMS of every
 * damper current (a block input named `current`, wired or from its
 * parameter), coil energy (the integral of every `power` signal, R i^2 of a
 * coil.rl), and the largest force each block with a grounded port transmits
 * to ground. Integrals are trapezoidal over the output rows, so their error is
 * that of the output grid (dt_out), not of the solver.
 */
#ifndef RD_CONTROL_METRICS_H
#define RD_CONTROL_METRICS_H

#include <stdbool.h>
#include <stddef.h>

#include "analyses/analysis.h"

typedef struct rd_ctrl_item {
    int block;
    size_t index; /* input (current), extra signal (power) or local DOF offset (support) */
    double max, integral, last;
} rd_ctrl_item;

typedef struct rd_ctrl_metrics {
    rd_model *m;
    bool amplitude; /* report the amplitude metrics (a node was measured) [true] */
    double limit;   /* amplitude limit [m]; 0: none */
    double peak, peak_speed, peak_time, time_above, t_first, t_last, a_last;
    long rows;
    rd_ctrl_item *cur, *coil, *sup;
    size_t ncur, ncoil, nsup;
} rd_ctrl_metrics;

/* rd_ctrl_init - find the currents, coils and supports of m; limit [m] (0:
 * none). RD_OK or RD_ENOMEM. Free with rd_ctrl_free. */
int rd_ctrl_init(rd_ctrl_metrics *cm, rd_model *m, double limit);

/* rd_ctrl_row - one output row at c with state y, yp and the vibration
 * amplitude a [m] of the measured node. 0, or a block's error code. */
int rd_ctrl_row(rd_ctrl_metrics *cm, const rd_ctx *c, const double *y, const double *yp, double a);

/* rd_ctrl_report - the metrics into rep: peak_amplitude [m], peak_speed
 * [rad/s], peak_time [s], time_above_limit [s] (with a limit; these four
 * only with cm->amplitude), and per block
 * current_max_B, current_rms_B [A], coil_energy_B [J], support_force_max_B [N]. */
void rd_ctrl_report(const rd_ctrl_metrics *cm, rd_an_report *rep);

/* rd_ctrl_free - release cm's lists. */
void rd_ctrl_free(rd_ctrl_metrics *cm);

#endif
