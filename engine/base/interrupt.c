/* interrupt.c - SIGINT flag (see interrupt.h). */
#define _POSIX_C_SOURCE 200809L
#include "base/interrupt.h"

#include <signal.h>
#include <string.h>
#include <unistd.h>

#include "base/rd_status.h"

static volatile sig_atomic_t g_flag;
static struct sigaction g_saved;
static bool g_installed;

static void on_sigint(int sig)
{
    /* Only async-signal-safe calls here: set the flag, write(2) a note. */
    static const char msg[] =
        "\nrotordyn: interrupted, stopping at the next safe point (Ctrl-C again to abort)\n";
    (void)sig;
    g_flag = 1;
    ssize_t w = write(STDERR_FILENO, msg, sizeof(msg) - 1);
    (void)w;
}

int rd_interrupt_install(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof(sa));
    sa.sa_handler = on_sigint;
    sigemptyset(&sa.sa_mask);
    /* SA_RESETHAND: the handler runs once, a second SIGINT is the default
     * action (terminate). SA_RESTART keeps blocking I/O of the run going. */
    sa.sa_flags = SA_RESETHAND | SA_RESTART;
    g_flag = 0;
    if (sigaction(SIGINT, &sa, g_installed ? NULL : &g_saved) != 0)
        return RD_EIO;
    g_installed = true;
    return RD_OK;
}

void rd_interrupt_uninstall(void)
{
    if (!g_installed)
        return;
    sigaction(SIGINT, &g_saved, NULL);
    g_installed = false;
}

bool rd_interrupted(void)
{
    return g_flag != 0;
}

void rd_interrupt_request(void)
{
    g_flag = 1;
}

void rd_interrupt_clear(void)
{
    g_flag = 0;
}
