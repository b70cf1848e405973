/* test_hooks.c - the registries (analysis types, plot kinds, commands) and the
 * capability hooks of block.h: a block type of the test's own, not in
 * blocks/, that forces the rotor through harmonic_load drives the
 * unbalance_response analysis exactly as the built-in `unbalance` does.
 */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/analysis.h"
#include "base/diag.h"
#include "base/fileio.h"
#include "base/rd_status.h"
#include "blocks/blocks.h"
#include "cli/cli.h"
#include "cli/cli_out.h"
#include "netlist/block.h"
#include "netlist/netlist.h"
#include "plot/plot.h"
#include "support/rd_test.h"

#define DATA RD_SOURCE_DIR "/tests/data/"
#define TMPDIR RD_BINARY_DIR "/tests/hooks_tmp"

/* ---- registries ---- */

START_TEST(test_analysis_registry)
{
    const rd_analysis_type *const *t = rd_analysis_types();
    const char *const *names = rd_analysis_names();
    size_t n = 0;
    for (; t[n]; n++) {
        ck_assert_str_eq(names[n], t[n]->name);
        ck_assert_ptr_eq(rd_analysis_find(t[n]->name), t[n]);
        ck_assert_msg(t[n]->doc && t[n]->doc[0] && !strchr(t[n]->doc, '\n'), "%s: doc", t[n]->name);
        ck_assert(t[n]->keys && t[n]->parse && t[n]->run && t[n]->free_cfg);
    }
    ck_assert_ptr_null(names[n]);
    ck_assert_uint_eq(n, 19);
    ck_assert_ptr_null(rd_analysis_find("transeint"));
}
END_TEST

START_TEST(test_plot_kind_registry)
{
    size_t n = 0;
    for (const rd_plot_kind *k = rd_plot_kinds(); k->name; k++, n++) {
        ck_assert_ptr_eq(rd_plot_kind_find(k->name), k);
        ck_assert(rd_plot_kind_known(k->name));
        ck_assert_msg(k->draw && k->doc && k->doc[0], "%s", k->name);
    }
    ck_assert_uint_eq(n, 28);
    ck_assert_ptr_null(rd_plot_kind_find("no_such_kind"));
    ck_assert(!rd_plot_kind_known(NULL));
}
END_TEST

START_TEST(test_command_registry)
{
    size_t n = 0;
    for (const rd_cli_command *c = rd_cli_commands(); c->name; c++, n++) {
        ck_assert_ptr_eq(rd_cli_command_find(c->name), c);
        ck_assert_msg(c->main && c->help && strncmp(c->synopsis, "rotordyn ", 9) == 0, "%s",
                      c->name);
    }
    ck_assert_uint_eq(n, 8);
    ck_assert_ptr_null(rd_cli_command_find("frobnicate"));
}
END_TEST

/* The netlist checks analysis types against the caller's names (with a
 * suggestion), or not at all without them. */
START_TEST(test_netlist_analysis_types)
{
    const char *path = rd_test_write(
        TMPDIR, "types.yaml",
        "netlist: 1\nblocks:\n  - {name: m, type: mass.point2, params: {mass: 1 kg}}\n"
        "analyses:\n  - {name: a, type: unbalance_respons}\n");
    rd_diag d;
    rd_diag_init(&d);
    rd_netlist *nl = rd_netlist_load(path, rd_blocks_builtin(), rd_analysis_names(), NULL, 0, &d);
    ck_assert_ptr_null(nl);
    ck_assert_uint_eq(d.nerrors, 1);
    ck_assert_str_eq(d.items[0].msg, "unknown analysis type 'unbalance_respons'; did you mean "
                                     "'unbalance_response'?");
    rd_diag_free(&d);
    rd_diag_init(&d);
    nl = rd_netlist_load(path, rd_blocks_builtin(), NULL, NULL, 0, &d);
    ck_assert_ptr_nonnull(nl);
    ck_assert_uint_eq(d.nerrors, 0);
    rd_netlist_free(&nl);
    rd_diag_free(&d);
}
END_TEST

/* ---- harmonic_load: a forcing block that is not `unbalance` ---- */

/* A rotating force |F| = me omega^power on one rotor4 port: power 2 is a mass
 * unbalance m e omega^2 (the analysis accepts it), power 1 is not. */
typedef struct rotating_force {
    double me, power;
} rotating_force;

static const rd_param_spec rf_params[] = {
    {"me", RD_PARAM_REAL, RD_DIMI(2, 2, 0, 0), "kg*m", offsetof(rotating_force, me), RD_PF_REQUIRED,
     0.0, RD_RANGE_POSITIVE, 0, 0, "m e"},
    {"power", RD_PARAM_REAL, RD_DIMI_DIMLESS, "", offsetof(rotating_force, power), 0, 2.0,
     RD_RANGE_ANY, 0, 0, "exponent of omega"},
    {NULL}};

static const rd_port_spec rf_ports[] = {{"at", RD_PORT_ROTOR4, "the node"}, {NULL}};

static int rf_residual(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                       const double *a, double *r)
{
    const rotating_force *s = b->inst;
    (void)q, (void)v, (void)a;
    double f = s->me * pow(c->omega, s->power);
    r[0] = -f * cos(c->phi);
    r[1] = -f * sin(c->phi);
    r[2] = r[3] = 0.0;
    return 0;
}

static void rf_pattern(const rd_block *b, unsigned char *P)
{
    (void)b;
    memset(P, 0, 16);
}

static int rf_harmonic_load(const rd_block *b, double omega, rd_harmonic_load *f)
{
    const rotating_force *s = b->inst;
    f->port = 0;
    f->amplitude = s->me * pow(omega, s->power);
    f->phase = 0.0;
    return RD_OK;
}

