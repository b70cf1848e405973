/* summary.c - summary.json writer (summary.h). */
#include "analyses/summary.h"

#include <stdlib.h>
#include <string.h>

#include "base/fileio.h"
#include "base/rd_status.h"

static bool plain_number(const char *s, double *v)
{
    char *end = NULL;
    if (!s || !*s)
        return false;
    *v = strtod(s, &end);
    return end && *end == '\0';
}

void rd_json_node(rd_json *j, const rd_netlist *nl, const rd_node *n)
{
    if (!n) {
        rd_json_null(j);
        return;
    }
    if (n->kind == RD_NODE_SCALAR) {
        const rd_node *r = nl ? rd_netlist_resolve(nl, n, NULL) : n;
        const char *t = r ? r->text : n->text;
        double v;
        if (!(r ? r->quoted : n->quoted) && plain_number(t, &v))
            rd_json_number(j, v);
        else
            rd_json_string(j, t);
        return;
    }
    if (n->kind == RD_NODE_MAP) {
        rd_json_begin_object(j);
        for (size_t i = 0; i < n->n; i++) {
            rd_json_key(j, n->pairs[i].key);
            rd_json_node(j, nl, n->pairs[i].val);
        }
        rd_json_end_object(j);
        return;
    }
    rd_json_begin_array(j);
    for (size_t i = 0; i < n->n; i++)
        rd_json_node(j, nl, n->items[i]);
    rd_json_end_array(j);
}

void rd_json_stats(rd_json *j, const rd_sim_stats *st)
{
    rd_json_begin_object(j);
    rd_json_key(j, "linear_solver");
    rd_json_string(j, st->linear);
    rd_json_key(j, "unknowns");
    rd_json_int(j, (long)st->unknowns);
    rd_json_key(j, "jacobian_nnz");
    rd_json_int(j, (long)st->nnz);
    rd_json_key(j, "half_bandwidth");
    rd_json_int(j, (long)st->bandwidth);
    rd_json_key(j, "steps");
    rd_json_int(j, st->steps);
    rd_json_key(j, "residual_evals");
    rd_json_int(j, st->res_evals);
    rd_json_key(j, "jacobian_evals");
    rd_json_int(j, st->jac_evals);
    rd_json_key(j, "error_test_failures");
    rd_json_int(j, st->err_fails);
    rd_json_key(j, "nonlinear_failures");
    rd_json_int(j, st->nl_fails);
    rd_json_key(j, "nonlinear_iterations");
    rd_json_int(j, st->nl_iters);
    rd_json_key(j, "order_histogram");
    rd_json_begin_array(j);
    for (int k = 1; k <= 5; k++)
        rd_json_int(j, st->order_hist[k]);
    rd_json_end_array(j);
    rd_json_key(j, "step_min_s");
    rd_json_number(j, st->h_min);
    rd_json_key(j, "step_max_s");
    rd_json_number(j, st->h_max);
    if (st->events > 0) { /* re-initialisations after onoff / source.step events */
        rd_json_key(j, "events");
        rd_json_int(j, st->events);
    }
    rd_json_end_object(j);
}

/* "solver_auto": the settings a time-domain run used that the netlist did not
 * write, chosen from the model (model/solver_auto.h), with the reasons; the
 * keys it wrote are listed under "given". */
void rd_json_solver_auto(rd_json *j, const rd_solver_auto *a)
{
    static const struct {
        unsigned bit;
        const char *key;
    } keys[] = {{RD_SOLVER_GIVEN_RTOL, "rtol"},
                {RD_SOLVER_GIVEN_ATOL_DISP, "atol.displacement"},
                {RD_SOLVER_GIVEN_ATOL_ROT, "atol.rotation"},
                {RD_SOLVER_GIVEN_ATOL_VEL, "atol.velocity"},
                {RD_SOLVER_GIVEN_ATOL_ANGVEL, "atol.angular_velocity"},
                {RD_SOLVER_GIVEN_MAX_ORDER, "max_order"}};
    const rd_solver_opts *o = &a->opts;
    const double val[] = {o->rtol,     o->atol_disp,   o->atol_rot,
                          o->atol_vel, o->atol_angvel, (double)o->max_order};
    rd_json_begin_object(j);
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
        if (a->chosen & keys[i].bit) {
            rd_json_key(j, keys[i].key);
            rd_json_number(j, val[i]);
        }
    if (a->chosen & RD_SOLVER_GIVEN_MAX_ORDER) {
        rd_json_key(j, "max_order_reason");
        rd_json_string(j, a->order_reason);
    }
    if (a->chosen & ~(RD_SOLVER_GIVEN_MAX_ORDER | RD_SOLVER_GIVEN_RTOL)) {
        rd_json_key(j, "length_scale_m");
        rd_json_number(j, a->length);
        rd_json_key(j, "length_from");
        rd_json_string(j, a->length_from);
        rd_json_key(j, "span_m");
        rd_json_number(j, a->span);
    }
    if (a->chosen & RD_SOLVER_GIVEN_RTOL) {
        rd_json_key(j, "amplification");
        rd_json_number(j, a->amplification);
    }
    if (a->chosen & (RD_SOLVER_GIVEN_ATOL_VEL | RD_SOLVER_GIVEN_ATOL_ANGVEL)) {
        rd_json_key(j, "velocity_frequency_rad_s");
        rd_json_number(j, a->velocity_freq);
    }
    rd_json_key(j, "excitation_rad_s");
    rd_json_number(j, a->excitation);
    rd_json_key(j, "given");
    rd_json_begin_array(j);
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
        if (o->given & keys[i].bit)
            rd_json_string(j, keys[i].key);
    rd_json_end_array(j);
    rd_json_end_object(j);
}

