/* test_api.c - the embedding API (engine/api/rd_api.h): loading from text
 * and files, --set semantics, listings, runs in memory that equal the files
 * `rotordyn run` writes, analysis specs, diagnostics with positions,
 * progress and cancellation through callbacks, two models in two threads,
 * block types as JSON and fits.
 *
 * The model is the Jeffcott rotor of examples/linear/jeffcott.yaml (its
 * closed form is in that file) with short analyses of our own, so that every
 * test takes well under a second.
 */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "analyses/analysis.h"
#include "api/rd_api.h"
#include "blocks/blocks.h"
#include "base/fileio.h"
#include "base/rd_status.h"
#include "io/csv.h"
#include "support/rd_test.h"

#define DIR RD_BINARY_DIR "/tests/api_tmp"

/* The analyses the tests run; steady is a short transient (0.2 s). */
static const char *const ANALYSES =
    "analyses:\n"
    "  - {name: steady, type: transient, speed: $speed, t_stop: 0.2 s, dt_out: 0.5 ms,\n"
    "     outputs: [disc.x, disc.y, damper.fx], file: jeffcott.csv}\n"
    "  - {name: modes, type: modal, speed: {from: 0 rad/s, to: 100 rad/s, step: 50 rad/s},\n"
    "     modes: 4, file: modal.csv}\n";

static char *g_text; /* jeffcott.yaml with ANALYSES for its own */

static void setup(void)
{
    char *src = rd_file_read(RD_SOURCE_DIR "/examples/linear/jeffcott.yaml", NULL);
    ck_assert_ptr_nonnull(src);
    char *cut = strstr(src, "\nanalyses:");
    ck_assert_ptr_nonnull(cut);
    cut[1] = '\0';
    g_text = malloc(strlen(src) + strlen(ANALYSES) + 1);
    ck_assert_ptr_nonnull(g_text);
    strcpy(g_text, src);
    strcat(g_text, ANALYSES);
    free(src);
}

static void teardown(void)
{
    free(g_text);
    g_text = NULL;
}

static rd_api_model *loaded(void)
{
    rd_api_model *m = rd_api_model_new();
    ck_assert_ptr_nonnull(m);
    ck_assert_int_eq(rd_api_load_text(m, "jeffcott", g_text, strlen(g_text), NULL), RD_OK);
    return m;
}

/* Index of table `name` in r, asserted. */
static size_t table_index(const rd_api_result *r, const char *name)
{
    for (size_t i = 0; i < rd_api_result_ntables(r); i++)
        if (strcmp(rd_api_table_name(r, i), name) == 0)
            return i;
    ck_abort_msg("no table %s", name);
    return 0;
}

/* Whether a diagnostic of the last call on m contains text. */
static bool diag_has(const rd_api_model *m, const char *text)
{
    for (size_t i = 0; i < rd_api_ndiag(m); i++)
        if (strstr(rd_api_diag(m, i)->msg, text))
            return true;
    return false;
}

static bool has_signal(const rd_api_model *m, const char *name, const char *unit)
{
    for (size_t i = 0; i < rd_api_nsignals(m); i++) {
        const char *n, *u;
        ck_assert_int_eq(rd_api_signal(m, i, &n, &u), RD_OK);
        if (strcmp(n, name) == 0)
            return strcmp(u, unit) == 0;
    }
    return false;
}

START_TEST(test_lists)
{
    rd_api_model *m = loaded();
    ck_assert(rd_api_loaded(m));
    ck_assert_str_eq(rd_api_version(), RD_VERSION);
    ck_assert(strstr(rd_api_title(m), "Jeffcott") != NULL);
    /* shaft of 2 segments: 3 nodes x 4 DOFs; the other blocks share its nodes */
    ck_assert_uint_eq(rd_api_ndof(m), 12);
    ck_assert_uint_eq(rd_api_nblocks(m), 6);
    const char *name, *type;
    ck_assert_int_eq(rd_api_block(m, 1, &name, &type), RD_OK);
    ck_assert_str_eq(name, "disc");
    ck_assert_str_eq(type, "disc.rigid");
    ck_assert_int_eq(rd_api_block(m, 6, &name, &type), RD_EINVAL);
    ck_assert(has_signal(m, "disc.x", "m"));
    ck_assert(has_signal(m, "damper.fx", "N"));
    ck_assert(has_signal(m, "shaft.n1.tx", "rad"));
    ck_assert(has_signal(m, "shaft.n2.vty", "rad/s"));
    ck_assert(!has_signal(m, "shaft.n3.x", "m")); /* 2 segments: n0..n2 */
    ck_assert_uint_eq(rd_api_nanalyses(m), 2);
    ck_assert_int_eq(rd_api_analysis(m, 1, &name, &type), RD_OK);
    ck_assert_str_eq(name, "modes");
    ck_assert_str_eq(type, "modal");
    const char *const *at = rd_api_analysis_types();
    bool modal = false;
    for (size_t i = 0; at[i]; i++)
        modal |= strcmp(at[i], "modal") == 0;
    ck_assert(modal);
    rd_api_model_free(&m);
    ck_assert_ptr_null(m);
    rd_api_model_free(&m); /* NULL-safe */
}
END_TEST

