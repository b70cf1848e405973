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

#include "block.h"
#include "netlist.h"
#include "node.h"
#include "rd_status.h"

#define CASE_DIR RD_SOURCE_DIR "/tests/netlists"
#define MAX_CASES 128

/* ---- the test-local block type ---- */

typedef struct local_inst {
    double clearance, poisson, k, current;
    int count;
} local_inst;

static const rd_param_spec local_params[] = {
    {"clearance", RD_PARAM_REAL, {2, 0, 0, 0}, "m", offsetof(local_inst, clearance),
     RD_PF_REQUIRED, 0, RD_RANGE_POSITIVE, 0, 0, "radial clearance"},
    {"poisson", RD_PARAM_REAL, {0, 0, 0, 0}, "", offsetof(local_inst, poisson), 0, 0.3,
     RD_RANGE_HALFOPEN, 0, 0.5, "Poisson's ratio"},
    {"k", RD_PARAM_REAL, {0, 2, -4, 0}, "N/m", offsetof(local_inst, k), 0, 0, RD_RANGE_NONNEG, 0,
     0, "stiffness"},
    {"current", RD_PARAM_REAL, {0, 0, 0, 2}, "A", offsetof(local_inst, current), RD_PF_OPTIONAL,
     0, RD_RANGE_ANY, 0, 0, "coil current"},
    {"count", RD_PARAM_INT, {0, 0, 0, 0}, "", offsetof(local_inst, count), 0, 1,
     RD_RANGE_POSITIVE, 0, 0, "a count"},
    {"fluid", RD_PARAM_CUSTOM, {0, 0, 0, 0}, "", 0, 0, 0, RD_RANGE_ANY, 0, 0, "parsed by setup"},
    {NULL, RD_PARAM_REAL, {0, 0, 0, 0}, NULL, 0, 0, 0, RD_RANGE_ANY, 0, 0, NULL},
};

static const rd_block_type local_type = {RD_BLOCK_ABI, "test.local", "test block", local_params,
                                         NULL, NULL, sizeof(local_inst), NULL, NULL, NULL,
                                         NULL, NULL, NULL};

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

static char *read_text(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return NULL;
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap);
    if (buf) {
        n = fread(buf, 1, cap - 1, fp);
        buf[n] = '\0';
    }
    fclose(fp);
    return buf;
}

/* diag_text - everything rd_diag_print writes, as one string. */
static char *diag_text(const rd_diag *d)
{
    FILE *fp = tmpfile();
    ck_assert_ptr_nonnull(fp);
    rd_diag_print(d, fp);
    long len = ftell(fp);
    rewind(fp);
    char *s = calloc((size_t)len + 1, 1);
    ck_assert_ptr_nonnull(s);
    ck_assert_uint_eq(fread(s, 1, (size_t)len, fp), (size_t)len);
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
        if (!rd_block_type_find(tok)) {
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
    char *text = read_text(yaml);
    if (missing_type(text, miss, sizeof(miss))) {
        printf("note: %s skipped: block type '%s' is not in the registry yet\n", yaml, miss);
        free(text);
        return;
    }
    bool apply = text && strstr(text, "# apply: local") != NULL;
    free(text);
    rd_diag d;
    rd_diag_init(&d);
    rd_netlist *nl = rd_netlist_load(yaml, NULL, 0, &d);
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
    char *want = read_text(expect);
    ck_assert_msg(want != NULL, "%s missing", expect);
    ck_assert_msg(strcmp(got, want) == 0, "%s: diagnostics differ\n--- got:\n%s--- expected:\n%s",
                  yaml, got, want);
    free(got);
    free(want);
    rd_netlist_free(&nl);
    rd_diag_free(&d);
}
END_TEST
