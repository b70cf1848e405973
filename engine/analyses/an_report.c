/* an_report.c - the report of one analysis run (analysis.h): growable lists
 * of files and results, a heap message, and the byte encoding that carries a
 * report across the parameter sweep's pipe. */
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/analysis.h"
#include "base/rd_status.h"
#include "base/rd_string.h"

int rd_report_init(rd_an_report *r, const char *name, const char *type)
{
    memset(r, 0, sizeof(*r));
    r->status = "ok";
    r->name = rd_strdup(name ? name : "");
    r->type = rd_strdup(type ? type : "");
    return r->name && r->type ? RD_OK : RD_ENOMEM;
}

void rd_report_free(rd_an_report *r)
{
    for (size_t i = 0; i < r->nfiles; i++) {
        free(r->files[i].path);
        free(r->files[i].role);
    }
    for (size_t i = 0; i < r->nres; i++) {
        free(r->res[i].key);
        free(r->res[i].str);
        free(r->res[i].unit);
    }
    free(r->files);
    free(r->res);
    free(r->name);
    free(r->type);
    free(r->message);
    for (size_t i = 0; i < r->nwarn; i++)
        free(r->warnings[i]);
    free(r->warnings);
    memset(r, 0, sizeof(*r));
}

/* grow - room for one more element of size sz in *arr (n used, *cap). */
static int grow(void **arr, size_t n, size_t *cap, size_t sz)
{
    if (n < *cap)
        return RD_OK;
    size_t c = *cap ? 2 * *cap : 8;
    void *p = realloc(*arr, c * sz);
    if (!p)
        return RD_ENOMEM;
    *arr = p;
    *cap = c;
    return RD_OK;
}

int rd_report_add_file(rd_an_report *r, const char *path, const char *role)
{
    if (grow((void **)&r->files, r->nfiles, &r->capfiles, sizeof(*r->files)) != RD_OK)
        return RD_ENOMEM;
    rd_report_file f = {rd_strdup(path), rd_strdup(role ? role : "")};
    if (!f.path || !f.role) {
        free(f.path);
        free(f.role);
        return RD_ENOMEM;
    }
    r->files[r->nfiles++] = f;
    return RD_OK;
}

void rd_report_drop_file(rd_an_report *r, const char *path)
{
    for (size_t i = 0; i < r->nfiles; i++)
        if (strcmp(r->files[i].path, path) == 0) {
            free(r->files[i].path);
            free(r->files[i].role);
            memmove(&r->files[i], &r->files[i + 1], (r->nfiles - i - 1) * sizeof(*r->files));
            r->nfiles--;
            return;
        }
}

/* add_value - append key with unit and (for a text result) str, all copied. */
static int add_value(rd_an_report *r, const char *key, bool is_str, double num, const char *str,
                     const char *unit)
{
    if (grow((void **)&r->res, r->nres, &r->capres, sizeof(*r->res)) != RD_OK)
        return RD_ENOMEM;
    rd_report_value v = {rd_strdup(key), is_str, num, is_str ? rd_strdup(str ? str : "") : NULL,
                         rd_strdup(unit ? unit : "")};
    if (!v.key || !v.unit || (is_str && !v.str)) {
        free(v.key);
        free(v.str);
        free(v.unit);
        return RD_ENOMEM;
    }
    r->res[r->nres++] = v;
    return RD_OK;
}

int rd_report_num(rd_an_report *r, const char *key, double v, const char *unit)
{
    return add_value(r, key, false, v, NULL, unit);
}

int rd_report_str(rd_an_report *r, const char *key, const char *s)
{
    return add_value(r, key, true, 0.0, s, NULL);
}

int rd_report_fail(rd_an_report *r, const char *fmt, ...)
{
    r->status = "failed";
    va_list ap;
    va_start(ap, fmt);
    char *msg = rd_vasprintf(fmt, ap);
    va_end(ap);
    if (!msg)
        return RD_ENOMEM;
    free(r->message);
    r->message = msg;
    return RD_OK;
}

