/* test_limits.c - no fixed limit leaks out of the layout: a shaft of more
 * sections than the old 255-port cap builds and its modal analysis matches
 * the closed form; a report with more files and results than the old 64/96
 * entries, and a message and strings longer than the old buffers, crosses
 * the parameter sweep's encoding unchanged. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/analysis.h"
#include "base/fileio.h"
#include "base/rd_status.h"
#include "blocks/blocks.h"
#include "support/rd_test.h"

#define TMPDIR RD_BINARY_DIR "/tests/limits_tmp"
#define PI 3.14159265358979323846

/* ---- a long shaft ---- */

/* A slender pinned-pinned steel shaft, L = 2 m, D = 20 mm (L/D = 100), of
 * 256 equal elements (257 rotor4 ports), on 1e10 N/m pins. */
#define NEL 256
#define KPIN 1e10

static const char long_shaft[] =
    "netlist: 1\n"
    "title: slender pinned-pinned shaft of 256 elements\n"
    "blocks:\n"
    "  - name: shaft\n"
    "    type: shaft.timoshenko\n"
    "    params: {length: 2 m, diameter: 20 mm, segments: 256, E: 210 GPa, poisson: 0.3,\n"
    "             rho: 7850 kg/m^3, shear_coefficient: 0.9}\n"
    "  - {name: pin_l, type: spring.linear, params: {kxx: 1e10 N/m, kyy: 1e10 N/m}}\n"
    "  - {name: pin_r, type: spring.linear, params: {like: pin_l}}\n"
    "connections:\n"
    "  - [shaft.n0, pin_l.a]\n"
    "  - [shaft.n256, pin_r.a]\n"
    "  - [ground, pin_l.b, pin_r.b]\n"
    "analyses:\n"
    "  - {name: m, type: modal, speeds: [0 rad/s], modes: 2, frequency_floor: 1 rad/s,\n"
    "     file: modal.csv}\n";

/* The two lowest frequencies [rad/s] of modal.csv (the x and y bending modes). */
static void first_pair(const char *csv, double f[2])
{
    char *text = rd_file_read(csv, NULL);
    ck_assert_ptr_nonnull(text);
    const char *line = strchr(text, '\n'); /* past the header */
    for (int k = 0; k < 2; k++) {
        ck_assert_ptr_nonnull(line);
        double speed, freq;
        int mode;
        ck_assert_int_eq(sscanf(line + 1, "%lf,%d,%lf", &speed, &mode, &freq), 3);
        ck_assert_int_eq(mode, k + 1);
        f[k] = freq;
        line = strchr(line + 1, '\n');
    }
    free(text);
}

START_TEST(test_long_shaft_modal)
{
    const char *path = rd_test_write(TMPDIR, "long_shaft.yaml", long_shaft);
    rd_model *m = rd_test_model(path, NULL, 0);
    int bi = rd_model_find_block(m, "shaft");
    ck_assert_int_ge(bi, 0);
    ck_assert_uint_eq(m->blocks[bi].b.nports, NEL + 1);
    ck_assert_str_eq(m->blocks[bi].b.port_name[NEL], "n256");
    rd_model_free(&m);

    rd_run_opts o = {.types = rd_blocks_builtin(),
                     .netlist_path = path,
                     .outdir = TMPDIR "/long_shaft",
                     .no_plots = true,
                     .quiet = true};
    ck_assert_int_eq(rd_run(&o), 0);
    double f[2];
    first_pair(TMPDIR "/long_shaft/modal.csv", f);

    /* Expected: the Timoshenko pinned-pinned closed form at k = pi/L. The
     * model differs from it in three ways, each bounded:
     *  - the elements (test_modal.c, test_pinned_pinned): shear part
     *    c_T (k h)^2/6 plus the O(h^4) bending part, h = L/NEL;
     *  - the pins: the flexibility adds (F = F_beam + F_pins), so by Weyl's
     *    inequality 1/w^2 <= 1/w_b^2 + 1/w_s^2 with w_s^2 = 2 k_pin/(rho A L)
     *    (the bounce on both pins, the stiffest-to-soften rigid mode): w is
     *    lowered by at most s/2, s = w_b^2/w_s^2 (5e-7 here), never raised;
     *  - the eigen-solver's round-off over 2 x 4 x 257 unknowns, measured by
     *    the split of the x/y pair (one mode twice): 10 times the split. */
    const double L = 2.0, D = 0.02, kappa = 0.9, rho = 7850, nu = 0.3;
    const double k = PI / L, kh = k * L / NEL, rg = D / 4, A = PI * D * D / 4;
    const double w = rd_test_timo_pinned(k, D, kappa, rho, nu);
    const double cT = 0.5 * (k * rg) * (k * rg) * (1 + 2 * (1 + nu) / kappa);
    const double fe = cT * kh * kh / 6 + rd_test_fe_tol(kh);
    const double s = w * w * rho * A * L / (2 * KPIN);
    const double split = fabs(f[1] - f[0]) / w, tol = fe + 10 * split;
    for (int i = 0; i < 2; i++) {
        double err = f[i] / w - 1;
        fprintf(stderr,
                "long shaft (%d elements): %.10f rad/s, Timoshenko %.10f (rel %.2e; allowed "
                "%.2e .. %.2e)\n",
                NEL, f[i], w, err, -(s / 2 + tol), tol);
        ck_assert_double_le(err, tol);
        ck_assert_double_ge(err, -(s / 2 + tol));
    }
}
END_TEST

