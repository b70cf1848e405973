/* block_ports.c - a block's ports, allocated to their number (block.h). */
#include <stdlib.h>

#include "base/rd_status.h"
#include "base/rd_string.h"
#include "netlist/block.h"

int rd_block_set_ports(rd_block *b, size_t n)
{
    rd_port_kind *kind = calloc(n ? n : 1, sizeof(*kind));
    char **name = calloc(n ? n : 1, sizeof(*name));
    if (!kind || !name) {
        free(kind);
        free(name);
        return RD_ENOMEM;
    }
    rd_block_free_ports(b);
    b->port_kind = kind;
    b->port_name = name;
    b->nports = n;
    return RD_OK;
}

int rd_block_set_port(rd_block *b, size_t i, rd_port_kind kind, const char *name)
{
    if (i >= b->nports || !name)
        return RD_EINVAL;
    char *copy = rd_strdup(name);
    if (!copy)
        return RD_ENOMEM;
    free(b->port_name[i]);
    b->port_name[i] = copy;
    b->port_kind[i] = kind;
    return RD_OK;
}

int rd_block_spec_ports(rd_block *b)
{
    const rd_port_spec *spec = b->type ? b->type->ports : NULL;
    size_t n = 0;
    while (spec && spec[n].name)
        n++;
    int rc = rd_block_set_ports(b, n);
    for (size_t i = 0; rc == RD_OK && i < n; i++)
        rc = rd_block_set_port(b, i, spec[i].kind, spec[i].name);
    return rc;
}

bool rd_block_ports_ok(const rd_block *b)
{
    for (size_t i = 0; i < b->nports; i++)
        if (!b->port_name[i] ||
            (b->port_kind[i] != RD_PORT_RING2 && b->port_kind[i] != RD_PORT_ROTOR4))
            return false;
    return true;
}

void rd_block_free_ports(rd_block *b)
{
    for (size_t i = 0; b->port_name && i < b->nports; i++)
        free(b->port_name[i]);
    free(b->port_name);
    free(b->port_kind);
    b->port_name = NULL;
    b->port_kind = NULL;
    b->nports = 0;
}
