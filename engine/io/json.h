/* json.h - a small streaming JSON writer (summary.json, fit_summary.json).
 *
 * Tracks nesting so commas are automatic: rd_json_key() then a value, or
 * values directly inside arrays. Non-finite numbers are written as null.
 */
#ifndef RD_JSON_H
#define RD_JSON_H

#include <stdbool.h>
#include <stdio.h>

#define RD_JSON_MAX_DEPTH 32

typedef struct rd_json {
    FILE *fp;
    int depth;
    bool first[RD_JSON_MAX_DEPTH]; /* no element yet at this level */
    bool after_key;
    int indent; /* spaces per level, 0 = compact */
} rd_json;

/* rd_json_init - start writing to fp with the given indent (2 is readable). */
void rd_json_init(rd_json *j, FILE *fp, int indent);
void rd_json_begin_object(rd_json *j);
void rd_json_end_object(rd_json *j);
void rd_json_begin_array(rd_json *j);
void rd_json_end_array(rd_json *j);
/* rd_json_key - object key (escaped); the next call writes its value. */
void rd_json_key(rd_json *j, const char *key);
void rd_json_string(rd_json *j, const char *s); /* NULL writes null */
void rd_json_number(rd_json *j, double v);      /* %.17g; NaN/Inf -> null */
void rd_json_int(rd_json *j, long v);
void rd_json_bool(rd_json *j, bool v);
void rd_json_null(rd_json *j);
/* rd_json_raw - text, already JSON (one value written by this writer at the
 * same depth), as the next value: the comma and newline are added. */
void rd_json_raw(rd_json *j, const char *text);

#endif