START_TEST(test_errors_have_positions)
{
    static const char bad[] = "netlist: 1\n"
                              "blocks:\n"
                              "  - {name: a, type: bearing.balll}\n"
                              "  - {name: b, type: spring.linear, params: {kxx: 3 kg}}\n";
    rd_api_model *m = rd_api_model_new();
    ck_assert_int_eq(rd_api_load_text(m, "bad.yaml", bad, strlen(bad), NULL), RD_EINVAL);
    ck_assert(!rd_api_loaded(m));
    ck_assert_uint_ge(rd_api_nerrors(m), 1);
    const rd_diag_item *it = rd_api_diag(m, 0);
    ck_assert_ptr_nonnull(it);
    ck_assert_int_eq(it->sev, RD_SEV_ERROR);
    ck_assert_str_eq(it->file, "bad.yaml");
    ck_assert_int_eq(it->line, 3);
    ck_assert_int_eq(it->col, 21); /* the type's value */
    ck_assert(strstr(it->msg, "did you mean 'bearing.ball'") != NULL);
    ck_assert_ptr_null(rd_api_diag(m, rd_api_ndiag(m)));
    /* nothing loaded: runs are refused with a message */
    rd_api_result *r = (rd_api_result *)&r;
    ck_assert_int_eq(rd_api_run(m, "steady", NULL, &r), RD_EINVAL);
    ck_assert_ptr_null(r);
    ck_assert(diag_has(m, "no netlist"));
    /* a file that does not exist */
    ck_assert_int_eq(rd_api_load_file(m, DIR "/no/such.yaml"), RD_EINVAL);
    ck_assert_uint_ge(rd_api_nerrors(m), 1);
    rd_api_model_free(&m);
}
END_TEST

/* The first forward damping ratio of the modal analysis at speed 0. */
static double first_zeta(rd_api_model *m)
{
    rd_api_result *r = NULL;
    ck_assert_int_eq(rd_api_run(m, "modes", NULL, &r), RD_OK);
    size_t t = table_index(r, "modal.csv");
    ck_assert_str_eq(rd_api_table_col_name(r, t, 3), "damping_ratio");
    double z = rd_api_table_column(r, t, 3)[0];
    rd_api_result_free(&r);
    return z;
}

/* --set semantics: the disc mode's damping ratio is c / (2 sqrt(k m)) for the
 * light damping here (zeta ~ 3e-3), so doubling c doubles it to O(zeta^2). */
START_TEST(test_set)
{
    rd_api_model *m = loaded();
    double z50 = first_zeta(m);
    ck_assert_int_eq(rd_api_set(m, "c", "100 N*s/m"), RD_OK);
    double z100 = first_zeta(m);
    ck_assert_double_eq_tol(z100 / z50, 2.0, 1e-4);
    /* a bad target or value: an error, and the model and settings are kept */
    ck_assert_int_eq(rd_api_set(m, "nosuch", "1"), RD_EINVAL);
    ck_assert(diag_has(m, "unknown parameter 'nosuch'"));
    ck_assert_int_eq(rd_api_set(m, "c", "3 kg"), RD_EINVAL);
    ck_assert(rd_api_loaded(m));
    ck_assert_double_eq_tol(first_zeta(m), z100, 1e-15);
    /* settings made before the load apply to it; a block parameter too */
    rd_api_model *m2 = rd_api_model_new();
    ck_assert_int_eq(rd_api_set(m2, "damper.cxx", "100 N*s/m"), RD_OK);
    ck_assert_int_eq(rd_api_set(m2, "damper.cyy", "100 N*s/m"), RD_OK);
    ck_assert_int_eq(rd_api_load_text(m2, "j", g_text, strlen(g_text), NULL), RD_OK);
    ck_assert_double_eq_tol(first_zeta(m2), z100, 1e-15);
    rd_api_model_free(&m2);
    rd_api_model_free(&m);
}
END_TEST

