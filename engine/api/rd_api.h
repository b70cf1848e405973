/* rd_api.h - the embedding API of librotordyn (docs/embedding.md).
 *
 * A program (or the Python package python/rotordyn) loads a netlist from a
 * file or from text, sets parameters as `rotordyn run --set` does, lists its
 * blocks, signals and analyses, runs one analysis by name or from a spec of
 * its own, and gets the results in memory: every CSV the analysis would have
 * written as a table of named columns with units, the other outputs as text,
 * and the analysis's entry of summary.json (results, units, stats, warnings)
 * both as values and as JSON. Nothing is written to disk unless an output
 * folder is asked for.
 *
 * Errors: every function returns RD_OK or a negative RD_E* code
 * (base/rd_status.h); what went wrong is in the handle's diagnostics
 * (rd_api_ndiag, rd_api_diag: "file:line:col: error: ..." items, the same as
 * the command line prints), which hold the messages of the last call that
 * loads, sets, runs or fits, warnings included.
 *
 * Threads: one handle per thread. Handles share nothing but what is
 * process-global in the engine, which the API serialises with locks: PLplot
 * (one figure stream: runs with plots on take a process-wide lock; plots are
 * off by default) and the fitter (Ceres' output is captured by redirecting
 * file descriptors 1 and 2, so fits take a process-wide lock). Cancellation
 * is per thread (the cancel callback of a run is polled only by the thread
 * that runs it). The library installs no signal handler: Ctrl-C belongs to
 * the host, which stops a run through the cancel callback.
 */
#ifndef RD_API_H
#define RD_API_H

#include <stdbool.h>
#include <stddef.h>

#include "base/diag.h"

/* The version of the embedding API: bumped when a function changes. */
#define RD_API_VERSION 1

typedef struct rd_api_model rd_api_model;   /* a netlist, its model and diagnostics */
typedef struct rd_api_result rd_api_result; /* what one run or fit produced */

/* rd_api_version - the library version ("0.1.0"; static). */
const char *rd_api_version(void);

/* ---- models ---- */

/* rd_api_model_new - an empty handle (no netlist yet). NULL when out of
 * memory. Release it with rd_api_model_free. */
rd_api_model *rd_api_model_new(void);

/* rd_api_model_free - release *m and everything it owns and set *m to NULL
 * (NULL or *m NULL: no-op). Results stay valid: they own their data. */
void rd_api_model_free(rd_api_model **m);

/* rd_api_load_file - load the netlist at path (netlist-schema), with the
 * parameters set so far (rd_api_set), and build its model, replacing the one
 * m had. RD_OK; RD_EINVAL when the netlist has errors (all of them in the
 * diagnostics, at file:line:col; m then has no model); RD_ENOMEM. */
int rd_api_load_file(rd_api_model *m, const char *path);

/* rd_api_load_text - as rd_api_load_file, from len bytes of YAML at text
 * (copied). name stands for the file in diagnostics (NULL: "<string>"); dir
 * is the folder the netlist's relative paths (fluid files, state files) are
 * read from (NULL: the current folder). */
int rd_api_load_text(rd_api_model *m, const char *name, const char *text, size_t len,
                     const char *dir);

/* rd_api_set - set target to value as `--set target=value` does: a top-level
 * parameter ("I", value "0.3 A") or a block parameter ("mrd_l.current"); a
 * second set of the same target replaces the first. Before a load the value
 * is kept for it; with a model loaded the netlist is loaded again with it.
 * RD_OK; RD_EINVAL (an unknown target or a bad value: the diagnostics say
 * where, and m keeps its model and its earlier settings); RD_ENOMEM. */
int rd_api_set(rd_api_model *m, const char *target, const char *value);

/* rd_api_loaded - whether m has a built model. */
bool rd_api_loaded(const rd_api_model *m);

/* ---- diagnostics ---- */

/* rd_api_ndiag - number of diagnostics of the last call on m. */
size_t rd_api_ndiag(const rd_api_model *m);

