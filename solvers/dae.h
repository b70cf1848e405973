/* dae.h - an implicit differential-algebraic system F(t, y, y') = 0 as the
 * IDA driver (ida_driver.h) sees it: sizes, callbacks and a user pointer, in
 * the manner of SUNDIALS' IDAResFn / IDALsJacFn / IDARootFn.
 *
 * The driver knows nothing of what the unknowns mean: whoever presents a
 * system as an rd_dae (engine/model/rotor_sim.c for a rotor model) fills this
 * table, keeps every array it points to alive while a simulation uses it, and
 * answers the callbacks through its own user pointer.
 *
 * Return convention of the residual, Jacobian and root callbacks (IDA's):
 * 0 success; > 0 a recoverable failure (IDA retries with a smaller step, e.g.
 * a non-finite value); < 0 fatal (the run stops).
 */
#ifndef RD_DAE_H
#define RD_DAE_H

#include <stddef.h>

/* F (n values) at time t [s] from y and y' (n each). Must not keep the
 * pointers. 0 / > 0 recoverable / < 0 fatal. */
typedef int (*rd_dae_residual_fn)(void *user, double t, const double *y, const double *yp,
                                  double *F);

/* The iteration matrix dF/dy + cj dF/dy' at (t, y, y') as the nnz values of
 * the fixed CSC pattern (colptr, rowind) of the rd_dae, in pattern order;
 * cj [1/s] is IDA's scalar of the BDF formula. 0 / > 0 / < 0 as above. */
typedef int (*rd_dae_jacobian_fn)(void *user, double t, double cj, const double *y,
                                  const double *yp, double *values);

/* The nroots root functions g (nroots values) at (t, y, y'). IDA locates the
 * times where a g_i crosses 0 in the direction root_dir[i]. 0 / < 0 fatal. */
typedef int (*rd_dae_root_fn)(void *user, double t, const double *y, const double *yp, double *g);

/* After a failed integration: a short English sentence naming the culprit
 * (e.g. the part of the system that returned a non-finite residual, and when)
 * into buf (len bytes, NUL-terminated), or "" when there is nothing to add.
 * The driver appends it to its own message after "; ". */
typedef void (*rd_dae_describe_fn)(void *user, char *buf, size_t len);

/* At an event: found holds the nroots flags of the roots found at t (+1 the
 * function rose through 0, -1 fell, 0 did not cross; IDAGetRootInfo's), or
 * is NULL at the time next_event gave. The DAE updates its discrete state and
 * returns a combination of the RD_DAE_EVENT_* bits, or < 0 (fatal). */
typedef int (*rd_dae_event_fn)(void *user, double t, const double *y, const double *yp,
                               const int *found);

/* The time [s] of the next time event after the present state, INFINITY when none. */
typedef double (*rd_dae_next_event_fn)(void *user);

#define RD_DAE_EVENT_REINIT 1 /* the system changed at t: the driver re-initialises IDA there */
#define RD_DAE_EVENT_REPORT 2 /* a root the run's on_root callback is to see */

typedef struct rd_dae {
    size_t n;                    /* unknowns, >= 1 */
    void *user;                  /* passed to every callback; not owned */
    rd_dae_residual_fn residual; /* required */
    rd_dae_jacobian_fn jacobian; /* required */
    /* Fixed sparsity pattern of the iteration matrix, compressed sparse
     * columns: the rows of column j are rowind[colptr[j] .. colptr[j+1]). */
    const size_t *colptr; /* n + 1 */
    const size_t *rowind; /* nnz, each < n */
    size_t nnz;
    size_t bandwidth;   /* half-bandwidth max |row - col| of the pattern (band solver) */
    const double *id;   /* n: 1.0 differential unknown, 0.0 algebraic (IDASetId) */
    const double *atol; /* n absolute tolerances, in the unit of each unknown */
    /* Optional root functions (nroots = 0: none; roots may then be NULL). */
    int nroots;
    const int *root_dir;  /* nroots: +1 rising, -1 falling, 0 either; NULL = 0 for all */
    rd_dae_root_fn roots; /* required when nroots > 0 */
    rd_dae_describe_fn describe_failure; /* may be NULL */
    /* Optional discrete events (ida_driver.h, rd_sim_run): NULL event = every
     * root is reported to on_root and nothing is re-initialised; NULL
     * next_event = no time events. */
    rd_dae_event_fn event;
    rd_dae_next_event_fn next_event;
} rd_dae;

#endif
