/* api_types.c - the block types as JSON for embedding hosts (rd_api.h), from
 * the same spec tables `rotordyn blocks` prints (netlist/block.h). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/api_impl.h"
#include "blocks/blocks.h"
#include "io/json.h"
#include "netlist/block.h"

static void param_json(rd_json *j, const rd_param_spec *p)
{
    char rng[64];
    if (p->type == RD_PARAM_CUSTOM && p->range == RD_RANGE_ANY)
        rng[0] = '\0'; /* a custom parameter's range is its own setup's */
    else
        rd_param_range_text(p, rng, sizeof rng);
    rd_json_begin_object(j);
    rd_json_key(j, "name");
    rd_json_string(j, p->name);
    rd_json_key(j, "unit");
    rd_json_string(j, p->unit ? p->unit : "");
    rd_json_key(j, "default");
    if (p->flags & RD_PF_REQUIRED)
        rd_json_string(j, "required");
    else if (p->flags & RD_PF_OPTIONAL || p->type == RD_PARAM_CUSTOM)
        rd_json_string(j, "optional");
    else
        rd_json_number(j, p->def);
    rd_json_key(j, "allowed");
    rd_json_string(j, rng);
    rd_json_key(j, "doc");
    rd_json_string(j, p->doc ? p->doc : "");
    rd_json_end_object(j);
}

static void type_json(rd_json *j, const rd_block_type *t)
{
    rd_json_begin_object(j);
    rd_json_key(j, "name");
    rd_json_string(j, t->name);
    rd_json_key(j, "doc");
    rd_json_string(j, t->doc ? t->doc : "");
    rd_json_key(j, "ports");
    rd_json_begin_array(j);
    for (const rd_port_spec *p = t->ports; p && p->name; p++) {
        rd_json_begin_object(j);
        rd_json_key(j, "name");
        rd_json_string(j, p->name);
        rd_json_key(j, "kind");
        rd_json_string(j, p->kind == RD_PORT_ROTOR4 ? "rotor4" : "ring2");
        rd_json_key(j, "doc");
        rd_json_string(j, p->doc ? p->doc : "");
        rd_json_end_object(j);
    }
    rd_json_end_array(j);
    rd_json_key(j, "params");
    rd_json_begin_array(j);
    for (const rd_param_spec *p = t->params; p && p->name; p++)
        param_json(j, p);
    rd_json_end_array(j);
    rd_json_key(j, "signals");
    rd_json_begin_array(j);
    for (const rd_signal_spec *s = t->signals; s && s->name; s++) {
        rd_json_begin_object(j);
        rd_json_key(j, "name");
        rd_json_string(j, s->name);
        rd_json_key(j, "unit");
        rd_json_string(j, s->unit);
        rd_json_key(j, "doc");
        rd_json_string(j, s->doc ? s->doc : "");
        rd_json_end_object(j);
    }
    rd_json_end_array(j);
    rd_json_end_object(j);
}

char *rd_api_block_types_json(const char *type)
{
    const rd_block_type *const *reg = rd_blocks_builtin();
    const rd_block_type *one = type ? rd_block_type_find(reg, type) : NULL;
    if (type && !one)
        return NULL;
    char *text = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&text, &len);
    if (!fp)
        return NULL;
    rd_json j;
    rd_json_init(&j, fp, 0);
    rd_json_begin_array(&j);
    for (const rd_block_type *const *t = reg; *t; t++)
        if (!one || *t == one)
            type_json(&j, *t);
    rd_json_end_array(&j);
    bool bad = ferror(fp) != 0;
    if (fclose(fp) != 0 || bad) {
        free(text);
        return NULL;
    }
    return text;
}
