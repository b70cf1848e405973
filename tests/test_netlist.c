/* test_netlist.c - YAML tree (node.c), netlist loader (netlist*.c) and block
 * parameters (params.c).
 *
 * tests/netlists/X.yaml are broken netlists; X.expect lists the diagnostics
 * the loader must print, exactly, in order. A case whose first comment lines
 * say "# needs: TYPE..." is skipped (with a note) while the registry lacks a
 * type; "# apply: local" also runs rd_params_apply with the test-local block
 * type below on every block (the real types are written concurrently).
 * RD_REGEN_EXPECT=1 rewrites the .expect files (review the diff!).
 */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <dirent.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "analyses/analysis.h"
#include "blocks/blocks.h"
#include "netlist/block.h"
#include "netlist/netlist.h"
#include "io/node.h"
#include "base/rd_status.h"
#include "base/fileio.h"
#include "support/rd_test.h"

#define CASE_DIR RD_SOURCE_DIR "/tests/netlists"
#define MAX_CASES 128

/* ---- the test-local block type ---- */

typedef struct local_inst {
    double clearance, poisson, k, current;
    int count;
} local_inst;

static const rd_param_spec local_params[] = {
    {"clearance",
     RD_PARAM_REAL,
     {2, 0, 0, 0},
     "m",
     offsetof(local_inst, clearance),
     RD_PF_REQUIRED,
     0,
     RD_RANGE_POSITIVE,
     0,
     0,
     "radial clearance"},
    {"poisson",
     RD_PARAM_REAL,
     {0, 0, 0, 0},
     "",
     offsetof(local_inst, poisson),
     0,
     0.3,
     RD_RANGE_HALFOPEN,
     0,
     0.5,
     "Poisson's ratio"},
    {"k",
     RD_PARAM_REAL,
     {0, 2, -4, 0},
     "N/m",
     offsetof(local_inst, k),
     0,
     0,
     RD_RANGE_NONNEG,
     0,
     0,
     "stiffness"},
    {"current",
     RD_PARAM_REAL,
     {0, 0, 0, 2},
     "A",
     offsetof(local_inst, current),
     RD_PF_OPTIONAL,
     0,
     RD_RANGE_ANY,
     0,
     0,
     "coil current"},
    {"count",
     RD_PARAM_INT,
     {0, 0, 0, 0},
     "",
     offsetof(local_inst, count),
     0,
     1,
     RD_RANGE_POSITIVE,
     0,
     0,
     "a count"},
    {"fluid", RD_PARAM_CUSTOM, {0, 0, 0, 0}, "", 0, 0, 0, RD_RANGE_ANY, 0, 0, "parsed by setup"},
    {NULL, RD_PARAM_REAL, {0, 0, 0, 0}, NULL, 0, 0, 0, RD_RANGE_ANY, 0, 0, NULL},
};

static const rd_block_type local_type = {.abi = RD_BLOCK_ABI,
                                         .name = "test.local",
                                         .doc = "test block",
                                         .params = local_params,
                                         .inst_size = sizeof(local_inst)};

/* apply_local - rd_params_apply with the local type on block i of nl. */
static int apply_local(const rd_netlist *nl, size_t i, local_inst *inst, unsigned char *given,
                       rd_diag *d)
{
    rd_block b;
    memset(&b, 0, sizeof(b));
    memset(inst, 0, sizeof(*inst));
    b.type = &local_type;
    b.name = nl->blocks[i].name;
    b.inst = inst;
    b.given = given;
    b.nl = nl;
    return rd_params_apply(&b, nl->blocks[i].params, nl->blocks[i].entry, d);
}

/* ---- helpers ---- */

/* diag_text - everything rd_diag_print writes, as one string. */
static char *diag_text(const rd_diag *d)
{
    FILE *fp = tmpfile();
    ck_assert_ptr_nonnull(fp);
    rd_diag_print(d, fp);
    rewind(fp);
    char *s = NULL;
    ck_assert_int_eq(rd_file_read_stream(fp, 0, &s, NULL), RD_OK);
    fclose(fp);
    return s;
}

