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

int rd_dense_lstsq(size_t n, double *A, double *b, double rcond, size_t *rank)
{
    if (n == 0)
        return RD_EINVAL;
    double *sv = malloc(n * sizeof(*sv));
    if (!sv)
        return RD_ENOMEM;
    lapack_int nn = (lapack_int)n, r = 0;
    lapack_int info = LAPACKE_dgelsd(LAPACK_ROW_MAJOR, nn, nn, 1, A, nn, b, 1, sv, rcond, &r);
    free(sv);
    if (rank)
        *rank = info == 0 ? (size_t)r : 0;
    return info == 0 ? RD_OK : info > 0 ? RD_ERANGE : RD_EINVAL;
}

int rd_dense_eig(size_t n, double *A, double *re, double *im)
{
    if (n == 0)
        return RD_EINVAL;
    lapack_int nn = (lapack_int)n;
    lapack_int info =
        LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', nn, A, nn, re, im, NULL, 1, NULL, 1);
    if (info == 0)
        return RD_OK;
    return info > 0 ? RD_ERANGE : info == LAPACK_WORK_MEMORY_ERROR ? RD_ENOMEM : RD_EINVAL;
}
