/* node.c - YAML (libyaml document API) to an owned rd_node tree (node.h).
 *
 * libyaml's loader keeps an alias as a second reference to the anchored node,
 * so a "billion laughs" document is small in memory but huge once copied. The
 * copy counts every node it makes and stops at RD_YAML_MAX_NODES; it also
 * bounds the nesting depth (a self-referencing anchor would never end).
 * Before that, a pass over libyaml's event stream (prescan) bounds the depth
 * and the node count as written while reading, so a hostile document is
 * refused in time proportional to what was read.
 * Duplicate keys, which libyaml accepts, are found here: all are reported,
 * each with a note at the first occurrence.
 */
#include "io/node.h"

#include <errno.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#include "base/fileio.h"
#include "base/rd_status.h"
#include "base/rd_string.h"

#define RD_YAML_MAX_NODES 100000u     /* expanded nodes per document */
#define RD_YAML_MAX_DEPTH 200         /* nesting depth */
#define RD_YAML_MAX_BYTES (64u << 20) /* file size */

/* A key error found during the copy; all are reported at the end, in file order. */
typedef struct key_err {
    int line, col;   /* the offending key */
    int fline, fcol; /* its first occurrence */
    char *key;       /* owned; NULL for a key that is not a scalar */
} key_err;

typedef struct loader {
    yaml_document_t *doc;
    const char *file; /* the root's shared copy */
    rd_diag *d;
    size_t count; /* nodes made so far */
    int depth;
    size_t nerr; /* duplicate keys, non-scalar keys */
    key_err *errs;
    size_t nerrs, caperrs;
    bool fatal; /* out of memory or a bound was hit: stop copying */
} loader;

void rd_node_free(rd_node **np)
{
    if (!np || !*np)
        return;
    rd_node *n = *np;
    free(n->text);
    for (size_t i = 0; n->pairs && i < n->n; i++) {
        free(n->pairs[i].key);
        rd_node_free(&n->pairs[i].val);
    }
    for (size_t i = 0; n->items && i < n->n; i++)
        rd_node_free(&n->items[i]);
    free(n->pairs);
    free(n->items);
    free(n); /* the root's file name lives in the same block */
    *np = NULL;
}

/* new_node - a zeroed node; when file_copy is not NULL the node is a root
 * and the file name is stored right behind it (is_root). */
static rd_node *new_node(rd_node_kind kind, const char *file, const char *file_copy)
{
    size_t extra = file_copy ? strlen(file_copy) + 1 : 0;
    rd_node *n = calloc(1, sizeof(*n) + extra);
    if (!n)
        return NULL;
    n->kind = kind;
    if (file_copy) {
        memcpy((char *)(n + 1), file_copy, extra);
        n->file = (const char *)(n + 1);
    } else {
        n->file = file;
    }
    return n;
}

static void load_error(loader *L, int line, int col, const char *msg, const char *arg)
{
    rd_diag_add(L->d, RD_SEV_ERROR, L->file, line, col, msg, arg);
}

/* add_key_err - remember a key error (counted even when memory runs out). */
static void add_key_err(loader *L, int line, int col, int fline, int fcol, const char *key)
{
    L->nerr++;
    if (L->nerrs == L->caperrs) {
        size_t cap = L->caperrs ? 2 * L->caperrs : 16;
        key_err *e = realloc(L->errs, cap * sizeof(*e));
        if (!e)
            return;
        L->errs = e;
        L->caperrs = cap;
    }
    char *k = key ? rd_strdup(key) : NULL;
    if (key && !k)
        return;
    L->errs[L->nerrs++] = (key_err){line, col, fline, fcol, k};
}

static int key_err_cmp(const void *a, const void *b)
{
    const key_err *x = a, *y = b;
    if (x->line != y->line)
        return (x->line > y->line) - (x->line < y->line);
    return (x->col > y->col) - (x->col < y->col);
}

/* flush_key_errs - report the key errors sorted by position, each duplicate
 * with a note at the first occurrence. */
