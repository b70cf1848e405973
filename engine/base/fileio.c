#define _POSIX_C_SOURCE 200809L
#include "base/fileio.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "base/rd_status.h"
#include "base/rd_string.h"

int rd_file_read_stream(FILE *fp, size_t max, char **text, size_t *len)
{
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap);
    *text = NULL;
    if (!buf)
        return RD_ENOMEM;
    for (;;) {
        if (n + 1 == cap) {
            char *b = realloc(buf, 2 * cap);
            if (!b) {
                free(buf);
                return RD_ENOMEM;
            }
            buf = b;
            cap *= 2;
        }
        size_t want = cap - n - 1; /* one byte more than max tells a longer stream */
        if (max > 0 && want > max + 1 - n)
            want = max + 1 - n;
        size_t got = fread(buf + n, 1, want, fp);
        n += got;
        if (max > 0 && n > max) {
            free(buf);
            return RD_ERANGE;
        }
        if (got == 0)
            break;
    }
    if (ferror(fp)) {
        free(buf);
        return RD_EIO;
    }
    buf[n] = '\0';
    *text = buf;
    if (len)
        *len = n;
    return RD_OK;
}

FILE *rd_file_open_input(const char *path, const char **why)
{
    /* O_NONBLOCK: open(2) of a FIFO without a writer would wait forever */
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    struct stat st;
    const char *w = NULL;
    if (fd < 0)
        w = strerror(errno);
    else if (fstat(fd, &st) != 0)
        w = strerror(errno);
    else if (!S_ISREG(st.st_mode))
        w = S_ISDIR(st.st_mode) ? "it is a folder, not a regular file"
                                : "not a regular file (a FIFO, device or socket is not read)";
    else if (fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) & ~O_NONBLOCK) != 0)
        w = strerror(errno);
    FILE *fp = w ? NULL : fdopen(fd, "rb");
    if (!w && !fp)
        w = strerror(errno);
    if (!fp && fd >= 0)
        close(fd);
    if (why)
        *why = w;
    return fp;
}

char *rd_file_read(const char *path, size_t *len)
{
    FILE *fp = rd_file_open_input(path, NULL);
    if (!fp)
        return NULL;
    char *text = NULL;
    rd_file_read_stream(fp, 0, &text, len);
    fclose(fp);
    return text;
}

/* The output folder whose subfolders are never followed through a link
 * (rd_out_confine); NULL: none. */
static char *g_root;
static size_t g_root_len;

int rd_out_confine(const char *dir)
{
    free(g_root);
    g_root = NULL;
    g_root_len = 0;
    if (!dir || !*dir)
        return RD_OK;
    if (!(g_root = rd_strdup(dir)))
        return RD_ENOMEM;
    g_root_len = strlen(g_root);
    while (g_root_len > 1 && g_root[g_root_len - 1] == '/') /* "out/" is "out" */
        g_root[--g_root_len] = '\0';
    return RD_OK;
}

/* below_root - the length of the confined folder's prefix of p when p lies
 * below it (p = ROOT "/" ...), else 0. */
static size_t below_root(const char *p)
{
    if (!g_root || strncmp(p, g_root, g_root_len) != 0 || p[g_root_len] != '/')
        return 0;
    return g_root_len;
}

/* linked_folder - whether the folder prefix p (NUL-ended, below the root) is a
 * symbolic link; told to sink as the reason nothing is written below it. */
static bool linked_folder(const char *p, const rd_sink *sink)
{
    struct stat st;
    if (lstat(p, &st) != 0 || !S_ISLNK(st.st_mode))
        return false;
    rd_sink_emit(sink, RD_SEV_ERROR, NULL, 0, 0,
                 "cannot write below '%s': it is a symbolic link (outputs stay inside the output "
                 "folder and never follow one)",
                 p);
    return true;
}

int rd_mkdirs(const char *dir, const rd_sink *sink)
{
    if (!dir || !*dir)
        return RD_OK;
    char *p = rd_strdup(dir);
    if (!p)
        return RD_ENOMEM;
    size_t root = below_root(p);
    for (char *s = p + 1;; s++) {
        if (*s == '/' || *s == '\0') {
            char c = *s;
            *s = '\0';
            /* below the confined output folder each component is checked
             * before it is used, so mkdir never goes through a link */
            if (root && (size_t)(s - p) > root && linked_folder(p, sink)) {
                free(p);
                return RD_EIO;
            }
            if (mkdir(p, 0777) != 0 && errno != EEXIST) {
                rd_sink_emit(sink, RD_SEV_ERROR, NULL, 0, 0, "cannot create folder '%s': %s", p,
                             strerror(errno));
                free(p);
                return RD_EIO;
            }
            *s = c;
            if (c == '\0')
                break;
        }
    }
    free(p);
    return RD_OK;
}

/* folders_unlinked - no folder of path below the confined root is a link. */
static bool folders_unlinked(const char *path, const rd_sink *sink)
{
    size_t root = below_root(path);
    if (!root)
        return true;
    char *p = rd_strdup(path);
    bool ok = p != NULL;
    for (char *s = p ? p + root + 1 : NULL; ok && (s = strchr(s, '/')); s++) {
        *s = '\0';
        ok = !linked_folder(p, sink);
        *s = '/';
    }
    free(p);
    return ok;
}

