/* rd_string.c - string copies (rd_string.h). */
#include "base/rd_string.h"

#include <stdlib.h>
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
