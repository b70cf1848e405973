/* block_ports.c - a block's ports, allocated to their number (block.h). */
#include <stdlib.h>
#include <string.h>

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
            (b->port_kind[i] != RD_PORT_RING2 && b->port_kind[i] != RD_PORT_ROTOR4 &&
             b->port_kind[i] != RD_PORT_STATE))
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

int rd_block_inputs_init(rd_block *b)
{
    size_t n = 0;
    while (b->type->inputs && b->type->inputs[n].name)
        n++;
    b->ninputs = n;
    if (n == 0)
        return RD_OK;
    b->in = calloc(n, sizeof(double));
    b->wired = calloc(n, 1);
    if (!b->in || !b->wired)
        return RD_ENOMEM;
    size_t len = strlen(b->name);
    for (size_t w = 0; b->nl && w < b->nl->nwires; w++) {
        const char *dst = b->nl->wires[w].dst->text;
        if (strncmp(dst, b->name, len) != 0 || dst[len] != '.')
            continue;
        for (size_t i = 0; i < n; i++)
            if (strcmp(dst + len + 1, b->type->inputs[i].name) == 0)
                b->wired[i] = 1;
    }
    for (size_t i = 0; i < n; i++)
        b->in[i] = b->type->inputs[i].def;
    return RD_OK;
}

void rd_block_free_inputs(rd_block *b)
{
    free(b->in);
    free(b->wired);
    b->in = NULL;
    b->wired = NULL;
    b->ninputs = 0;
}

bool rd_block_param_wired(const rd_block *b, const char *param)
{
    for (size_t i = 0; b->wired && i < b->ninputs; i++)
        if (b->wired[i] && b->type->inputs[i].param && strcmp(b->type->inputs[i].param, param) == 0)
            return true;
    return false;
}

int rd_block_port_index(const rd_block *b, const char *name)
{
    for (size_t p = 0; p < b->nports; p++)
        if (b->port_name[p] && strcmp(b->port_name[p], name) == 0)
            return (int)p;
    return b->type && b->type->port_alias ? b->type->port_alias(b, name) : -1;
}
