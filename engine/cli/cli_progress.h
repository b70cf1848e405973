/* cli_progress.h - how the command line shows progress reports (base/progress.h).
 *
 * On a terminal (isatty) a one-line bar, redrawn at most 10 times a second:
 * `label [#####.....] 45.0/100 s  12.3 s/s  ETA 0:05`. Elsewhere (logs, CI)
 * plain lines at every 10 % of the total or every 5 s, whichever comes first.
 * Nothing at all when quiet. Each report ends with one line `label: done ...`.
 */
#ifndef RD_CLI_PROGRESS_H
#define RD_CLI_PROGRESS_H

#include <stdio.h>

#include "base/progress.h"

typedef enum {
    RD_PROGRESS_AUTO = 0, /* bar when the stream is a terminal, else plain lines */
    RD_PROGRESS_BAR,      /* one redrawn line (\r) */
    RD_PROGRESS_PLAIN,    /* periodic full lines */
    RD_PROGRESS_QUIET     /* nothing */
} rd_progress_mode;

/* The drawer's settings; lives as long as the sink made from it. */
typedef struct rd_cli_progress {
    rd_progress_mode mode; /* never AUTO once made */
    FILE *fp;
} rd_cli_progress;

/* rd_cli_progress_sink - a sink drawing reports on fp (NULL = stderr) in
 * mode; AUTO resolves through isatty(fileno(fp)) into r->mode. QUIET gives a
 * sink without fn, so reports stay inactive. r must outlive the sink. */
rd_progress_sink rd_cli_progress_sink(rd_cli_progress *r, rd_progress_mode mode, FILE *fp);

#endif
