/* test_bounds.c - every count parameter of every block and analysis has an
 * upper bound that `rotordyn check` enforces (issue 19 item 2: no input
 * allocates or loops without limit; docs/security.md "Limits").
 *
 * Table-driven from the engine's own tables, so a new count cannot slip by:
 *   - every integer parameter of every registered block type must have a
 *     closed range, and a line in block_cases (a netlist and the instance
 *     that has it); `check --set INST.PARAM=hi+1` (and lo-1) must fail with
 *     "INST.PARAM: must be in [lo, hi]", and `rotordyn blocks TYPE` must show
 *     "lo..hi";
 *   - every line of rd_an_count_limits() (engine/analyses/an_limits.c) must
 *     have a line in an_cases (an analysis entry that uses it); the entry
 *     with the key at lo passes check, at lo-1, hi+1 and lo+0.5 it fails
 *     with "KEY: must be an integer in [lo, hi], got V" at the value;
 *   - the bounds made of several keys (size_cases): a steady record, a padded
 *     spectrum, trace rows, a Campbell table.
 * A new block count or analysis count is one line in the engine's table and
 * one line here. Outputs go to BUILD/tests/bounds_tmp. */
#define _POSIX_C_SOURCE 200809L
#include <check.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "analyses/analysis.h"
#include "base/fileio.h"
#include "base/rd_status.h"
#include "blocks/blocks.h"
#include "support/rd_test.h"

#define TMP RD_BINARY_DIR "/tests/bounds_tmp"
#define JEFFCOTT RD_SOURCE_DIR "/examples/linear/jeffcott.yaml"
#define MRD_SMALL RD_SOURCE_DIR "/tests/data/rotor_mrd_small.yaml"
#define ONOFF_SMALL RD_SOURCE_DIR "/tests/data/onoff_small.yaml"
#define JOURNAL_SMALL RD_SOURCE_DIR "/tests/data/journal_small.yaml"

/* The messages of a check, one per line. */
typedef struct msgs {
    char text[16384];
    size_t len;
} msgs;

static void collect(void *ctx, const rd_diag_item *it)
{
    msgs *m = ctx;
    char line[1024];
    rd_diag_format(it, line, sizeof(line));
    if (m->len + strlen(line) + 2 < sizeof(m->text))
        m->len += (size_t)snprintf(m->text + m->len, sizeof(m->text) - m->len, "%s\n", line);
}

/* The line of the analysis entry in the last netlist check() wrote. */
static int entry_line;

/* `rotordyn check` on src (its analyses replaced by `analyses`, when not
 * NULL) with one --set (may be NULL); the exit code, messages into *m. */
static int check(const char *src, const char *analyses, const char *set, msgs *m)
{
    char *text = rd_file_read(src, NULL);
    ck_assert_ptr_nonnull(text);
    if (analyses) {
        char *cut = strstr(text, "\nanalyses:");
        ck_assert_ptr_nonnull(cut);
        cut[1] = '\0';
        entry_line = 2; /* after the lines kept and `analyses:` */
        for (const char *c = text; *c; c++)
            entry_line += *c == '\n';
    }
    char *full = malloc(strlen(text) + (analyses ? strlen(analyses) : 0) + 32);
    ck_assert_ptr_nonnull(full);
    sprintf(full, "%s%s%s", text, analyses ? "analyses:\n  - " : "", analyses ? analyses : "");
    const char *path = rd_test_write(TMP, "case.yaml", full);
    free(text);
    free(full);
    char target[128] = "", value[64] = "";
    rd_override ov = {target, value};
    if (set) {
        const char *eq = strchr(set, '=');
        ck_assert_ptr_nonnull(eq);
        snprintf(target, sizeof(target), "%.*s", (int)(eq - set), set);
        snprintf(value, sizeof(value), "%s", eq + 1);
    }
    m->len = 0;
    m->text[0] = '\0';
    rd_run_opts o = {.types = rd_blocks_builtin(),
                     .netlist_path = path,
                     .outdir = TMP "/out",
                     .ov = set ? &ov : NULL,
                     .nov = set ? 1 : 0,
                     .no_plots = true,
                     .quiet = true,
                     .check_only = true,
                     .sink = {collect, m}};
    return rd_run(&o);
}