static void flush_key_errs(loader *L)
{
    if (L->nerrs)
        qsort(L->errs, L->nerrs, sizeof(*L->errs), key_err_cmp);
    for (size_t i = 0; i < L->nerrs; i++) {
        const key_err *e = &L->errs[i];
        if (!e->key) {
            load_error(L, e->line, e->col, "a mapping key must be a plain scalar%s", "");
            continue;
        }
        load_error(L, e->line, e->col, "duplicate key '%s'", e->key);
        rd_diag_add(L->d, RD_SEV_NOTE, L->file, e->fline, e->fcol, "'%s' first defined here",
                    e->key);
        free(e->key);
    }
    free(L->errs);
    L->errs = NULL;
    L->nerrs = L->caperrs = 0;
}

static rd_node *convert(loader *L, yaml_node_t *y, const char *root_file);

/* key_cmp - order pair indices by key, then by position in the map. */
typedef struct key_ref {
    const char *key;
    size_t idx;
} key_ref;

static int key_cmp(const void *a, const void *b)
{
    const key_ref *x = a, *y = b;
    int c = strcmp(x->key, y->key);
    if (c)
        return c;
    return (x->idx > y->idx) - (x->idx < y->idx);
}

/* check_duplicates - report every repeated key of map m in file order. */
static void check_duplicates(loader *L, const rd_node *m)
{
    if (m->n < 2)
        return;
    key_ref *r = malloc(m->n * sizeof(*r));
    size_t *first = malloc(m->n * sizeof(*first));
    if (!r || !first) {
        free(r);
        free(first);
        L->fatal = true;
        load_error(L, m->line, m->col, "out of memory%s", "");
        return;
    }
    for (size_t i = 0; i < m->n; i++) {
        r[i] = (key_ref){m->pairs[i].key, i};
        first[i] = i;
    }
    qsort(r, m->n, sizeof(*r), key_cmp);
    for (size_t i = 1; i < m->n; i++)
        if (strcmp(r[i].key, r[i - 1].key) == 0)
            first[r[i].idx] = first[r[i - 1].idx];
    for (size_t i = 0; i < m->n; i++) {
        if (first[i] == i)
            continue;
        const rd_node_pair *p = &m->pairs[i], *f = &m->pairs[first[i]];
        add_key_err(L, p->line, p->col, f->line, f->col, p->key);
    }
    free(r);
    free(first);
}

static int convert_map(loader *L, yaml_node_t *y, rd_node *n)
{
    size_t cnt = (size_t)(y->data.mapping.pairs.top - y->data.mapping.pairs.start);
    n->pairs = calloc(cnt ? cnt : 1, sizeof(*n->pairs));
    if (!n->pairs)
        return -1;
    for (size_t i = 0; i < cnt; i++) {
        yaml_node_pair_t *yp = &y->data.mapping.pairs.start[i];
        yaml_node_t *k = yaml_document_get_node(L->doc, yp->key);
        yaml_node_t *v = yaml_document_get_node(L->doc, yp->value);
        if (!k || !v)
            return -1;
        int kl = (int)k->start_mark.line + 1, kc = (int)k->start_mark.column + 1;
        if (k->type != YAML_SCALAR_NODE) {
            add_key_err(L, kl, kc, 0, 0, NULL);
            continue;
        }
        rd_node_pair *p = &n->pairs[n->n];
        p->key = rd_strdup_len((const char *)k->data.scalar.value, k->data.scalar.length);
        if (!p->key)
            return -1;
        p->line = kl;
        p->col = kc;
        n->n++;
        p->val = convert(L, v, NULL);
        if (!p->val)
            return -1;
    }
    check_duplicates(L, n);
    return 0;
}

static int convert_seq(loader *L, yaml_node_t *y, rd_node *n)
{
    size_t cnt = (size_t)(y->data.sequence.items.top - y->data.sequence.items.start);
    n->items = calloc(cnt ? cnt : 1, sizeof(*n->items));
    if (!n->items)
        return -1;
    for (size_t i = 0; i < cnt; i++) {
        yaml_node_t *v = yaml_document_get_node(L->doc, y->data.sequence.items.start[i]);
        if (!v)
            return -1;
        n->items[i] = convert(L, v, NULL);
        if (!n->items[i])
            return -1;
        n->n++;
    }
    return 0;
}