int rd_report_warn(rd_an_report *r, const rd_sink *sink, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char *msg = rd_vasprintf(fmt, ap);
    va_end(ap);
    if (!msg)
        return RD_ENOMEM;
    rd_sink_emit(sink, RD_SEV_WARNING, NULL, 0, 0, "%s '%s': %s", r->type ? r->type : "",
                 r->name ? r->name : "", msg);
    if (grow((void **)&r->warnings, r->nwarn, &r->capwarn, sizeof(*r->warnings)) != RD_OK) {
        free(msg);
        return RD_ENOMEM;
    }
    r->warnings[r->nwarn++] = msg;
    return RD_OK;
}

/* ---- the encoding ----
 * "RDR1", then name, type, status, message (strings), wall_s (f64), nfiles
 * (u64) x {path, role}, nres (u64) x {key, is_str (u8), num (f64), str, unit},
 * nwarn (u64) x warning (string).
 * A string is a u64 length and its bytes, without the NUL; NO_STR stands for
 * NULL. Numbers are their native bytes. */

#define MAGIC "RDR2"
#define NO_STR UINT64_MAX

typedef struct wbuf {
    char *p;
    size_t n, cap;
    bool oom;
} wbuf;

static void put(wbuf *w, const void *src, size_t n)
{
    if (w->oom)
        return;
    if (w->n + n > w->cap) {
        size_t c = w->cap ? w->cap : 256;
        while (c < w->n + n)
            c *= 2;
        char *p = realloc(w->p, c);
        if (!p) {
            w->oom = true;
            return;
        }
        w->p = p;
        w->cap = c;
    }
    memcpy(w->p + w->n, src, n);
    w->n += n;
}

static void put_u64(wbuf *w, uint64_t v)
{
    put(w, &v, sizeof(v));
}

static void put_f64(wbuf *w, double v)
{
    put(w, &v, sizeof(v));
}

static void put_str(wbuf *w, const char *s)
{
    uint64_t n = s ? (uint64_t)strlen(s) : NO_STR;
    put_u64(w, n);
    if (s)
        put(w, s, (size_t)n);
}

int rd_report_encode(const rd_an_report *r, char **buf, size_t *len)
{
    wbuf w = {0};
    put(&w, MAGIC, 4);
    put_str(&w, r->name);
    put_str(&w, r->type);
    put_str(&w, r->status);
    put_str(&w, r->message);
    put_f64(&w, r->wall_s);
    put_u64(&w, r->nfiles);
    for (size_t i = 0; i < r->nfiles; i++) {
        put_str(&w, r->files[i].path);
        put_str(&w, r->files[i].role);
    }
    put_u64(&w, r->nres);
    for (size_t i = 0; i < r->nres; i++) {
        const rd_report_value *v = &r->res[i];
        unsigned char is_str = v->is_str;
        put_str(&w, v->key);
        put(&w, &is_str, 1);
        put_f64(&w, v->num);
        put_str(&w, v->str);
        put_str(&w, v->unit);
    }
    put_u64(&w, r->nwarn);
    for (size_t i = 0; i < r->nwarn; i++)
        put_str(&w, r->warnings[i]);
    if (w.oom) {
        free(w.p);
        *buf = NULL;
        *len = 0;
        return RD_ENOMEM;
    }
    *buf = w.p;
    *len = w.n;
    return RD_OK;
}

typedef struct rbuf {
    const char *p;
    size_t n, at;
    int rc; /* first error */
} rbuf;

static void get(rbuf *b, void *dst, size_t n)
{
    if (b->rc == RD_OK && n > b->n - b->at)
        b->rc = RD_EINVAL;
    if (b->rc != RD_OK) {
        memset(dst, 0, n);
        return;
    }
    memcpy(dst, b->p + b->at, n);
    b->at += n;
}

static uint64_t get_u64(rbuf *b)
{
    uint64_t v;
    get(b, &v, sizeof(v));
    return v;
}

static double get_f64(rbuf *b)
{
    double v;
    get(b, &v, sizeof(v));
    return v;
}

