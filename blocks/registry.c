/* registry.c - the static table of built-in block types (ngspice style).
 * To add a block type: write blocks/<type>.c exporting
 * `const rd_block_type rd_block_<type>`, declare it in blocks/blocks.h and
 * list it here. */
#include "netlist/block.h"
#include "blocks/blocks.h"

static const rd_block_type *const registry[] = {
    &rd_block_shaft_timoshenko,
    &rd_block_disc_rigid,
    &rd_block_mass_point2,
    &rd_block_spring_linear,
    &rd_block_spring_squirrel_cage,
    &rd_block_spring_cubic,
    &rd_block_damper_linear,
    &rd_block_unbalance,
    &rd_block_bearing_ball,
    &rd_block_load_point,
    &rd_block_bearing_linear,
    &rd_block_bearing_journal,
    &rd_block_mrd_squeeze_film,
    &rd_block_actuator_force,
    &rd_block_coil_rl,
    &rd_block_sig_constant,
    &rd_block_sig_envelope,
    &rd_block_sig_gain,
    &rd_block_sig_lag,
    &rd_block_sig_onoff,
    &rd_block_sig_pid,
    &rd_block_sig_rate_limit,
    &rd_block_sig_saturation,
    &rd_block_sig_sum,
    &rd_block_source_step,
    &rd_block_source_table,
    NULL /* sentinel: keep last */
};

const rd_block_type *const *rd_blocks_builtin(void)
{
    return registry;
}
