/* materials.h - the built-in library of shaft materials (docs/shaft.md §1).
 *
 * Pure data. Each entry gives Young's modulus and the density, and either the
 * shear modulus G (then Poisson's ratio follows as nu = E/(2G) - 1) or
 * Poisson's ratio (then G = E/(2(1+nu))), as its source gives them.
 */
#ifndef RD_MATERIALS_H
#define RD_MATERIALS_H

#include <stddef.h>

typedef struct rd_material {
    const char *name;   /* "steel" */
    double E;           /* Young's modulus [Pa] > 0 */
    double G;           /* shear modulus [Pa] > 0, or 0 when poisson is given instead */
    double poisson;     /* Poisson's ratio, used when G is 0 */
    double rho;         /* density [kg/m^3] >= 0 */
    const char *source; /* where the values come from (one line) */
} rd_material;

/* rd_material_builtin - the built-in material named name, or NULL. The
 * entries are static (never freed). */
const rd_material *rd_material_builtin(const char *name);

/* rd_material_builtin_at - the i-th built-in material (i from 0), NULL past
 * the last; for listings and "did you mean". */
const rd_material *rd_material_builtin_at(size_t i);

/* rd_material_shear_modulus - G [Pa] of m: m->G when given, else
 * E / (2 (1 + poisson)). */
double rd_material_shear_modulus(const rd_material *m);

#endif