/* A netlist and an instance for each block type with an integer parameter. */
static const struct {
    const char *type, *netlist, *inst;
} block_cases[] = {
    {"shaft.timoshenko", MRD_SMALL, "shaft"},  {"bearing.ball", MRD_SMALL, "brg_l"},
    {"mrd.squeeze_film", MRD_SMALL, "mrd_l"},  {"onoff", ONOFF_SMALL, "sw"},
    {"bearing.journal", JOURNAL_SMALL, "brg"},
};

START_TEST(test_block_count_bounds)
{
    size_t checked = 0;
    for (const rd_block_type *const *t = rd_blocks_builtin(); *t; t++)
        for (const rd_param_spec *p = (*t)->params; p && p->name; p++) {
            if (p->type != RD_PARAM_INT)
                continue;
            ck_assert_msg(p->range == RD_RANGE_CLOSED && isfinite(p->hi) && p->hi <= 1e7,
                          "%s.%s: an integer parameter needs a closed range [lo, hi]", (*t)->name,
                          p->name);
            size_t k = 0, nk = sizeof(block_cases) / sizeof(block_cases[0]);
            while (k < nk && strcmp(block_cases[k].type, (*t)->name) != 0)
                k++;
            ck_assert_msg(k < nk, "add a line for %s to block_cases", (*t)->name);
            const double bad[] = {p->hi + 1, p->lo - 1};
            for (int i = 0; i < 2; i++) {
                char set[160], want[160];
                msgs m;
                snprintf(set, sizeof(set), "%s.%s=%.17g", block_cases[k].inst, p->name, bad[i]);
                ck_assert_int_eq(check(block_cases[k].netlist, NULL, set, &m), 2);
                snprintf(want, sizeof(want), "error: %s.%s: must be in [%g, %g], got %g",
                         block_cases[k].inst, p->name, p->lo, p->hi, bad[i]);
                ck_assert_msg(strstr(m.text, want), "%s: want '%s' in:\n%s", set, want, m.text);
            }
            checked++;
        }
    ck_assert_uint_eq(checked, 7); /* segments, balls, coil_turns, nodes, table_nodes, initial,
                                      the journal bearing's nodes */
    /* `rotordyn blocks` documents the ranges */
    const char *args[] = {"blocks", "mrd.squeeze_film", NULL};
    ck_assert_int_eq(rd_test_wait(rd_test_spawn(NULL, TMP "/blk.out", TMP "/blk.err", args)), 0);
    char *out = rd_file_read(TMP "/blk.out", NULL);
    ck_assert_ptr_nonnull(out);
    ck_assert_msg(strstr(out, "1..4096") && strstr(out, "1..20000") && strstr(out, "1..1e+06"),
                  "%s", out);
    free(out);
}
END_TEST

/* An analysis entry (on the Jeffcott rotor) for each line of the count
 * table; %s is the value of the line's key. */
