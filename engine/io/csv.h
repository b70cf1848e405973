/* csv.h - a general reader for comma-separated data files.
 *
 * Rules: lines starting with '#' (after optional blanks) are comments and kept
 * in `comments`; blank lines are skipped; the first other line is the header;
 * every further line is a row with exactly as many cells as the header.
 * Cells may be quoted ("a, b" and "" for a quote). CRLF line ends are
 * accepted. Cells are kept as text, with their 1-based line and column, so
 * that numeric conversion can report "file:line:col: error: ..." (diag.h).
 * Result CSVs written by rotordyn use headers `name[unit]`; rd_csv_split_unit
 * splits them.
 */
#ifndef RD_CSV_H
#define RD_CSV_H

#include <stdbool.h>
#include <stddef.h>

#include "base/diag.h"

typedef struct rd_csv {
    char *path;      /* file name as given (owned) */
    size_t ncols;    /* header cells */
    size_t nrows;    /* data rows */
    char **names;    /* ncols header names, trimmed (point into buf) */
    char **cells;    /* nrows * ncols, row-major, trimmed (point into buf) */
    int *line;       /* nrows: 1-based line of each row */
    int *col;        /* nrows * ncols: 1-based column where each cell starts */
    int header_line; /* 1-based line of the header */
    char **comments; /* ncomments comment lines without the '#' (point into buf) */
    size_t ncomments;
    char *buf; /* the file text, cut in place (owned) */
} rd_csv;

/* rd_csv_read - read and split the CSV file at path into c (overwritten).
 * Every malformed line (wrong cell count, unterminated quote) is reported in
 * d at its position; reading goes on so that all are reported.
 * Returns RD_OK, RD_EIO (cannot read; message in d), RD_EINVAL (malformed or
 * no header; messages in d) or RD_ENOMEM. On error c is freed and zeroed.
 * The caller releases c with rd_csv_free. */
int rd_csv_read(const char *path, rd_csv *c, rd_diag *d);

/* rd_csv_parse - as rd_csv_read, from text in memory (len bytes, copied);
 * name is used in diagnostics. */
int rd_csv_parse(const char *name, const char *text, size_t len, rd_csv *c, rd_diag *d);

/* rd_csv_free - release everything in c and zero it; safe on a zeroed c. */
void rd_csv_free(rd_csv *c);

/* rd_csv_find - index of the column whose header equals name (exact match),
 * or -1. With `name[unit]` headers a bare name also matches (first hit). */
int rd_csv_find(const rd_csv *c, const char *name);

/* rd_csv_cell - text of cell (row, col) (0-based), never NULL for valid
 * indices; asserts the indices. */
const char *rd_csv_cell(const rd_csv *c, size_t row, size_t col);

/* rd_csv_number - the cell (row, col) as a finite double. Empty, non-numeric,
 * NaN or Inf cells add "file:line:col: error: column 'X': expected a number,
 * got 'text'" to d (d may be NULL) and return RD_EINVAL; else RD_OK. */
int rd_csv_number(const rd_csv *c, size_t row, size_t col, double *out, rd_diag *d);

/* rd_csv_try_number - lenient conversion: true and *out set when the whole
 * cell is a number (nan and inf accepted, as written by printf), else false. */
bool rd_csv_try_number(const rd_csv *c, size_t row, size_t col, double *out);

/* rd_csv_column - convert a whole column with rd_csv_number into out (nrows
 * values, caller-allocated). Every bad cell is reported. RD_OK or RD_EINVAL. */
int rd_csv_column(const rd_csv *c, size_t col, double *out, rd_diag *d);

/* rd_csv_split_unit - split a header "name[unit]" into name and unit (unit
 * "" when there is no [...] suffix). Writes NUL-terminated strings truncated
 * to the buffer sizes. Returns true when a unit was present. */
bool rd_csv_split_unit(const char *header, char *name, size_t nlen, char *unit, size_t ulen);

#endif
