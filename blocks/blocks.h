/* blocks.h - the built-in block types (one file each in blocks/).
 *
 * Besides the type declarations this header gives static-initializer forms of
 * the dimensions of engine/base/units.h: RD_DIM2() is a compound literal, which ISO
 * C (-Wpedantic) does not accept in the static rd_param_spec tables, so a
 * table writes RD_DIMI_STIFFNESS where code writes RD_STIFFNESS.
 * tests/test_blocks.c checks that every pair is the same dimension.
 */
#ifndef RD_BLOCKS_H
#define RD_BLOCKS_H

#include "netlist/block.h"

#define RD_DIMI(m2, kg2, s2, A2)                                                                   \
    {                                                                                              \
        (m2), (kg2), (s2), (A2)                                                                    \
    }
#define RD_DIMI_DIMLESS RD_DIMI(0, 0, 0, 0)
#define RD_DIMI_LENGTH RD_DIMI(2, 0, 0, 0)
#define RD_DIMI_MASS RD_DIMI(0, 2, 0, 0)
#define RD_DIMI_TIME RD_DIMI(0, 0, 2, 0)
#define RD_DIMI_CURRENT RD_DIMI(0, 0, 0, 2)
#define RD_DIMI_ANGLE RD_DIMI_DIMLESS
#define RD_DIMI_ANG_SPEED RD_DIMI(0, 0, -2, 0)
#define RD_DIMI_ANG_ACCEL RD_DIMI(0, 0, -4, 0)
#define RD_DIMI_VELOCITY RD_DIMI(2, 0, -2, 0)
#define RD_DIMI_ACCEL RD_DIMI(2, 0, -4, 0)
#define RD_DIMI_FORCE RD_DIMI(2, 2, -4, 0)
#define RD_DIMI_STIFFNESS RD_DIMI(0, 2, -4, 0)
#define RD_DIMI_DAMPING RD_DIMI(0, 2, -2, 0)
#define RD_DIMI_PRESSURE RD_DIMI(-2, 2, -4, 0)
#define RD_DIMI_DENSITY RD_DIMI(-6, 2, 0, 0)
#define RD_DIMI_VISCOSITY RD_DIMI(-2, 2, -2, 0)
#define RD_DIMI_HERTZ_K RD_DIMI(-1, 2, -4, 0)
#define RD_DIMI_INERTIA RD_DIMI(4, 2, 0, 0)
#define RD_DIMI_FIELD RD_DIMI(-2, 0, 0, 2)
#define RD_DIMI_FLUX RD_DIMI(0, 2, -4, -2)
#define RD_DIMI_SHEAR_RATE RD_DIMI(0, 0, -2, 0)

/* rd_blocks_builtin - the NULL-ended table of the built-in block types, for
 * rd_netlist_load and `rotordyn blocks` (static; never NULL). */
const rd_block_type *const *rd_blocks_builtin(void);

/* Mechanical types. */
extern const rd_block_type rd_block_shaft_timoshenko;
extern const rd_block_type rd_block_disc_rigid;
extern const rd_block_type rd_block_mass_point2;
extern const rd_block_type rd_block_spring_linear;
extern const rd_block_type rd_block_spring_squirrel_cage;
extern const rd_block_type rd_block_damper_linear;
extern const rd_block_type rd_block_unbalance;
extern const rd_block_type rd_block_bearing_ball;
/* MR squeeze-film damper. */
extern const rd_block_type rd_block_mrd_squeeze_film;

#endif
