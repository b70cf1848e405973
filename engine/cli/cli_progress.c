/* cli_progress.c - progress bar / periodic progress lines (see cli_progress.h). */
#define _POSIX_C_SOURCE 200809L
#include "cli/cli_progress.h"

#include <math.h>
#include <unistd.h>

#define BAR_WIDTH 30
#define BAR_PERIOD 0.1   /* s: at most 10 redraws a second */
#define PLAIN_PERIOD 5.0 /* s: a plain line at least this often */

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
static void fmt_status(const rd_progress *p, char *out, size_t len)
{
    double el = p->now - p->t0;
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

static void draw_bar(FILE *fp, rd_progress *p)
{
    char st[160], bar[BAR_WIDTH + 1];
    double f = p->total > 0 ? p->done / p->total : 0.0;
    f = f < 0 ? 0 : f > 1 ? 1 : f;
    int full = (int)(f * BAR_WIDTH + 0.5);
    for (int i = 0; i < BAR_WIDTH; i++)
        bar[i] = i < full ? '#' : '.';
    bar[BAR_WIDTH] = '\0';
    fmt_status(p, st, sizeof(st));
    if (p->total > 0)
        fprintf(fp, "\r%s [%s] %s\033[K", p->label, bar, st);
    else
        fprintf(fp, "\r%s %s\033[K", p->label, st);
    fflush(fp);
    p->shown = p->now;
}

static void plain_line(FILE *fp, rd_progress *p)
{
    char st[160];
    fmt_status(p, st, sizeof(st));
    if (p->total > 0)
        fprintf(fp, "%s: %3.0f%% (%s)\n", p->label, 100.0 * p->done / p->total, st);
    else
        fprintf(fp, "%s: %s\n", p->label, st);
    fflush(fp);
    p->shown = p->now;
}

/* Final line: done/total, elapsed time, mean rate; the bar's line is ended. */
static void final_line(FILE *fp, rd_progress_mode mode, const rd_progress *p)
{
    double el = p->now - p->t0;
    char dur[32];
    fmt_duration(el, dur, sizeof(dur));
    const char *lead = mode == RD_PROGRESS_BAR ? "\r" : "";
    const char *clear = mode == RD_PROGRESS_BAR ? "\033[K" : "";
    double rate = el > 0 ? p->done / el : 0.0;
    if (p->total > 0)
        fprintf(fp, "%s%s: done %.4g/%.4g %s in %s (%.3g s, %.3g %s/s)%s\n", lead, p->label,
                p->done, p->total, p->unit, dur, el, rate, p->unit, clear);
    else
        fprintf(fp, "%s%s: done %.4g %s in %s (%.3g s)%s\n", lead, p->label, p->done, p->unit, dur,
                el, clear);
    fflush(fp);
}

static void draw(void *ctx, rd_progress *p, rd_progress_event ev)
{
    const rd_cli_progress *r = ctx;
    if (ev == RD_PROGRESS_END)
        final_line(r->fp, r->mode, p);
    else if (r->mode == RD_PROGRESS_BAR) {
        if (ev == RD_PROGRESS_BEGIN || p->now - p->shown >= BAR_PERIOD)
            draw_bar(r->fp, p);
    } else if (ev == RD_PROGRESS_TENTH ||
               (ev == RD_PROGRESS_TICK && p->now - p->shown >= PLAIN_PERIOD)) {
        plain_line(r->fp, p);
    }
}

rd_progress_sink rd_cli_progress_sink(rd_cli_progress *r, rd_progress_mode mode, FILE *fp)
{
    r->fp = fp ? fp : stderr;
    if (mode == RD_PROGRESS_AUTO)
        mode = isatty(fileno(r->fp)) ? RD_PROGRESS_BAR : RD_PROGRESS_PLAIN;
    r->mode = mode;
    return (rd_progress_sink){mode == RD_PROGRESS_QUIET ? NULL : draw, r};
}