/* rd_api_diag - diagnostic i (0-based) of the last call, or NULL when i is
 * out of range. Owned by m, valid until the next call that loads, sets, runs
 * or fits. rd_diag_format / rd_diag_text (base/diag.h) make the usual line. */
const rd_diag_item *rd_api_diag(const rd_api_model *m, size_t i);

/* rd_api_nerrors - how many of them are errors. */
size_t rd_api_nerrors(const rd_api_model *m);

/* ---- what a model has (all strings owned by m, valid until the next load
 * or set; i 0-based; RD_EINVAL when i is out of range or nothing is loaded) ---- */

/* rd_api_title - the netlist's title ("" when none or nothing loaded). */
const char *rd_api_title(const rd_api_model *m);

/* rd_api_ndof - second-order degrees of freedom of the model (0 when none). */
size_t rd_api_ndof(const rd_api_model *m);

/* rd_api_nblocks, rd_api_block - the blocks: name and type ("bearing.ball"). */
size_t rd_api_nblocks(const rd_api_model *m);
int rd_api_block(const rd_api_model *m, size_t i, const char **name, const char **type);

/* rd_api_nsignals, rd_api_signal - every signal an analysis may record
 * (netlist-schema §8): "BLOCK.x", "BLOCK.fx", "BLOCK.PORT.DOF", the block
 * types' extra signals, with their SI units. */
size_t rd_api_nsignals(const rd_api_model *m);
int rd_api_signal(const rd_api_model *m, size_t i, const char **name, const char **unit);

/* rd_api_nanalyses, rd_api_analysis - the netlist's analyses: name, type. */
size_t rd_api_nanalyses(const rd_api_model *m);
int rd_api_analysis(const rd_api_model *m, size_t i, const char **name, const char **type);

/* rd_api_analysis_types - NULL-ended names of the analysis types (static). */
const char *const *rd_api_analysis_types(void);

/* rd_api_block_types_json - the block types as a malloc'ed JSON array
 * (caller frees), each {"name", "doc", "ports": [{"name", "kind", "doc"}],
 * "params": [{"name", "unit", "default" (SI number, or "required" /
 * "optional"), "allowed", "doc"}], "signals": [{"name", "unit", "doc"}]}, from
 * the same tables as `rotordyn blocks`. type NULL: every type; else only
 * that one (NULL when there is no such type). NULL when out of memory. */
char *rd_api_block_types_json(const char *type);

/* ---- runs ---- */

/* rd_api_progress_fn - a progress report of a long run: label ("sweep
 * wc_sweep"), done of total (total <= 0: unknown) in unit ("s", "speeds"),
 * event 0 begin, 1 tick, 2 a 10 % mark, 3 end (base/progress.h). */
typedef void (*rd_api_progress_fn)(void *ctx, const char *label, double done, double total,
                                   const char *unit, int event);

/* rd_api_cancel_fn - polled by the run's loops (at most every 20 ms);
 * return true to stop the run: it ends at the next safe point with the
 * results so far (status "partial") and RD_EINTR. */
typedef bool (*rd_api_cancel_fn)(void *ctx);

typedef struct rd_api_run_opts {
    const char *outdir; /* write the outputs (and summary.json) here as `rotordyn run -o`
                           does; NULL: in memory only */
    bool plots;         /* figures too (needs outdir; takes the process-wide plot lock) */
    rd_api_progress_fn progress;
    rd_api_cancel_fn cancel;
    void *ctx; /* passed to progress and cancel */
} rd_api_run_opts;

/* rd_api_run - run the analysis named name of m's netlist (opts NULL: in
 * memory, no callbacks). *out gets the result (caller frees with
 * rd_api_result_free) unless the run could not start. Returns RD_OK (status
 * "ok"); RD_EINTR (cancelled: status "partial"); RD_ESOLVER or another
 * negative code when the analysis failed (status "failed", the reason in
 * rd_api_result_message and in the diagnostics); RD_EINVAL with *out NULL
 * when nothing is loaded or there is no analysis of that name (the
 * diagnostics say so, with the closest name). */
int rd_api_run(rd_api_model *m, const char *name, const rd_api_run_opts *opts, rd_api_result **out);

