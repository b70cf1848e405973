/* summary.h - DIR/summary.json (netlist-schema §1). */
#ifndef RD_SUMMARY_H
#define RD_SUMMARY_H

#include "analyses/analysis.h"
#include "io/json.h"

/* rd_summary_write - version, netlist path, overrides, the warnings of
 * loading and building the model (`warnings`: each RD_SEV_WARNING item of
 * build as its "file:line:col: warning: ..." line, e.g. a free rigid-body
 * mode; build may be NULL: none), the resolved netlist (parameters after
 * overrides, blocks with every parameter including defaults in SI,
 * connections, solver, analyses as written with references resolved) and one
 * entry per report, then the entries of an earlier summary.json at path for
 * analyses this run did not redo (their files stay), each marked
 * "earlier_run": true. Atomic. RD_OK or RD_EIO (the reason to o->sink). */
int rd_summary_write(const char *path, const rd_run_opts *o, const rd_model *m,
                     const rd_diag *build, const rd_an_report *reps, size_t n);

/* rd_json_report - one analysis's entry of summary.json's "analyses" as a
 * JSON object value: name, type, status, message, warnings, files, stats,
 * solver_auto, results, units, wall_s. */
void rd_json_report(rd_json *j, const rd_an_report *r);

/* rd_json_stats - solver statistics as a JSON object value. */
void rd_json_stats(rd_json *j, const rd_sim_stats *st);

/* rd_json_solver_auto - the automatic solver choices of a run as a JSON object
 * value: each chosen key with its value, max_order_reason, length_scale_m,
 * length_from, span_m, excitation_rad_s and the list of given keys. */
void rd_json_solver_auto(rd_json *j, const rd_solver_auto *a);

/* rd_json_node - a netlist node as JSON, `$name` references resolved,
 * numeric scalars as numbers. */
void rd_json_node(rd_json *j, const rd_netlist *nl, const rd_node *n);

#endif
