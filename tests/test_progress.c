/* test_progress.c - progress reports (engine/base/progress.h) as the command line draws
 * them (engine/cli/cli_progress.h), and the SIGINT flag (engine/base/interrupt.h).
 *
 * Progress output goes to a tmpfile (not a terminal), so the plain mode is what a log or CI
 * sees. Counts of lines follow from the rules in progress.h (a line per 10 % mark, a bar
 * redrawn at most every 0.1 s), not from observed output. The interrupt tests raise SIGINT
 * with raise() and rd_interrupt_request(), never by timing.
 */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "base/interrupt.h"
#include "base/progress.h"
#include "base/rd_status.h"
#include "cli/cli_progress.h"
#include "base/fileio.h"
#include "support/rd_test.h"

static char *g_text;

/* Whole content of fp (rewound), NUL-terminated in g_text (kept until the
 * next call); fp is closed. */
static const char *slurp(FILE *fp)
{
    fflush(fp);
    rewind(fp);
    free(g_text);
    ck_assert_int_eq(rd_file_read_stream(fp, 0, &g_text, NULL), RD_OK);
    fclose(fp);
    return g_text;
}

static size_t count(const char *s, const char *needle)
{
    size_t n = 0;
    for (const char *p = s; (p = strstr(p, needle)); p += strlen(needle))
        n++;
    return n;
}

START_TEST(test_plain_lines_every_tenth)
{
    FILE *fp = tmpfile();
    ck_assert_ptr_nonnull(fp);
    rd_progress p;
    rd_cli_progress r;
    rd_progress_sink sk = rd_cli_progress_sink(&r, RD_PROGRESS_PLAIN, fp);
    rd_progress_start(&p, &sk, "transient", 100.0, "steps");
    for (int i = 1; i <= 100; i++)
        rd_progress_update(&p, i);
    rd_progress_finish(&p);
    const char *s = slurp(fp);
    /* One line per 10 % mark: 10 lines with '%', plus the final line. The 5 s rule cannot
     * add lines: the loop takes microseconds. */
    ck_assert_uint_eq(count(s, "%"), 10);
    ck_assert_ptr_nonnull(strstr(s, "transient:  10% (10/100 steps"));
    ck_assert_ptr_nonnull(strstr(s, "transient: 100% (100/100 steps"));
    ck_assert_ptr_nonnull(strstr(s, "transient: done 100/100 steps in"));
    ck_assert_uint_eq(count(s, "\n"), 11);
    ck_assert_ptr_null(strchr(s, '\r')); /* no terminal control in plain mode */
}
END_TEST

START_TEST(test_plain_skips_marks_passed_at_once)
{
    FILE *fp = tmpfile();
    rd_progress p;
    rd_cli_progress r;
    rd_progress_sink sk = rd_cli_progress_sink(&r, RD_PROGRESS_PLAIN, fp);
    rd_progress_start(&p, &sk, "sweep", 40.0, "speeds");
    rd_progress_update(&p, 35.0); /* 87.5 %: marks 10..80 % passed in one step, one line */
    rd_progress_update(&p, 40.0);
    rd_progress_finish(&p);
    const char *s = slurp(fp);
    ck_assert_uint_eq(count(s, "%"), 2);
    ck_assert_ptr_nonnull(strstr(s, "sweep:  88% (35/40 speeds"));
}
END_TEST

START_TEST(test_quiet_prints_nothing)
{
    FILE *fp = tmpfile();
    rd_progress p;
    rd_cli_progress r;
    rd_progress_sink sk = rd_cli_progress_sink(&r, RD_PROGRESS_QUIET, fp);
    ck_assert(sk.fn == NULL); /* quiet (--quiet): no sink at all */
    rd_progress_start(&p, &sk, "quiet", 10.0, "s");
    ck_assert(!p.active);
    for (int i = 0; i <= 10; i++)
        rd_progress_update(&p, i);
    rd_progress_finish(&p);
    ck_assert_str_eq(slurp(fp), "");
    /* No sink: the library tells nothing and reads no clock. */
    rd_progress_start(&p, NULL, "none", 10.0, "s");
    ck_assert(!p.active);
    rd_progress_update(&p, 10.0);
    ck_assert_uint_eq(p.calls, 0);
    rd_progress_finish(&p);
}
END_TEST

START_TEST(test_auto_on_file_is_plain)
{
    FILE *fp = tmpfile();
    rd_progress p;
    rd_cli_progress r;
    rd_progress_sink sk = rd_cli_progress_sink(&r, RD_PROGRESS_AUTO, fp);
    ck_assert_int_eq(r.mode, RD_PROGRESS_PLAIN); /* a tmpfile is not a terminal */
    rd_progress_start(&p, &sk, "auto", 10.0, "s");
    rd_progress_update(&p, 10.0);
    rd_progress_finish(&p);
    ck_assert_ptr_nonnull(strstr(slurp(fp), "auto: 100%"));
}
END_TEST

