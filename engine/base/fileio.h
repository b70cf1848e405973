/* fileio.h - atomic output files and folders (netlist-schema §1).
 *
 * Every result file is written under a temporary name in its final folder and
 * renamed into place on success, so a crash or Ctrl-C never leaves a
 * half-written result.
 */
#ifndef RD_FILEIO_H
#define RD_FILEIO_H

#include <stdbool.h>
#include <stdio.h>

#include "base/diag.h"

typedef struct rd_afile {
    FILE *fp;    /* write here */
    char *path;  /* final name (owned) */
    char *tmp;   /* temporary name (owned; NULL when written to memory) */
    rd_sink msg; /* where a failure to write is told (copied at open) */
    char *mem;   /* the text, when captured in memory (rd_capture_set) */
    size_t memlen;
} rd_afile;

/* rd_capture - where the output files of the calling thread go, for an
 * embedding program that wants results in memory (api/rd_api.h). fn is
 * called at each successful rd_afile_commit with the final path and the
 * whole text of the file (valid during the call only). With files false the
 * file is written to memory only: no folder is created and nothing appears
 * on disk; with files true it is written as usual and then handed to fn. */
typedef struct rd_capture {
    void (*fn)(void *ctx, const char *path, const char *text, size_t len);
    void *ctx;
    bool files;
} rd_capture;

/* rd_capture_set - install *c (copied; NULL: none, files are written as
 * usual) for the rd_afile_open calls of the calling thread (thread-local). */
void rd_capture_set(const rd_capture *c);

/* rd_out_create - create tmp, the temporary file that will be renamed to the
 * output path, as a new regular file opened with mode ("w" or "wb"), without
 * following a symbolic link at tmp (a stale tmp is removed first). An existing
 * path that is not a regular file (a symlink, a device, a folder, a FIFO) is
 * refused: an output never replaces one; nor is a path written through a
 * symbolic link to a folder below the rd_out_confine folder. Returns RD_OK with *fp open, or
 * RD_EIO with "cannot write 'PATH': why" sent to sink (NULL: told nowhere). */
int rd_out_create(const char *path, const char *tmp, const char *mode, const rd_sink *sink,
                  FILE **fp);

/* rd_afile_open - create folders of path as needed and open a temporary file
 * next to it. Returns RD_OK, RD_ENOMEM or RD_EIO with the reason ("cannot
 * write 'PATH': strerror") sent to sink (NULL: told nowhere); the sink is
 * kept for rd_afile_commit. */
int rd_afile_open(rd_afile *f, const char *path, const rd_sink *sink);

/* rd_afile_commit - flush, close and rename into place. RD_OK or RD_EIO
 * (the reason to the sink given at open). The handle is released either way. */
int rd_afile_commit(rd_afile *f);

/* rd_afile_abort - close and delete the temporary; no-op on a closed handle. */
void rd_afile_abort(rd_afile *f);

/* rd_file_open_input - open path for reading ("rb") as an input file: the
 * open does not block (a FIFO or a device given as a netlist cannot stall
 * it) and anything but a regular file is refused. Returns the stream (caller
 * fcloses; blocking reads again) or NULL with *why (if not NULL) set to a
 * static phrase: strerror(errno), or "not a regular file" for a FIFO,
 * device, socket or folder. */
FILE *rd_file_open_input(const char *path, const char **why);

/* rd_file_read - the whole file as a NUL-terminated malloc'ed string (caller
 * frees); *len (may be NULL) gets its size in bytes. NULL when it cannot be
 * opened (rd_file_open_input: regular files only) or read, or memory runs
 * out. */
char *rd_file_read(const char *path, size_t *len);

/* rd_file_read_stream - the rest of fp (from its position to the end) as a
 * NUL-terminated malloc'ed string in *text (caller frees; NULL unless RD_OK),
 * its size in bytes in *len (may be NULL). max > 0 bounds the size: a longer
 * stream is RD_ERANGE after reading at most max + 1 bytes. fp stays open.
 * Returns RD_OK, RD_ENOMEM, RD_EIO (a read error) or RD_ERANGE. */
int rd_file_read_stream(FILE *fp, size_t max, char **text, size_t *len);

/* rd_out_confine - name dir (copied; NULL or "" clears) as the output folder
 * of this process: from now on no folder below it is followed through a
 * symbolic link, by rd_mkdirs or rd_out_create (so rd_afile_open and the
 * figures), for paths written as dir + "/" + name. With rd_path_confined
 * names this keeps every output inside dir even when a link to a folder
 * elsewhere was planted in it. RD_OK or RD_ENOMEM. Not thread-safe: set it
 * before the work starts. */
int rd_out_confine(const char *dir);

/* rd_mkdirs - mkdir -p (below the rd_out_confine folder: refusing a symbolic
 * link among the folders). RD_OK, RD_ENOMEM or RD_EIO with "cannot create
 * folder 'DIR': strerror" sent to sink (NULL: told nowhere). */
int rd_mkdirs(const char *dir, const rd_sink *sink);

/* rd_path_confined - whether name may name an output inside an output folder
 * (netlist-schema §9): a relative path of one or more components, with no
 * '..' component, not empty, not ending in '/' and not naming a folder ('.'
 * as last component), so that dir + "/" + name stays under dir. When it may
 * not, *why (if why is not NULL) says why, as a static phrase. */
bool rd_path_confined(const char *name, const char **why);

/* rd_path_join - dir + "/" + name, malloc'ed (name returned copied when
 * absolute or dir is NULL/empty). */
char *rd_path_join(const char *dir, const char *name);

/* rd_path_dir - folder part of path ("." when none), malloc'ed. */
char *rd_path_dir(const char *path);

#endif
