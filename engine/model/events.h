/* events.h - the discrete events of a model's blocks (netlist-schema §9,
 * events; block.h: event_nroots ... event_reset), private to engine/model.
 *
 * The root functions of every block with event_nroots > 0 are concatenated
 * in block order; the time events are the blocks' event_time. rotor_sim
 * presents them to the IDA driver (dae.h: roots, event, next_event), which
 * stops exactly at each and re-initialises IDA when a discrete state changed.
 */
#ifndef RD_EVENTS_H
#define RD_EVENTS_H

#include <stdbool.h>
#include <stddef.h>

#include "model/model.h"

/* rd_model_event_nroots - the number of root functions of m's blocks. */
int rd_model_event_nroots(const rd_model *m);

/* rd_model_event_roots - those root functions g (rd_model_event_nroots
 * values) at the state y, yp (2N each) at c: 0, or a block's error code. */
int rd_model_event_roots(rd_model *m, const rd_ctx *c, const double *y, const double *yp,
                         double *g);

/* rd_model_event_next - the earliest pending time event [s] of m's blocks,
 * INFINITY when none. */
double rd_model_event_next(const rd_model *m);

/* rd_model_event_apply - at an event at c: found (rd_model_event_nroots
 * flags, +1 rising, -1 falling, 0 none) at a root, NULL at a time event (every
 * block whose event_time is c->t or earlier). Returns the number of blocks
 * whose discrete state changed. */
int rd_model_event_apply(rd_model *m, const rd_ctx *c, const int *found);

/* rd_model_events_reset - every block's discrete state for a run from t0 [s]. */
void rd_model_events_reset(rd_model *m, double t0);

#endif
