/* node.h - a YAML document as a small owned tree that keeps source positions.
 *
 * The loader (libyaml document API) copies every scalar, key and mark into
 * this tree, detects duplicate keys and bounds alias expansion, so nothing
 * downstream touches libyaml. Lines and columns are 1-based.
 */
#ifndef RD_NODE_H
#define RD_NODE_H

#include <stdbool.h>
#include <stddef.h>

#include "base/diag.h"

typedef enum { RD_NODE_SCALAR, RD_NODE_MAP, RD_NODE_SEQ } rd_node_kind;

typedef struct rd_node rd_node;

typedef struct rd_node_pair {
    char *key;     /* owned */
    int line, col; /* position of the key */
    rd_node *val;  /* owned */
} rd_node_pair;

struct rd_node {
    rd_node_kind kind;
    const char *file;    /* shared, owned by the root (rd_node_free of the root frees it) */
    int line, col;       /* start of the node */
    char *text;          /* RD_NODE_SCALAR: the value as written (owned) */
    bool quoted;         /* RD_NODE_SCALAR: written in quotes */
    size_t n;            /* number of pairs (MAP) or items (SEQ) */
    rd_node_pair *pairs; /* RD_NODE_MAP */
    rd_node **items;     /* RD_NODE_SEQ */
};

/* rd_yaml_load_file - parse one YAML document into a tree.
 * Returns the root (caller frees with rd_node_free) or NULL when the file
 * cannot be read, is not YAML (syntax error: one diagnostic at its position,
 * parsing stops), has duplicate keys, or expands aliases beyond a bound.
 * Duplicate keys are all reported; the tree is still returned NULL. */
rd_node *rd_yaml_load_file(const char *path, rd_diag *d);

/* rd_yaml_load_string - as rd_yaml_load_file, from memory; name is used in
 * diagnostics as the file name. */
rd_node *rd_yaml_load_string(const char *name, const char *text, size_t len, rd_diag *d);

/* rd_yaml_load_file_keep - as rd_yaml_load_file, but a document whose only
 * errors are in its content (a duplicate key: rd_node_get finds the first; a
 * key that is not a plain scalar: its pair is left out; a string with a NUL
 * byte: cut there) is returned anyway, with those errors in d and
 * *content_errors true, so that a checker can go on to report the errors of
 * the rest of the file (rotordyn check). NULL when no tree could be built. */
rd_node *rd_yaml_load_file_keep(const char *path, rd_diag *d, bool *content_errors);

/* rd_yaml_load_string_keep - rd_yaml_load_file_keep from memory (name as in
 * rd_yaml_load_string). */
rd_node *rd_yaml_load_string_keep(const char *name, const char *text, size_t len, rd_diag *d,
                                  bool *content_errors);

/* rd_node_free - free a tree and set *n to NULL; NULL or *n == NULL is a no-op. */
void rd_node_free(rd_node **n);

/* rd_node_clone - deep copy (file pointer shared with the source root). */
rd_node *rd_node_clone(const rd_node *n);

/* rd_node_get - value of key in a mapping, or NULL (also when n is not a map). */
const rd_node *rd_node_get(const rd_node *map, const char *key);

/* rd_node_check_keys - report every key of map not in allowed (NULL-ended)
 * as "file:line:col: error: unknown key 'X' in WHAT; did you mean 'Y'?"
 * (the suggestion only when one is close). Returns the number reported. */
int rd_node_check_keys(const rd_node *map, const char *const *allowed, const char *what,
                       rd_diag *d);

/* rd_suggest - the candidate closest to word by edit distance, or NULL when
 * none is within max(2, strlen(word)/3). cands is NULL-ended. */
const char *rd_suggest(const char *word, const char *const *cands);

/* rd_node_error - add an error located at node n (n may be NULL). */
void rd_node_error(rd_diag *d, const rd_node *n, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* rd_node_warning - as rd_node_error, as a warning. */
void rd_node_warning(rd_diag *d, const rd_node *n, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

#endif
