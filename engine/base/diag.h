/* diag.h - a list of diagnostics in gcc style: "file:line:col: error: msg".
 *
 * Loaders append every error they find and go on, so that one run reports all
 * the errors of a file. Lines and columns are 1-based (libyaml marks + 1).
 */
#ifndef RD_DIAG_H
#define RD_DIAG_H

#include <stddef.h>
#include <stdio.h>

typedef enum { RD_SEV_ERROR, RD_SEV_WARNING, RD_SEV_NOTE } rd_severity;

typedef struct rd_diag_item {
    rd_severity sev;
    char *file; /* owned copy, may be NULL */
    int line;   /* 1-based, 0 = unknown */
    int col;    /* 1-based, 0 = unknown */
    char *msg;  /* owned */
} rd_diag_item;

typedef struct rd_diag {
    rd_diag_item *items;
    size_t n, cap;
    size_t nerrors;
    size_t max_items; /* stop storing after this many (0 = 1000) */
} rd_diag;

/* rd_diag_init - empty list. rd_diag_free releases every item (NULL is a no-op). */
void rd_diag_init(rd_diag *d);
void rd_diag_free(rd_diag *d);

/* rd_diag_add - append a printf-formatted message at file:line:col.
 * file may be NULL, line/col 0 when unknown. Out of memory drops the message
 * but still counts the error, so callers can rely on nerrors. */
void rd_diag_add(rd_diag *d, rd_severity sev, const char *file, int line, int col, const char *fmt,
                 ...) __attribute__((format(printf, 6, 7)));

/* rd_diag_print - write all items to fp, one per line, in insertion order. */
void rd_diag_print(const rd_diag *d, FILE *fp);

/* rd_diag_has_errors - true when at least one RD_SEV_ERROR was added. */
int rd_diag_has_errors(const rd_diag *d);

#endif