/* get_str - a malloc'ed string, or NULL for NO_STR (or after an error). */
static char *get_str(rbuf *b)
{
    uint64_t n = get_u64(b);
    if (b->rc != RD_OK || n == NO_STR)
        return NULL;
    if (n > b->n - b->at) {
        b->rc = RD_EINVAL;
        return NULL;
    }
    char *s = rd_strdup_len(b->p + b->at, (size_t)n);
    if (!s)
        b->rc = RD_ENOMEM;
    b->at += (size_t)n;
    return s;
}

/* The static status string named by s (the report points at a literal). */
static const char *status_of(const char *s)
{
    static const char *const known[] = {"ok", "failed", "partial"};
    for (size_t i = 0; s && i < sizeof(known) / sizeof(known[0]); i++)
        if (strcmp(s, known[i]) == 0)
            return known[i];
    return NULL;
}

/* get_list - a list's count, which the rest of the bytes must be able to
 * hold at min bytes an entry, and zeroed room for it (*cap entries). NULL
 * with *count = 0 for an empty list or after an error. */
static void *get_list(rbuf *b, size_t min, size_t size, size_t *count, size_t *cap)
{
    uint64_t n = get_u64(b);
    if (b->rc == RD_OK && n > (b->n - b->at) / min)
        b->rc = RD_EINVAL;
    void *p = b->rc == RD_OK && n > 0 ? calloc((size_t)n, size) : NULL;
    if (b->rc == RD_OK && n > 0 && !p)
        b->rc = RD_ENOMEM;
    *count = p ? (size_t)n : 0;
    *cap = *count;
    return p;
}

static void get_files(rbuf *b, rd_an_report *r)
{
    size_t n;
    r->files = get_list(b, 16, sizeof(*r->files), &n, &r->capfiles);
    for (size_t i = 0; b->rc == RD_OK && i < n; i++, r->nfiles++) {
        r->files[i].path = get_str(b);
        r->files[i].role = get_str(b);
        if (b->rc == RD_OK && (!r->files[i].path || !r->files[i].role))
            b->rc = RD_EINVAL;
    }
}

static void get_values(rbuf *b, rd_an_report *r)
{
    size_t n;
    r->res = get_list(b, 33, sizeof(*r->res), &n, &r->capres);
    for (size_t i = 0; b->rc == RD_OK && i < n; i++, r->nres++) {
        rd_report_value *v = &r->res[i];
        unsigned char is_str = 0;
        v->key = get_str(b);
        get(b, &is_str, 1);
        v->is_str = is_str != 0;
        v->num = get_f64(b);
        v->str = get_str(b);
        v->unit = get_str(b);
        if (b->rc == RD_OK && (!v->key || !v->unit || is_str > 1 || v->is_str != (v->str != NULL)))
            b->rc = RD_EINVAL;
    }
}

static void get_warnings(rbuf *b, rd_an_report *r)
{
    size_t n;
    r->warnings = get_list(b, 8, sizeof(*r->warnings), &n, &r->capwarn);
    for (size_t i = 0; b->rc == RD_OK && i < n; i++, r->nwarn++) {
        r->warnings[i] = get_str(b);
        if (b->rc == RD_OK && !r->warnings[i])
            b->rc = RD_EINVAL;
    }
}

int rd_report_decode(const char *buf, size_t len, rd_an_report *r)
{
    rbuf b = {buf, len, 0, RD_OK};
    char magic[4];
    memset(r, 0, sizeof(*r));
    get(&b, magic, 4);
    if (b.rc == RD_OK && memcmp(magic, MAGIC, 4) != 0)
        b.rc = RD_EINVAL;
    r->name = get_str(&b);
    r->type = get_str(&b);
    char *status = get_str(&b);
    r->status = status_of(status);
    free(status);
    r->message = get_str(&b);
    r->wall_s = get_f64(&b);
    if (b.rc == RD_OK && (!r->name || !r->type || !r->status))
        b.rc = RD_EINVAL;
    get_files(&b, r);
    get_values(&b, r);
    get_warnings(&b, r);
    if (b.rc == RD_OK && b.at != len)
        b.rc = RD_EINVAL; /* trailing bytes: not one report */
    if (b.rc != RD_OK)
        rd_report_free(r);
    return b.rc;
}