/* The table of a run in memory holds exactly the numbers of the CSV
 * `rotordyn run` writes for the same netlist, and nothing is written. */
START_TEST(test_memory_equals_cli)
{
    rd_test_rm_rf(DIR "/cli");
    const char *path = rd_test_write(DIR "/cli", "j.yaml", g_text);
    rd_api_model *m = rd_api_model_new();
    ck_assert_int_eq(rd_api_load_file(m, path), RD_OK);
    rd_api_result *r = NULL;
    ck_assert_int_eq(rd_api_run(m, "steady", NULL, &r), RD_OK);
    ck_assert_str_eq(rd_api_result_status(r), "ok");
    ck_assert_str_eq(rd_api_result_type(r), "transient");
    ck_assert_str_eq(rd_api_result_name(r), "steady");
    ck_assert_str_eq(rd_api_result_message(r), "");
    struct stat st;
    ck_assert_int_ne(stat("jeffcott.csv", &st), 0);
    ck_assert_int_ne(stat("summary.json", &st), 0);
    /* the same netlist through the command line's run */
    rd_run_opts o = {.types = rd_blocks_builtin(),
                     .netlist_path = path,
                     .outdir = DIR "/cli/out",
                     .no_plots = true,
                     .quiet = true};
    ck_assert_int_eq(rd_run(&o), 0);
    rd_csv c;
    rd_diag d;
    rd_diag_init(&d);
    ck_assert_int_eq(rd_csv_read(DIR "/cli/out/jeffcott.csv", &c, &d), RD_OK);
    size_t t = table_index(r, "jeffcott.csv");
    ck_assert_uint_eq(rd_api_table_ncols(r, t), c.ncols);
    ck_assert_uint_eq(rd_api_table_nrows(r, t), c.nrows);
    ck_assert_uint_eq(c.nrows, 401); /* 0.2 s / 0.5 ms + 1 */
    ck_assert_str_eq(rd_api_table_col_name(r, t, 1), "disc.x");
    ck_assert_str_eq(rd_api_table_col_unit(r, t, 1), "m");
    ck_assert_str_eq(rd_api_table_col_unit(r, t, 3), "N");
    for (size_t k = 0; k < c.ncols; k++) {
        const double *col = rd_api_table_column(r, t, k);
        ck_assert(rd_api_table_col_numeric(r, t, k));
        for (size_t i = 0; i < c.nrows; i++) {
            double v;
            ck_assert_int_eq(rd_csv_number(&c, i, k, &v, &d), RD_OK);
            ck_assert_msg(v == col[i], "row %zu col %zu: %.17g vs %.17g", i, k, v, col[i]);
            ck_assert_str_eq(rd_api_table_cell(r, t, i, k), rd_csv_cell(&c, i, k));
        }
    }
    ck_assert_ptr_null(rd_api_table_column(r, t, c.ncols));
    rd_csv_free(&c);
    rd_diag_free(&d);
    /* the file's text and the summary entry as summary.json has it */
    const char *fpath, *text;
    size_t len;
    ck_assert_int_eq(rd_api_result_file(r, 0, &fpath, &text, &len), RD_OK);
    char *disk = rd_test_read_out(DIR "/cli", "out", fpath);
    ck_assert_str_eq(text, disk);
    ck_assert_uint_eq(len, strlen(disk));
    free(disk);
    char *summary = rd_test_read_out(DIR "/cli", "out", "summary.json");
    const char *js = rd_api_result_json(r);
    ck_assert(strstr(js, "\"status\": \"ok\"") != NULL);
    const char *ls = rd_test_json_at(js, "linear_solver");
    ck_assert_int_eq(strncmp(ls, rd_test_json_at(summary, "linear_solver"), strcspn(ls, ",")), 0);
    ck_assert(strtol(rd_test_json_at(js, "steps"), NULL, 10) ==
              strtol(rd_test_json_at(summary, "steps"), NULL, 10));
    free(summary);
    rd_api_result_free(&r);
    ck_assert_ptr_null(r);
    rd_api_model_free(&m);
}
END_TEST

/* With an output folder the run writes as `rotordyn run -o` does, and the
 * result still has everything in memory. */
