/* api_impl.h - what the files of the embedding API share (rd_api.h). */
#ifndef RD_API_IMPL_H
#define RD_API_IMPL_H

#include "analyses/analysis.h"
#include "io/csv.h"
#include "api/rd_api.h"
#include "model/model.h"
#include "model/signals.h"
#include "netlist/netlist.h"

typedef struct api_setting {
    char *target, *value;
} api_setting;

struct rd_api_model {
    rd_diag d;        /* the diagnostics of the last call */
    rd_model *model;  /* NULL until a load succeeds; owns its netlist */
    api_setting *set; /* rd_api_set, in call order */
    size_t nset, capset;
    rd_override *ov; /* nset views of set for the loaders */
    rd_signal *sig;  /* every signal of model (rd_api_signal) */
    size_t nsig;
};

typedef struct api_table {
    char *name;
    size_t nrows, ncols;
    char **cols, **units;
    double **data; /* ncols arrays of nrows */
    bool *numeric; /* ncols */
    rd_csv csv;    /* the parsed file, for the cells' text */
} api_table;

typedef struct api_file {
    char *path, *text;
    size_t len;
} api_file;

struct rd_api_result {
    rd_an_report rep;
    char *json;
    api_file *files;
    size_t nfiles, capfiles;
    api_table *tables;
    size_t ntables;
};

/* api_sink - a sink that appends every message to m->d. */
rd_sink api_sink(rd_api_model *m);

/* api_reset_diag - empty m->d for a new call. */
void api_reset_diag(rd_api_model *m);

/* api_result_new - an empty result with its report initialised for name and
 * type; NULL when out of memory. */
rd_api_result *api_result_new(const char *name, const char *type);

/* api_result_capture - the rd_capture callback: keeps a copy of an output
 * file in the result (ctx). */
void api_result_capture(void *ctx, const char *path, const char *text, size_t len);

/* api_result_finish - the JSON entry and the tables from the report and the
 * captured files. RD_OK or RD_ENOMEM. */
int api_result_finish(rd_api_result *r);

#endif
