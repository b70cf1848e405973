/* diag.h - the one channel for what the library has to tell its user.
 *
 * Two halves:
 *  - rd_diag, a list of diagnostics in gcc style ("file:line:col: error: msg")
 *    for bad input. Loaders append every error they find and go on, so that
 *    one run reports all the errors of a file. Lines and columns are 1-based
 *    (libyaml marks + 1).
 *  - rd_sink, a callback the caller installs for messages that arise while
 *    the library works: warnings, notes, run errors and "wrote FILE" lines.
 *    The library never prints: with no sink installed it is silent, and only
 *    the command line (engine/cli/) decides what reaches stdout or stderr.
 * Both carry the same item, formatted the same way by rd_diag_format.
 */
#ifndef RD_DIAG_H
#define RD_DIAG_H

#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

typedef enum {
    RD_SEV_ERROR,
    RD_SEV_WARNING,
    RD_SEV_NOTE,
    RD_SEV_INFO /* not a problem ("wrote FILE"): shown without a severity word */
} rd_severity;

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
    size_t nerrors;   /* every error added, repeats too (so a delta tells a caller's failure) */
    size_t nrepeated; /* of them, left out as repeats of an earlier error */
    size_t max_items; /* stop storing after this many (0 = 1000) */
    bool skip_notes;  /* the last error repeated an earlier one: its notes are dropped too */
} rd_diag;

/* rd_diag_at - where a piece of input text came from, for the parsers that
 * see only the text (units, signal names, state files): the position of the
 * message and the text put before and after it ("parameter 'k': " ...
 * ", through 'x'"). Every field may be NULL or 0. */
typedef struct rd_diag_at {
    const char *file;
    int line, col;
    const char *pre, *post;
} rd_diag_at;

/* rd_diag_init - empty list. rd_diag_free releases every item (NULL is a no-op). */
void rd_diag_init(rd_diag *d);
void rd_diag_free(rd_diag *d);

/* rd_diag_add - append a printf-formatted message at file:line:col.
 * file may be NULL, line/col 0 when unknown. An error with the same text at
 * the same place as an earlier error of d is left out, with the notes that
 * follow it (a later stage that checks a value again says nothing new); it
 * counts in nerrors and nrepeated. Out of memory drops the message but still counts the error,
 * so callers can rely on nerrors. */
void rd_diag_add(rd_diag *d, rd_severity sev, const char *file, int line, int col, const char *fmt,
                 ...) __attribute__((format(printf, 6, 7)));

/* rd_diag_add_at - as rd_diag_add at *at (NULL: nowhere), the message between
 * at->pre and at->post. d NULL is a no-op (the caller wants no message). */
void rd_diag_add_at(rd_diag *d, rd_severity sev, const rd_diag_at *at, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

/* rd_diag_format - one item as one line without the newline:
 * "FILE:LINE:COL: SEVERITY: MSG" (FILE "rotordyn" when NULL; LINE and COL
 * left out when 0; no severity word for RD_SEV_INFO). Writes at most len
 * bytes into buf (NUL-terminated when len > 0) and returns the length of the
 * whole line, as snprintf does. */
int rd_diag_format(const rd_diag_item *it, char *buf, size_t len);

/* rd_diag_text - rd_diag_format into a malloc'ed string (caller frees);
 * NULL when out of memory. */
char *rd_diag_text(const rd_diag_item *it);

/* rd_diag_print - write all items to fp, one per line, in insertion order,
 * and a note when items were dropped. For tests and tools; the library hands
 * its lists to a sink (rd_sink_diag) instead. */
void rd_diag_print(const rd_diag *d, FILE *fp);

/* rd_diag_has_errors - true when at least one RD_SEV_ERROR was added. */
int rd_diag_has_errors(const rd_diag *d);

/* rd_sink - receives each message as it arises; the item and its strings
 * are valid only during the call. fn NULL drops everything. */
typedef struct rd_sink {
    void (*fn)(void *ctx, const rd_diag_item *it);
    void *ctx;
} rd_sink;

/* rd_sink_emit - send a printf-formatted message at file:line:col (as
 * rd_diag_add) to s; s NULL or s->fn NULL: nothing happens. */
void rd_sink_emit(const rd_sink *s, rd_severity sev, const char *file, int line, int col,
                  const char *fmt, ...) __attribute__((format(printf, 6, 7)));

/* rd_sink_vemit - rd_sink_emit with a va_list. */
void rd_sink_vemit(const rd_sink *s, rd_severity sev, const char *file, int line, int col,
                   const char *fmt, va_list ap) __attribute__((format(printf, 6, 0)));

/* rd_sink_diag - send every item of d to s in insertion order, then the
 * note "further diagnostics were dropped" when d dropped some. */
void rd_sink_diag(const rd_sink *s, const rd_diag *d);

#endif