START_TEST(test_outdir_writes)
{
    rd_test_rm_rf(DIR "/outdir");
    rd_api_model *m = loaded();
    rd_api_run_opts o = {.outdir = DIR "/outdir"};
    rd_api_result *r = NULL;
    ck_assert_int_eq(rd_api_run(m, "modes", &o, &r), RD_OK);
    char *csv = rd_test_read_out(DIR, "outdir", "modal.csv");
    char *js = rd_test_read_out(DIR, "outdir", "summary.json");
    ck_assert(strstr(js, "\"name\": \"modes\"") != NULL);
    bool found = false;
    for (size_t i = 0; i < rd_api_result_nfiles(r); i++) {
        const char *p, *text;
        ck_assert_int_eq(rd_api_result_file(r, i, &p, &text, NULL), RD_OK);
        if (strcmp(p, DIR "/outdir/modal.csv") == 0)
            found = strcmp(text, csv) == 0;
    }
    ck_assert(found);
    ck_assert_uint_ge(rd_api_result_nvalues(r), 1);
    free(csv);
    free(js);
    rd_api_result_free(&r);
    rd_api_model_free(&m);
}
END_TEST

START_TEST(test_spec)
{
    rd_api_model *m = loaded();
    static const char spec[] = "{name: one, type: modal, speeds: [$speed], modes: 2}";
    rd_api_result *r = NULL;
    ck_assert_int_eq(rd_api_run_spec(m, spec, strlen(spec), NULL, &r), RD_OK);
    size_t t = table_index(r, "modal.csv"); /* the type's default name */
    ck_assert_uint_eq(rd_api_table_nrows(r, t), 2);
    ck_assert_double_eq(rd_api_table_column(r, t, 0)[0], 200.0); /* $speed */
    /* whirl is text: NAN in the numbers, the words in the cells */
    ck_assert(!rd_api_table_col_numeric(r, t, 5));
    ck_assert(isnan(rd_api_table_column(r, t, 5)[0]));
    ck_assert(strstr("forward backward", rd_api_table_cell(r, t, 0, 5)) != NULL);
    const char *key, *str, *unit;
    double num;
    ck_assert_int_eq(rd_api_result_value(r, 0, &key, &num, &str, &unit), RD_OK);
    ck_assert_int_eq(rd_api_result_value(r, rd_api_result_nvalues(r), &key, &num, &str, &unit),
                     RD_EINVAL);
    rd_api_result_free(&r);
    /* a bad key, at its line and column of the spec */
    static const char bad[] = "name: two\ntype: modal\nspeedz: [1 rad/s]\n";
    ck_assert_int_eq(rd_api_run_spec(m, bad, strlen(bad), NULL, &r), RD_EINVAL);
    ck_assert_ptr_null(r);
    const rd_diag_item *it = rd_api_diag(m, 0);
    ck_assert_str_eq(it->file, "<analysis>");
    ck_assert_int_eq(it->line, 3);
    ck_assert_int_eq(it->col, 1);
    /* an unknown name gets the closest one */
    ck_assert_int_eq(rd_api_run(m, "mode", NULL, &r), RD_EINVAL);
    ck_assert(diag_has(m, "did you mean 'modes'"));
    rd_api_model_free(&m);
}
END_TEST

typedef struct counter {
    int polls, stop_after;
    int begins, ends;
    double last_done, total;
} counter;

static bool cancel_after(void *ctx)
{
    counter *c = ctx;
    return ++c->polls > c->stop_after;
}

static void progress(void *ctx, const char *label, double done, double total, const char *unit,
                     int event)
{
    counter *c = ctx;
    (void)label;
    ck_assert_str_eq(unit, "s");
    c->begins += event == 0;
    c->ends += event == 3;
    c->last_done = done;
    c->total = total;
}

