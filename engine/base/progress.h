/* progress.h - progress reports of long runs on stderr.
 *
 * On a terminal (isatty(2)) a one-line bar, redrawn at most 10 times a
 * second: `label [#####.....] 45.0/100 s  12.3 s/s  ETA 0:05`. Elsewhere
 * (logs, CI) plain lines every 10 % of the total or every 5 s, whichever
 * comes first. Nothing at all when quiet. rd_progress_update is cheap enough
 * for a hot loop: it reads the clock only every `stride` calls, the stride
 * adapting so that the clock is read about every millisecond.
 */
#ifndef RD_PROGRESS_H
#define RD_PROGRESS_H

#include <stdbool.h>
#include <stdio.h>

typedef enum {
    RD_PROGRESS_AUTO = 0, /* bar when stderr is a terminal, else plain lines */
    RD_PROGRESS_BAR,      /* one redrawn line (\r) */
    RD_PROGRESS_PLAIN,    /* periodic full lines */
    RD_PROGRESS_QUIET     /* nothing */
} rd_progress_mode;

typedef struct rd_progress {
    char label[64];
    char unit[16];
    double total; /* <= 0: unknown (no bar, no ETA) */
    double done;
    rd_progress_mode mode;
    FILE *fp;
    double t0;         /* start time [s], CLOCK_MONOTONIC */
    double last_print; /* time of the last output [s] */
    int next_tenth;    /* plain mode: next 10 % mark to report (1..10) */
    unsigned calls, stride;
    double last_clock; /* time of the last clock read [s] */
    bool active;
} rd_progress;

/* rd_progress_set_default - process-wide mode and stream used by
 * rd_progress_start (e.g. RD_PROGRESS_QUIET for --quiet). fp NULL = stderr. */
void rd_progress_set_default(rd_progress_mode mode, FILE *fp);

/* rd_progress_start - begin a report of `total` `unit` (e.g. 0.5 "s" of
 * simulated time, 40 "speeds"), with the default mode and stream. label and
 * unit are copied (truncated to the buffer sizes). */
void rd_progress_start(rd_progress *p, const char *label, double total, const char *unit);

/* rd_progress_start_ex - as rd_progress_start with an explicit mode and
 * stream (fp NULL = stderr); AUTO resolves through isatty(fileno(fp)). */
void rd_progress_start_ex(rd_progress *p, const char *label, double total, const char *unit,
                          rd_progress_mode mode, FILE *fp);

/* rd_progress_update - `done` units completed so far (monotone in normal
 * use; a smaller value is shown as given). */
void rd_progress_update(rd_progress *p, double done);

/* rd_progress_finish - final line (done/total, elapsed time, mean rate) and
 * end of the report; the bar's line is terminated. No-op when not started. */
void rd_progress_finish(rd_progress *p);

#endif
