/* rd_test_block.h - blocks built by hand for block-level tests: a block of a
 * type with its parameter defaults written as rd_params_apply would, without a
 * netlist; parameters set by name; ports and setup(); the finite-difference
 * check of a block's analytic Jacobian. Test code only: failures abort the
 * running Check test. */
#ifndef RD_TEST_BLOCK_H
#define RD_TEST_BLOCK_H

#include <stddef.h>
#include <stdint.h>

#include "netlist/block.h"

/* rd_test_block_nparams - the number of parameters in t's spec table. */
size_t rd_test_block_nparams(const rd_block_type *t);

/* rd_test_block_new - a block of type t named "test" with every defaulted
 * parameter at its default. Free with rd_test_block_free. */
rd_block *rd_test_block_new(const rd_block_type *t);

/* rd_test_block_set - set parameter `name` (SI value v; an int parameter takes
 * (int)v) and mark it given; aborts the test when t has no such parameter. */
void rd_test_block_set(rd_block *b, const char *name, double v);

/* rd_test_block_finish - ports from the type's spec, setup() without a params
 * node, and ndof. Returns setup's code (RD_OK or a negative RD_E* code). */
int rd_test_block_finish(rd_block *b);

/* rd_test_block_free - destroy(), ports, instance and the block itself. */
void rd_test_block_free(rd_block *b);

/* rd_test_check_jacobian - the block's analytic dr/dq, dr/dv, dr/da at (q, v, a)
 * against central differences of its residual (step 1e-6 max(|x_j|, scale));
 * with a pattern(), entries outside it must be exactly zero. Aborts on a
 * mismatch, naming the entry. */
void rd_test_check_jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                            const double *a, double scale);

/* rd_test_random_ctx - a context with time, speed, spin acceleration, angle and
 * gravity drawn from *seed (rd_test_urand), for Jacobian checks. */
rd_ctx rd_test_random_ctx(uint64_t *seed);

#endif