/* ---- the report encoding ---- */

/* A report beyond every old limit: 200 files (64), 300 results (96), keys,
 * texts and paths longer than their old buffers (64, 64, 512 bytes), and a
 * message of 3000 bytes (1024). */
static void big_report(rd_an_report *r)
{
    char lng[700];
    memset(lng, 'x', sizeof(lng) - 1);
    lng[sizeof(lng) - 1] = '\0';
    ck_assert_int_eq(rd_report_init(r, "a sweep with a rather long name", "parameter_sweep"),
                     RD_OK);
    for (int i = 0; i < 200; i++) {
        char path[800];
        snprintf(path, sizeof(path), "out/%s/f%03d.csv", i == 7 ? lng : "d", i);
        ck_assert_int_eq(rd_report_add_file(r, path, i % 2 ? "plot" : "csv"), RD_OK);
    }
    for (int i = 0; i < 300; i++) {
        char key[800];
        snprintf(key, sizeof(key), "result_%03d%s", i, i == 5 ? lng : "");
        if (i % 3 == 0)
            ck_assert_int_eq(rd_report_str(r, key, i == 6 ? lng : "period-1"), RD_OK);
        else
            ck_assert_int_eq(
                rd_report_num(r, key, i == 4 ? -0.0 : 1.0 / (i + 1), i % 3 == 1 ? "rad/s" : NULL),
                RD_OK);
    }
    char msg[3001];
    memset(msg, 'm', sizeof(msg) - 1);
    msg[sizeof(msg) - 1] = '\0';
    ck_assert_int_eq(rd_report_fail(r, "%s", msg), RD_OK);
    r->status = "partial";
    r->wall_s = 12.5;
}

static void assert_same(const rd_an_report *a, const rd_an_report *b)
{
    ck_assert_str_eq(a->name, b->name);
    ck_assert_str_eq(a->type, b->type);
    ck_assert_str_eq(a->status, b->status);
    ck_assert_pstr_eq(a->message, b->message);
    ck_assert(memcmp(&a->wall_s, &b->wall_s, sizeof(double)) == 0);
    ck_assert_uint_eq(a->nfiles, b->nfiles);
    for (size_t i = 0; i < a->nfiles; i++) {
        ck_assert_str_eq(a->files[i].path, b->files[i].path);
        ck_assert_str_eq(a->files[i].role, b->files[i].role);
    }
    ck_assert_uint_eq(a->nres, b->nres);
    for (size_t i = 0; i < a->nres; i++) {
        const rd_report_value *x = &a->res[i], *y = &b->res[i];
        ck_assert_str_eq(x->key, y->key);
        ck_assert_int_eq(x->is_str, y->is_str);
        ck_assert(memcmp(&x->num, &y->num, sizeof(double)) == 0); /* bit for bit: -0 too */
        ck_assert_str_eq(x->unit, y->unit);
        if (x->is_str)
            ck_assert_str_eq(x->str, y->str);
        else
            ck_assert_ptr_null(y->str);
    }
}