bool rd_path_confined(const char *name, const char **why)
{
    const char *w = NULL;
    size_t n = strlen(name);
    if (n == 0)
        w = "it is empty";
    else if (name[0] == '/')
        w = "it is an absolute path";
    else if (name[n - 1] == '/')
        w = "it ends in '/' (a folder)";
    for (const char *c = name; !w && *c;) {
        size_t len = strcspn(c, "/");
        if (len == 2 && c[0] == '.' && c[1] == '.')
            w = "it has a '..' component";
        else if (len == 1 && c[0] == '.' && c[1] == '\0')
            w = "it names a folder ('.')";
        c += len + (c[len] == '/');
    }
    if (why)
        *why = w;
    return w == NULL;
}

char *rd_path_join(const char *dir, const char *name)
{
    if (!dir || !*dir || name[0] == '/')
        return rd_strdup(name);
    size_t a = strlen(dir), b = strlen(name);
    char *p = malloc(a + b + 2);
    if (!p)
        return NULL;
    memcpy(p, dir, a);
    p[a] = '/';
    memcpy(p + a + 1, name, b + 1);
    return p;
}

char *rd_path_dir(const char *path)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        return rd_strdup(".");
    if (slash == path)
        return rd_strdup("/");
    return rd_strdup_len(path, (size_t)(slash - path));
}

int rd_out_create(const char *path, const char *tmp, const char *mode, const rd_sink *sink,
                  FILE **fp)
{
    struct stat st;
    *fp = NULL;
    if (!folders_unlinked(path, sink))
        return RD_EIO;
    if (lstat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
        rd_sink_emit(sink, RD_SEV_ERROR, NULL, 0, 0,
                     "cannot write '%s': it exists and is not a regular file (an output never "
                     "replaces a link, device or folder)",
                     path);
        return RD_EIO;
    }
    unlink(tmp); /* a stale one (ENOENT is the usual case) */
    int fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW, 0666);
    if (fd >= 0 && !(*fp = fdopen(fd, mode))) {
        int e = errno;
        close(fd);
        unlink(tmp);
        errno = e;
    }
    if (!*fp) {
        rd_sink_emit(sink, RD_SEV_ERROR, NULL, 0, 0, "cannot write '%s': %s", tmp, strerror(errno));
        return RD_EIO;
    }
    return RD_OK;
}

static _Thread_local rd_capture t_capture;

void rd_capture_set(const rd_capture *c)
{
    t_capture = c ? *c : (rd_capture){0};
}

/* An output in memory only (open_memstream, POSIX 2008). */
static int afile_open_mem(rd_afile *f, const char *path, const rd_sink *sink)
{
    if (!(f->path = rd_strdup(path)))
        return RD_ENOMEM;
    if (sink)
        f->msg = *sink;
    if (!(f->fp = open_memstream(&f->mem, &f->memlen))) {
        free(f->path);
        memset(f, 0, sizeof(*f));
        return RD_ENOMEM;
    }
    return RD_OK;
}

int rd_afile_open(rd_afile *f, const char *path, const rd_sink *sink)
{
    memset(f, 0, sizeof(*f));
    if (t_capture.fn && !t_capture.files)
        return afile_open_mem(f, path, sink);
    char *dir = rd_path_dir(path);
    if (!dir)
        return RD_ENOMEM;
    int rc = rd_mkdirs(dir, sink);
    free(dir);
    if (rc != RD_OK)
        return rc;
    f->path = rd_strdup(path);
    f->tmp = malloc(strlen(path) + 32);
    if (!f->path || !f->tmp)
        goto out_nomem;
    snprintf(f->tmp, strlen(path) + 32, "%s.tmp%ld", path, (long)getpid());
    if (sink)
        f->msg = *sink;
    if (rd_out_create(path, f->tmp, "w", sink, &f->fp) != RD_OK) {
        free(f->path);
        free(f->tmp);
        memset(f, 0, sizeof(*f));
        return RD_EIO;
    }
    return RD_OK;
out_nomem:
    free(f->path);
    free(f->tmp);
    memset(f, 0, sizeof(*f));
    return RD_ENOMEM;
}

/* Hand a committed output to the capture of this thread (if any). */
static void afile_capture(rd_afile *f)
{
    if (!t_capture.fn)
        return;
    if (f->mem) {
        t_capture.fn(t_capture.ctx, f->path, f->mem, f->memlen);
        return;
    }
    size_t len = 0;
    char *text = rd_file_read(f->path, &len);
    if (text)
        t_capture.fn(t_capture.ctx, f->path, text, len);
    free(text);
}

int rd_afile_commit(rd_afile *f)
{
    int rc = RD_OK;
    if (!f->fp)
        return RD_EIO;
    if (fflush(f->fp) != 0 || ferror(f->fp))
        rc = RD_EIO;
    if (fclose(f->fp) != 0)
        rc = RD_EIO;
    f->fp = NULL;
    if (rc == RD_OK && f->tmp && rename(f->tmp, f->path) != 0)
        rc = RD_EIO;
    if (rc != RD_OK) {
        rd_sink_emit(&f->msg, RD_SEV_ERROR, NULL, 0, 0, "cannot write '%s': %s", f->path,
                     strerror(errno));
        if (f->tmp)
            remove(f->tmp);
    } else {
        afile_capture(f);
    }
    free(f->path);
    free(f->tmp);
    free(f->mem);
    f->path = f->tmp = f->mem = NULL;
    return rc;
}

void rd_afile_abort(rd_afile *f)
{
    if (f->fp) {
        fclose(f->fp);
        if (f->tmp)
            remove(f->tmp);
    }
    free(f->path);
    free(f->tmp);
    free(f->mem);
    memset(f, 0, sizeof(*f));
}
