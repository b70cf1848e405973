/* fluid_file.h - MR fluid files (netlist-schema §6): read, write, inline laws.
 *
 * A fluid file states its units (field_unit, stress_unit); coefficients are
 * kept as written and rd_yield_stress_eval converts. Written by `rotordyn
 * fit`, read by the mrd.squeeze_film block (`fluid: {file: PATH}` or inline
 * `fluid: {yield_stress: {...}}`).
 */
#ifndef RD_FLUID_FILE_H
#define RD_FLUID_FILE_H

#include "base/diag.h"
#include "models/mr_fluid.h"
#include "io/node.h"

/* rd_fluid_default - the seed paper's fluid: bilinear, eta = 0.3 Pa s,
 * alpha = 500, SG-MRF2035 rational law variant R with clip on. */
rd_mr_fluid rd_fluid_default(void);

/* rd_fluid_parse_yield - parse a `yield_stress:` mapping into y. Keys absent
 * from the map keep the values already in y (so `{clip: false}` alone keeps
 * the default coefficients); a `law:` different from y's resets the law's
 * coefficients to required. Errors located at the nodes. RD_OK or RD_EINVAL. */
int rd_fluid_parse_yield(const rd_node *map, rd_yield_stress *y, rd_diag *d);

/* rd_fluid_parse - parse a whole fluid document (root map with `fluid: 1`)
 * into f; name/source (may be NULL) receive malloc'ed copies. */
int rd_fluid_parse(const rd_node *root, rd_mr_fluid *f, char **name, char **source, rd_diag *d);

/* rd_fluid_load - rd_yaml_load_file + rd_fluid_parse. */
int rd_fluid_load(const char *path, rd_mr_fluid *f, char **name, char **source, rd_diag *d);

/* rd_fluid_write - write f as a fluid file, atomically (temporary + rename).
 * Coefficients in kA/m and kPa for the rational/saturating/power laws.
 * Returns RD_OK or RD_EIO (the reason to sink, which may be NULL). */
int rd_fluid_write(const char *path, const rd_mr_fluid *f, const char *name, const char *source,
                   const rd_sink *sink);

#endif
