/* diag.c - gcc-style diagnostics collected in a list (diag.h). */
#include "base/diag.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#define RD_DIAG_DEFAULT_MAX 1000

static char *copy_str(const char *s)
{
    size_t n = strlen(s) + 1;
    char *p = malloc(n);
    if (p)
        memcpy(p, s, n);
    return p;
}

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
    d->n = d->cap = d->nerrors = 0;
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

void rd_diag_add(rd_diag *d, rd_severity sev, const char *file, int line, int col, const char *fmt,
                 ...)
{
    if (sev == RD_SEV_ERROR)
        d->nerrors++;
    size_t max = d->max_items ? d->max_items : RD_DIAG_DEFAULT_MAX;
    if (d->n >= max || grow(d) != 0)
        return; /* dropped, but the error is still counted */
    va_list ap;
    va_start(ap, fmt);
    char *msg = format(fmt, ap);
    va_end(ap);
    char *f = file ? copy_str(file) : NULL;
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
    }
    return "error";
}

void rd_diag_print(const rd_diag *d, FILE *fp)
{
    for (size_t i = 0; i < d->n; i++) {
        const rd_diag_item *it = &d->items[i];
        const char *file = it->file ? it->file : "rotordyn";
        if (it->line > 0 && it->col > 0)
            fprintf(fp, "%s:%d:%d: ", file, it->line, it->col);
        else if (it->line > 0)
            fprintf(fp, "%s:%d: ", file, it->line);
        else
            fprintf(fp, "%s: ", file);
        fprintf(fp, "%s: %s\n", sev_name(it->sev), it->msg);
    }
    size_t max = d->max_items ? d->max_items : RD_DIAG_DEFAULT_MAX;
    if (d->n >= max)
        fprintf(fp, "rotordyn: note: further diagnostics were dropped (%zu errors in all)\n",
                d->nerrors);
}

int rd_diag_has_errors(const rd_diag *d)
{
    return d->nerrors > 0;
}