static rd_node *convert(loader *L, yaml_node_t *y, const char *root_file)
{
    int line = (int)y->start_mark.line + 1, col = (int)y->start_mark.column + 1;
    if (L->fatal)
        return NULL;
    /* the prescan bounded the nodes as written: only aliases can get here */
    if (++L->count > RD_YAML_MAX_NODES) {
        load_error(L, line, col, "document too large: more than %s nodes after alias expansion",
                   "100000");
        L->fatal = true;
        return NULL;
    }
    if (L->depth >= RD_YAML_MAX_DEPTH) {
        load_error(L, line, col, "document nested too deeply (more than %s levels)", "200");
        L->fatal = true;
        return NULL;
    }
    rd_node_kind kind = y->type == YAML_MAPPING_NODE    ? RD_NODE_MAP
                        : y->type == YAML_SEQUENCE_NODE ? RD_NODE_SEQ
                                                        : RD_NODE_SCALAR;
    rd_node *n = new_node(kind, L->file, root_file);
    if (!n)
        goto oom;
    if (root_file)
        L->file = n->file;
    n->line = line;
    n->col = col;
    int rc = 0;
    L->depth++;
    if (kind == RD_NODE_SCALAR) {
        n->text = rd_strdup_len((const char *)y->data.scalar.value, y->data.scalar.length);
        /* a "\0" escape would silently cut the C string that every user of
         * the tree reads: refuse it (e.g. a file name "a\0b" would write "a") */
        if (memchr(y->data.scalar.value, '\0', y->data.scalar.length)) {
            load_error(L, line, col, "a string must not contain a NUL byte ('\\0')%s", "");
            L->nerr++;
        }
        n->quoted = y->data.scalar.style == YAML_SINGLE_QUOTED_SCALAR_STYLE ||
                    y->data.scalar.style == YAML_DOUBLE_QUOTED_SCALAR_STYLE;
        rc = n->text ? 0 : -1;
    } else if (kind == RD_NODE_MAP) {
        rc = convert_map(L, y, n);
    } else {
        rc = convert_seq(L, y, n);
    }
    L->depth--;
    if (rc == 0)
        return n;
    rd_node_free(&n);
oom:
    if (!L->fatal) {
        load_error(L, line, col, "out of memory while copying the document%s", "");
        L->fatal = true;
    }
    return NULL;
}

/* offset_pos - 1-based line and column of byte offset off in text. */
static void offset_pos(const char *text, size_t len, size_t off, int *line, int *col)
{
    *line = 1;
    *col = 1;
    for (size_t i = 0; i < off && i < len; i++) {
        if (text[i] == '\n') {
            ++*line;
            *col = 1;
        } else {
            ++*col;
        }
    }
}

static void report_parse_error(const yaml_parser_t *p, const char *name, const char *text,
                               size_t len, rd_diag *d)
{
    const char *problem = p->problem ? p->problem : "unknown YAML error";
    if (p->error == YAML_MEMORY_ERROR) {
        rd_diag_add(d, RD_SEV_ERROR, name, 0, 0, "out of memory while parsing");
    } else if (p->error == YAML_READER_ERROR) {
        int line, col;
        offset_pos(text, len, p->problem_offset, &line, &col);
        if (p->problem_value != -1)
            rd_diag_add(d, RD_SEV_ERROR, name, line, col, "%s (#%X at byte %zu)", problem,
                        (unsigned)p->problem_value, p->problem_offset);
        else
            rd_diag_add(d, RD_SEV_ERROR, name, line, col, "%s (at byte %zu)", problem,
                        p->problem_offset);
    } else if (p->context) {
        rd_diag_add(d, RD_SEV_ERROR, name, (int)p->problem_mark.line + 1,
                    (int)p->problem_mark.column + 1, "%s (%s at line %d col %d)", problem,
                    p->context, (int)p->context_mark.line + 1, (int)p->context_mark.column + 1);
    } else {
        rd_diag_add(d, RD_SEV_ERROR, name, (int)p->problem_mark.line + 1,
                    (int)p->problem_mark.column + 1, "%s", problem);
    }
}

