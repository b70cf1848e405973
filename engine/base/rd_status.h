/* rd_status.h - error codes shared by every rotordyn module.
 *
 * Actions return RD_OK (0) or a negative RD_E* code (kernel style); predicates
 * return bool. rd_strerror() gives a one-line English meaning.
 */
#ifndef RD_STATUS_H
#define RD_STATUS_H

enum {
    RD_OK = 0,
    RD_ENOMEM = -1,  /* allocation failed */
    RD_EINVAL = -2,  /* bad input (netlist, data, option): exit code 2 */
    RD_EIO = -3,     /* file could not be read or written */
    RD_ESOLVER = -4, /* the integrator or a nonlinear solve failed: exit code 1 */
    RD_ERANGE = -5,  /* a value left its physical range during a run */
    RD_EUNSUP = -6,  /* valid input that this build does not support */
    RD_EINTR = -7    /* stopped by the user (SIGINT); partial results kept */
};

/* rd_strerror - static English text for an RD_* code; never NULL. */
const char *rd_strerror(int code);

#endif
