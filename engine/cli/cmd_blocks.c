/* cmd_blocks.c - `rotordyn blocks [TYPE]`: the block types, documented from
 * their own spec tables (so the documentation cannot drift from the code). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "blocks/blocks.h"
#include "cli/cli.h"
#include "netlist/block.h"
#include "io/node.h"

static void describe(const rd_block_type *t)
{
    printf("%s\n  %s\n\nports:\n", t->name, t->doc ? t->doc : "");
    if (!t->ports)
        printf("  n0..nN (rotor4: x, y, tx, ty), set by the parameters\n");
    for (const rd_port_spec *p = t->ports; p && p->name; p++)
        printf("  %-10s %-7s %s\n", p->name,
               p->kind == RD_PORT_ROTOR4  ? "rotor4"
               : p->kind == RD_PORT_STATE ? "state"
                                          : "ring2",
               p->doc ? p->doc : "");
    if (t->ports && !t->ports[0].name)
        printf("  (none)\n");
    printf("\nparameters (unit, default, allowed):\n");
    for (const rd_param_spec *p = t->params; p && p->name; p++) {
        char def[48], rng[64];
        if (p->flags & RD_PF_REQUIRED)
            snprintf(def, sizeof(def), "required");
        else if (p->flags & RD_PF_OPTIONAL || p->type == RD_PARAM_CUSTOM)
            snprintf(def, sizeof(def), "optional");
        else
            snprintf(def, sizeof(def), "%g", p->def);
        rd_param_range_text(p, rng, sizeof(rng));
        printf("  %-22s %-10s %-10s %-14s %s\n", p->name, p->unit ? p->unit : "-", def,
               p->type == RD_PARAM_CUSTOM ? "" : rng, p->doc ? p->doc : "");
    }
    printf("\nsignals:\n  x, y [m]       first port's displacement\n"
           "  fx, fy [N]     force the block exerts on its first port\n"
           "  PORT.DOF       x y tx ty vx vy vtx vty of any port\n");
    for (const rd_signal_spec *s = t->signals; s && s->name; s++)
        printf("  %-14s [%s] %s\n", s->name, s->unit, s->doc ? s->doc : "");
    if (!t->inputs || !t->inputs[0].name)
        return;
    printf("\ninputs (wire them in signals:; unit, value when unwired):\n");
    for (const rd_input_spec *in = t->inputs; in->name; in++) {
        char def[48];
        if (in->required)
            snprintf(def, sizeof(def), "required");
        else if (in->param)
            snprintf(def, sizeof(def), "param %s", in->param);
        else
            snprintf(def, sizeof(def), "%g", in->def);
        printf("  %-14s %-6s %-16s %s\n", in->name, in->unit ? in->unit : "-", def,
               in->doc ? in->doc : "");
    }
}

/* The error for an unknown TYPE, with the closest name of the table. */
static void unknown_type(const rd_block_type *const *reg, const char *type)
{
    size_t n = 0;
    while (reg[n])
        n++;
    const char **names = malloc((n + 1) * sizeof(*names));
    for (size_t i = 0; names && i <= n; i++)
        names[i] = reg[i] ? reg[i]->name : NULL;
    const char *sug = names ? rd_suggest(type, names) : NULL;
    fprintf(stderr, "rotordyn: error: unknown block type '%s'%s%s%s\n", type,
            sug ? "; did you mean '" : "", sug ? sug : "", sug ? "'?" : "");
    free(names);
}

int rd_cmd_blocks(int argc, char **argv)
{
    const rd_block_type *const *reg = rd_blocks_builtin();
    if (argc < 2) {
        printf("block types (rotordyn blocks TYPE for details):\n");
        for (const rd_block_type *const *t = reg; *t; t++)
            printf("  %-22s %.70s%s\n", (*t)->name, (*t)->doc ? (*t)->doc : "",
                   (*t)->doc && strlen((*t)->doc) > 70 ? "..." : "");
        return 0;
    }
    const rd_block_type *t = rd_block_type_find(reg, argv[1]);
    if (!t) {
        unknown_type(reg, argv[1]);
        return 2;
    }
    describe(t);
    return 0;
}
