/* journal.h - the restart journal of a study, DIR/NAME.journal
 * (docs/studies.md): the one output that is not written atomically. It is
 * appended to, one line at a time, each line fsync'ed before the run goes
 * on, so a job that is killed (a node lost, a batch time limit) leaves every
 * point it finished, and `rotordyn run --resume` continues from there.
 *
 * Lines (fields separated by one TAB; text fields have TAB and newline
 * replaced by a space):
 *   # rotordyn study journal 1
 *   key HEX16 NPOINTS      the study it belongs to (see rd_journal_key)
 *   start I                point I was started
 *   stopped I              point I was stopped by an interrupt (its start does not count)
 *   done I STATUS NRES {KEY UNIT n VALUE | KEY UNIT s TEXT}... MESSAGE
 * Numbers are written %.17g, so a resumed table is bit-identical to an
 * uninterrupted one. A last line without its newline (the process died while
 * writing it) is ignored. */
#ifndef RD_JOURNAL_H
#define RD_JOURNAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "analyses/points.h"

typedef struct rd_journal {
    int fd; /* -1 when closed */
    char *path;
} rd_journal;

/* rd_journal_key - FNV-1a 64 of the netlist file's bytes, the run's --set
 * overrides and every point's overrides: a journal resumes only the study
 * that wrote it. */
uint64_t rd_journal_key(const rd_run_opts *o, const rd_point_spec *spec, size_t n);

/* rd_journal_open - open path for appending. resume false: start it anew
 * (header and key). resume true: read it into out[n] (done points with their
 * reports, starts counted; points neither done nor stopped after their last
 * start count as started) and append from its end; a missing journal starts
 * anew. RD_OK, RD_EINVAL (the journal belongs to another study or is not a
 * journal: *why says which, static) or RD_EIO. */
int rd_journal_open(rd_journal *j, const char *path, bool resume, uint64_t key, size_t n,
                    rd_point_out *out, const char **why);

/* rd_journal_start / rd_journal_stopped / rd_journal_done - append the line of
 * point i (its report for done) and fsync. RD_OK or RD_EIO. */
int rd_journal_start(rd_journal *j, size_t i);
int rd_journal_stopped(rd_journal *j, size_t i);
int rd_journal_done(rd_journal *j, size_t i, const rd_an_report *rep);

/* rd_journal_close - close it (no-op when closed). */
void rd_journal_close(rd_journal *j);

#endif
