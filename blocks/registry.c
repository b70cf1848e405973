/* registry.c - the static table of built-in block types (ngspice style).
 * To add a block type: write blocks/<type>.c exporting
 * `const rd_block_type rd_block_<type>`, declare it in blocks/blocks.h and
 * list it here. */
#include <string.h>

#include "block.h"
#include "blocks.h"

static const rd_block_type *const registry[] = {
    &rd_block_shaft_timoshenko,
    &rd_block_disc_rigid,
    &rd_block_mass_point2,
    &rd_block_spring_linear,
    &rd_block_spring_squirrel_cage,
    &rd_block_damper_linear,
    &rd_block_unbalance,
    &rd_block_bearing_ball,
    &rd_block_mrd_squeeze_film,
    NULL /* sentinel: keep last */
};

const rd_block_type *const *rd_block_registry(void)
{
    return registry;
}

const rd_block_type *rd_block_type_find(const char *name)
{
    for (const rd_block_type *const *t = registry; *t; t++)
        if (strcmp((*t)->name, name) == 0)
            return *t;
    return NULL;
}
