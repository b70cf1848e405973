/* linalg.c - small dense linear algebra (linalg.h). */
#include "solvers/linalg.h"

#include <lapacke.h>
#include <stdlib.h>

#include "base/rd_status.h"

int rd_dense_solve(size_t n, double *A, double *b)
{
    if (n == 0)
        return RD_EINVAL;
    lapack_int *piv = malloc(n * sizeof(*piv));
    if (!piv)
        return RD_ENOMEM;
    lapack_int nn = (lapack_int)n;
    lapack_int info = LAPACKE_dgesv(LAPACK_ROW_MAJOR, nn, 1, A, nn, piv, b, 1);
    free(piv);
    return info == 0 ? RD_OK : info > 0 ? RD_ERANGE : RD_EINVAL;
}
