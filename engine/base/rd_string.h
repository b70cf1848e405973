/* rd_string.h - string copies: the one strdup of every layer.
 *
 * ISO C11 has no strdup (it is POSIX, and C23), and a _POSIX_C_SOURCE in
 * every file that copies a name would be noise, so the library keeps its own.
 */
#ifndef RD_STRING_H
#define RD_STRING_H

#include <stdarg.h>
#include <stddef.h>

/* rd_strdup - a malloc'ed copy of the NUL-terminated string s; the caller
 * frees it. Returns NULL when s is NULL or memory runs out. */
char *rd_strdup(const char *s);

/* rd_strdup_len - a malloc'ed copy of the n bytes at s followed by a NUL (s
 * need not be terminated; a NUL inside is copied like any byte, unlike
 * strndup); the caller frees it. Returns NULL when memory runs out. */
char *rd_strdup_len(const char *s, size_t n);

/* rd_asprintf / rd_vasprintf - a malloc'ed string formatted as printf would
 * (the caller frees it), or NULL when out of memory or the format fails. */
char *rd_asprintf(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
char *rd_vasprintf(const char *fmt, va_list ap) __attribute__((format(printf, 1, 0)));

#endif
