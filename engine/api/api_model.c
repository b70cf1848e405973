/* api_model.c - handles of the embedding API: load, set, diagnostics and
 * what a model has (rd_api.h). */
#include <stdlib.h>
#include <string.h>

#include "api/api_impl.h"
#include "base/rd_status.h"
#include "base/rd_string.h"
#include "blocks/blocks.h"
#include "netlist/block.h"

const char *rd_api_version(void)
{
    return RD_VERSION;
}

static void collect(void *ctx, const rd_diag_item *it)
{
    rd_api_model *m = ctx;
    rd_diag_add(&m->d, it->sev, it->file, it->line, it->col, "%s", it->msg);
}

rd_sink api_sink(rd_api_model *m)
{
    return (rd_sink){.fn = collect, .ctx = m};
}

void api_reset_diag(rd_api_model *m)
{
    rd_diag_free(&m->d);
    rd_diag_init(&m->d);
}

rd_api_model *rd_api_model_new(void)
{
    rd_api_model *m = calloc(1, sizeof(*m));
    if (m)
        rd_diag_init(&m->d);
    return m;
}

static void drop_model(rd_api_model *m)
{
    rd_model_free(&m->model);
    free(m->sig);
    m->sig = NULL;
    m->nsig = 0;
}

void rd_api_model_free(rd_api_model **mp)
{
    if (!mp || !*mp)
        return;
    rd_api_model *m = *mp;
    drop_model(m);
    for (size_t i = 0; i < m->nset; i++) {
        free(m->set[i].target);
        free(m->set[i].value);
    }
    free(m->set);
    free(m->ov);
    rd_diag_free(&m->d);
    free(m);
    *mp = NULL;
}

/* The signals a block offers, as rd_signal_parse resolves them: BLOCK.x/y/fx/fy,
 * every port's DOFs and the type's extra signals (netlist-schema §8). */
static int add_signal(rd_api_model *m, size_t *cap, const char *text)
{
    if (m->nsig == *cap) {
        size_t nc = *cap ? 2 * *cap : 64;
        rd_signal *ns = realloc(m->sig, nc * sizeof(*ns));
        if (!ns)
            return RD_ENOMEM;
        m->sig = ns;
        *cap = nc;
    }
    if (rd_signal_parse(m->model, text, &m->sig[m->nsig], NULL, NULL) == RD_OK)
        m->nsig++;
    return RD_OK;
}

static int list_signals(rd_api_model *m)
{
    static const char *const first[] = {"x", "y", "fx", "fy", NULL};
    static const char *const r4[] = {"x", "y", "tx", "ty", "vx", "vy", "vtx", "vty", NULL};
    static const char *const r2[] = {"x", "y", "vx", "vy", NULL};
    size_t cap = 0;
    char buf[200];
    int rc = RD_OK;
    for (size_t b = 0; rc == RD_OK && b < m->model->nblocks; b++) {
        const rd_block *blk = &m->model->blocks[b].b;
        for (const char *const *s = first; rc == RD_OK && *s; s++) {
            snprintf(buf, sizeof buf, "%s.%s", blk->name, *s);
            rc = add_signal(m, &cap, buf);
        }
        for (size_t p = 0; rc == RD_OK && p < blk->nports; p++) {
            const char *const *dofs = blk->port_kind[p] == RD_PORT_ROTOR4 ? r4 : r2;
            for (const char *const *s = dofs; rc == RD_OK && *s; s++) {
                snprintf(buf, sizeof buf, "%s.%s.%s", blk->name, blk->port_name[p], *s);
                rc = add_signal(m, &cap, buf);
            }
        }
        for (const rd_signal_spec *e = blk->type->signals; rc == RD_OK && e && e->name; e++) {
            snprintf(buf, sizeof buf, "%s.%s", blk->name, e->name);
            rc = add_signal(m, &cap, buf);
        }
    }
    return rc;
}

/* Take the netlist nl (NULL: its load failed) as m's new model. */
static int adopt(rd_api_model *m, rd_netlist *nl)
{
    rd_model *mod = nl ? rd_model_build(nl, &m->d) : NULL; /* takes nl */
    if (!mod)
        return RD_EINVAL;
    drop_model(m);
    m->model = mod;
    if (list_signals(m) != RD_OK) {
        drop_model(m);
        rd_diag_add(&m->d, RD_SEV_ERROR, NULL, 0, 0, "out of memory");
        return RD_ENOMEM;
    }
    return RD_OK;
}

int rd_api_load_file(rd_api_model *m, const char *path)
{
    api_reset_diag(m);
    drop_model(m);
    rd_netlist *nl =
        rd_netlist_load(path, rd_blocks_builtin(), rd_analysis_names(), m->ov, m->nset, &m->d);
    return adopt(m, nl);
}

