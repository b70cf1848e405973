/* journal.c - the study's restart journal (journal.h). */
#define _POSIX_C_SOURCE 200809L
#include "analyses/journal.h"

#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "base/fileio.h"
#include "base/rd_status.h"
#include "base/rd_string.h"

#define HEADER "# rotordyn study journal 1\n"

static uint64_t fnv(uint64_t h, const char *s, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        h ^= (unsigned char)s[i];
        h *= 0x100000001b3ULL;
    }
    return h;
}

uint64_t rd_journal_key(const rd_run_opts *o, const rd_point_spec *spec, size_t n)
{
    uint64_t h = 0xcbf29ce484222325ULL;
    size_t len = 0;
    char *text = rd_file_read(o->netlist_path, &len);
    if (text)
        h = fnv(h, text, len);
    free(text);
    for (size_t i = 0; i < o->nov; i++) {
        h = fnv(h, o->ov[i].target, strlen(o->ov[i].target));
        h = fnv(h, "=", 1);
        h = fnv(h, o->ov[i].value, strlen(o->ov[i].value));
        h = fnv(h, "\n", 1);
    }
    for (size_t i = 0; i < n; i++)
        h = fnv(h, spec[i].set, strlen(spec[i].set) + 1);
    return h;
}

/* One line in one write(2), then fsync: the line is on disk before the run
 * goes on (an interrupted write leaves a line without its newline). */
static int append(rd_journal *j, const char *line)
{
    if (!line)
        return RD_ENOMEM;
    size_t n = strlen(line), put = 0;
    while (put < n) {
        ssize_t w = write(j->fd, line + put, n - put);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return RD_EIO;
        put += (size_t)w;
    }
    return fsync(j->fd) == 0 ? RD_OK : RD_EIO;
}

/* text with TAB, CR and LF as spaces (malloc'ed) */
static char *clean(const char *s)
{
    char *c = rd_strdup(s ? s : "");
    for (char *p = c; p && *p; p++)
        if (*p == '\t' || *p == '\n' || *p == '\r')
            *p = ' ';
    return c;
}

/* Append "\tfield" to *buf (reallocated); false on ENOMEM (*buf freed). */
static bool add_field(char **buf, const char *field)
{
    char *c = clean(field);
    char *nb = c && *buf ? rd_asprintf("%s\t%s", *buf, c) : NULL;
    free(c);
    free(*buf);
    *buf = nb;
    return nb != NULL;
}

int rd_journal_start(rd_journal *j, size_t i)
{
    char *l = rd_asprintf("start\t%zu\n", i);
    int rc = append(j, l);
    free(l);
    return rc;
}

int rd_journal_stopped(rd_journal *j, size_t i)
{
    char *l = rd_asprintf("stopped\t%zu\n", i);
    int rc = append(j, l);
    free(l);
    return rc;
}

int rd_journal_done(rd_journal *j, size_t i, const rd_an_report *rep)
{
    char *l = rd_asprintf("done\t%zu\t%s\t%zu", i, rep->status, rep->nres);
    for (size_t k = 0; l && k < rep->nres; k++) {
        const rd_report_value *v = &rep->res[k];
        char num[40];
        snprintf(num, sizeof(num), "%.17g", v->num);
        if (!add_field(&l, v->key) || !add_field(&l, v->unit) ||
            !add_field(&l, v->is_str ? "s" : "n") || !add_field(&l, v->is_str ? v->str : num))
            break;
    }
    if (l)
        add_field(&l, rep->message ? rep->message : "");
    char *line = l ? rd_asprintf("%s\n", l) : NULL;
    int rc = append(j, line);
    free(line);
    free(l);
    return rc;
}

/* Split line at TABs into f[] (at most cap fields); the count. */
static size_t split(char *line, char **f, size_t cap)
{
    size_t n = 0;
    for (char *p = line; p && n < cap; n++) {
        f[n] = p;
        p = strchr(p, '\t');
        if (p)
            *p++ = '\0';
    }
    return n;
}

