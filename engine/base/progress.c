/* progress.c - progress reports told to a sink (see progress.h). */
#define _POSIX_C_SOURCE 200809L
#include "base/progress.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#define MAX_STRIDE 65536u

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void tell(rd_progress *p, rd_progress_event ev, double t)
{
    p->now = t;
    p->sink.fn(p->sink.ctx, p, ev);
}

void rd_progress_start(rd_progress *p, const rd_progress_sink *sink, const char *label,
                       double total, const char *unit)
{
    memset(p, 0, sizeof(*p));
    snprintf(p->label, sizeof(p->label), "%s", label ? label : "");
    snprintf(p->unit, sizeof(p->unit), "%s", unit ? unit : "");
    p->total = isfinite(total) ? total : 0.0;
    if (sink)
        p->sink = *sink;
    p->t0 = p->shown = p->last_clock = now_s();
    p->next_tenth = 1;
    p->stride = 1;
    p->active = p->sink.fn != NULL;
    if (p->active)
        tell(p, RD_PROGRESS_BEGIN, p->t0);
}

/* The next 10 % mark passed. */
static bool passed_mark(const rd_progress *p)
{
    return p->total > 0 && p->next_tenth <= 10 && p->done >= p->total * p->next_tenth / 10.0;
}

/* Adapt the stride so that the clock is read about every 1-10 ms. */
static double read_clock(rd_progress *p)
{
    double t = now_s(), dt = t - p->last_clock;
    if (dt < 1e-3 && p->stride < MAX_STRIDE)
        p->stride *= 2;
    else if (dt > 1e-2 && p->stride > 1)
        p->stride /= 2;
    p->last_clock = t;
    return t;
}

void rd_progress_update(rd_progress *p, double done)
{
    p->done = done;
    if (!p->active)
        return;
    bool mark = passed_mark(p);
    if (!mark && ++p->calls < p->stride)
        return;
    p->calls = 0;
    double t = read_clock(p);
    if (mark)
        while (passed_mark(p)) /* skip the marks passed meanwhile: one event */
            p->next_tenth++;
    tell(p, mark ? RD_PROGRESS_TENTH : RD_PROGRESS_TICK, t);
}

void rd_progress_finish(rd_progress *p)
{
    if (!p->active)
        return;
    tell(p, RD_PROGRESS_END, now_s());
    p->active = false;
}
