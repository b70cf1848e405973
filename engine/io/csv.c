/* csv.c - general CSV reader (see csv.h). The file text is read once and cut
 * in place: cells are pointers into that buffer, so a large result CSV costs
 * one allocation for the text plus the index arrays. */
#include "io/csv.h"

#include <assert.h>
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "base/fileio.h"
#include "base/rd_status.h"
#include "base/rd_string.h"

/* A growable list of cells of one line (reused between lines). */
typedef struct cellvec {
    char **s;
    int *col;
    size_t n, cap;
} cellvec;

static int cellvec_push(cellvec *v, char *s, int col)
{
    if (v->n == v->cap) {
        size_t cap = v->cap ? 2 * v->cap : 16;
        char **ns = realloc(v->s, cap * sizeof *ns);
        if (!ns)
            return RD_ENOMEM;
        v->s = ns;
        int *nc = realloc(v->col, cap * sizeof *nc);
        if (!nc)
            return RD_ENOMEM;
        v->col = nc;
        v->cap = cap;
    }
    v->s[v->n] = s;
    v->col[v->n] = col;
    v->n++;
    return RD_OK;
}

/* Trim blanks at both ends, in place; returns the new start. */
static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t')
        s++;
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t'))
        s[--n] = '\0';
    return s;
}

/* Split one line (NUL-terminated, modified in place) into v. Quoted cells are
 * unescaped in place (the text only shrinks). Returns RD_OK, RD_EINVAL on an
 * unterminated quote (reported) or RD_ENOMEM. */
static int split_line(char *line, int lineno, const char *file, cellvec *v, rd_diag *d)
{
    v->n = 0;
    char *r = line;
    for (;;) {
        char *start = r;
        int col = (int)(start - line) + 1;
        while (*start == ' ' || *start == '\t')
            start++;
        char *cell = start, *w = start;
        bool quoted = *start == '"';
        if (quoted) {
            r = start + 1;
            for (;;) {
                if (*r == '\0') {
                    rd_diag_add(d, RD_SEV_ERROR, file, lineno, col, "unterminated quoted cell");
                    return RD_EINVAL;
                }
                if (*r == '"' && r[1] == '"') {
                    *w++ = '"';
                    r += 2;
                } else if (*r == '"') {
                    r++;
                    break;
                } else {
                    *w++ = *r++;
                }
            }
            while (*r == ' ' || *r == '\t')
                r++;
            if (*r != ',' && *r != '\0') {
                rd_diag_add(d, RD_SEV_ERROR, file, lineno, (int)(r - line) + 1,
                            "text after a quoted cell");
                return RD_EINVAL;
            }
        } else {
            r = start;
            while (*r != ',' && *r != '\0')
                r++;
            w = r;
        }
        char sep = *r;
        *w = '\0';
        if (cellvec_push(v, quoted ? cell : trim(cell), col) != RD_OK)
            return RD_ENOMEM;
        if (sep == '\0')
            break;
        r++; /* past the comma */
    }
    return RD_OK;
}

/* Append v as a data row; grows the row arrays geometrically. */
static int add_row(rd_csv *c, const cellvec *v, int lineno, size_t *rowcap)
{
    if (c->nrows == *rowcap) {
        size_t cap = *rowcap ? 2 * *rowcap : 64;
        if (c->ncols && cap > SIZE_MAX / c->ncols / sizeof(char *))
            return RD_ENOMEM;
        char **cells = realloc(c->cells, cap * c->ncols * sizeof *cells);
        if (!cells)
            return RD_ENOMEM;
        c->cells = cells;
        int *cols = realloc(c->col, cap * c->ncols * sizeof *cols);
        if (!cols)
            return RD_ENOMEM;
        c->col = cols;
        int *lines = realloc(c->line, cap * sizeof *lines);
        if (!lines)
            return RD_ENOMEM;
        c->line = lines;
        *rowcap = cap;
    }
    memcpy(c->cells + c->nrows * c->ncols, v->s, c->ncols * sizeof *v->s);
    memcpy(c->col + c->nrows * c->ncols, v->col, c->ncols * sizeof *v->col);
    c->line[c->nrows++] = lineno;
    return RD_OK;
}

