/* report.h - fill a Markdown template with the results of a run
 * (`rotordyn run NETLIST --report TEMPLATE`, written to DIR/REPORT.md).
 *
 * Placeholders, replaced in the text:
 *   {{NAME.KEY}}        result KEY of analysis NAME, %.4g with its unit
 *   {{NAME.KEY|U}}      the same converted to display unit U: mm, um, MPa, kPa, kN, rpm, %
 *   {{NAME.status}}     ok / partial / failed
 *   {{NAME.wall_s}}     wall time of the analysis [s]
 *   {{fig:NAME:ROLE}}   path (relative to DIR) of the first file of NAME whose name contains ROLE
 *                       (or whose role is ROLE); e.g. {{fig:steady:orbit}}
 *   {{table:NAME}}      the analysis's main CSV as a Markdown table (at most 60 rows)
 * An unknown placeholder is kept and reported as a warning, so a template
 * error never hides a result. */
#ifndef RD_REPORT_H
#define RD_REPORT_H

#include "analyses/analysis.h"

/* rd_report_write - read tmpl, write DIR/REPORT.md atomically. RD_OK or RD_EIO;
 * errors, unfilled placeholders and the "report in FILE" line go to sink. */
int rd_report_write(const char *tmpl, const char *outdir, const rd_an_report *reps, size_t n,
                    const rd_sink *sink);

/* What REPORT.html shows besides the report and the analyses. */
typedef struct rd_report_html_opts {
    const char *title;        /* the page title (the netlist's title); NULL = "rotordyn report" */
    const char *netlist_path; /* shown, and its text, in the Netlist section; may be NULL */
    const rd_override *set;   /* the run's --set overrides (nset) */
    size_t nset;
} rd_report_html_opts;

/* rd_report_html_available - true when this build renders REPORT.html
 * (built with libcmark-gfm). */
bool rd_report_html_available(void);

/* rd_report_html - write DIR/REPORT.html from DIR/REPORT.md (written first by
 * rd_report_write): the Markdown rendered by libcmark-gfm (pipe tables), a
 * navigation of the analyses, per analysis its results, warnings, every
 * figure and an interactive chart of its first CSV (uPlot, inlined with its
 * licence, when installed: RD_UPLOT_DIR at build or run time; else a note
 * and the static figures), solver statistics and the netlist. Every figure
 * is inlined as a data: URI, so the file opens alone. RD_OK, RD_EIO,
 * RD_ENOMEM, or RD_EUNSUP with a note to sink when built without
 * libcmark-gfm (REPORT.md is still there). */
int rd_report_html(const char *outdir, const rd_an_report *reps, size_t n,
                   const rd_report_html_opts *o, const rd_sink *sink);

#endif