/* A done line's fields into rep; false when they do not make one. */
static bool parse_done(char **f, size_t nf, rd_an_report *rep)
{
    size_t nres = strtoul(f[3], NULL, 10);
    if (nf != 4 + 4 * nres + 1 || nres > 100000)
        return false;
    rd_report_init(rep, "", "");
    rep->status = strcmp(f[2], "ok") == 0 ? "ok" : "failed";
    for (size_t k = 0; k < nres; k++) {
        char **v = f + 4 + 4 * k;
        if (v[2][0] == 's')
            rd_report_str(rep, v[0], v[3]);
        else
            rd_report_num(rep, v[0], strtod(v[3], NULL), v[1]);
    }
    if (f[nf - 1][0])
        rep->message = rd_strdup(f[nf - 1]);
    return true;
}

/* The journal's text into out[]; RD_EINVAL when it is another study's. */
static int read_back(char *text, uint64_t key, size_t n, rd_point_out *out, const char **why)
{
    if (strncmp(text, HEADER, strlen(HEADER)) != 0) {
        *why = "it is not a rotordyn study journal";
        return RD_EINVAL;
    }
    bool keyed = false;
    int *open = calloc(n + 1, sizeof(*open)); /* starts since the last done/stopped */
    size_t cap = 4 * 100000 + 8;
    char **f = malloc(cap * sizeof(*f));
    if (!open || !f) {
        free(open);
        free(f);
        return RD_ENOMEM;
    }
    for (char *line = text + strlen(HEADER), *nl; (nl = strchr(line, '\n')); line = nl + 1) {
        *nl = '\0'; /* a last line without newline is never reached */
        size_t nf = split(line, f, cap);
        if (nf == 3 && strcmp(f[0], "key") == 0) {
            uint64_t k = strtoull(f[1], NULL, 16);
            if (k != key || strtoul(f[2], NULL, 10) != n) {
                *why = "it belongs to another study (the netlist, --set or the points differ)";
                free(open);
                free(f);
                return RD_EINVAL;
            }
            keyed = true;
            continue;
        }
        size_t i = nf >= 2 ? strtoul(f[1], NULL, 10) : n;
        if (!keyed || i >= n)
            continue;
        if (strcmp(f[0], "start") == 0) {
            open[i]++;
        } else if (strcmp(f[0], "stopped") == 0) {
            open[i] = 0;
        } else if (strcmp(f[0], "done") == 0 && nf >= 5) {
            rd_an_report rep;
            if (parse_done(f, nf, &rep)) {
                rd_report_free(&out[i].rep);
                out[i].rep = rep;
                out[i].state = RD_POINT_DONE;
                open[i] = 0;
            }
        }
    }
    for (size_t i = 0; i < n; i++)
        if (out[i].state != RD_POINT_DONE)
            out[i].starts = open[i];
    free(open);
    free(f);
    if (!keyed) {
        *why = "it has no key line";
        return RD_EINVAL;
    }
    return RD_OK;
}

int rd_journal_open(rd_journal *j, const char *path, bool resume, uint64_t key, size_t n,
                    rd_point_out *out, const char **why)
{
    j->fd = -1;
    j->path = rd_strdup(path);
    *why = NULL;
    if (!j->path)
        return RD_ENOMEM;
    char *dir = rd_path_dir(path);
    int rc = dir ? rd_mkdirs(dir, NULL) : RD_ENOMEM;
    free(dir);
    if (rc != RD_OK)
        return rc;
    bool anew = true;
    if (resume) {
        char *text = rd_file_read(path, NULL);
        if (text) {
            rc = read_back(text, key, n, out, why);
            free(text);
            if (rc != RD_OK)
                return rc;
            anew = false;
        }
    }
    /* O_NOFOLLOW: a symbolic link at the journal's name is refused, as for
     * every output (rd_out_create) */
    j->fd = open(
        path, O_WRONLY | O_CREAT | O_APPEND | O_NOFOLLOW | O_CLOEXEC | (anew ? O_TRUNC : 0), 0644);
    if (j->fd < 0) {
        *why = strerror(errno);
        return RD_EIO;
    }
    if (anew) {
        char *l = rd_asprintf(HEADER "key\t%016" PRIx64 "\t%zu\n", key, n);
        rc = append(j, l);
        free(l);
    }
    return rc;
}

void rd_journal_close(rd_journal *j)
{
    if (j->fd >= 0)
        close(j->fd);
    j->fd = -1;
    free(j->path);
    j->path = NULL;
}
