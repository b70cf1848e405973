/* wiring.h - the `signals:` wires of a model (netlist-schema §9, signals), private to
 * engine/model.
 *
 * A wire carries the value of one model output (a DOF, a block force or extra
 * signal, or the reserved time, speed, phase) into one signal input of a
 * block. Before each evaluation the engine fills every wired input in an
 * order where a block's inputs are set before any output of it that depends
 * on them directly is read (a topological order; a cycle of such direct
 * feedthrough is an algebraic loop and is refused). The Jacobian gets the
 * chain rule dr_B/du * du/d(q, v, a): u's gradient over the DOFs it may depend
 * on (dep) is the source block's own tangent row, plus, through its inputs,
 * the gradients of the wires that feed it.
 */
#ifndef RD_WIRING_H
#define RD_WIRING_H

#include "model/model.h"
#include "model/signals.h"

typedef struct rd_wire {
    int block;         /* the block whose input it drives */
    size_t input;      /* index into that block's inputs */
    rd_signal src;     /* the source */
    const rd_node *at; /* the destination as written (for messages) */
    size_t *dep;       /* global DOFs the value may depend on, sorted */
    size_t ndep;
    double *grad;          /* 3 ndep: du/dq, du/dv, du/da at dep */
    size_t *pos_q, *pos_v; /* [ndof of block * ndep]: CSC positions (trash = nnz) */
} rd_wire;

/* rd__wires_resolve - sources of m->nl's wires against the built model,
 * dependency sets, evaluation order; errors (unknown source with a did-you-mean,
 * unwired input without default, algebraic loop naming its blocks) into d at
 * their positions. Call after the DOFs are numbered. RD_OK, RD_EINVAL, RD_ENOMEM. */
int rd__wires_resolve(rd_model *m, rd_diag *d);

/* rd__wires_free - release m's wires. */
void rd__wires_free(rd_model *m);

/* rd__wires_fill - every wired input from global q, v, a (N + 1 each, slot N
 * = ground) at c. 0 or a block's error code. */
int rd__wires_fill(rd_model *m, const rd_ctx *c, const double *q, const double *v, const double *a);

/* rd__wires_jacobian - add the wires' chain-rule terms (dr/du du/dy + cj
 * dr/du du/dy') to m->jval at the state in m->qbuf, vbuf, abuf. */
int rd__wires_jacobian(rd_model *m, const rd_ctx *c, double cj);

/* rd__wires_linearise - add them to dense N x N K, C, M (row-major). */
int rd__wires_linearise(rd_model *m, const rd_ctx *c, double *K, double *C, double *M);

#endif