static const struct {
    const char *limit, *entry;
} an_cases[] = {
    {"modal.modes", "{name: a, type: modal, speeds: [100 rad/s], modes: %s}"},
    {"steady.samples_per_rev", "{name: a, type: spectrum, speed: 200 rad/s, samples_per_rev: %s}"},
    {"periodic.samples_per_rev",
     "{name: a, type: periodic, speed: 200 rad/s, samples_per_rev: %s}"},
    {"periodic.period", "{name: a, type: periodic, speed: 200 rad/s, period: %s}"},
    {"periodic.max_iterations", "{name: a, type: periodic, speed: 200 rad/s, max_iterations: %s}"},
    {"continuation.max_points",
     "{name: a, type: continuation, from: 100 rad/s, to: 200 rad/s, max_points: %s}"},
    {"critical_speed_map.points", "{name: a, type: critical_speed_map, stiffness: {from: 1e5 N/m, "
                                  "to: 1e8 N/m, points: %s}}"},
    {"critical_speed_map.modes",
     "{name: a, type: critical_speed_map, stiffness: {from: 1e5 N/m, to: 1e8 N/m}, modes: %s}"},
    {"stability_level1.points",
     "{name: a, type: stability_level1, speed: 100 rad/s, at: [disc.at], points: %s}"},
    {"spectrum.pad", "{name: a, type: spectrum, speed: 200 rad/s, pad: %s}"},
    {"spectrum.peaks", "{name: a, type: poincare, speed: 200 rad/s, peaks: %s}"},
    {"study.samples",
     "{name: a, type: study, parameters: {c: {distribution: uniform, low: 40 N*s/m, high: 60 "
     "N*s/m}}, design: lhs, samples: %s, analysis: {type: modal, speeds: [100 rad/s]}}"},
    {"points.jobs", "{name: a, type: parameter_sweep, parameter: c, values: [50 N*s/m], "
                    "analysis: {type: modal, speeds: [100 rad/s]}, jobs: %s}"},
};

START_TEST(test_analysis_count_bounds)
{
    size_t nc = sizeof(an_cases) / sizeof(an_cases[0]), lines = 0;
    for (const rd_an_count_limit *l = rd_an_count_limits(); l->name; l++, lines++) {
        size_t k = 0;
        while (k < nc && strcmp(an_cases[k].limit, l->name) != 0)
            k++;
        ck_assert_msg(k < nc, "add a line for the count limit %s to an_cases", l->name);
        const char *key = strchr(l->name, '.') + 1;
        const double vals[] = {l->lo, l->lo - 1, l->hi + 1, l->lo + 0.5};
        for (int i = 0; i < 4; i++) {
            char v[64], entry[512], want[256];
            msgs m;
            snprintf(v, sizeof(v), "%.17g", vals[i]);
            snprintf(entry, sizeof(entry), an_cases[k].entry, v);
            int code = check(JEFFCOTT, entry, NULL, &m);
            if (i == 0) { /* the entry itself is good */
                ck_assert_msg(code == 0, "%s at %s:\n%s", l->name, v, m.text);
                continue;
            }
            ck_assert_int_eq(code, 2);
            snprintf(want, sizeof(want), "case.yaml:%d:", entry_line);
            ck_assert_msg(strstr(m.text, want), "%s: no error on the entry's line:\n%s", l->name,
                          m.text);
            snprintf(want, sizeof(want), "error: %s: must be an integer in [%g, %g], got %g (", key,
                     l->lo, l->hi, vals[i]);
            ck_assert_msg(strstr(m.text, want), "%s = %s: want '%s' in:\n%s", l->name, v, want,
                          m.text);
        }
    }
    ck_assert_uint_eq(lines, nc);
}
END_TEST

/* `rotordyn analyses TYPE` prints the bounds of the count keys that TYPE
 * reads, from the same table check enforces: every type a line names is an
 * analysis type, a type that has a line's key among its keys is named by
 * exactly one line of that key (samples_per_rev has two bounds, by family),
 * and the command shows "KEY  lo..hi" for each of its lines. */
