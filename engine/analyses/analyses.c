/* analyses.c - the static registry of analysis types (analysis.h), ngspice
 * style like the block types of blocks/registry.c. To add one: write
 * engine/analyses/an_<type>.c exporting `const rd_analysis_type
 * rd_analysis_<type>`, declare it below and list it in the table. The table's
 * order is the order of rd_analysis_names(), which did-you-mean suggestions
 * follow (netlist.c). */
#define _POSIX_C_SOURCE 200809L
#include <pthread.h>
#include <string.h>

#include "analyses/analysis.h"

extern const rd_analysis_type rd_analysis_transient;
extern const rd_analysis_type rd_analysis_modal;
extern const rd_analysis_type rd_analysis_unbalance_response;
extern const rd_analysis_type rd_analysis_spectrum;
extern const rd_analysis_type rd_analysis_poincare;
extern const rd_analysis_type rd_analysis_sweep;
extern const rd_analysis_type rd_analysis_runup;
extern const rd_analysis_type rd_analysis_current_schedule;
extern const rd_analysis_type rd_analysis_control_compare;
extern const rd_analysis_type rd_analysis_parameter_sweep;
extern const rd_analysis_type rd_analysis_mrd;
extern const rd_analysis_type rd_analysis_periodic;
extern const rd_analysis_type rd_analysis_study;
extern const rd_analysis_type rd_analysis_continuation;
extern const rd_analysis_type rd_analysis_stability_map;
extern const rd_analysis_type rd_analysis_static;
extern const rd_analysis_type rd_analysis_frequency_response;
extern const rd_analysis_type rd_analysis_critical_speed_map;
extern const rd_analysis_type rd_analysis_stability_level1;

static const rd_analysis_type *const table[] = {
    &rd_analysis_transient,
    &rd_analysis_modal,
    &rd_analysis_unbalance_response,
    &rd_analysis_spectrum,
    &rd_analysis_poincare,
    &rd_analysis_sweep,
    &rd_analysis_runup,
    &rd_analysis_current_schedule,
    &rd_analysis_control_compare,
    &rd_analysis_parameter_sweep,
    &rd_analysis_mrd,
    &rd_analysis_periodic,
    &rd_analysis_study,
    &rd_analysis_continuation,
    &rd_analysis_stability_map,
    &rd_analysis_static,
    &rd_analysis_frequency_response,
    &rd_analysis_critical_speed_map,
    &rd_analysis_stability_level1,
    NULL /* sentinel: keep last */
};

#define NTYPES (sizeof(table) / sizeof(table[0]) - 1)

/* The names of the table, filled once (the names live in the descriptors of
 * other files, so they cannot be a constant initializer here). */
static const char *names[NTYPES + 1];
static pthread_once_t names_once = PTHREAD_ONCE_INIT;

static void names_fill(void)
{
    for (size_t i = 0; i < NTYPES; i++)
        names[i] = table[i]->name;
    names[NTYPES] = NULL;
}

const rd_analysis_type *const *rd_analysis_types(void)
{
    return table;
}

const rd_analysis_type *rd_analysis_find(const char *name)
{
    for (size_t i = 0; name && table[i]; i++)
        if (strcmp(table[i]->name, name) == 0)
            return table[i];
    return NULL;
}

const char *const *rd_analysis_names(void)
{
    pthread_once(&names_once, names_fill);
    return names;
}