/* check_single_document - a second document in the stream is an error. */
static bool check_single_document(yaml_parser_t *p, const char *name, const char *text, size_t len,
                                  rd_diag *d)
{
    yaml_document_t doc2;
    if (!yaml_parser_load(p, &doc2)) {
        report_parse_error(p, name, text, len, d);
        return false;
    }
    yaml_node_t *r = yaml_document_get_root_node(&doc2);
    bool ok = r == NULL;
    if (!ok)
        rd_diag_add(d, RD_SEV_ERROR, name, (int)r->start_mark.line + 1,
                    (int)r->start_mark.column + 1,
                    "more than one YAML document in the file (only one is allowed)");
    yaml_document_delete(&doc2);
    return ok;
}

/* prescan_event - account for one event of the stream in *depth (enclosing
 * collections) and *nodes; false, with the error in d, when a bound is hit. */
static bool prescan_event(const yaml_event_t *e, const char *name, int *depth, size_t *nodes,
                          rd_diag *d)
{
    int line = (int)e->start_mark.line + 1, col = (int)e->start_mark.column + 1;
    switch (e->type) {
    case YAML_SEQUENCE_END_EVENT:
    case YAML_MAPPING_END_EVENT: --*depth; return true;
    case YAML_ALIAS_EVENT: /* one node until expanded */
    case YAML_SCALAR_EVENT:
    case YAML_SEQUENCE_START_EVENT:
    case YAML_MAPPING_START_EVENT: break;
    default: return true;
    }
    if (++*nodes > RD_YAML_MAX_NODES) {
        rd_diag_add(d, RD_SEV_ERROR, name, line, col, "document too large: more than %u nodes",
                    RD_YAML_MAX_NODES);
        return false;
    }
    if (*depth >= RD_YAML_MAX_DEPTH) {
        rd_diag_add(d, RD_SEV_ERROR, name, line, col,
                    "document nested too deeply (more than %d levels)", RD_YAML_MAX_DEPTH);
        return false;
    }
    if (e->type == YAML_SEQUENCE_START_EVENT || e->type == YAML_MAPPING_START_EVENT)
        ++*depth;
    return true;
}

/* prescan - read the event stream once before loading, bounding the nesting
 * depth and the node count as the events arrive: libyaml's loader builds the
 * whole document first, and its scanner slows down with the flow nesting
 * depth (100k levels, a 200 KB file, took 195 s), so a document past a bound
 * is refused after reading only up to the point where it crossed it. A
 * syntax error is reported here too. Returns true when the document may be
 * loaded. */
static bool prescan(const char *name, const char *text, size_t len, rd_diag *d)
{
    yaml_parser_t p;
    yaml_event_t e;
    if (!yaml_parser_initialize(&p)) {
        rd_diag_add(d, RD_SEV_ERROR, name, 0, 0, "out of memory");
        return false;
    }
    yaml_parser_set_input_string(&p, (const unsigned char *)text, len);
    int depth = 0;
    size_t nodes = 0;
    bool ok = true, end = false;
    while (ok && !end) {
        if (!yaml_parser_parse(&p, &e)) {
            report_parse_error(&p, name, text, len, d);
            ok = false;
            break;
        }
        ok = prescan_event(&e, name, &depth, &nodes, d);
        end = e.type == YAML_STREAM_END_EVENT;
        yaml_event_delete(&e);
    }
    yaml_parser_delete(&p);
    return ok;
}

/* load_string - rd_yaml_load_string; with kept != NULL a document whose only
 * errors are in its content (key errors, NUL strings) is returned anyway and
 * *kept tells whether it had such errors. */
