/* materials.c - the built-in shaft materials (materials.h; docs/shaft.md §1).
 *
 * The values are the ones their sources state; a source that gives both G and
 * nu for a metal whose isotropic relation G = E/(2(1+nu)) does not hold to
 * its rounding is entered with the pair it lists first (noted per entry).
 */
#include "models/materials.h"

#include <string.h>

static const rd_material lib[] = {
    /* ROSS (petrobras/ross, ross/materials.py, the `steel` of its examples and
     * tests): E = 211 GPa, G_s = 81.2 GPa, rho = 7810 kg/m^3 (nu = 0.2993). */
    {"steel", 211e9, 81.2e9, 0.0, 7810.0, "ROSS steel (ross/materials.py): E 211 GPa, G 81.2 GPa"},
    /* AISI 304 annealed, ASM Aerospace Specification Metals / MatWeb data
     * sheet: E = 193 GPa, nu = 0.29, rho = 8000 kg/m^3 (its G = 86 GPa does
     * not satisfy the isotropic relation with E and nu; E and nu are used). */
    {"stainless_304", 193e9, 0.0, 0.29, 8000.0, "AISI 304, ASM/MatWeb: E 193 GPa, nu 0.29"},
    /* Aluminium 6061-T6, ASM Aerospace Specification Metals / MatWeb data
     * sheet: E = 68.9 GPa, G = 26 GPa, rho = 2700 kg/m^3 (nu = 0.325; the
     * sheet lists 0.33). */
    {"aluminium_6061", 68.9e9, 26e9, 0.0, 2700.0, "Al 6061-T6, ASM/MatWeb: E 68.9 GPa, G 26 GPa"},
    /* Ti-6Al-4V (grade 5, annealed), ASM Aerospace Specification Metals /
     * MatWeb data sheet: E = 113.8 GPa, G = 44 GPa, rho = 4430 kg/m^3
     * (nu = 0.293; the sheet lists 0.342, not isotropic with E and G). */
    {"titanium_6al4v", 113.8e9, 44e9, 0.0, 4430.0, "Ti-6Al-4V, ASM/MatWeb: E 113.8 GPa, G 44 GPa"},
};

const rd_material *rd_material_builtin_at(size_t i)
{
    return i < sizeof lib / sizeof lib[0] ? &lib[i] : NULL;
}

const rd_material *rd_material_builtin(const char *name)
{
    for (size_t i = 0; name && i < sizeof lib / sizeof lib[0]; i++)
        if (strcmp(lib[i].name, name) == 0)
            return &lib[i];
    return NULL;
}

double rd_material_shear_modulus(const rd_material *m)
{
    return m->G > 0.0 ? m->G : m->E / (2.0 * (1.0 + m->poisson));
}