static int add_comment(rd_csv *c, char *text, size_t *cap)
{
    if (c->ncomments == *cap) {
        size_t ncap = *cap ? 2 * *cap : 4;
        char **nc = realloc(c->comments, ncap * sizeof *nc);
        if (!nc)
            return RD_ENOMEM;
        c->comments = nc;
        *cap = ncap;
    }
    c->comments[c->ncomments++] = trim(text);
    return RD_OK;
}

/* Take the header from v (copying the pointers). */
static int set_header(rd_csv *c, const cellvec *v, int lineno)
{
    c->names = malloc(v->n * sizeof *c->names);
    if (!c->names)
        return RD_ENOMEM;
    memcpy(c->names, v->s, v->n * sizeof *v->s);
    c->ncols = v->n;
    c->header_line = lineno;
    return RD_OK;
}

/* Handle one line: comment, blank, header or row. */
static int do_line(rd_csv *c, char *line, int lineno, cellvec *v, size_t *rowcap, size_t *comcap,
                   rd_diag *d)
{
    size_t n = strlen(line);
    if (n > 0 && line[n - 1] == '\r')
        line[n - 1] = '\0';
    const char *p = line;
    while (*p == ' ' || *p == '\t')
        p++;
    if (*p == '\0')
        return RD_OK;
    if (*p == '#')
        return add_comment(c, line + (p - line) + 1, comcap);
    int rc = split_line(line, lineno, c->path, v, d);
    if (rc != RD_OK)
        return rc;
    if (!c->names)
        return set_header(c, v, lineno);
    if (v->n != c->ncols) {
        rd_diag_add(d, RD_SEV_ERROR, c->path, lineno, 1,
                    "%zu cells, but the header (line %d) has %zu", v->n, c->header_line, c->ncols);
        return RD_EINVAL;
    }
    return add_row(c, v, lineno, rowcap);
}

static int parse_buffer(rd_csv *c, rd_diag *d)
{
    cellvec v = {0};
    size_t rowcap = 0, comcap = 0;
    int status = RD_OK, lineno = 0;
    char *s = c->buf;
    while (*s) {
        char *nl = strchr(s, '\n');
        if (nl)
            *nl = '\0';
        int rc = do_line(c, s, ++lineno, &v, &rowcap, &comcap, d);
        if (rc == RD_ENOMEM) {
            status = rc;
            break;
        }
        if (rc != RD_OK)
            status = rc;
        if (!nl)
            break;
        s = nl + 1;
    }
    free(v.s);
    free(v.col);
    if (status == RD_OK && !c->names) {
        rd_diag_add(d, RD_SEV_ERROR, c->path, lineno, 0, "no header line");
        status = RD_EINVAL;
    }
    return status;
}

int rd_csv_parse(const char *name, const char *text, size_t len, rd_csv *c, rd_diag *d)
{
    assert(c && text && name);
    memset(c, 0, sizeof *c);
    c->path = rd_strdup(name);
    c->buf = malloc(len + 1);
    if (!c->path || !c->buf) {
        rd_csv_free(c);
        return RD_ENOMEM;
    }
    memcpy(c->buf, text, len);
    c->buf[len] = '\0';
    const char *nul = memchr(text, '\0', len);
    if (nul) { /* located (issue 19 item 5): line and column of the first NUL */
        int line = 1, col = 1;
        for (const char *p = text; p < nul; p++, col++)
            if (*p == '\n') {
                line++;
                col = 0;
            }
        rd_diag_add(d, RD_SEV_ERROR, name, line, col, "binary data (NUL byte) in a CSV file");
        rd_csv_free(c);
        return RD_EINVAL;
    }
    int rc = parse_buffer(c, d);
    if (rc != RD_OK)
        rd_csv_free(c);
    return rc;
}

