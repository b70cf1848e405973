/* geometry.h - the drawable geometry of a model (`rotordyn draw`, the rotor
 * figure of every report): every block's shapes (block.h shapes hook) placed
 * on one axial axis.
 *
 * Axial positions: each shaft block (a block with port_position) numbers z
 * from its own first port; shafts that share a net are chained (the second
 * starts where the net is on the first), an unconnected shaft is placed after
 * the ones before it. A net between blocks that are not shafts (a bearing's
 * outer ring) takes the z of the rotor net it is connected to through them,
 * and a level: 0 on the rotor, k when k connecting blocks lie between it and
 * the rotor. Ground has level RD_GEOM_GROUND.
 */
#ifndef RD_MODEL_GEOMETRY_H
#define RD_MODEL_GEOMETRY_H

#include <stddef.h>

#include "model/model.h"

#define RD_GEOM_GROUND (-1)

typedef struct rd_geom_item {
    rd_shape_kind kind;
    const char *block;           /* the block's name (owned by the model) */
    double z0, z1;               /* axial extent [m]: a section's ends, a disc's faces; a symbol
                                    has z0 = z1 = the z of its node */
    double d_outer, d_inner;     /* [m]; NaN for symbols and discs given by their mass */
    double d_outer_b, d_inner_b; /* a section's diameters at z1 (tapered: not d_outer, d_inner) */
    int level, level_b;          /* levels of the shape's two nodes (RD_GEOM_GROUND = ground) */
} rd_geom_item;

typedef struct rd_geom_node {
    double z;          /* [m] */
    int index;         /* node number: rotor nodes by ascending z, from 0 */
    const char *label; /* the net's first port, "shaft.n3" (owned by the model) */
} rd_geom_node;

typedef struct rd_rotor_geom {
    rd_geom_item *item; /* sections first (ascending z), then the other shapes in block order */
    size_t nitem;
    rd_geom_node *node; /* the rotor's nodes (level 0 nets), ascending z */
    size_t nnode;
    size_t unplaced; /* shapes left out: their block reaches no net of known z */
} rd_rotor_geom;

/* rd_model_geometry - the geometry of m into *g (zeroed first; free with
 * rd_rotor_geom_free). Returns RD_OK, RD_ENOMEM, or a block's negative code
 * from its shapes hook. */
int rd_model_geometry(const rd_model *m, rd_rotor_geom *g);

/* rd_rotor_geom_free - release what rd_model_geometry allocated (g zeroed). */
void rd_rotor_geom_free(rd_rotor_geom *g);

#endif