/* missing_type - the first "# needs:" type the registry lacks, or NULL. */
static const char *missing_type(const char *text, char *buf, size_t len)
{
    const char *p = text ? strstr(text, "# needs:") : NULL;
    if (!p)
        return NULL;
    p += strlen("# needs:");
    size_t line = strcspn(p, "\n");
    char list[256];
    snprintf(list, sizeof(list), "%.*s", (int)(line < 255 ? line : 255), p);
    for (char *tok = strtok(list, " "); tok; tok = strtok(NULL, " ")) {
        if (!rd_block_type_find(rd_blocks_builtin(), tok)) {
            snprintf(buf, len, "%s", tok);
            return buf;
        }
    }
    return NULL;
}

static char *cases[MAX_CASES];
static int ncases;

static int name_cmp(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static void find_cases(void)
{
    DIR *dir = opendir(CASE_DIR);
    if (!dir)
        return;
    for (struct dirent *e; (e = readdir(dir)) && ncases < MAX_CASES;) {
        size_t n = strlen(e->d_name);
        if (n > 5 && strcmp(e->d_name + n - 5, ".yaml") == 0)
            cases[ncases++] = strndup(e->d_name, n - 5);
    }
    closedir(dir);
    qsort(cases, (size_t)ncases, sizeof(cases[0]), name_cmp);
}

/* ---- broken netlists ---- */

START_TEST(test_case_count)
{
    /* guards against a missing folder: the brief asks for at least 15 cases */
    ck_assert_int_ge(ncases, 15);
}
END_TEST

START_TEST(test_broken_netlist)
{
    ck_assert_int_eq(chdir(CASE_DIR), 0);
    char yaml[256], expect[256], miss[64];
    snprintf(yaml, sizeof(yaml), "%s.yaml", cases[_i]);
    snprintf(expect, sizeof(expect), "%s.expect", cases[_i]);
    char *text = rd_file_read(yaml, NULL);
    if (missing_type(text, miss, sizeof(miss))) {
        printf("note: %s skipped: block type '%s' is not in the registry yet\n", yaml, miss);
        free(text);
        return;
    }
    bool apply = text && strstr(text, "# apply: local") != NULL;
    if (text && strstr(text, "\n# stage: model\n")) { /* an error of the model or an analysis */
        printf("note: %s: checked by test_cli through rotordyn check\n", yaml);
        free(text);
        return;
    }
    free(text);
    rd_diag d;
    rd_diag_init(&d);
    rd_netlist *nl = rd_netlist_load(yaml, rd_blocks_builtin(), rd_analysis_names(), NULL, 0, &d);
    if (nl && apply) {
        for (size_t i = 0; i < nl->nblocks; i++) {
            local_inst inst;
            unsigned char given[8];
            apply_local(nl, i, &inst, given, &d);
        }
    }
    ck_assert_msg(rd_diag_has_errors(&d), "%s: no error reported", yaml);
    char *got = diag_text(&d);
    if (getenv("RD_REGEN_EXPECT")) {
        FILE *fp = fopen(expect, "w");
        ck_assert_ptr_nonnull(fp);
        fputs(got, fp);
        fclose(fp);
    }
    char *want = rd_file_read(expect, NULL);
    ck_assert_msg(want != NULL, "%s missing", expect);
    ck_assert_msg(strcmp(got, want) == 0, "%s: diagnostics differ\n--- got:\n%s--- expected:\n%s",
                  yaml, got, want);
    free(got);
    free(want);
    rd_netlist_free(&nl);
    rd_diag_free(&d);
}
END_TEST

/* ---- good netlists: like:, $param, overrides ---- */

#define GOOD RD_SOURCE_DIR "/tests/netlists/good/like_params.yaml"

/* load_good - the good netlist, or NULL (with a note) when its types are missing. */
static rd_netlist *load_good(const rd_override *ov, size_t nov, rd_diag *d)
{
    char miss[64];
    char *text = rd_file_read(GOOD, NULL);
    ck_assert_ptr_nonnull(text);
    const char *m = missing_type(text, miss, sizeof(miss));
    free(text);
    if (m) {
        printf("note: %s skipped: block type '%s' is not in the registry yet\n", GOOD, m);
        return NULL;
    }
    rd_diag_init(d);
    rd_netlist *nl = rd_netlist_load(GOOD, rd_blocks_builtin(), rd_analysis_names(), ov, nov, d);
    if (!nl)
        rd_diag_print(d, stdout);
    ck_assert_ptr_nonnull(nl);
    return nl;
}

static const rd_netlist_block *block(const rd_netlist *nl, const char *name)
{
    for (size_t i = 0; i < nl->nblocks; i++)
        if (strcmp(nl->blocks[i].name, name) == 0)
            return &nl->blocks[i];
    ck_abort_msg("no block %s", name);
    return NULL;
}

/* param_si - a block's merged parameter in SI, through rd_netlist_quantity. */
static double param_si(const rd_netlist *nl, const char *blk, const char *key, rd_dim dim)
{
    rd_diag d;
    rd_diag_init(&d);
    double v = NAN;
    const rd_node *n = rd_node_get(block(nl, blk)->params, key);
    ck_assert_msg(n != NULL, "%s.%s missing", blk, key);
    ck_assert_int_eq(rd_netlist_quantity(nl, n, dim, &v, NULL, &d), RD_OK);
    rd_diag_free(&d);
    return v;
}

/* Unit factors are exact decimal scalings or one product, so results are
 * within a few ulp of the literal: compare to 1e-14 relative. */
#define CK_REL(a, b) ck_assert_double_eq_tol((a), (b), 1e-14 * fabs(b))

START_TEST(test_good_like_and_params)
{
    rd_diag d;
    rd_netlist *nl = load_good(NULL, 0, &d);
    if (!nl)
        return;
    ck_assert_str_eq(nl->title, "like, $param and --set");
    ck_assert_uint_eq(nl->nblocks, 4);
    ck_assert_uint_eq(nl->nparams, 4);
    /* like: copies entries as written: ce_x gets ce_r's, which has ce_l's + cyy */
    const rd_node *p = block(nl, "ce_x")->params;
    ck_assert_uint_eq(p->n, 2);
    ck_assert_ptr_null(rd_node_get(p, "like"));
    ck_assert_str_eq(rd_node_get(p, "cxx")->text, "$c"); /* references stay references */
    ck_assert_str_eq(rd_node_get(p, "cyy")->text, "300 N*s/m");
    CK_REL(param_si(nl, "ce_x", "cxx", RD_DAMPING), 400.0);
    CK_REL(param_si(nl, "ce_l", "cyy", RD_DAMPING), 200.0);
    CK_REL(param_si(nl, "ring", "mass", RD_MASS), 0.23);
    /* connections */
    ck_assert_uint_eq(nl->nconns, 2);
    ck_assert(!nl->conns[0].ground);
    ck_assert(nl->conns[1].ground);
    ck_assert_uint_eq(nl->conns[0].n, 3);
    ck_assert_str_eq(nl->conns[0].refs[1].block, "ce_l");
    ck_assert_str_eq(nl->conns[0].refs[1].port, "a");
    ck_assert_int_eq(nl->conns[0].refs[1].line, 15);
    ck_assert_int_eq(nl->conns[0].refs[1].col, 14);
    /* environment and solver (defaults where not given, netlist-schema §3) */
    ck_assert(nl->has_gravity);
    CK_REL(nl->gravity[1], -9.81);
    CK_REL(nl->solver.rtol, 1e-7);
    CK_REL(nl->solver.atol_disp, 1e-9);
    CK_REL(nl->solver.atol_rot, 1e-8);
    CK_REL(nl->solver.atol_vel, 1e-6);
    CK_REL(nl->solver.atol_angvel, 1e-5);
    ck_assert_int_eq(nl->solver.linear, RD_LIN_BAND);
    ck_assert_int_eq(nl->solver.jacobian, RD_JAC_AUTO);
    CK_REL(nl->solver.max_step, 20e-6);
    ck_assert_int_eq(nl->solver.max_order, 3);
    ck_assert_uint_eq(nl->nanalyses, 1);
    /* rev as a duration */
    bool rev = false;
    double v = 0;
    ck_assert_int_eq(
        rd_netlist_quantity(nl, rd_node_get(nl->analyses[0], "settle"), RD_TIME, &v, &rev, &d),
        RD_OK);
    ck_assert(rev);
    CK_REL(v, 150.0);
    char *path = rd_netlist_path(nl, "fluids/x.yaml");
    ck_assert_str_eq(path, RD_SOURCE_DIR "/tests/netlists/good/fluids/x.yaml");
    free(path);
    ck_assert(!rd_diag_has_errors(&d));
    rd_netlist_free(&nl);
    ck_assert_ptr_null(nl);
    rd_diag_free(&d);
}
END_TEST

START_TEST(test_good_overrides)
{
    const rd_override ov[] = {
        {"c0", "500N*s/m"},         /* through $c, and ce_r/ce_x through like: */
        {"ce_r.cyy", "0.1 kN*s/m"}, /* this block only */
        {"ring.mass", "1kg"},       /* replaces a $m reference */
        {"I", "0.5A"},              /* no space between number and unit */
        {"ce_l.cdd", "1"},          /* an unknown key is added; rd_params_apply rejects it */
    };
    rd_diag d;
    rd_netlist *nl = load_good(ov, 5, &d);
    if (!nl)
        return;
    CK_REL(param_si(nl, "ce_l", "cxx", RD_DAMPING), 500.0);
    CK_REL(param_si(nl, "ce_x", "cxx", RD_DAMPING), 500.0);
    CK_REL(param_si(nl, "ce_r", "cyy", RD_DAMPING), 100.0);
    CK_REL(param_si(nl, "ce_x", "cyy", RD_DAMPING), 300.0);
    CK_REL(param_si(nl, "ring", "mass", RD_MASS), 1.0);
    ck_assert_str_eq(rd_node_get(block(nl, "ce_l")->params, "cdd")->text, "1");
    double v = 0;
    rd_netlist_param *I = &nl->params[3];
    ck_assert_str_eq(I->name, "I");
    ck_assert_int_eq(rd_netlist_quantity(nl, I->value, RD_CURRENT, &v, NULL, &d), RD_OK);
    CK_REL(v, 0.5);
    rd_netlist_free(&nl);
    rd_diag_free(&d);
}
END_TEST

START_TEST(test_bad_overrides)
{
    const rd_override ov[] = {{"c1", "1"}, {"ce_q.cxx", "1"}, {"m", "0.3 Q"}};
    char miss[64];
    char *text = rd_file_read(GOOD, NULL);
    const char *m = missing_type(text, miss, sizeof(miss));
    free(text);
    if (m) {
        printf("note: overrides test skipped: '%s' not registered yet\n", m);
        return;
    }
    rd_diag d;
    rd_diag_init(&d);
    rd_netlist *nl = rd_netlist_load(GOOD, rd_blocks_builtin(), rd_analysis_names(), ov, 3, &d);
    ck_assert_ptr_null(nl);
    char *got = diag_text(&d);
    const char *want =
        "command line: error: --set c1=1: unknown parameter 'c1'; did you mean 'c0'?\n"
        "command line: error: parameter 'm': expected a quantity, got \"0.3 Q\" "
        "(unknown unit 'Q')\n"
        "command line: error: --set ce_q.cxx=1: unknown block 'ce_q'; did you mean 'ce_l'?\n";
    ck_assert_str_eq(got, want);
    free(got);
    rd_diag_free(&d);
}
END_TEST

/* ---- rd_params_apply with the local type: values, defaults, given ---- */

START_TEST(test_params_apply_values)
{
    static const char yaml[] = "netlist: 1\n"
                               "parameters: {I: 2 A}\n"
                               "blocks:\n"
                               "  - {name: b, type: mass.point2,\n"
                               "     params: {clearance: 30 um, k: 2 kN/mm, current: $I,"
                               " count: 8, fluid: {file: f.yaml}}}\n";
    char miss[64];
    if (missing_type("# needs: mass.point2", miss, sizeof(miss))) {
        printf("note: params test skipped: mass.point2 not registered yet\n");
        return;
    }
    char path[] = "/tmp/rd_test_params_XXXXXX";
    int fd = mkstemp(path);
    ck_assert_int_ge(fd, 0);
    ck_assert_int_eq(write(fd, yaml, sizeof(yaml) - 1), (int)(sizeof(yaml) - 1));
    close(fd);
    rd_diag d;
    rd_diag_init(&d);
    rd_netlist *nl = rd_netlist_load(path, rd_blocks_builtin(), rd_analysis_names(), NULL, 0, &d);
    unlink(path);
    ck_assert_ptr_nonnull(nl);
    local_inst inst;
    unsigned char given[8];
    ck_assert_int_eq(apply_local(nl, 0, &inst, given, &d), RD_OK);
    CK_REL(inst.clearance, 30e-6);
    CK_REL(inst.k, 2e6);
    CK_REL(inst.current, 2.0);
    CK_REL(inst.poisson, 0.3); /* the default */
    ck_assert_int_eq(inst.count, 8);
    ck_assert_int_eq(given[0], 1);
    ck_assert_int_eq(given[1], 0);
    ck_assert_int_eq(given[3], 1);
    ck_assert_int_eq(given[5], 1); /* custom: marked given, left to setup() */
    ck_assert(!rd_diag_has_errors(&d));
    rd_netlist_free(&nl);
    rd_diag_free(&d);
}
END_TEST

/* ---- YAML tree ---- */

static rd_node *load_str(const char *s, rd_diag *d)
{
    rd_diag_init(d);
    return rd_yaml_load_string("t.yaml", s, strlen(s), d);
}

START_TEST(test_yaml_positions)
{
    rd_diag d;
    rd_node *r = load_str("a: 1\nb: [x, \"y\"]\nc:\n  d: e\n  f:\n", &d);
    ck_assert_ptr_nonnull(r);
    ck_assert_int_eq(r->kind, RD_NODE_MAP);
    ck_assert_str_eq(r->file, "t.yaml");
    ck_assert_uint_eq(r->n, 3);
    ck_assert_int_eq(r->pairs[1].line, 2);
    ck_assert_int_eq(r->pairs[1].col, 1);
    const rd_node *b = rd_node_get(r, "b");
    ck_assert_int_eq(b->kind, RD_NODE_SEQ);
    ck_assert_int_eq(b->col, 4);
    ck_assert_int_eq(b->items[1]->line, 2);
    ck_assert_int_eq(b->items[1]->col, 8);
    ck_assert(b->items[1]->quoted);
    ck_assert(!b->items[0]->quoted);
    const rd_node *c = rd_node_get(r, "c");
    ck_assert_int_eq(c->pairs[1].line, 5);
    ck_assert_int_eq(c->pairs[1].col, 3);
    ck_assert_str_eq(rd_node_get(c, "f")->text, ""); /* an empty value is "" */
    ck_assert_ptr_null(rd_node_get(c, "zz"));
    ck_assert_ptr_null(rd_node_get(b, "x"));
    rd_node *cl = rd_node_clone(c);
    ck_assert_str_eq(rd_node_get(cl, "d")->text, "e");
    ck_assert_ptr_eq(cl->file, r->file);
    rd_node_free(&cl);
    rd_node_free(&r);
    ck_assert_ptr_null(r);
    rd_node_free(&r); /* no-op */
    ck_assert(!rd_diag_has_errors(&d));
    rd_diag_free(&d);
}
END_TEST

START_TEST(test_yaml_duplicates)
{
    rd_diag d;
    rd_node *r = load_str("a: 1\nb: 2\na: 3\nm: {b: 1, b: 2}\nb: 4\n", &d);
    ck_assert_ptr_null(r);
    char *got = diag_text(&d);
    ck_assert_str_eq(got, "t.yaml:3:1: error: duplicate key 'a'\n"
                          "t.yaml:1:1: note: 'a' first defined here\n"
                          "t.yaml:4:11: error: duplicate key 'b'\n"
                          "t.yaml:4:5: note: 'b' first defined here\n"
                          "t.yaml:5:1: error: duplicate key 'b'\n"
                          "t.yaml:2:1: note: 'b' first defined here\n");
    free(got);
    rd_diag_free(&d);
}
END_TEST

START_TEST(test_yaml_syntax_error)
{
    rd_diag d;
    rd_node *r = load_str("a: 1\nb: [1, 2\nc: 3\n", &d);
    ck_assert_ptr_null(r);
    ck_assert_uint_eq(d.n, 1); /* one diagnostic, then parsing stops */
    ck_assert_int_eq(d.items[0].line, 3);
    ck_assert_int_eq(d.items[0].col, 2);
    ck_assert_str_eq(d.items[0].msg, "did not find expected ',' or ']' "
                                     "(while parsing a flow sequence at line 2 col 4)");
    rd_diag_free(&d);
}
END_TEST

START_TEST(test_yaml_alias_bomb)
{
    /* 9^9 = 387e6 nodes once expanded: must stop at the bound, quickly */
    rd_diag d;
    rd_diag_init(&d);
    rd_node *r = rd_yaml_load_file(CASE_DIR "/alias_bomb.yaml", &d);
    ck_assert_ptr_null(r);
    ck_assert_uint_eq(d.nerrors, 1);
    ck_assert_ptr_nonnull(strstr(d.items[0].msg, "after alias expansion"));
    rd_diag_free(&d);
    /* a self-referencing anchor ends at the depth bound */
    r = load_str("a: &x [1, *x]\n", &d);
    ck_assert_ptr_null(r);
    ck_assert(rd_diag_has_errors(&d));
    rd_diag_free(&d);
}
END_TEST

START_TEST(test_yaml_junk)
{
    /* binary junk, invalid UTF-8, NUL bytes, UTF-16 BOMs, empty input: an
     * error or (for bytes that happen to be a valid scalar) a tree, never a crash */
    static const char *const junk[] = {
        "\x7f\x45\x4c\x46\x02\x01\x01\x00",
        "a: \xc3\x28\n",
        "a: \xff\xfe\n",
        "\xfe\xff\x00\x61",
        "\xff\xfe\x61\x00\x3a\x00",
        "{[",
        "a: b: c",
        "\t- x",
        "",
        "# only a comment\n",
        "---\n...\n",
        "a: *undefined\n",
    };
    static const size_t len[] = {8, 6, 6, 4, 6, 2, 7, 4, 0, 17, 8, 14};
    for (size_t i = 0; i < sizeof(junk) / sizeof(junk[0]); i++) {
        rd_diag d;
        rd_diag_init(&d);
        rd_node *r = rd_yaml_load_string("j", junk[i], len[i], &d);
        ck_assert_msg(r != NULL || rd_diag_has_errors(&d), "case %zu: NULL without error", i);
        /* 3, 4: UTF-16 text that is a valid scalar/map; 10: an explicit empty document */
        if (i != 3 && i != 4 && i != 10)
            ck_assert_msg(r == NULL, "case %zu accepted", i);
        rd_node_free(&r);
        rd_diag_free(&d);
    }
    char buf[4096];
    unsigned s = 12345u; /* fixed LCG: reproducible pseudo-random bytes */
    for (int k = 0; k < 50; k++) {
        for (size_t i = 0; i < sizeof(buf); i++) {
            s = s * 1103515245u + 12345u;
            buf[i] = (char)(s >> 16);
        }
        rd_diag d;
        rd_diag_init(&d);
        rd_node *r = rd_yaml_load_string("rand", buf, sizeof(buf), &d);
        ck_assert(r != NULL || rd_diag_has_errors(&d));
        rd_node_free(&r);
        rd_diag_free(&d);
    }
}
END_TEST

START_TEST(test_suggest_and_check_keys)
{
    static const char *const keys[] = {"blocks", "connections", "solver", "analyses", NULL};
    ck_assert_str_eq(rd_suggest("blokcs", keys), "blocks"); /* swap */
    ck_assert_str_eq(rd_suggest("solvr", keys), "solver");  /* deletion */
    ck_assert_str_eq(rd_suggest("conections", keys), "connections");
    ck_assert_ptr_null(rd_suggest("zzz", keys));
    ck_assert_ptr_null(rd_suggest("", keys));
    rd_diag d;
    rd_node *r = load_str("blocks: 1\nanalysis: 2\nfoo: 3\n", &d);
    ck_assert_int_eq(rd_node_check_keys(r, keys, "netlist", &d), 2);
    char *got = diag_text(&d);
    ck_assert_str_eq(got, "t.yaml:2:1: error: unknown key 'analysis' in netlist; did you mean "
                          "'analyses'?\n"
                          "t.yaml:3:1: error: unknown key 'foo' in netlist\n");
    free(got);
    rd_node_error(&d, rd_node_get(r, "foo"), "x=%d", 7);
    rd_node_warning(&d, NULL, "w");
    ck_assert_str_eq(d.items[2].msg, "x=7");
    ck_assert_int_eq(d.items[2].col, 6);
    ck_assert_uint_eq(d.nerrors, 3);
    rd_node_free(&r);
    rd_diag_free(&d);
}
END_TEST

START_TEST(test_diag_format)
{
    rd_diag d;
    rd_diag_init(&d);
    rd_diag_add(&d, RD_SEV_ERROR, "f.yaml", 3, 7, "bad %s", "x");
    rd_diag_add(&d, RD_SEV_WARNING, "f.yaml", 3, 0, "w");
    rd_diag_add(&d, RD_SEV_NOTE, NULL, 0, 0, "n");
    ck_assert(rd_diag_has_errors(&d));
    ck_assert_uint_eq(d.nerrors, 1);
    char *got = diag_text(&d);
    ck_assert_str_eq(got, "f.yaml:3:7: error: bad x\nf.yaml:3: warning: w\nrotordyn: note: n\n");
    free(got);
    rd_diag_free(&d);
    rd_diag_init(&d);
    d.max_items = 2; /* beyond the cap messages are dropped but still counted */
    for (int i = 0; i < 5; i++)
        rd_diag_add(&d, RD_SEV_ERROR, NULL, 0, 0, "e%d", i);
    ck_assert_uint_eq(d.n, 2);
    ck_assert_uint_eq(d.nerrors, 5);
    rd_diag_free(&d);
    rd_diag_free(NULL);
}
END_TEST

int main(void)
{
    find_cases();
    Suite *s = suite_create("netlist");
    TCase *tc = tcase_create("broken");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_case_count);
    tcase_add_loop_test(tc, test_broken_netlist, 0, ncases);
    suite_add_tcase(s, tc);
    TCase *tg = tcase_create("good");
    tcase_set_timeout(tg, 60);
    tcase_add_test(tg, test_good_like_and_params);
    tcase_add_test(tg, test_good_overrides);
    tcase_add_test(tg, test_bad_overrides);
    tcase_add_test(tg, test_params_apply_values);
    suite_add_tcase(s, tg);
    TCase *ty = tcase_create("yaml");
    tcase_set_timeout(ty, 60);
    tcase_add_test(ty, test_yaml_positions);
    tcase_add_test(ty, test_yaml_duplicates);
    tcase_add_test(ty, test_yaml_syntax_error);
    tcase_add_test(ty, test_yaml_alias_bomb);
    tcase_add_test(ty, test_yaml_junk);
    tcase_add_test(ty, test_suggest_and_check_keys);
    tcase_add_test(ty, test_diag_format);
    suite_add_tcase(s, ty);
    int failed = rd_test_run(s, CK_FORK_GETENV);
    for (int i = 0; i < ncases; i++)
        free(cases[i]);
    return failed != 0;
}