static rd_node *load_string(const char *name, const char *text, size_t len, rd_diag *d, bool *kept)
{
    yaml_parser_t p;
    yaml_document_t doc;
    rd_node *root = NULL;
    if (!name)
        name = "<string>";
    if (!prescan(name, text, len, d))
        return NULL;
    if (!yaml_parser_initialize(&p)) {
        rd_diag_add(d, RD_SEV_ERROR, name, 0, 0, "out of memory");
        return NULL;
    }
    yaml_parser_set_input_string(&p, (const unsigned char *)text, len);
    if (!yaml_parser_load(&p, &doc)) {
        report_parse_error(&p, name, text, len, d);
        goto done;
    }
    yaml_node_t *y = yaml_document_get_root_node(&doc);
    if (!y) {
        rd_diag_add(d, RD_SEV_ERROR, name, 0, 0, "empty document (expected a YAML mapping)");
    } else {
        loader L = {.doc = &doc, .file = name, .d = d};
        root = convert(&L, y, name);
        L.file = name; /* the root (owner of the copy) may be gone */
        flush_key_errs(&L);
        if (kept)
            *kept = root && L.nerr > 0;
        else if (root && L.nerr > 0)
            rd_node_free(&root);
    }
    yaml_document_delete(&doc);
    if (root && !check_single_document(&p, name, text, len, d))
        rd_node_free(&root);
done:
    yaml_parser_delete(&p);
    return root;
}

/* read_all - the whole file in a malloc'ed buffer (NUL added), or NULL. */
static char *read_all(const char *path, size_t *len, rd_diag *d)
{
    const char *why = NULL;
    FILE *fp = rd_file_open_input(path, &why);
    if (!fp) {
        rd_diag_add(d, RD_SEV_ERROR, path, 0, 0, "cannot open: %s", why);
        return NULL;
    }
    char *buf = NULL;
    int rc = rd_file_read_stream(fp, RD_YAML_MAX_BYTES, &buf, len);
    fclose(fp);
    if (rc == RD_EIO)
        rd_diag_add(d, RD_SEV_ERROR, path, 0, 0, "read error");
    else if (rc != RD_OK)
        rd_diag_add(d, RD_SEV_ERROR, path, 0, 0, "file too large or out of memory (limit %u MiB)",
                    RD_YAML_MAX_BYTES >> 20);
    return buf;
}

rd_node *rd_yaml_load_string(const char *name, const char *text, size_t len, rd_diag *d)
{
    return load_string(name, text, len, d, NULL);
}

rd_node *rd_yaml_load_string_keep(const char *name, const char *text, size_t len, rd_diag *d,
                                  bool *content_errors)
{
    *content_errors = false;
    return load_string(name, text, len, d, content_errors);
}

rd_node *rd_yaml_load_file_keep(const char *path, rd_diag *d, bool *content_errors)
{
    size_t len = 0;
    *content_errors = false;
    char *text = read_all(path, &len, d);
    if (!text)
        return NULL;
    rd_node *root = load_string(path, text, len, d, content_errors);
    free(text);
    return root;
}

rd_node *rd_yaml_load_file(const char *path, rd_diag *d)
{
    size_t len = 0;
    char *text = read_all(path, &len, d);
    if (!text)
        return NULL;
    rd_node *root = rd_yaml_load_string(path, text, len, d);
    free(text);
    return root;
}

static rd_node *clone_rec(const rd_node *s)
{
    rd_node *n = new_node(s->kind, s->file, NULL);
    if (!n)
        return NULL;
    n->line = s->line;
    n->col = s->col;
    n->quoted = s->quoted;
    if (s->kind == RD_NODE_SCALAR) {
        n->text = rd_strdup(s->text);
        if (!n->text)
            goto fail;
    } else if (s->kind == RD_NODE_MAP) {
        n->pairs = calloc(s->n ? s->n : 1, sizeof(*n->pairs));
        if (!n->pairs)
            goto fail;
        for (; n->n < s->n; n->n++) {
            const rd_node_pair *sp = &s->pairs[n->n];
            rd_node_pair *p = &n->pairs[n->n];
            *p = (rd_node_pair){rd_strdup(sp->key), sp->line, sp->col, clone_rec(sp->val)};
            if (!p->key || !p->val) {
                n->n++;
                goto fail;
            }
        }
    } else {
        n->items = calloc(s->n ? s->n : 1, sizeof(*n->items));
        if (!n->items)
            goto fail;
        for (; n->n < s->n; n->n++)
            if (!(n->items[n->n] = clone_rec(s->items[n->n])))
                goto fail;
    }
    return n;
fail:
    rd_node_free(&n);
    return NULL;
}