static void block_params(rd_json *j, const rd_netlist *nl, const rd_mblock *mb,
                         const rd_netlist_block *nb)
{
    const rd_block_type *t = mb->b.type;
    rd_json_begin_object(j);
    for (size_t i = 0; t->params && t->params[i].name; i++) {
        const rd_param_spec *ps = &t->params[i];
        const char *base = (const char *)mb->b.inst;
        if (ps->type == RD_PARAM_CUSTOM) {
            const rd_node *n = nb ? rd_node_get(nb->params, ps->name) : NULL;
            if (n) {
                rd_json_key(j, ps->name);
                rd_json_node(j, nl, n);
            }
            continue;
        }
        if ((ps->flags & RD_PF_OPTIONAL) && !mb->b.given[i])
            continue;
        rd_json_key(j, ps->name);
        if (ps->type == RD_PARAM_INT) {
            int v;
            memcpy(&v, base + ps->offset, sizeof(v));
            rd_json_int(j, v);
        } else {
            double v;
            memcpy(&v, base + ps->offset, sizeof(v));
            rd_json_number(j, v);
        }
    }
    rd_json_end_object(j);
}

static void resolved(rd_json *j, const rd_model *m)
{
    const rd_netlist *nl = m->nl;
    rd_json_begin_object(j);
    rd_json_key(j, "title");
    rd_json_string(j, nl->title);
    rd_json_key(j, "parameters");
    rd_json_begin_object(j);
    for (size_t i = 0; i < nl->nparams; i++) {
        rd_json_key(j, nl->params[i].name);
        rd_json_node(j, nl, nl->params[i].value);
    }
    rd_json_end_object(j);
    rd_json_key(j, "blocks");
    rd_json_begin_array(j);
    for (size_t i = 0; i < m->nblocks; i++) {
        rd_json_begin_object(j);
        rd_json_key(j, "name");
        rd_json_string(j, m->blocks[i].b.name);
        rd_json_key(j, "type");
        rd_json_string(j, m->blocks[i].b.type->name);
        rd_json_key(j, "params_si");
        block_params(j, nl, &m->blocks[i], i < nl->nblocks ? &nl->blocks[i] : NULL);
        rd_json_end_object(j);
    }
    rd_json_end_array(j);
    rd_json_key(j, "connections");
    rd_json_node(j, nl, rd_node_get(nl->root, "connections"));
    rd_json_key(j, "solver");
    rd_json_node(j, nl, rd_node_get(nl->root, "solver"));
    rd_json_key(j, "analyses");
    rd_json_node(j, nl, rd_node_get(nl->root, "analyses"));
    rd_json_end_object(j);
}

void rd_json_report(rd_json *j, const rd_an_report *r)
{
    rd_json_begin_object(j);
    rd_json_key(j, "name");
    rd_json_string(j, r->name);
    rd_json_key(j, "type");
    rd_json_string(j, r->type);
    rd_json_key(j, "status");
    rd_json_string(j, r->status);
    if (r->message && r->message[0]) {
        rd_json_key(j, "message");
        rd_json_string(j, r->message);
    }
    rd_json_key(j, "warnings");
    rd_json_begin_array(j);
    for (size_t i = 0; i < r->nwarn; i++)
        rd_json_string(j, r->warnings[i]);
    rd_json_end_array(j);
    rd_json_key(j, "files");
    rd_json_begin_array(j);
    for (size_t i = 0; i < r->nfiles; i++) {
        rd_json_begin_object(j);
        rd_json_key(j, "path");
        rd_json_string(j, r->files[i].path);
        rd_json_key(j, "role");
        rd_json_string(j, r->files[i].role);
        rd_json_end_object(j);
    }
    rd_json_end_array(j);
    rd_json_key(j, "stats");
    if (r->has_stats)
        rd_json_stats(j, &r->stats);
    else {
        rd_json_begin_object(j);
        rd_json_end_object(j);
    }
    if (r->has_stats) {
        rd_json_key(j, "solver_auto");
        rd_json_solver_auto(j, &r->sauto);
    }
    rd_json_key(j, "results");
    rd_json_begin_object(j);
    for (size_t i = 0; i < r->nres; i++) {
        rd_json_key(j, r->res[i].key);
        if (r->res[i].is_str)
            rd_json_string(j, r->res[i].str);
        else
            rd_json_number(j, r->res[i].num);
    }
    rd_json_end_object(j);
    rd_json_key(j, "units");
    rd_json_begin_object(j);
    for (size_t i = 0; i < r->nres; i++)
        if (!r->res[i].is_str && r->res[i].unit[0]) {
            rd_json_key(j, r->res[i].key);
            rd_json_string(j, r->res[i].unit);
        }
    rd_json_end_object(j);
    rd_json_key(j, "wall_s");
    rd_json_number(j, r->wall_s);
    rd_json_end_object(j);
}

