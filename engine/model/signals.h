/* signals.h - named outputs of a model (netlist-schema §8).
 *
 * `BLOCK.PORT.DOF` (x, y, tx, ty, vx, vy, vtx, vty), `BLOCK.x`/`BLOCK.y`
 * (the block's first port), `BLOCK.fx`/`BLOCK.fy` (force the block exerts on
 * its first port, i.e. minus its residual there), and each block type's extra
 * signals (rd_block_type.signals).
 */
#ifndef RD_SIGNALS_H
#define RD_SIGNALS_H

#include <stddef.h>

#include "model/model.h"

/* RD_SIG_TIME, SPEED, PHASE: the reserved sources of `signals:` wires
 * (netlist-schema §9, signals): t [s], omega [rad/s], phi mod 2 pi [rad]. */
typedef enum {
    RD_SIG_Q,
    RD_SIG_V,
    RD_SIG_FORCE,
    RD_SIG_EXTRA,
    RD_SIG_TIME,
    RD_SIG_SPEED,
    RD_SIG_PHASE
} rd_signal_kind;

typedef struct rd_signal {
    rd_signal_kind kind;
    int block;     /* block index (FORCE, EXTRA; also the owner of Q/V) */
    size_t dof;    /* global DOF (Q, V; ndof = ground: value 0) */
    size_t local;  /* local DOF (FORCE) or extra index (EXTRA) */
    char name[96]; /* as written */
    char unit[24]; /* SI unit for headers */
} rd_signal;

/* rd_signal_parse - resolve text against the model. RD_OK, or RD_EINVAL with
 * an error naming what was expected (with a "did you mean") added to d at
 * *at, where the text was written (d NULL: no message). */
int rd_signal_parse(const rd_model *m, const char *text, rd_signal *s, rd_diag *d,
                    const rd_diag_at *at);

/* rd_signals_eval - values of n signals at a state (y, yp interleaved 2N).
 * Each block is evaluated at most once. Returns 0 or a block's error code. */
int rd_signals_eval(rd_model *m, const rd_signal *s, size_t n, const rd_ctx *c, const double *y,
                    const double *yp, double *out);

/* rd_model_set_state - split interleaved y, yp into m->qbuf, vbuf, abuf. */
void rd_model_set_state(rd_model *m, const double *y, const double *yp);

#endif
