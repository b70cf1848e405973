/* progress.c - progress bar / periodic progress lines (see progress.h). */
#define _POSIX_C_SOURCE 200809L
#include "base/progress.h"

#include <math.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#define BAR_WIDTH 30
#define BAR_PERIOD 0.1   /* s: at most 10 redraws a second */
#define PLAIN_PERIOD 5.0 /* s: a plain line at least this often */
#define MAX_STRIDE 65536u

static rd_progress_mode g_mode = RD_PROGRESS_AUTO;
static FILE *g_fp;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void rd_progress_set_default(rd_progress_mode mode, FILE *fp)
{
    g_mode = mode;
    g_fp = fp;
}

void rd_progress_start(rd_progress *p, const char *label, double total, const char *unit)
{
    rd_progress_start_ex(p, label, total, unit, g_mode, g_fp);
}

static void fmt_duration(double s, char *out, size_t len)
{
    if (!isfinite(s) || s < 0) {
        snprintf(out, len, "?");
        return;
    }
    long t = (long)(s + 0.5);
    if (t >= 3600)
        snprintf(out, len, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
    else
        snprintf(out, len, "%ld:%02ld", t / 60, t % 60);
}

/* "12.3/100 s  8.1 s/s  ETA 0:11" (total unknown: "12.3 s  8.1 s/s"). */
static void fmt_status(const rd_progress *p, double t, char *out, size_t len)
{
    double el = t - p->t0;
    double rate = el > 0 ? p->done / el : 0.0;
    char eta[32] = "?";
    if (p->total > 0 && rate > 0)
        fmt_duration((p->total - p->done) / rate, eta, sizeof(eta));
    if (p->total > 0)
        snprintf(out, len, "%.4g/%.4g %s  %.3g %s/s  ETA %s", p->done, p->total, p->unit, rate,
                 p->unit, eta);
    else
        snprintf(out, len, "%.4g %s  %.3g %s/s", p->done, p->unit, rate, p->unit);
}

static void draw_bar(rd_progress *p, double t)
{
    char st[160], bar[BAR_WIDTH + 1];
    double f = p->total > 0 ? p->done / p->total : 0.0;
    f = f < 0 ? 0 : f > 1 ? 1 : f;
    int full = (int)(f * BAR_WIDTH + 0.5);
    for (int i = 0; i < BAR_WIDTH; i++)
        bar[i] = i < full ? '#' : '.';
    bar[BAR_WIDTH] = '\0';
    fmt_status(p, t, st, sizeof(st));
    if (p->total > 0)
        fprintf(p->fp, "\r%s [%s] %s\033[K", p->label, bar, st);
    else
        fprintf(p->fp, "\r%s %s\033[K", p->label, st);
    fflush(p->fp);
    p->last_print = t;
}

static void plain_line(rd_progress *p, double t)
{
    char st[160];
    fmt_status(p, t, st, sizeof(st));
    if (p->total > 0)
        fprintf(p->fp, "%s: %3.0f%% (%s)\n", p->label, 100.0 * p->done / p->total, st);
    else
        fprintf(p->fp, "%s: %s\n", p->label, st);
    fflush(p->fp);
    p->last_print = t;
}

void rd_progress_start_ex(rd_progress *p, const char *label, double total, const char *unit,
                          rd_progress_mode mode, FILE *fp)
{
    memset(p, 0, sizeof(*p));
    snprintf(p->label, sizeof(p->label), "%s", label ? label : "");
    snprintf(p->unit, sizeof(p->unit), "%s", unit ? unit : "");
    p->total = isfinite(total) ? total : 0.0;
    p->fp = fp ? fp : stderr;
    if (mode == RD_PROGRESS_AUTO)
        mode = isatty(fileno(p->fp)) ? RD_PROGRESS_BAR : RD_PROGRESS_PLAIN;
    p->mode = mode;
    p->t0 = p->last_print = p->last_clock = now_s();
    p->next_tenth = 1;
    p->stride = 1;
    p->active = mode != RD_PROGRESS_QUIET;
    if (p->active && mode == RD_PROGRESS_BAR)
        draw_bar(p, p->t0);
}

/* The next 10 % mark passed: report it, skipping marks passed meanwhile. */
static bool passed_mark(rd_progress *p)
{
    return p->mode == RD_PROGRESS_PLAIN && p->total > 0 && p->next_tenth <= 10 &&
           p->done >= p->total * p->next_tenth / 10.0;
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
    if (p->mode == RD_PROGRESS_BAR) {
        if (t - p->last_print >= BAR_PERIOD)
            draw_bar(p, t);
        return;
    }
    if (mark) {
        while (p->next_tenth <= 10 && p->done >= p->total * p->next_tenth / 10.0)
            p->next_tenth++;
        plain_line(p, t);
    } else if (t - p->last_print >= PLAIN_PERIOD) {
        plain_line(p, t);
    }
}

void rd_progress_finish(rd_progress *p)
{
    if (!p->active)
        return;
    double t = now_s(), el = t - p->t0;
    char dur[32];
    fmt_duration(el, dur, sizeof(dur));
    const char *lead = p->mode == RD_PROGRESS_BAR ? "\r" : "";
    const char *clear = p->mode == RD_PROGRESS_BAR ? "\033[K" : "";
    double rate = el > 0 ? p->done / el : 0.0;
    if (p->total > 0)
        fprintf(p->fp, "%s%s: done %.4g/%.4g %s in %s (%.3g s, %.3g %s/s)%s\n", lead, p->label,
                p->done, p->total, p->unit, dur, el, rate, p->unit, clear);
    else
        fprintf(p->fp, "%s%s: done %.4g %s in %s (%.3g s)%s\n", lead, p->label, p->done, p->unit,
                dur, el, clear);
    fflush(p->fp);
    p->active = false;
}
