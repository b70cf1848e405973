/* cmd_analyses.c - `rotordyn analyses [TYPE]`: the analysis types, each with
 * its keys and the bounds of its count keys, printed from the engine's own
 * tables (analyses.c, an_limits.c) so that the list cannot drift from the
 * code (docs/security.md "Limits"). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/analysis.h"
#include "cli/cli.h"
#include "io/node.h"

/* One line of the count table: KEY, lo..hi and why. */
static void limit_line(const rd_an_count_limit *l)
{
    char rng[48];
    snprintf(rng, sizeof(rng), "%g..%g", l->lo, l->hi);
    printf("  %-16s %-10s %s\n", rd_an_count_limit_key(l), rng, l->why);
}

static void describe(const rd_analysis_type *t)
{
    printf("%s\n  %s\n\nkeys (besides name, type, file, outputs, plots):\n ", t->name,
           t->doc ? t->doc : "");
    size_t col = 1;
    for (const char *const *k = t->keys; k && *k; k++) {
        if (col + strlen(*k) + 1 > 90) {
            printf("\n ");
            col = 1;
        }
        col += (size_t)printf(" %s", *k);
    }
    printf("%s\n\ncount keys (integers lo..hi; check refuses others):\n",
           t->keys && t->keys[0] ? "" : " (none)");
    bool any = false;
    for (const rd_an_count_limit *l = rd_an_count_limits(); l->name; l++)
        if (rd_an_count_limit_applies(l, t->name)) {
            limit_line(l);
            any = true;
        }
    if (!any)
        printf("  (none)\n");
}

/* The error for an unknown TYPE, with the closest name. */
static void unknown_type(const char *type)
{
    const char *sug = rd_suggest(type, rd_analysis_names());
    fprintf(stderr, "rotordyn: error: unknown analysis type '%s'%s%s%s\n", type,
            sug ? "; did you mean '" : "", sug ? sug : "", sug ? "'?" : "");
}

int rd_cmd_analyses(int argc, char **argv)
{
    if (argc < 2) {
        printf("analysis types (rotordyn analyses TYPE for details):\n");
        for (const rd_analysis_type *const *t = rd_analysis_types(); *t; t++)
            printf("  %-22s %.70s%s\n", (*t)->name, (*t)->doc ? (*t)->doc : "",
                   (*t)->doc && strlen((*t)->doc) > 70 ? "..." : "");
        printf("\ncount keys (integers lo..hi; check refuses others):\n");
        for (const rd_an_count_limit *l = rd_an_count_limits(); l->name; l++) {
            limit_line(l);
            printf("  %-16s %-10s (%s)\n", "", "", l->types);
        }
        return 0;
    }
    const rd_analysis_type *t = rd_analysis_find(argv[1]);
    if (!t) {
        unknown_type(argv[1]);
        return 2;
    }
    describe(t);
    return 0;
}
