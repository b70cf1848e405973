/* json.c - streaming JSON writer (json.h). */
#include "io/json.h"

#include <math.h>

void rd_json_init(rd_json *j, FILE *fp, int indent)
{
    j->fp = fp;
    j->depth = 0;
    j->first[0] = true;
    j->after_key = false;
    j->indent = indent;
}

static void newline(rd_json *j)
{
    if (!j->indent)
        return;
    fputc('\n', j->fp);
    for (int i = 0; i < j->depth * j->indent; i++)
        fputc(' ', j->fp);
}

/* Separator before a value or key at the current level. */
static void pre_value(rd_json *j)
{
    if (j->after_key) {
        j->after_key = false;
        return;
    }
    if (j->depth > 0) {
        if (!j->first[j->depth])
            fputc(',', j->fp);
        newline(j);
    }
    j->first[j->depth] = false;
}

static void open(rd_json *j, char c)
{
    pre_value(j);
    fputc(c, j->fp);
    if (j->depth + 1 < RD_JSON_MAX_DEPTH)
        j->depth++;
    j->first[j->depth] = true;
}

static void close(rd_json *j, char c)
{
    bool empty = j->first[j->depth];
    if (j->depth > 0)
        j->depth--;
    if (!empty)
        newline(j);
    fputc(c, j->fp);
    if (j->depth == 0)
        fputc('\n', j->fp);
}

void rd_json_begin_object(rd_json *j)
{
    open(j, '{');
}

void rd_json_end_object(rd_json *j)
{
    close(j, '}');
}

void rd_json_begin_array(rd_json *j)
{
    open(j, '[');
}

void rd_json_end_array(rd_json *j)
{
    close(j, ']');
}

static void put_escaped(FILE *fp, const char *s)
{
    fputc('"', fp);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        switch (*p) {
        case '"': fputs("\\\"", fp); break;
        case '\\': fputs("\\\\", fp); break;
        case '\n': fputs("\\n", fp); break;
        case '\t': fputs("\\t", fp); break;
        case '\r': fputs("\\r", fp); break;
        default:
            if (*p < 0x20)
                fprintf(fp, "\\u%04x", *p);
            else
                fputc(*p, fp);
        }
    }
    fputc('"', fp);
}

void rd_json_key(rd_json *j, const char *key)
{
    pre_value(j);
    put_escaped(j->fp, key);
    fputs(j->indent ? ": " : ":", j->fp);
    j->after_key = true;
}

void rd_json_string(rd_json *j, const char *s)
{
    pre_value(j);
    if (s)
        put_escaped(j->fp, s);
    else
        fputs("null", j->fp);
}

void rd_json_number(rd_json *j, double v)
{
    pre_value(j);
    if (isfinite(v))
        fprintf(j->fp, "%.17g", v);
    else
        fputs("null", j->fp);
}

void rd_json_int(rd_json *j, long v)
{
    pre_value(j);
    fprintf(j->fp, "%ld", v);
}

void rd_json_bool(rd_json *j, bool v)
{
    pre_value(j);
    fputs(v ? "true" : "false", j->fp);
}

void rd_json_null(rd_json *j)
{
    pre_value(j);
    fputs("null", j->fp);
}

void rd_json_raw(rd_json *j, const char *text)
{
    pre_value(j);
    fputs(text, j->fp);
}
