/* rd_test.h - helpers shared by the tests (tests/support, compiled into every
 * tests/test_*.c runner): deterministic random numbers, a clock, files and
 * folders, the spawned binary, diagnostics, models, the Check runner, and the
 * closed forms more than one test compares with.
 *
 * The helpers assert (Check's ck_assert) instead of returning errors: a test
 * that cannot write its input file has failed.
 */
#ifndef RD_TEST_H
#define RD_TEST_H

#include <check.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>

#include "base/diag.h"
#include "model/model.h"
#include "netlist/netlist.h"

/* ---- numbers ---- */

/* rd_test_urand - the next number of a 64-bit linear congruential sequence
 * (Knuth's MMIX constants) in [lo, hi), from its top 53 bits; *state is the
 * sequence (seed it with any value). A fixed, platform-independent sequence
 * keeps the randomised tests reproducible. */
double rd_test_urand(uint64_t *state, double lo, double hi);

/* rd_test_random_state - q[i] ~ U(-1, 1) s_i with s_i = dscale rel[i] (rel
 * NULL: s_i = dscale), v[i] ~ 1e3 of that [1/s] and a[i] ~ 1e6 of it [1/s^2]
 * (the proportions of a 1 kHz vibration), drawn in the order q, v, a per i. */
void rd_test_random_state(uint64_t *state, size_t n, double dscale, const double *rel, double *q,
                          double *v, double *a);

/* rd_test_now_s - a monotonic clock [s]. */
double rd_test_now_s(void);

/* ---- files and the binary ---- */

/* rd_test_write - write text to dir/name (dir created as needed); returns the
 * path in a static buffer that the next call overwrites. */
const char *rd_test_write(const char *dir, const char *name, const char *text);

/* rd_test_rm_rf - remove path and everything below it (missing: nothing). */
void rd_test_rm_rf(const char *path);

/* rd_test_tmpdir - a new folder /tmp/rd_test_NAME_XXXXXX (mkdtemp) into dir
 * (len bytes), asserted; the fixture's teardown removes it with rd_test_rm_rf. */
void rd_test_tmpdir(char *dir, size_t len, const char *name);

/* The solver of the signal-block tests (test_control, test_events): rtol 1e-9
 * with absolute tolerances far below the signals' scales, so that their BDF
 * errors are those of rtol (the allowances there are 3000 rtol). */
#define RD_TEST_SOLVER_TIGHT                                                                       \
    "solver: {rtol: 1e-9, atol: {displacement: 1e-13 m, velocity: 1e-10 m/s}}\n"

/* rd_test_model_tight - text (a netlist without solver:) followed by
 * RD_TEST_SOLVER_TIGHT, written to dir/n.yaml and built (asserted, as
 * rd_test_model). */
rd_model *rd_test_model_tight(const char *dir, const char *text);

/* rd_test_spawn - start the built rotordyn (RD_BINARY_DIR/rotordyn) with the
 * NULL-ended args in folder cwd (NULL: ours), its stdout into the file out
 * and its stderr into err (both opened before the folder changes), in a
 * process group of its own so that a signal sent to the group reaches it
 * and its children only. Returns its pid. */
pid_t rd_test_spawn(const char *cwd, const char *out, const char *err, const char *const *args);

/* rd_test_wait - wait for pid; its exit code, or 128 + the signal that
 * killed it. */
int rd_test_wait(pid_t pid);

/* ---- the library ---- */

/* rd_test_diag_has - true when an item of d contains msg; when none does,
 * d is printed to stderr (the test is about to fail on it). */
bool rd_test_diag_has(const rd_diag *d, const char *msg);

/* rd_test_model - load and build the netlist at path with the built-in block
 * types and the overrides ov[nov]; the diagnostics are printed and the test
 * fails when that does not work. Free with rd_model_free. */
rd_model *rd_test_model(const char *path, const rd_override *ov, size_t nov);

/* rd_test_run_netlist - the netlist file src with each pair subs[2i] ->
 * subs[2i+1] replaced (first match, asserted; subs NULL-ended, may be NULL)
 * and the text `analyses` appended under `analyses:`, written to
 * dir/name.yaml and run as `rotordyn run -q --no-plots` into dir/name.
 * Returns the run's exit code. */
int rd_test_run_netlist(const char *src, const char *dir, const char *name, const char *const *subs,
                        const char *analyses);

/* rd_test_read_out - the text of dir/name/file (malloc'ed; asserts it exists). */
char *rd_test_read_out(const char *dir, const char *name, const char *file);

/* rd_test_json_at - the text after `"key": ` in json (the first match; asserts
 * there is one); read it with strtod or strncmp. */
const char *rd_test_json_at(const char *json, const char *key);

/* A CSV read back as numbers: rows x cols (non-numeric fields NAN), the header
 * line kept. RD_TEST_CSV(c, r, k) is row r, column k. */
typedef struct rd_test_csv {
    char header[4096];
    double *v;
    size_t rows, cols;
} rd_test_csv;

#define RD_TEST_CSV(c, r, k) ((c).v[(r) * (c).cols + (k)])

/* rd_test_csv_read - dir/name/file as numbers (asserts it exists and has a
 * header). Free with rd_test_csv_free. */
rd_test_csv rd_test_csv_read(const char *dir, const char *name, const char *file);

/* rd_test_csv_col - the index of the column whose header field is col (the
 * whole field, unit included, e.g. "disc.at.x.amplitude[m]"); asserts there
 * is one. */
size_t rd_test_csv_col(const rd_test_csv *c, const char *col);

/* rd_test_csv_free - release c's numbers (NULL-safe). */
void rd_test_csv_free(rd_test_csv *c);

/* rd_test_run - run every test of s (fork mode fork, e.g. CK_FORK_GETENV:
 * Check's default, or CK_NOFORK) and return the number of failures. */
int rd_test_run(Suite *s, enum fork_status fork);

/* ---- closed forms ---- */

/* rd_test_timo_pinned - the first-branch angular frequency [rad/s] of a
 * pinned-pinned Timoshenko beam of a solid circular section (diameter dia
 * [m], E = 210 GPa, Poisson's ratio nu, shear coefficient kappa, density rho
 * [kg/m^3]) for the wavenumber k = n pi / L [1/m]: the lower root w^2 of
 *     (rho A w^2 - kGA k^2)(rho I w^2 - E I k^2 - kGA) - (kGA k)^2 = 0. */
double rd_test_timo_pinned(double k, double dia, double kappa, double rho, double nu);

/* rd_test_fe_tol - the relative frequency error of cubic Hermite elements
 * with consistent mass at kh = wavenumber x element length: (k h)^4 / 1440
 * (eigenvalue error (k h)^4/720, frequency half of it), times 2 for the
 * shear-deformable interpolation and higher-order terms, plus 1e-10. */
double rd_test_fe_tol(double kh);

#endif
