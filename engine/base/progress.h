/* progress.h - progress reports of long runs, through a sink the caller installs.
 *
 * The library only measures: a report has a label, a unit, a total (<= 0:
 * unknown) and the amount done, and tells its sink when it starts, when it
 * ends, when a 10 % mark of the total is passed, and now and then in between
 * (a "tick", when the clock was read). Drawing is the sink's business (the
 * command line's bar or plain lines are in engine/cli/cli_progress.c). With no
 * sink the report is inactive: updates return at once and no clock is read.
 * rd_progress_update is cheap enough for a hot loop: it reads the clock only
 * every `stride` calls, the stride adapting so that the clock is read about
 * every millisecond.
 */
#ifndef RD_PROGRESS_H
#define RD_PROGRESS_H

#include <stdbool.h>

typedef enum {
    RD_PROGRESS_BEGIN, /* the report starts (now = t0) */
    RD_PROGRESS_TICK,  /* the clock was read during the report */
    RD_PROGRESS_TENTH, /* one or more 10 % marks of the total were passed */
    RD_PROGRESS_END    /* the report ends (done is final) */
} rd_progress_event;

typedef struct rd_progress rd_progress;

/* rd_progress_sink - fn is called with the report at each event; it may set
 * p->shown when it showed the report (for its own rate limit). fn NULL: no
 * report. */
typedef struct rd_progress_sink {
    void (*fn)(void *ctx, rd_progress *p, rd_progress_event ev);
    void *ctx;
} rd_progress_sink;

struct rd_progress {
    char label[64];
    char unit[16];
    double total; /* <= 0: unknown (no fraction, no ETA) */
    double done;
    double t0;    /* start time [s], CLOCK_MONOTONIC */
    double now;   /* time of the event being told [s] */
    double shown; /* when the sink last showed the report [s] (t0 at start; set by the sink) */
    rd_progress_sink sink;
    /* private */
    int next_tenth; /* next 10 % mark to tell (1..10) */
    unsigned calls, stride;
    double last_clock; /* time of the last clock read [s] */
    bool active;
};

/* rd_progress_start - begin a report of `total` `unit` (e.g. 0.5 "s" of
 * simulated time, 40 "speeds") told to sink (NULL or fn NULL: inactive).
 * label and unit are copied (truncated to the buffer sizes). */
void rd_progress_start(rd_progress *p, const rd_progress_sink *sink, const char *label,
                       double total, const char *unit);

/* rd_progress_update - `done` units completed so far (monotone in normal
 * use; a smaller value is shown as given). */
void rd_progress_update(rd_progress *p, double done);

/* rd_progress_finish - tell the end of the report (RD_PROGRESS_END). No-op
 * when not started or inactive. */
void rd_progress_finish(rd_progress *p);

#endif