/* object_end - the '}' that closes the JSON object starting at s ('{'), or
 * NULL when the text ends first (strings with their escapes skipped). */
static const char *object_end(const char *s)
{
    int depth = 0;
    for (; *s; s++) {
        if (*s == '"') {
            for (s++; *s && *s != '"'; s++)
                if (*s == '\\' && s[1])
                    s++;
            if (!*s)
                return NULL;
        } else if (*s == '{' || *s == '[') {
            depth++;
        } else if ((*s == '}' || *s == ']') && --depth == 0) {
            return *s == '}' ? s : NULL;
        }
    }
    return NULL;
}

/* redone - whether the record rec (its text) is of an analysis this run
 * reported: its first "name" is one of reps'. */
static bool redone(const char *rec, size_t len, const rd_an_report *reps, size_t n)
{
    static const char key[] = "\"name\": \"";
    const char *k = strstr(rec, key);
    if (!k || k >= rec + len)
        return false;
    k += sizeof(key) - 1;
    const char *e = strchr(k, '"');
    for (size_t i = 0; e && i < n; i++)
        if (reps[i].name && strlen(reps[i].name) == (size_t)(e - k) &&
            strncmp(reps[i].name, k, (size_t)(e - k)) == 0)
            return true;
    return false;
}

/* keep_earlier - the records of an earlier summary.json at path (written by
 * this writer) of the analyses this run did not redo, copied as they were
 * with "earlier_run": true in front, so that `run --analysis X` into a folder
 * keeps the record of the files the other analyses left there (issue 19
 * item 4). A file of another shape gives nothing. */
static void keep_earlier(rd_json *j, const char *path, const rd_an_report *reps, size_t n)
{
    char *old = rd_file_read(path, NULL);
    const char *s = old ? strstr(old, "\n  \"analyses\": [") : NULL;
    for (s = s ? strchr(s, '[') + 1 : NULL; s;) {
        s += strspn(s, " \t\r\n,");
        const char *e = *s == '{' ? object_end(s) : NULL;
        if (!e)
            break;
        size_t len = (size_t)(e - s) + 1;
        char *rec = redone(s, len, reps, n) ? NULL : malloc(len + 32);
        if (rec) {
            bool marked =
                strstr(s, "\"earlier_run\": true") && strstr(s, "\"earlier_run\": true") < e;
            snprintf(rec, len + 32, "{%s%.*s", marked ? "" : "\n      \"earlier_run\": true,",
                     (int)(len - 1), s + 1);
            rd_json_raw(j, rec);
            free(rec);
        }
        s = e + 1;
    }
    free(old);
}

/* build_warnings - the warnings of the model's load and build as texts. */
static void build_warnings(rd_json *j, const rd_diag *build)
{
    rd_json_key(j, "warnings");
    rd_json_begin_array(j);
    for (size_t i = 0; build && i < build->n; i++) {
        char *t = build->items[i].sev == RD_SEV_WARNING ? rd_diag_text(&build->items[i]) : NULL;
        if (t)
            rd_json_string(j, t);
        free(t);
    }
    rd_json_end_array(j);
}

int rd_summary_write(const char *path, const rd_run_opts *o, const rd_model *m,
                     const rd_diag *build, const rd_an_report *reps, size_t n)
{
    rd_afile f;
    int rc = rd_afile_open(&f, path, &o->sink);
    if (rc != RD_OK)
        return rc;
    rd_json j;
    rd_json_init(&j, f.fp, 2);
    rd_json_begin_object(&j);
    rd_json_key(&j, "rotordyn");
    rd_json_string(&j, RD_VERSION);
    rd_json_key(&j, "netlist");
    rd_json_string(&j, o->netlist_path);
    rd_json_key(&j, "overrides");
    rd_json_begin_object(&j);
    for (size_t i = 0; i < o->nov; i++) {
        rd_json_key(&j, o->ov[i].target);
        rd_json_string(&j, o->ov[i].value);
    }
    rd_json_end_object(&j);
    build_warnings(&j, build);
    rd_json_key(&j, "resolved");
    resolved(&j, m);
    rd_json_key(&j, "analyses");
    rd_json_begin_array(&j);
    for (size_t i = 0; i < n; i++)
        rd_json_report(&j, &reps[i]);
    keep_earlier(&j, path, reps, n);
    rd_json_end_array(&j);
    rd_json_end_object(&j);
    return rd_afile_commit(&f);
}
