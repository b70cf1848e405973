/* sun_fast.h - the SUNDIALS kernels the time marching spends its time in
 * (serial vector operations, band LU), compiled with the project's flags.
 *
 * Why: Debian's SUNDIALS 6.4.1 packages are built without optimisation
 * (their objects keep every local on the stack), so a band solve or a
 * weighted norm of 96 numbers costs several times what the same loop costs
 * at -O2. On the paper rotor (examples/paper/rotor_mrd.yaml, 96 unknowns,
 * half-bandwidth 15) perf put 79 % of a 0 A run inside libsundials_ida:
 * the band back-substitution 37 %, the weighted squared sum 15 %, the band
 * factorisation 7 % (docs/time-marching.md). These replacements perform the
 * same floating-point operations in the same order as the library's serial
 * vector and band kernels (v6.4.1), so results are bitwise identical
 * (tests/test_sun_fast.c); only the cost changes.
 *
 * The band LU is partial-pivoting Gaussian elimination in column (saxpy)
 * form with negated multipliers, the algorithm of LINPACK's dgbfa/dgbsl
 * (Dongarra, Bunch, Moler and Stewart, LINPACK Users' Guide, SIAM 1979),
 * on SUNDIALS band storage (which is LAPACK's: column j holds rows
 * j - smu .. j + ml).
 */
#ifndef RD_SUN_FAST_H
#define RD_SUN_FAST_H

#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

/* rd_nvec_fast_ops - replace the arithmetic operations of the serial vector
 * v (linear sum, scale, const, products, norms ...) by this file's
 * optimised ones with identical results. Vectors cloned from v afterwards
 * inherit them (N_VClone copies the operation table). Returns 0, or -1 when
 * v is not a serial vector (left unchanged). */
int rd_nvec_fast_ops(N_Vector v);

/* rd_band_fast_zero - make SUNMatZero(A) of the band matrix A the project's
 * memset; returns 0, or -1 when A is not a band matrix. */
int rd_band_fast_zero(SUNMatrix A);

/* rd_linsol_band_fast - a direct SUNLinearSolver for the band matrix A and
 * serial vectors like y: the same factorisation and solve as
 * SUNLinSol_Band, bitwise, at compiled speed. A must have a stored upper
 * bandwidth >= min(n - 1, mu + ml) (SUNBandMatrix makes it so). Returns the
 * solver (free with SUNLinSolFree) or NULL when A is not square band, y not
 * serial of A's size, or memory is short. */
SUNLinearSolver rd_linsol_band_fast(N_Vector y, SUNMatrix A, SUNContext ctx);

#endif
