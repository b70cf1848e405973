/* diag.c - gcc-style diagnostics collected in a list, and message sinks (diag.h). */
#include "base/diag.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "base/rd_string.h"

#define RD_DIAG_DEFAULT_MAX 1000

void rd_diag_init(rd_diag *d)
{
    memset(d, 0, sizeof(*d));
}

void rd_diag_free(rd_diag *d)
{
    if (!d)
        return;
    for (size_t i = 0; i < d->n; i++) {
        free(d->items[i].file);
        free(d->items[i].msg);
    }
    free(d->items);
    d->items = NULL;
    d->n = d->cap = d->nerrors = d->nrepeated = 0;
    d->skip_notes = false;
}

/* format - vsnprintf into a fresh buffer of the right size; NULL on failure. */
static char *format(const char *fmt, va_list ap)
{
    va_list ap2;
    va_copy(ap2, ap);
    int len = vsnprintf(NULL, 0, fmt, ap2);
    va_end(ap2);
    if (len < 0)
        return NULL;
    char *msg = malloc((size_t)len + 1);
    if (msg)
        vsnprintf(msg, (size_t)len + 1, fmt, ap);
    return msg;
}

static int grow(rd_diag *d)
{
    if (d->n < d->cap)
        return 0;
    size_t cap = d->cap ? 2 * d->cap : 16;
    rd_diag_item *items = realloc(d->items, cap * sizeof(*items));
    if (!items)
        return -1;
    d->items = items;
    d->cap = cap;
    return 0;
}

/* repeated - an error with this text at this place is in d already. */
static bool repeated(const rd_diag *d, const char *file, int line, int col, const char *msg)
{
    for (size_t i = 0; i < d->n; i++) {
        const rd_diag_item *it = &d->items[i];
        if (it->sev == RD_SEV_ERROR && it->line == line && it->col == col &&
            strcmp(it->msg, msg) == 0 &&
            (it->file == file || (it->file && file && strcmp(it->file, file) == 0)))
            return true;
    }
    return false;
}

void rd_diag_add(rd_diag *d, rd_severity sev, const char *file, int line, int col, const char *fmt,
                 ...)
{
    va_list ap;
    va_start(ap, fmt);
    char *msg = format(fmt, ap);
    va_end(ap);
    /* a stage that checks what an earlier one checked already (a `$name`
     * resolved by the loader and again by a block) says nothing new */
    if (sev == RD_SEV_NOTE && d->skip_notes) {
        free(msg);
        return;
    }
    if (sev == RD_SEV_ERROR)
        d->nerrors++;
    d->skip_notes = sev == RD_SEV_ERROR && msg && repeated(d, file, line, col, msg);
    if (d->skip_notes) {
        d->nrepeated++;
        free(msg);
        return;
    }
    size_t max = d->max_items ? d->max_items : RD_DIAG_DEFAULT_MAX;
    if (d->n >= max || grow(d) != 0) {
        free(msg);
        return; /* dropped, but the error is still counted */
    }
    char *f = file ? rd_strdup(file) : NULL;
    if (!msg || (file && !f)) {
        free(msg);
        free(f);
        return;
    }
    d->items[d->n++] = (rd_diag_item){sev, f, line, col, msg};
}

static const char *sev_name(rd_severity s)
{
    switch (s) {
    case RD_SEV_ERROR: return "error";
    case RD_SEV_WARNING: return "warning";
    case RD_SEV_NOTE: return "note";
    case RD_SEV_INFO: return "";
    }
    return "error";
}

void rd_diag_add_at(rd_diag *d, rd_severity sev, const rd_diag_at *at, const char *fmt, ...)
{
    if (!d)
        return;
    static const rd_diag_at nowhere;
    if (!at)
        at = &nowhere;
    va_list ap;
    va_start(ap, fmt);
    char *msg = format(fmt, ap);
    va_end(ap);
    if (msg)
        rd_diag_add(d, sev, at->file, at->line, at->col, "%s%s%s", at->pre ? at->pre : "", msg,
                    at->post ? at->post : "");
    else if (sev == RD_SEV_ERROR)
        d->nerrors++; /* dropped, but still counted */
    free(msg);
}

int rd_diag_format(const rd_diag_item *it, char *buf, size_t len)
{
    const char *file = it->file ? it->file : "rotordyn";
    char pos[48] = "";
    if (it->line > 0 && it->col > 0)
        snprintf(pos, sizeof(pos), ":%d:%d", it->line, it->col);
    else if (it->line > 0)
        snprintf(pos, sizeof(pos), ":%d", it->line);
    if (it->sev == RD_SEV_INFO)
        return snprintf(buf, len, "%s%s: %s", file, pos, it->msg);
    return snprintf(buf, len, "%s%s: %s: %s", file, pos, sev_name(it->sev), it->msg);
}

char *rd_diag_text(const rd_diag_item *it)
{
    int n = rd_diag_format(it, NULL, 0);
    char *s = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (s)
        rd_diag_format(it, s, (size_t)n + 1);
    return s;
}

static void to_file(void *fp, const rd_diag_item *it)
{
    char *s = rd_diag_text(it);
    if (s)
        fprintf(fp, "%s\n", s);
    free(s);
}

void rd_diag_print(const rd_diag *d, FILE *fp)
{
    rd_sink s = {to_file, fp};
    rd_sink_diag(&s, d);
}

void rd_sink_vemit(const rd_sink *s, rd_severity sev, const char *file, int line, int col,
                   const char *fmt, va_list ap)
{
    if (!s || !s->fn)
        return;
    char *msg = format(fmt, ap);
    if (!msg)
        return;
    rd_diag_item it = {sev, (char *)file, line, col, msg};
    s->fn(s->ctx, &it);
    free(msg);
}

void rd_sink_emit(const rd_sink *s, rd_severity sev, const char *file, int line, int col,
                  const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    rd_sink_vemit(s, sev, file, line, col, fmt, ap);
    va_end(ap);
}

void rd_sink_diag(const rd_sink *s, const rd_diag *d)
{
    if (!s || !s->fn)
        return;
    for (size_t i = 0; i < d->n; i++)
        s->fn(s->ctx, &d->items[i]);
    size_t max = d->max_items ? d->max_items : RD_DIAG_DEFAULT_MAX;
    if (d->n >= max)
        rd_sink_emit(s, RD_SEV_NOTE, NULL, 0, 0,
                     "further diagnostics were dropped (%zu errors in all)", d->nerrors);
}

int rd_diag_has_errors(const rd_diag *d)
{
    return d->nerrors > 0;
}
