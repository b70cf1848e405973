/* interrupt.c - SIGINT/SIGTERM/SIGHUP flag (see interrupt.h). */
#define _POSIX_C_SOURCE 200809L
#include "base/interrupt.h"

#include <signal.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "base/rd_status.h"

/* The signals that stop a run at the next safe point: Ctrl-C, and what
 * `timeout`, `kill`, batch schedulers (SIGTERM) and a closed terminal
 * (SIGHUP) send, so every one of them ends with summary.json and no
 * temporary files (issue 19). */
static const int g_sigs[] = {SIGINT, SIGTERM, SIGHUP};
#define NSIGS (sizeof(g_sigs) / sizeof(g_sigs[0]))

static volatile sig_atomic_t g_flag;
static struct sigaction g_saved[NSIGS];
static bool g_installed;

/* The cancel callback of each thread (one model per thread, api/rd_api.h):
 * thread-local, so that two embedded runs in two threads cancel apart. */
static _Thread_local struct {
    rd_cancel_fn fn;
    void *ctx;
    double next; /* monotonic time of the next poll [s] */
    bool hit;
} t_cancel;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void rd_interrupt_set_cancel(rd_cancel_fn fn, void *ctx)
{
    t_cancel.fn = fn;
    t_cancel.ctx = ctx;
    t_cancel.next = 0;
    t_cancel.hit = false;
}

/* The callback is rate-limited: a Python one costs microseconds and takes
 * the interpreter's lock, and the loops ask once per output step. */
static bool cancel_requested(void)
{
    if (t_cancel.hit)
        return true;
    double t = now_s();
    if (t < t_cancel.next)
        return false;
    t_cancel.next = t + RD_CANCEL_POLL_S;
    t_cancel.hit = t_cancel.fn(t_cancel.ctx);
    return t_cancel.hit;
}

static void on_stop_signal(int sig)
{
    /* Only async-signal-safe calls here: set the flag, write(2) a note. */
    static const char msg_int[] =
        "\nrotordyn: interrupted, stopping at the next safe point (Ctrl-C again to abort)\n";
    static const char msg_other[] =
        "\nrotordyn: asked to stop (SIGTERM/SIGHUP), stopping at the next safe point\n";
    g_flag = 1;
    ssize_t w = sig == SIGINT ? write(STDERR_FILENO, msg_int, sizeof(msg_int) - 1)
                              : write(STDERR_FILENO, msg_other, sizeof(msg_other) - 1);
    (void)w;
}

int rd_interrupt_install(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof(sa));
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    /* SA_RESETHAND: the handler runs once, a second signal is the default
     * action (terminate). SA_RESTART keeps blocking I/O of the run going. */
    sa.sa_flags = SA_RESETHAND | SA_RESTART;
    g_flag = 0;
    for (size_t i = 0; i < NSIGS; i++)
        if (sigaction(g_sigs[i], &sa, g_installed ? NULL : &g_saved[i]) != 0)
            return RD_EIO;
    g_installed = true;
    return RD_OK;
}

void rd_interrupt_uninstall(void)
{
    if (!g_installed)
        return;
    for (size_t i = 0; i < NSIGS; i++)
        sigaction(g_sigs[i], &g_saved[i], NULL);
    g_installed = false;
}

bool rd_interrupted(void)
{
    if (g_flag)
        return true;
    return t_cancel.fn && cancel_requested();
}

void rd_interrupt_request(void)
{
    g_flag = 1;
}

void rd_interrupt_clear(void)
{
    g_flag = 0;
}