int rd_csv_read(const char *path, rd_csv *c, rd_diag *d)
{
    assert(path && c);
    memset(c, 0, sizeof *c);
    const char *why = NULL;
    FILE *fp = rd_file_open_input(path, &why);
    if (!fp) {
        rd_diag_add(d, RD_SEV_ERROR, path, 0, 0, "cannot open: %s", why);
        return RD_EIO;
    }
    size_t cap = 1 << 16, len = 0;
    char *text = malloc(cap);
    int rc = text ? RD_OK : RD_ENOMEM;
    while (rc == RD_OK) {
        if (len == cap) {
            char *nt = realloc(text, cap * 2);
            if (!nt) {
                rc = RD_ENOMEM;
                break;
            }
            text = nt;
            cap *= 2;
        }
        size_t got = fread(text + len, 1, cap - len, fp);
        len += got;
        if (got == 0)
            break;
    }
    if (rc == RD_OK && ferror(fp)) {
        rd_diag_add(d, RD_SEV_ERROR, path, 0, 0, "read error");
        rc = RD_EIO;
    }
    fclose(fp);
    if (rc == RD_OK)
        rc = rd_csv_parse(path, text, len, c, d);
    free(text);
    return rc;
}

void rd_csv_free(rd_csv *c)
{
    if (!c)
        return;
    free(c->path);
    free(c->names);
    free(c->cells);
    free(c->line);
    free(c->col);
    free(c->comments);
    free(c->buf);
    memset(c, 0, sizeof *c);
}

int rd_csv_find(const rd_csv *c, const char *name)
{
    assert(c && name);
    size_t n = strlen(name);
    for (size_t j = 0; j < c->ncols; j++)
        if (strcmp(c->names[j], name) == 0)
            return (int)j;
    for (size_t j = 0; j < c->ncols; j++)
        if (strncmp(c->names[j], name, n) == 0 && c->names[j][n] == '[')
            return (int)j;
    return -1;
}

const char *rd_csv_cell(const rd_csv *c, size_t row, size_t col)
{
    assert(c && row < c->nrows && col < c->ncols);
    return c->cells[row * c->ncols + col];
}

bool rd_csv_try_number(const rd_csv *c, size_t row, size_t col, double *out)
{
    const char *s = rd_csv_cell(c, row, col);
    if (*s == '\0')
        return false;
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end != '\0')
        return false;
    if (errno == ERANGE && isfinite(v) && v != 0.0)
        return false;
    *out = v;
    return true;
}

int rd_csv_number(const rd_csv *c, size_t row, size_t col, double *out, rd_diag *d)
{
    double v;
    if (!rd_csv_try_number(c, row, col, &v) || !isfinite(v)) {
        if (d)
            rd_diag_add(d, RD_SEV_ERROR, c->path, c->line[row], c->col[row * c->ncols + col],
                        "column '%s': expected a finite number, got '%s'", c->names[col],
                        rd_csv_cell(c, row, col));
        return RD_EINVAL;
    }
    *out = v;
    return RD_OK;
}

int rd_csv_column(const rd_csv *c, size_t col, double *out, rd_diag *d)
{
    assert(c && col < c->ncols && (out || c->nrows == 0));
    int rc = RD_OK;
    for (size_t i = 0; i < c->nrows; i++)
        if (rd_csv_number(c, i, col, &out[i], d) != RD_OK)
            rc = RD_EINVAL;
    return rc;
}

/* Copy at most len-1 bytes of s[0..n) into dst. */
static void copy_part(char *dst, size_t len, const char *s, size_t n)
{
    if (len == 0)
        return;
    if (n >= len)
        n = len - 1;
    memcpy(dst, s, n);
    dst[n] = '\0';
}

bool rd_csv_split_unit(const char *header, char *name, size_t nlen, char *unit, size_t ulen)
{
    assert(header);
    size_t n = strlen(header);
    const char *lb = strchr(header, '[');
    if (n > 0 && header[n - 1] == ']' && lb) {
        copy_part(name, nlen, header, (size_t)(lb - header));
        copy_part(unit, ulen, lb + 1, (size_t)(header + n - 1 - (lb + 1)));
        return true;
    }
    copy_part(name, nlen, header, n);
    copy_part(unit, ulen, "", 0);
    return false;
}
