/* interrupt.h - Ctrl-C (and SIGTERM, SIGHUP) handling for long runs.
 *
 * rd_interrupt_install() sets a handler for SIGINT, SIGTERM and SIGHUP that
 * only raises a flag
 * (volatile sig_atomic_t), so a run can stop at a safe point, keep partial
 * results and return RD_EINTR. The handler is installed with SA_RESETHAND:
 * a second signal of the same kind gets the default action and ends the
 * process at once.
 */
#ifndef RD_INTERRUPT_H
#define RD_INTERRUPT_H

#include <stdbool.h>

/* rd_interrupt_install - clear the flag and install the handler of SIGINT,
 * SIGTERM and SIGHUP, saving the previous actions. Returns RD_OK or RD_EIO (sigaction failed).
 * Calling it again while installed only clears the flag and re-arms. */
int rd_interrupt_install(void);

/* rd_interrupt_uninstall - restore the action saved by install (no-op when
 * not installed). The flag keeps its value. */
void rd_interrupt_uninstall(void);

/* rd_interrupted - true once SIGINT, SIGTERM or SIGHUP arrived (or
 * rd_interrupt_request was called) since the last install/clear, or the
 * cancel callback of this thread (rd_interrupt_set_cancel) asked to stop.
 * Without a callback it is an async-signal-safe read, cheap; with one it
 * reads the clock. */
bool rd_interrupted(void);

/* rd_interrupt_request - raise the flag as a Ctrl-C would (tests, GUIs). */
void rd_interrupt_request(void);

/* rd_interrupt_clear - lower the flag. */
void rd_interrupt_clear(void);

/* rd_cancel_fn - asked whether the caller wants the run of this thread to
 * stop; returns true to stop. Called from the solver loops of the calling
 * thread, at most every RD_CANCEL_POLL_S seconds. */
typedef bool (*rd_cancel_fn)(void *ctx);

#define RD_CANCEL_POLL_S 0.02

/* rd_interrupt_set_cancel - install fn (NULL: none) as the cancel callback of
 * the calling thread: while installed, rd_interrupted() on this thread is also
 * true once fn returned true (and stays true until it is replaced). For an
 * embedding program (api/rd_api.h), which must not install a signal handler
 * in its host's process; the flag above stays process-wide. */
void rd_interrupt_set_cancel(rd_cancel_fn fn, void *ctx);

#endif
