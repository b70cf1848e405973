/* block_param.c - read a block's parameters by name through its spec table. */
#include <string.h>

#include "netlist/block.h"

bool rd_block_param(const rd_block *b, const char *name, double *value)
{
    for (const rd_param_spec *p = b->type->params; p && p->name; p++) {
        if (strcmp(p->name, name) != 0)
            continue;
        const char *base = (const char *)b->inst;
        if (p->type == RD_PARAM_REAL) {
            memcpy(value, base + p->offset, sizeof(double));
            return true;
        }
        if (p->type == RD_PARAM_INT) {
            int v;
            memcpy(&v, base + p->offset, sizeof(int));
            *value = v;
            return true;
        }
        return false;
    }
    return false;
}

const rd_block_type *rd_block_type_find(const rd_block_type *const *types, const char *name)
{
    for (const rd_block_type *const *t = types; t && *t; t++)
        if (strcmp((*t)->name, name) == 0)
            return *t;
    return NULL;
}