START_TEST(test_progress_and_cancel)
{
    rd_api_model *m = loaded();
    counter c = {.stop_after = 1000000};
    rd_api_run_opts o = {.progress = progress, .cancel = cancel_after, .ctx = &c};
    rd_api_result *r = NULL;
    ck_assert_int_eq(rd_api_run(m, "steady", &o, &r), RD_OK);
    ck_assert_int_eq(c.begins, 1);
    ck_assert_int_eq(c.ends, 1);
    ck_assert_double_eq_tol(c.total, 0.2, 1e-12);
    ck_assert_double_eq_tol(c.last_done, 0.2, 1e-12);
    ck_assert_int_ge(c.polls, 1); /* polled at least once, rate-limited */
    rd_api_result_free(&r);
    /* stop at the first poll: partial results, RD_EINTR */
    c = (counter){.stop_after = 0};
    ck_assert_int_eq(rd_api_run(m, "steady", &o, &r), RD_EINTR);
    ck_assert_str_eq(rd_api_result_status(r), "partial");
    size_t t = table_index(r, "jeffcott.csv");
    ck_assert_uint_lt(rd_api_table_nrows(r, t), 401);
    ck_assert_uint_ge(rd_api_table_nrows(r, t), 1);
    rd_api_result_free(&r);
    /* the callback is gone once the run returned */
    ck_assert_int_eq(rd_api_run(m, "steady", NULL, &r), RD_OK);
    ck_assert_uint_eq(rd_api_table_nrows(r, table_index(r, "jeffcott.csv")), 401);
    rd_api_result_free(&r);
    rd_api_model_free(&m);
}
END_TEST

/* The linear analyses poll the cancel too (between speeds): a cancel at once
 * stops a modal and an unbalance sweep with RD_EINTR and status partial, and
 * the same runs without it are whole. Without the polls in solvers/campbell.c
 * and solvers/unbalance.c the runs end whole and write their tables. */
START_TEST(test_linear_cancel)
{
    rd_api_model *m = loaded();
    static const char modal[] = "{name: many, type: modal, speed: {from: 0 rad/s, to: 1000 rad/s, "
                                "step: 1 rad/s}, modes: 2}";
    static const char unb[] = "{name: unb, type: unbalance_response,\n"
                              " speed: {from: 10 rad/s, to: 1000 rad/s, step: 1 rad/s},\n"
                              " outputs: [disc.x]}";
    const char *specs[2] = {modal, unb};
    for (int k = 0; k < 2; k++) {
        counter c = {.stop_after = 0};
        rd_api_run_opts o = {.cancel = cancel_after, .ctx = &c};
        rd_api_result *r = NULL;
        ck_assert_msg(rd_api_run_spec(m, specs[k], strlen(specs[k]), &o, &r) == RD_EINTR,
                      "spec %d was not cancelled", k);
        ck_assert_ptr_nonnull(r);
        ck_assert_str_eq(rd_api_result_status(r), "partial");
        ck_assert_int_ge(c.polls, 1);
        /* stopped before the end: no table (a run polled only after its end
         * has its whole table) */
        ck_assert_uint_eq(rd_api_result_ntables(r), 0);
        rd_api_result_free(&r);
        ck_assert_int_eq(rd_api_run_spec(m, specs[k], strlen(specs[k]), NULL, &r), RD_OK);
        ck_assert_str_eq(rd_api_result_status(r), "ok");
        ck_assert_uint_ge(rd_api_result_ntables(r), 1);
        rd_api_result_free(&r);
    }
    rd_api_model_free(&m);
}
END_TEST

typedef struct job {
    const char *c; /* damping to set */
    bool cancel;   /* cancel at once */
    int rc;
    double last_x; /* disc.x at the end */
    size_t rows;
} job;

static bool always(void *ctx)
{
    (void)ctx;
    return true;
}

static void *run_job(void *arg)
{
    job *j = arg;
    rd_api_model *m = rd_api_model_new();
    rd_api_set(m, "c", j->c);
    j->rc = rd_api_load_text(m, "j", g_text, strlen(g_text), NULL);
    rd_api_run_opts o = {.cancel = j->cancel ? always : NULL};
    rd_api_result *r = NULL;
    if (j->rc == RD_OK)
        j->rc = rd_api_run(m, "steady", &o, &r);
    if (r) {
        size_t t = 0;
        while (strcmp(rd_api_table_name(r, t), "jeffcott.csv") != 0)
            t++;
        j->rows = rd_api_table_nrows(r, t);
        j->last_x = rd_api_table_column(r, t, 1)[j->rows - 1];
    }
    rd_api_result_free(&r);
    rd_api_model_free(&m);
    return NULL;
}

/* Two models in two threads give what each gives alone; a cancel in one
 * thread does not stop the other. */