int rd_api_load_text(rd_api_model *m, const char *name, const char *text, size_t len,
                     const char *dir)
{
    api_reset_diag(m);
    drop_model(m);
    rd_netlist *nl =
        rd_netlist_load_text(name ? name : "<string>", text, len, dir, rd_blocks_builtin(),
                             rd_analysis_names(), m->ov, m->nset, &m->d);
    return adopt(m, nl);
}

static void refresh_ov(rd_api_model *m)
{
    for (size_t i = 0; i < m->nset; i++)
        m->ov[i] = (rd_override){.target = m->set[i].target, .value = m->set[i].value};
}

/* Grow m->set and m->ov to hold one more setting. */
static int reserve_set(rd_api_model *m)
{
    if (m->nset < m->capset)
        return RD_OK;
    size_t nc = m->capset ? 2 * m->capset : 8;
    api_setting *ns = realloc(m->set, nc * sizeof(*ns));
    if (!ns)
        return RD_ENOMEM;
    m->set = ns;
    rd_override *no = realloc(m->ov, nc * sizeof(*no));
    if (!no)
        return RD_ENOMEM;
    m->ov = no;
    m->capset = nc;
    refresh_ov(m);
    return RD_OK;
}

int rd_api_set(rd_api_model *m, const char *target, const char *value)
{
    api_reset_diag(m);
    size_t i = 0;
    while (i < m->nset && strcmp(m->set[i].target, target) != 0)
        i++;
    char *nv = rd_strdup(value);
    char *nt = i < m->nset ? NULL : rd_strdup(target);
    if (!nv || (i == m->nset && (!nt || reserve_set(m) != RD_OK))) {
        free(nv);
        free(nt);
        return RD_ENOMEM;
    }
    char *old = NULL;
    if (i < m->nset) {
        old = m->set[i].value;
        m->set[i].value = nv;
    } else {
        m->set[m->nset++] = (api_setting){.target = nt, .value = nv};
    }
    refresh_ov(m);
    if (!m->model) {
        free(old);
        return RD_OK;
    }
    rd_model *keep = m->model;
    rd_netlist *nl = rd_netlist_reload(keep->nl, m->ov, m->nset, &m->d);
    rd_model *mod = nl ? rd_model_build(nl, &m->d) : NULL;
    if (!mod) { /* undo: the model and the settings stay as they were */
        if (old) {
            free(m->set[i].value);
            m->set[i].value = old;
        } else {
            m->nset--;
            free(m->set[m->nset].target);
            free(m->set[m->nset].value);
        }
        refresh_ov(m);
        return RD_EINVAL;
    }
    free(old);
    m->model = NULL;
    drop_model(m);
    rd_model_free(&keep);
    m->model = mod;
    return list_signals(m);
}

bool rd_api_loaded(const rd_api_model *m)
{
    return m && m->model;
}

size_t rd_api_ndiag(const rd_api_model *m)
{
    return m->d.n;
}

const rd_diag_item *rd_api_diag(const rd_api_model *m, size_t i)
{
    return i < m->d.n ? &m->d.items[i] : NULL;
}

size_t rd_api_nerrors(const rd_api_model *m)
{
    return m->d.nerrors - m->d.nrepeated;
}

const char *rd_api_title(const rd_api_model *m)
{
    return m->model && m->model->nl->title ? m->model->nl->title : "";
}

size_t rd_api_ndof(const rd_api_model *m)
{
    return m->model ? m->model->ndof : 0;
}

size_t rd_api_nblocks(const rd_api_model *m)
{
    return m->model ? m->model->nblocks : 0;
}

int rd_api_block(const rd_api_model *m, size_t i, const char **name, const char **type)
{
    if (!m->model || i >= m->model->nblocks)
        return RD_EINVAL;
    *name = m->model->blocks[i].b.name;
    *type = m->model->blocks[i].b.type->name;
    return RD_OK;
}

size_t rd_api_nsignals(const rd_api_model *m)
{
    return m->model ? m->nsig : 0;
}

int rd_api_signal(const rd_api_model *m, size_t i, const char **name, const char **unit)
{
    if (!m->model || i >= m->nsig)
        return RD_EINVAL;
    *name = m->sig[i].name;
    *unit = m->sig[i].unit;
    return RD_OK;
}

size_t rd_api_nanalyses(const rd_api_model *m)
{
    return m->model ? m->model->nl->nanalyses : 0;
}

int rd_api_analysis(const rd_api_model *m, size_t i, const char **name, const char **type)
{
    if (!m->model || i >= m->model->nl->nanalyses)
        return RD_EINVAL;
    *name = rd_an_string(m->model->nl->analyses[i], "name", "");
    *type = rd_an_string(m->model->nl->analyses[i], "type", "");
    return RD_OK;
}

const char *const *rd_api_analysis_types(void)
{
    return rd_analysis_names();
}
