/* netlist_signals.c - the `signals:` section (netlist-schema §9, signals): wires from
 * a model output to a block's signal input.
 *
 *     signals:
 *       - [disc.x, env.x]           # source, then one or more inputs
 *       - [coil.i, mrd_l.current, mrd_r.current]
 *
 * Checked here (the block types are known): each destination is BLOCK.INPUT
 * of an existing block whose type has that input, and no input is wired twice;
 * a `--set` of a wired input is refused. Sources name model outputs (ports,
 * forces, extra signals, the reserved time/speed/phase): the model checks
 * them (model/wiring.c), where the ports are known.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "netlist/block.h"
#include "netlist/netlist.h"
#include "netlist/netlist_impl.h"
#include "base/rd_status.h"

static long find_block(const rd_netlist *nl, const char *name, size_t len)
{
    for (size_t i = 0; i < nl->nblocks; i++) {
        const char *bn = nl->blocks[i].name;
        if (bn && strlen(bn) == len && strncmp(bn, name, len) == 0)
            return (long)i;
    }
    return -1;
}

static void bad_block(const rd_netlist *nl, const rd_node *at, const char *name, size_t len,
                      rd_diag *d)
{
    const char **names = malloc((nl->nblocks + 1) * sizeof(*names));
    const char *s = NULL;
    if (names) {
        size_t k = 0;
        for (size_t i = 0; i < nl->nblocks; i++)
            if (nl->blocks[i].name)
                names[k++] = nl->blocks[i].name;
        names[k] = NULL;
        char word[128];
        snprintf(word, sizeof(word), "%.*s", (int)(len < 127 ? len : 127), name);
        s = rd_suggest(word, names);
    }
    rd_node_error(d, at, "signals: '%s': unknown block '%.*s'%s%s%s", at->text, (int)len, name,
                  s ? "; did you mean '" : "", s ? s : "", s ? "'?" : "");
    free(names);
}

/* check_input - dst names an input of an existing block; false (reported) otherwise. */
static bool check_input(const rd_netlist *nl, const rd_node *dst, rd_diag *d)
{
    const char *dot = strchr(dst->text, '.');
    if (!dot || !dot[1] || strchr(dot + 1, '.')) {
        rd_node_error(d, dst, "signals: '%s': an input is written BLOCK.INPUT", dst->text);
        return false;
    }
    size_t len = (size_t)(dot - dst->text);
    long bi = find_block(nl, dst->text, len);
    if (bi < 0) {
        bad_block(nl, dst, dst->text, len, d);
        return false;
    }
    const rd_netlist_block *b = &nl->blocks[bi];
    const rd_block_type *t = b->type ? rd_block_type_find(nl->types, b->type) : NULL;
    if (!t)
        return false; /* unknown type: reported with the block */
    const char *names[64];
    char list[512] = "";
    size_t n = 0;
    for (const rd_input_spec *in = t->inputs; in && in->name && n < 63; in++, n++) {
        if (strcmp(in->name, dot + 1) == 0)
            return true;
        names[n] = in->name;
        size_t used = strlen(list);
        snprintf(list + used, sizeof(list) - used, "%s%s", n ? ", " : "", in->name);
    }
    names[n] = NULL;
    const char *s = rd_suggest(dot + 1, names);
    if (n == 0)
        rd_node_error(d, dst, "signals: '%s': block '%s' (%s) has no signal inputs", dst->text,
                      b->name, t->name);
    else
        rd_node_error(d, dst, "signals: '%s': block '%s' (%s) has no input '%s'%s%s%s (inputs: %s)",
                      dst->text, b->name, t->name, dot + 1, s ? "; did you mean '" : "", s ? s : "",
                      s ? "'?" : "", list);
    return false;
}

static bool scalar_ok(const rd_node *n, const char *what, rd_diag *d)
{
    if (n->kind == RD_NODE_SCALAR && n->text[0])
        return true;
    rd_node_error(d, n, "signals: expected %s name", what);
    return false;
}

static int add_wire(rd_netlist *nl, const rd_node *src, const rd_node *dst, rd_diag *d)
{
    for (size_t w = 0; w < nl->nwires; w++)
        if (strcmp(nl->wires[w].dst->text, dst->text) == 0) {
            rd_node_error(d, dst, "signals: input '%s' is wired twice (first at line %d, col %d)",
                          dst->text, nl->wires[w].dst->line, nl->wires[w].dst->col);
            return RD_OK;
        }
    rd_netlist_wire *nw = realloc(nl->wires, (nl->nwires + 1) * sizeof(*nw));
    if (!nw)
        return RD_ENOMEM;
    nl->wires = nw;
    nl->wires[nl->nwires++] = (rd_netlist_wire){src, dst};
    return RD_OK;
}

int rd_nl_parse_signals(rd_netlist *nl, const rd_node *list, const rd_override *ov, size_t nov,
                        rd_diag *d)
{
    if (!list)
        return RD_OK;
    if (list->kind != RD_NODE_SEQ) {
        rd_node_error(d, list, "signals: expected a list of [SOURCE, BLOCK.INPUT, ...] wires");
        return RD_OK;
    }
    for (size_t i = 0; i < list->n; i++) {
        const rd_node *w = list->items[i];
        if (w->kind != RD_NODE_SEQ || w->n < 2) {
            rd_node_error(d, w, "signals: expected a wire [SOURCE, BLOCK.INPUT, ...]");
            continue;
        }
        if (!scalar_ok(w->items[0], "a source", d))
            continue;
        for (size_t k = 1; k < w->n; k++) {
            const rd_node *dst = w->items[k];
            if (!scalar_ok(dst, "an input", d) || !check_input(nl, dst, d))
                continue;
            int rc = add_wire(nl, w->items[0], dst, d);
            if (rc != RD_OK)
                return rc;
        }
    }
    for (size_t i = 0; i < nov; i++)
        for (size_t w = 0; w < nl->nwires; w++)
            if (strcmp(ov[i].target, nl->wires[w].dst->text) == 0)
                rd_diag_add(d, RD_SEV_ERROR, "command line", 0, 0,
                            "--set %s=%s: '%s' is wired in signals: (%s:%d:%d); a wired input "
                            "takes its value from the wire: remove the wire or the --set",
                            ov[i].target, ov[i].value, ov[i].target, nl->wires[w].dst->file,
                            nl->wires[w].dst->line, nl->wires[w].dst->col);
    return RD_OK;
}
