/* study_table.h - the outputs of a study (an_study.c, docs/studies.md):
 *   FILE         one row per point, by index:
 *                point, each input [unit], status, each result [unit], message
 *                (values %.17g; a failed point has nan results and its error)
 *   FILE_stats   per numeric result over the ok points: n, mean, std (n - 1),
 *                min, p05, p25, p50, p75, p95, max (percentiles by linear
 *                interpolation between order statistics, Hyndman-Fan type 7)
 *   summary.json points_total, points_done, points_failed, and RESULT.mean,
 *                RESULT.std, RESULT.p05, RESULT.p50, RESULT.p95
 *   figures      plot kind `study`: per result, scatter against each input
 *                and a histogram */
#ifndef RD_STUDY_TABLE_H
#define RD_STUDY_TABLE_H

#include <stddef.h>

#include "analyses/analysis.h"
#include "analyses/points.h"

typedef struct rd_study_table {
    const rd_an_env *env;
    const rd_node *an; /* the study's entry (plots:) */
    const char *file;  /* the table's path */
    size_t n, npar;
    const char *const *par_names, *const *par_units; /* npar */
    const double *x;                                 /* n x npar inputs, SI */
    const rd_point_out *out;                         /* n */
} rd_study_table;

/* rd_study_percentile - the p-quantile (0 <= p <= 1) of the n sorted values v
 * (type 7: v[h] interpolated at h = (n - 1) p); NaN when n = 0. */
double rd_study_percentile(const double *v, size_t n, double p);

/* rd_study_write - write the table and the statistics, fill rep (results,
 * files, a warning when points failed) and draw the figures. RD_OK, RD_EIO
 * or RD_ENOMEM. */
int rd_study_write(const rd_study_table *t, rd_an_report *rep);

#endif