START_TEST(test_report_round_trip)
{
    rd_an_report r, back;
    big_report(&r);
    ck_assert_uint_eq(r.nfiles, 200);
    ck_assert_uint_eq(r.nres, 300);
    char *buf = NULL;
    size_t len = 0;
    ck_assert_int_eq(rd_report_encode(&r, &buf, &len), RD_OK);
    ck_assert_int_eq(rd_report_decode(buf, len, &back), RD_OK);
    assert_same(&r, &back);
    rd_report_free(&back);

    /* An empty report (no message, no entries) too. */
    rd_an_report e;
    char *ebuf = NULL;
    size_t elen = 0;
    ck_assert_int_eq(rd_report_init(&e, "", "modal"), RD_OK);
    ck_assert_int_eq(rd_report_encode(&e, &ebuf, &elen), RD_OK);
    ck_assert_int_eq(rd_report_decode(ebuf, elen, &back), RD_OK);
    ck_assert_ptr_null(back.message);
    ck_assert_uint_eq(back.nfiles + back.nres, 0);
    assert_same(&e, &back);
    rd_report_free(&back);
    rd_report_free(&e);
    free(ebuf);

    /* Anything but one whole report is RD_EINVAL with an empty result: the
     * bytes cut short (a point's process that died mid-write: every cut in
     * the first and last 64 bytes, every 97th between), a byte more, a wrong
     * tag. */
    for (size_t cut = 0; cut < len; cut += cut < 64 || cut + 64 > len ? 1 : 97) {
        ck_assert_int_eq(rd_report_decode(buf, cut, &back), RD_EINVAL);
        ck_assert_ptr_null(back.name);
        ck_assert_uint_eq(back.nfiles + back.nres, 0);
    }
    char *more = malloc(len + 1);
    ck_assert_ptr_nonnull(more);
    memcpy(more, buf, len);
    more[len] = 0;
    ck_assert_int_eq(rd_report_decode(more, len + 1, &back), RD_EINVAL);
    more[0] = 'X';
    ck_assert_int_eq(rd_report_decode(more, len, &back), RD_EINVAL);
    free(more);
    rd_report_free(&r);
    free(buf);
}
END_TEST

/* rd_report_* keep every entry: the old arrays dropped what did not fit. */
START_TEST(test_report_grows)
{
    rd_an_report r;
    ck_assert_int_eq(rd_report_init(&r, "m", "modal"), RD_OK);
    for (int i = 0; i < 1000; i++) {
        char key[32];
        snprintf(key, sizeof(key), "k%d", i);
        ck_assert_int_eq(rd_report_num(&r, key, i, "m"), RD_OK);
    }
    ck_assert_uint_eq(r.nres, 1000);
    ck_assert_str_eq(r.res[999].key, "k999");
    ck_assert_double_eq(r.res[999].num, 999);
    ck_assert_ptr_null(r.message);
    ck_assert_str_eq(r.status, "ok");
    ck_assert_int_eq(rd_report_fail(&r, "first %d", 1), RD_OK);
    ck_assert_int_eq(rd_report_fail(&r, "second"), RD_OK);
    ck_assert_str_eq(r.message, "second");
    ck_assert_str_eq(r.status, "failed");
    rd_report_free(&r);
    ck_assert_ptr_null(r.res);
    rd_report_free(&r); /* a freed report is empty: a no-op */
}
END_TEST

int main(void)
{
    Suite *s = suite_create("limits");
    TCase *rep = tcase_create("report");
    tcase_add_test(rep, test_report_round_trip);
    tcase_add_test(rep, test_report_grows);
    suite_add_tcase(s, rep);
    TCase *shaft = tcase_create("long_shaft"); /* a dense eigenproblem of 2056 unknowns */
    tcase_set_timeout(shaft, 120);
    tcase_add_test(shaft, test_long_shaft_modal);
    suite_add_tcase(s, shaft);
    return rd_test_run(s, CK_FORK_GETENV) != 0;
}