/* rd_api_run_spec - as rd_api_run, for an analysis written in YAML at text
 * (len bytes): one entry as in the netlist's `analyses:` list, e.g.
 * "{name: c, type: modal, speeds: {from: 0, to: 500 rad/s, step: 50 rad/s}}",
 * `$name` references resolving against m's parameters. RD_EINVAL with *out
 * NULL when the spec has errors (at their line and column of text). */
int rd_api_run_spec(rd_api_model *m, const char *text, size_t len, const rd_api_run_opts *opts,
                    rd_api_result **out);

/* rd_api_fit - run the fit spec at spec_path (netlist-schema §6) as
 * `rotordyn fit` does; m holds the diagnostics (it needs no netlist). The
 * result's values are the fitted parameters in their units (each with
 * NAME_stderr), cost [Pa^2], rms and max_residual [Pa], r2, iterations,
 * converged ("true"/"false"); its tables fit_data.csv; its files the fluid
 * file, fit_summary.json and fit.log. Only opts->outdir and opts->plots are
 * used. Returns as rd_api_run (RD_EINVAL: the spec or its data has errors). */
int rd_api_fit(rd_api_model *m, const char *spec_path, const rd_api_run_opts *opts,
               rd_api_result **out);

/* ---- results (strings and arrays owned by r; i, c 0-based) ---- */

/* rd_api_result_free - release *r and set it to NULL (NULL-safe). */
void rd_api_result_free(rd_api_result **r);

/* rd_api_result_name, _type, _status, _message - the analysis's name and type,
 * "ok" | "partial" | "failed", and why it failed ("" when it did not). */
const char *rd_api_result_name(const rd_api_result *r);
const char *rd_api_result_type(const rd_api_result *r);
const char *rd_api_result_status(const rd_api_result *r);
const char *rd_api_result_message(const rd_api_result *r);

/* rd_api_result_json - the analysis's entry of summary.json (name, type,
 * status, warnings, files, stats, solver_auto, results, units, wall_s) as
 * JSON text. */
const char *rd_api_result_json(const rd_api_result *r);

/* rd_api_result_nvalues, rd_api_result_value - the results: key, and either a
 * number num in SI unit unit ("" when none; str NULL) or a text str (num
 * NAN). Any out pointer may be NULL. RD_EINVAL when i is out of range. */
size_t rd_api_result_nvalues(const rd_api_result *r);
int rd_api_result_value(const rd_api_result *r, size_t i, const char **key, double *num,
                        const char **str, const char **unit);

/* rd_api_result_nfiles, rd_api_result_file - every output the run produced:
 * its path (under opts->outdir, or under "." as if written there when in
 * memory) and its whole text (len bytes, NUL-terminated). */
size_t rd_api_result_nfiles(const rd_api_result *r);
int rd_api_result_file(const rd_api_result *r, size_t i, const char **path, const char **text,
                       size_t *len);

/* rd_api_result_ntables, rd_api_table_* - the CSV outputs as tables:
 * rd_api_table_name is the file's path (as rd_api_result_file), nrows x
 * ncols; column c's name and unit are split from its header "name[unit]";
 * rd_api_table_column gives its nrows values (NAN for a cell that is not a
 * number, whose text rd_api_table_cell gives), exactly the numbers the
 * file holds. NULL / 0 when i or c is out of range. */
size_t rd_api_result_ntables(const rd_api_result *r);
const char *rd_api_table_name(const rd_api_result *r, size_t i);
size_t rd_api_table_nrows(const rd_api_result *r, size_t i);
size_t rd_api_table_ncols(const rd_api_result *r, size_t i);
const char *rd_api_table_col_name(const rd_api_result *r, size_t i, size_t c);
const char *rd_api_table_col_unit(const rd_api_result *r, size_t i, size_t c);
const double *rd_api_table_column(const rd_api_result *r, size_t i, size_t c);
bool rd_api_table_col_numeric(const rd_api_result *r, size_t i, size_t c);
const char *rd_api_table_cell(const rd_api_result *r, size_t i, size_t row, size_t c);

#endif
