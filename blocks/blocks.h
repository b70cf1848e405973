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
extern const rd_block_type rd_block_spring_squirrel_cage;
extern const rd_block_type rd_block_spring_cubic;
extern const rd_block_type rd_block_damper_linear;
extern const rd_block_type rd_block_unbalance;
extern const rd_block_type rd_block_bearing_ball;
/* MR squeeze-film damper. */
extern const rd_block_type rd_block_mrd_squeeze_film;
/* Signal blocks and actuators (netlist-schema §9.2). */
extern const rd_block_type rd_block_actuator_force;
extern const rd_block_type rd_block_coil_rl;
extern const rd_block_type rd_block_sig_constant;
extern const rd_block_type rd_block_sig_gain;
extern const rd_block_type rd_block_sig_lag;
extern const rd_block_type rd_block_sig_pid;
extern const rd_block_type rd_block_sig_rate_limit;
extern const rd_block_type rd_block_sig_saturation;

#endif