START_TEST(test_analyses_command)
{
    size_t shown = 0;
    for (const rd_an_count_limit *l = rd_an_count_limits(); l->name; l++) {
        const char *key = rd_an_count_limit_key(l);
        ck_assert_msg(l->types && l->types[0], "%s names no analysis type", l->name);
        for (const rd_analysis_type *const *t = rd_analysis_types(); *t; t++) {
            bool has = false;
            for (const char *const *k = (*t)->keys; k && *k; k++)
                has |= strcmp(*k, key) == 0;
            size_t lines = 0;
            for (const rd_an_count_limit *o = rd_an_count_limits(); o->name; o++)
                lines += strcmp(rd_an_count_limit_key(o), key) == 0 &&
                         rd_an_count_limit_applies(o, (*t)->name);
            ck_assert_msg(!has || lines == 1, "%s has key %s: named by %zu lines of an_limits.c",
                          (*t)->name, key, lines);
            if (!rd_an_count_limit_applies(l, (*t)->name))
                continue;
            const char *args[] = {"analyses", (*t)->name, NULL};
            ck_assert_int_eq(rd_test_wait(rd_test_spawn(NULL, TMP "/an.out", TMP "/an.err", args)),
                             0);
            char *out = rd_file_read(TMP "/an.out", NULL), want[128];
            ck_assert_ptr_nonnull(out);
            snprintf(want, sizeof(want), "  %-16s %g..%g ", key, l->lo, l->hi);
            ck_assert_msg(strstr(out, want), "rotordyn analyses %s: no '%s' in:\n%s", (*t)->name,
                          want, out);
            free(out);
            shown++;
        }
        size_t named = 0; /* every name of the line is a type */
        for (const char *s = l->types; *s; s += strspn(s, " ")) {
            size_t w = strcspn(s, " ");
            char name[64];
            snprintf(name, sizeof(name), "%.*s", (int)w, s);
            ck_assert_msg(rd_analysis_find(name), "%s: '%s' is no analysis type", l->name, name);
            named++;
            s += w;
        }
        ck_assert_uint_gt(named, 0);
    }
    ck_assert_uint_ge(shown, 22);
    const char *args[] = {"analyses", "perodic", NULL};
    ck_assert_int_eq(rd_test_wait(rd_test_spawn(NULL, TMP "/an.out", TMP "/an.err", args)), 2);
    char *err = rd_file_read(TMP "/an.err", NULL);
    ck_assert_msg(err && strstr(err, "unknown analysis type 'perodic'; did you mean 'periodic'?"),
                  "%s", err);
    free(err);
}
END_TEST

/* Sizes made of several keys. */
static const struct {
    const char *netlist, *entry, *want;
} size_cases[] = {
    {JEFFCOTT, "{name: a, type: sweep, speed: [200 rad/s], record: 20000 rev}",
     "record: 2e+04 revolutions x 64 samples_per_rev is 1.28e+06 samples; at most 1e+06"},
    {JEFFCOTT, "{name: a, type: modal, speeds: [100 rad/s], about: orbit, record: 1e5 rev}",
     "record: 1e+05 revolutions x 64 samples_per_rev"},
    {JEFFCOTT, "{name: a, type: spectrum, speed: 200 rad/s, record: 10000 rev, pad: 64}",
     "pad: the padded record has 4.1e+07 samples; at most 1.68e+07"},
    {JEFFCOTT, "{name: a, type: runup, speed: {from: 0 rad/s, to: 1000 rad/s, rate: 1e-3 rad/s^2}}",
     "runup: 5.09e+09 rows"},
    {JEFFCOTT, "{name: a, type: transient, speed: 100 rad/s, t_stop: 1e6 s, dt_out: 1e-3 s}",
     "dt_out gives 1e+09 rows; at most 5e7"},
    {JEFFCOTT, "{name: a, type: modal, speed: {from: 1 rad/s, to: 1e6 rad/s, step: 1 rad/s}}",
     "modal: 1000000 speeds x 6 modes is more than 1e6 table entries"},
};

START_TEST(test_size_bounds)
{
    for (size_t k = 0; k < sizeof(size_cases) / sizeof(size_cases[0]); k++) {
        msgs m;
        int code = check(size_cases[k].netlist, size_cases[k].entry, NULL, &m);
        ck_assert_msg(code == 2 && strstr(m.text, size_cases[k].want), "%s: want '%s' in:\n%s",
                      size_cases[k].entry, size_cases[k].want, m.text);
    }
}
END_TEST

int main(void)
{
    mkdir(TMP, 0755);
    Suite *s = suite_create("bounds");
    TCase *tc = tcase_create("bounds");
    tcase_add_test(tc, test_block_count_bounds);
    tcase_add_test(tc, test_analysis_count_bounds);
    tcase_add_test(tc, test_analyses_command);
    tcase_add_test(tc, test_size_bounds);
    suite_add_tcase(s, tc);
    return rd_test_run(s, CK_FORK_GETENV) != 0;
}
