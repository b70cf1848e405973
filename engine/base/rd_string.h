/* rd_string.h - string copies: the one strdup of every layer.
 *
 * ISO C11 has no strdup (it is POSIX, and C23), and a _POSIX_C_SOURCE in
 * every file that copies a name would be noise, so the library keeps its own.
 */
#ifndef RD_STRING_H
#define RD_STRING_H

#include <stddef.h>

/* rd_strdup - a malloc'ed copy of the NUL-terminated string s; the caller
 * frees it. Returns NULL when s is NULL or memory runs out. */
char *rd_strdup(const char *s);

/* rd_strdup_len - a malloc'ed copy of the n bytes at s followed by a NUL (s
 * need not be terminated; a NUL inside is copied like any byte, unlike
 * strndup); the caller frees it. Returns NULL when memory runs out. */
char *rd_strdup_len(const char *s, size_t n);

#endif
