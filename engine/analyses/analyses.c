/* analyses.c - the static registry of analysis types (analysis.h). To add
 * one: write engine/an_<type>.c exporting `const rd_analysis_type
 * rd_analysis_<type>`, declare it below and list it in the table. */
#include <string.h>

#include "analyses/analysis.h"

extern const rd_analysis_type rd_analysis_transient;
extern const rd_analysis_type rd_analysis_modal;
extern const rd_analysis_type rd_analysis_unbalance_response;
extern const rd_analysis_type rd_analysis_mrd;
extern const rd_analysis_type rd_analysis_spectrum;
extern const rd_analysis_type rd_analysis_poincare;
extern const rd_analysis_type rd_analysis_sweep;
extern const rd_analysis_type rd_analysis_runup;
extern const rd_analysis_type rd_analysis_parameter_sweep;

static const rd_analysis_type *const table[] = {
    &rd_analysis_transient,
    &rd_analysis_modal,
    &rd_analysis_unbalance_response,
    &rd_analysis_mrd,
    &rd_analysis_spectrum,
    &rd_analysis_poincare,
    &rd_analysis_sweep,
    &rd_analysis_runup,
    &rd_analysis_parameter_sweep,
    NULL,
};

static const char *const names[] = {
    "transient", "modal", "unbalance_response", "spectrum", "poincare",
    "sweep",     "runup", "parameter_sweep",    "mrd",      NULL};

const rd_analysis_type *rd_analysis_find(const char *name)
{
    for (size_t i = 0; table[i]; i++)
        if (strcmp(table[i]->name, name) == 0)
            return table[i];
    return NULL;
}

const char *const *rd_analysis_names(void)
{
    return names;
}