START_TEST(test_two_threads)
{
    job alone[2] = {{.c = "50 N*s/m"}, {.c = "80 N*s/m"}};
    run_job(&alone[0]);
    run_job(&alone[1]);
    ck_assert_int_eq(alone[0].rc, RD_OK);
    ck_assert(alone[0].last_x != alone[1].last_x);
    job par[3] = {{.c = "50 N*s/m"}, {.c = "80 N*s/m"}, {.c = "50 N*s/m", .cancel = true}};
    pthread_t th[3];
    for (int i = 0; i < 3; i++)
        ck_assert_int_eq(pthread_create(&th[i], NULL, run_job, &par[i]), 0);
    for (int i = 0; i < 3; i++)
        pthread_join(th[i], NULL);
    for (int i = 0; i < 2; i++) {
        ck_assert_int_eq(par[i].rc, RD_OK);
        ck_assert_uint_eq(par[i].rows, 401);
        ck_assert(par[i].last_x == alone[i].last_x);
    }
    ck_assert_int_eq(par[2].rc, RD_EINTR);
    ck_assert_uint_lt(par[2].rows, 401);
}
END_TEST

START_TEST(test_block_types_json)
{
    char *all = rd_api_block_types_json(NULL);
    ck_assert_ptr_nonnull(all);
    ck_assert(strstr(all, "\"name\":\"bearing.ball\"") != NULL);
    ck_assert(strstr(all, "\"name\":\"shaft.timoshenko\"") != NULL);
    char *one = rd_api_block_types_json("spring.linear");
    ck_assert_ptr_nonnull(one);
    ck_assert(strstr(one, "\"name\":\"kxx\",\"unit\":\"N/m\"") != NULL);
    ck_assert(strstr(one, "bearing.ball") == NULL);
    ck_assert_ptr_null(rd_api_block_types_json("spring.linearr"));
    free(all);
    free(one);
}
END_TEST

/* A fit in memory: the same fluid file text as `rotordyn fit` writes (both
 * are one code path; this checks that capturing changes nothing). */
START_TEST(test_fit)
{
    rd_api_model *m = rd_api_model_new();
    rd_api_result *r = NULL;
    ck_assert_int_eq(
        rd_api_fit(m, RD_SOURCE_DIR "/examples/fit/saberi_sam31_bingham.yaml", NULL, &r), RD_OK);
    ck_assert_str_eq(rd_api_result_status(r), "ok");
    size_t t = table_index(r, "fit_data.csv");
    ck_assert_uint_gt(rd_api_table_nrows(r, t), 10);
    bool r2 = false;
    for (size_t i = 0; i < rd_api_result_nvalues(r); i++) {
        const char *key;
        double v;
        rd_api_result_value(r, i, &key, &v, NULL, NULL);
        if (strcmp(key, "r2") == 0)
            r2 = v > 0.5 && v <= 1.0;
    }
    ck_assert(r2);
    rd_test_rm_rf(DIR "/fit");
    rd_api_result *w = NULL;
    rd_api_run_opts o = {.outdir = DIR "/fit"};
    ck_assert_int_eq(rd_api_fit(m, RD_SOURCE_DIR "/examples/fit/saberi_sam31_bingham.yaml", &o, &w),
                     RD_OK);
    for (size_t i = 0; i < rd_api_result_nfiles(r); i++) {
        const char *p, *text;
        rd_api_result_file(r, i, &p, &text, NULL);
        if (strcmp(p, "fit.log") == 0)
            continue; /* the solver's timings differ */
        char *disk = rd_test_read_out(DIR, "fit", p);
        ck_assert_msg(strcmp(disk, text) == 0, "%s differs", p);
        free(disk);
    }
    rd_api_result_free(&w);
    rd_api_result_free(&r);
    ck_assert_int_eq(rd_api_fit(m, DIR "/no_spec.yaml", NULL, &r), RD_EINVAL);
    ck_assert_ptr_null(r);
    ck_assert_uint_ge(rd_api_nerrors(m), 1);
    rd_api_model_free(&m);
}
END_TEST

static Suite *api_suite(void)
{
    Suite *s = suite_create("api");
    TCase *tc = tcase_create("api");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_lists);
    tcase_add_test(tc, test_errors_have_positions);
    tcase_add_test(tc, test_set);
    tcase_add_test(tc, test_memory_equals_cli);
    tcase_add_test(tc, test_outdir_writes);
    tcase_add_test(tc, test_spec);
    tcase_add_test(tc, test_progress_and_cancel);
    tcase_add_test(tc, test_linear_cancel);
    tcase_add_test(tc, test_two_threads);
    tcase_add_test(tc, test_block_types_json);
    tcase_add_test(tc, test_fit);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    int failed = rd_test_run(api_suite(), CK_FORK_GETENV);
    return failed != 0;
}
