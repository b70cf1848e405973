/* rd_string.c - string copies (rd_string.h). */
#include "base/rd_string.h"

#include <stdlib.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

char *rd_strdup(const char *s)
{
    return s ? rd_strdup_len(s, strlen(s)) : NULL;
}

char *rd_strdup_len(const char *s, size_t n)
{
    char *p = malloc(n + 1);
    if (p) {
        memcpy(p, s, n);
        p[n] = '\0';
    }
    return p;
}

char *rd_vasprintf(const char *fmt, va_list ap)
{
    va_list ap2;
    va_copy(ap2, ap);
    int n = vsnprintf(NULL, 0, fmt, ap2);
    va_end(ap2);
    char *out = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (out)
        vsnprintf(out, (size_t)n + 1, fmt, ap);
    return out;
}

char *rd_asprintf(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char *out = rd_vasprintf(fmt, ap);
    va_end(ap);
    return out;
}