START_TEST(test_bar_rate_limited)
{
    FILE *fp = tmpfile();
    rd_progress p;
    rd_cli_progress r;
    rd_progress_sink sk = rd_cli_progress_sink(&r, RD_PROGRESS_BAR, fp);
    double t0 = rd_test_now_s();
    rd_progress_start(&p, &sk, "bar", 1e6, "steps");
    for (int i = 1; i <= 1000000; i++)
        rd_progress_update(&p, i);
    rd_progress_finish(&p);
    double el = rd_test_now_s() - t0;
    const char *s = slurp(fp);
    /* Redraws: the first at start, then at most one per 0.1 s, then the final line. */
    size_t nr = count(s, "\r");
    ck_assert_uint_ge(nr, 2);
    ck_assert_msg((double)nr <= 2.0 + el / 0.1 + 1.0, "%zu redraws in %.3f s", nr, el);
    ck_assert_ptr_nonnull(strstr(s, "bar [......"));
    ck_assert_ptr_nonnull(strstr(s, "bar: done 1e+06/1e+06 steps"));
    ck_assert_uint_eq(count(s, "\n"), 1); /* the bar is one line, ended by finish */
}
END_TEST

START_TEST(test_unknown_total)
{
    FILE *fp = tmpfile();
    rd_progress p;
    rd_cli_progress r;
    rd_progress_sink sk = rd_cli_progress_sink(&r, RD_PROGRESS_PLAIN, fp);
    rd_progress_start(&p, &sk, "runup", 0.0, "s");
    for (int i = 0; i < 1000; i++)
        rd_progress_update(&p, 1e-3 * i);
    rd_progress_finish(&p);
    const char *s = slurp(fp);
    ck_assert_uint_eq(count(s, "%"), 0); /* no fraction without a total */
    ck_assert_ptr_nonnull(strstr(s, "runup: done 0.999 s in"));
}
END_TEST

/* ---- interrupt ---------------------------------------------------------- */

START_TEST(test_interrupt_flag)
{
    ck_assert_int_eq(rd_interrupt_install(), RD_OK);
    ck_assert(!rd_interrupted());
    rd_interrupt_request();
    ck_assert(rd_interrupted());
    rd_interrupt_clear();
    ck_assert(!rd_interrupted());
    ck_assert_int_eq(raise(SIGINT), 0); /* the handler runs before raise returns */
    ck_assert(rd_interrupted());
    rd_interrupt_uninstall();
    ck_assert(rd_interrupted()); /* uninstall keeps the flag */
    rd_interrupt_clear();
}
END_TEST

START_TEST(test_uninstall_restores_previous)
{
    struct sigaction ign, cur;
    memset(&ign, 0, sizeof(ign));
    ign.sa_handler = SIG_IGN;
    sigemptyset(&ign.sa_mask);
    ck_assert_int_eq(sigaction(SIGINT, &ign, NULL), 0);
    ck_assert_int_eq(rd_interrupt_install(), RD_OK);
    ck_assert_int_eq(rd_interrupt_install(), RD_OK); /* re-arm keeps the saved action */
    rd_interrupt_uninstall();
    ck_assert_int_eq(sigaction(SIGINT, NULL, &cur), 0);
    ck_assert(cur.sa_handler == SIG_IGN);
    ign.sa_handler = SIG_DFL;
    sigaction(SIGINT, &ign, NULL);
}
END_TEST

START_TEST(test_second_sigint_kills)
{
    pid_t pid = fork();
    ck_assert_int_ge(pid, 0);
    if (pid == 0) {
        if (rd_interrupt_install() != RD_OK)
            _exit(3);
        raise(SIGINT);
        if (!rd_interrupted())
            _exit(4);
        raise(SIGINT); /* default action now: the child dies of SIGINT */
        _exit(0);
    }
    int st = 0;
    ck_assert_int_eq(waitpid(pid, &st, 0), pid);
    ck_assert_msg(WIFSIGNALED(st) && WTERMSIG(st) == SIGINT, "child status 0x%x", st);
}
END_TEST

static Suite *progress_suite(void)
{
    Suite *s = suite_create("progress");
    TCase *tc = tcase_create("progress");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_plain_lines_every_tenth);
    tcase_add_test(tc, test_plain_skips_marks_passed_at_once);
    tcase_add_test(tc, test_quiet_prints_nothing);
    tcase_add_test(tc, test_auto_on_file_is_plain);
    tcase_add_test(tc, test_bar_rate_limited);
    tcase_add_test(tc, test_unknown_total);
    suite_add_tcase(s, tc);
    TCase *ti = tcase_create("interrupt");
    tcase_set_timeout(ti, 60);
    tcase_add_test(ti, test_interrupt_flag);
    tcase_add_test(ti, test_uninstall_restores_previous);
    tcase_add_test(ti, test_second_sigint_kills);
    suite_add_tcase(s, ti);
    return s;
}

int main(void)
{
    int failed = rd_test_run(progress_suite(), CK_FORK_GETENV);
    return failed != 0;
}