rd_node *rd_node_clone(const rd_node *n)
{
    return n ? clone_rec(n) : NULL;
}

const rd_node *rd_node_get(const rd_node *map, const char *key)
{
    if (!map || map->kind != RD_NODE_MAP)
        return NULL;
    for (size_t i = 0; i < map->n; i++)
        if (strcmp(map->pairs[i].key, key) == 0)
            return map->pairs[i].val;
    return NULL;
}

/* osa_distance - optimal-string-alignment edit distance (insert, delete,
 * substitute, swap of neighbours); SIZE_MAX for words over 63 bytes. */
static size_t osa_distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    if (la > 63 || lb > 63)
        return (size_t)-1;
    size_t D[64][64];
    for (size_t i = 0; i <= la; i++)
        D[i][0] = i;
    for (size_t j = 0; j <= lb; j++)
        D[0][j] = j;
    for (size_t i = 1; i <= la; i++) {
        for (size_t j = 1; j <= lb; j++) {
            size_t cost = a[i - 1] != b[j - 1];
            size_t v = D[i - 1][j - 1] + cost;
            if (D[i - 1][j] + 1 < v)
                v = D[i - 1][j] + 1;
            if (D[i][j - 1] + 1 < v)
                v = D[i][j - 1] + 1;
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] &&
                D[i - 2][j - 2] + 1 < v)
                v = D[i - 2][j - 2] + 1;
            D[i][j] = v;
        }
    }
    return D[la][lb];
}

const char *rd_suggest(const char *word, const char *const *cands)
{
    if (!word || !cands)
        return NULL;
    size_t lw = strlen(word);
    size_t limit = lw / 3 > 2 ? lw / 3 : 2;
    const char *best = NULL;
    size_t bestd = (size_t)-1;
    for (const char *const *c = cands; *c; c++) {
        size_t dist = osa_distance(word, *c);
        size_t lc = strlen(*c), longer = lc > lw ? lc : lw;
        /* a distance equal to the longer length shares nothing: no hint */
        if (dist <= limit && dist < longer && dist < bestd) {
            best = *c;
            bestd = dist;
        }
    }
    return best;
}

int rd_node_check_keys(const rd_node *map, const char *const *allowed, const char *what, rd_diag *d)
{
    if (!map || map->kind != RD_NODE_MAP)
        return 0;
    int bad = 0;
    for (size_t i = 0; i < map->n; i++) {
        const rd_node_pair *p = &map->pairs[i];
        bool ok = false;
        for (const char *const *a = allowed; *a && !ok; a++)
            ok = strcmp(*a, p->key) == 0;
        if (ok)
            continue;
        const char *s = rd_suggest(p->key, allowed);
        if (s)
            rd_diag_add(d, RD_SEV_ERROR, map->file, p->line, p->col,
                        "unknown key '%s' in %s; did you mean '%s'?", p->key, what, s);
        else
            rd_diag_add(d, RD_SEV_ERROR, map->file, p->line, p->col, "unknown key '%s' in %s",
                        p->key, what);
        bad++;
    }
    return bad;
}

static void node_vadd(rd_diag *d, rd_severity sev, const rd_node *n, const char *fmt, va_list ap)
{
    char small[512];
    va_list ap2;
    va_copy(ap2, ap);
    int len = vsnprintf(small, sizeof(small), fmt, ap2);
    va_end(ap2);
    char *msg = small;
    if (len >= (int)sizeof(small)) {
        msg = malloc((size_t)len + 1);
        if (msg)
            vsnprintf(msg, (size_t)len + 1, fmt, ap);
        else
            msg = small; /* truncated rather than lost */
    }
    rd_diag_add(d, sev, n ? n->file : NULL, n ? n->line : 0, n ? n->col : 0, "%s",
                len < 0 ? fmt : msg);
    if (msg != small)
        free(msg);
}

void rd_node_error(rd_diag *d, const rd_node *n, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    node_vadd(d, RD_SEV_ERROR, n, fmt, ap);
    va_end(ap);
}

void rd_node_warning(rd_diag *d, const rd_node *n, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    node_vadd(d, RD_SEV_WARNING, n, fmt, ap);
    va_end(ap);
}
