/* blocks.h - the built-in block types (one file each in blocks/). */
#ifndef RD_BLOCKS_H
#define RD_BLOCKS_H

#include "netlist/block.h"

/* rd_blocks_builtin - the NULL-ended table of the built-in block types, for
 * rd_netlist_load and `rotordyn blocks` (static; never NULL). */
const rd_block_type *const *rd_blocks_builtin(void);

/* Mechanical types. */
extern const rd_block_type rd_block_shaft_timoshenko;
extern const rd_block_type rd_block_disc_rigid;
extern const rd_block_type rd_block_mass_point2;
extern const rd_block_type rd_block_spring_linear;
extern const rd_block_type rd_block_bearing_linear;
extern const rd_block_type rd_block_bearing_journal;
extern const rd_block_type rd_block_spring_squirrel_cage;
extern const rd_block_type rd_block_spring_cubic;
extern const rd_block_type rd_block_damper_linear;
extern const rd_block_type rd_block_unbalance;
extern const rd_block_type rd_block_bearing_ball;
extern const rd_block_type rd_block_load_point;
/* MR squeeze-film damper. */
extern const rd_block_type rd_block_mrd_squeeze_film;
/* Signal blocks and actuators (netlist-schema §9, signal blocks). */
extern const rd_block_type rd_block_actuator_force;
extern const rd_block_type rd_block_coil_rl;
extern const rd_block_type rd_block_sig_constant;
extern const rd_block_type rd_block_sig_envelope;
extern const rd_block_type rd_block_sig_gain;
extern const rd_block_type rd_block_sig_lag;
extern const rd_block_type rd_block_sig_onoff;
extern const rd_block_type rd_block_sig_pid;
extern const rd_block_type rd_block_sig_rate_limit;
extern const rd_block_type rd_block_sig_saturation;
extern const rd_block_type rd_block_sig_sum;
extern const rd_block_type rd_block_source_step;
extern const rd_block_type rd_block_source_table;

/* rd_source_table_set - replace the points of a `source.table` block b with
 * (x[k], y[k]), k < n (copied; x strictly increasing, SI). RD_OK, RD_EINVAL
 * (n = 0 or x not increasing: b unchanged) or RD_ENOMEM. */
int rd_source_table_set(rd_block *b, const double *x, const double *y, size_t n);

/* rd_source_table_eval - y(x) of a `source.table` block b. */
double rd_source_table_eval(const rd_block *b, double x);

#endif
