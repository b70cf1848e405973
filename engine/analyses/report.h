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

#endif
