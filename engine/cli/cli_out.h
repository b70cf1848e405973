/* cli_out.h - what the command line shows of the library's work.
 *
 * The library never prints; it tells its caller through sinks (base/diag.h,
 * base/progress.h) and callbacks. These are the ones the command line
 * installs: messages on stderr one line each, progress as a bar or plain
 * lines on stderr, a summary of each analysis on stderr, the `check` line on
 * stdout.
 */
#ifndef RD_CLI_OUT_H
#define RD_CLI_OUT_H

#include "analyses/analysis.h"
#include "base/diag.h"

/* rd_cli_sink - a sink writing each message to stderr as one line
 * (rd_diag_format). */
rd_sink rd_cli_sink(void);

/* rd_cli_run - rd_run(o) with the command line's sinks installed in o:
 * messages, progress (none with o->quiet) and per-analysis summaries (only
 * the failed ones with o->quiet) on stderr, and for `check` the line
 * "NETLIST: ok: N blocks, ..." on stdout. Returns rd_run's exit code. */
int rd_cli_run(rd_run_opts *o);

#endif
