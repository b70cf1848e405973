/* linalg.h - small dense linear algebra for the layers above solvers/, so that
 * LAPACKE stays a dependency of this layer alone (docs/architecture.md). */
#ifndef RD_LINALG_H
#define RD_LINALG_H

#include <stddef.h>

/* rd_dense_solve - solve A x = b for a dense row-major n x n matrix A by LU
 * with partial pivoting (LAPACK dgesv). A is overwritten by its factors, b
 * (n values) by the solution x. Returns RD_OK, RD_ERANGE when A is exactly
 * singular (a zero pivot), RD_EINVAL for n == 0, or RD_ENOMEM. */
int rd_dense_solve(size_t n, double *A, double *b);

#endif