static const rd_block_type rotating_force_type = {
    .abi = RD_BLOCK_ABI,
    .name = "test.rotating_force",
    .doc = "a rotating force me omega^power (test only)",
    .params = rf_params,
    .ports = rf_ports,
    .inst_size = sizeof(rotating_force),
    .residual = rf_residual,
    .pattern = rf_pattern,
    .harmonic_load = rf_harmonic_load,
};

/* The built-in types and the test's own. */
static const rd_block_type *const *types_with_force(void)
{
    static const rd_block_type *types[64];
    size_t n = 0;
    for (const rd_block_type *const *t = rd_blocks_builtin(); *t && n < 62; t++)
        types[n++] = *t;
    types[n++] = &rotating_force_type;
    types[n] = NULL;
    return types;
}

/* tests/data/jeffcott.yaml, its unbalance replaced by `unb` (a block entry's
 * type and params) when given, + an unbalance_response analysis. */
static const char *netlist_with(const char *name, const char *unb)
{
    static char path[512];
    char *text = rd_file_read(DATA "jeffcott.yaml", NULL);
    ck_assert_ptr_nonnull(text);
    const char *old = "type: unbalance, params: {mass: 10 kg, eccentricity: $ecc}";
    char *at = strstr(text, old);
    ck_assert_ptr_nonnull(at);
    ck_assert_int_eq(rd_mkdirs(TMPDIR, NULL), RD_OK);
    snprintf(path, sizeof(path), "%s/%s.yaml", TMPDIR, name);
    FILE *fp = fopen(path, "w");
    ck_assert_ptr_nonnull(fp);
    fprintf(fp, "%.*s%s%s", (int)(at - text), text, unb ? unb : old, at + strlen(old));
    fputs("analyses:\n  - {name: ub, type: unbalance_response, speed: {from: 200 rad/s, to: 300 "
          "rad/s, step: 5 rad/s}, file: ub.csv}\n",
          fp);
    fclose(fp);
    free(text);
    return path;
}

static int run(const char *netlist, const char *out)
{
    char dir[512];
    snprintf(dir, sizeof(dir), "%s/%s", TMPDIR, out);
    rd_run_opts o = {.types = types_with_force(),
                     .netlist_path = netlist,
                     .outdir = dir,
                     .no_plots = true,
                     .quiet = true};
    return rd_cli_run(&o);
}

static char *out_file(const char *out, const char *file)
{
    char path[768];
    snprintf(path, sizeof(path), "%s/%s/%s", TMPDIR, out, file);
    return rd_file_read(path, NULL);
}

/* The response table: the header (default outputs: the forced node) and the
 * numbers of the builtin and of the test block agree to round-off. */
START_TEST(test_harmonic_load_any_block)
{
    ck_assert_int_eq(run(netlist_with("builtin", NULL), "builtin"), 0);
    ck_assert_int_eq(
        run(netlist_with("own", "type: test.rotating_force, params: {me: 1e-3 kg*m}"), "own"), 0);
    char *a = out_file("builtin", "ub.csv"), *b = out_file("own", "ub.csv");
    ck_assert(a && b);
    const char *header = "speed[rad/s],unb.at.x.amplitude[m],unb.at.x.phase[rad],"
                         "unb.at.y.amplitude[m],unb.at.y.phase[rad],unb.at.semi_major[m],"
                         "unb.at.semi_minor[m],unb.at.attitude[rad],unb.at.kappa\n";
    ck_assert_int_eq(strncmp(a, header, strlen(header)), 0);
    ck_assert_int_eq(strncmp(b, header, strlen(header)), 0);
    size_t rows = 0;
    for (char *p = a + strlen(header), *q = b + strlen(header); *p && *q; rows++) {
        for (int k = 0; k < 9; k++) { /* speed, 2 x (amplitude, phase), the orbit */
            char *pe, *qe;
            double x = strtod(p, &pe), y = strtod(q, &qe);
            ck_assert_double_eq_tol(x, y, 1e-9 * fabs(x) + 1e-300);
            p = pe + (*pe == ',' || *pe == '\n');
            q = qe + (*qe == ',' || *qe == '\n');
        }
    }
    ck_assert_uint_eq(rows, 21);
    free(a);
    free(b);
}
END_TEST

static char captured[4096];

static void capture(void *ctx, const rd_diag_item *it)
{
    (void)ctx;
    size_t n = strlen(captured);
    rd_diag_format(it, captured + n, sizeof(captured) - n);
}

/* A force that does not scale as omega^2 is an input error with a reason,
 * found by check (issue 19 item 5; it failed the analysis in run before). */
START_TEST(test_harmonic_load_not_unbalance)
{
    const char *nl =
        netlist_with("linear", "type: test.rotating_force, params: {me: 1e-3 kg*m, power: 1}");
    captured[0] = '\0';
    rd_run_opts o = {.types = types_with_force(),
                     .netlist_path = nl,
                     .outdir = TMPDIR "/linear",
                     .no_plots = true,
                     .quiet = true,
                     .check_only = true,
                     .sink = {capture, NULL}};
    ck_assert_int_eq(rd_run(&o), 2);
    ck_assert_msg(strstr(captured, "block 'unb': its harmonic load is not a mass unbalance"), "%s",
                  captured);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("hooks");
    TCase *tc = tcase_create("hooks");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_analysis_registry);
    tcase_add_test(tc, test_plot_kind_registry);
    tcase_add_test(tc, test_command_registry);
    tcase_add_test(tc, test_netlist_analysis_types);
    tcase_add_test(tc, test_harmonic_load_any_block);
    tcase_add_test(tc, test_harmonic_load_not_unbalance);
    suite_add_tcase(s, tc);
    int failed = rd_test_run(s, CK_FORK_GETENV);
    return failed != 0;
}
