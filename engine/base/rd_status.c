#include "base/rd_status.h"

const char *rd_strerror(int code)
{
    switch (code) {
    case RD_OK: return "success";
    case RD_ENOMEM: return "out of memory";
    case RD_EINVAL: return "invalid input";
    case RD_EIO: return "input/output error";
    case RD_ESOLVER: return "solver failure";
    case RD_ERANGE: return "value out of range";
    case RD_EUNSUP: return "not supported";
    case RD_EINTR: return "interrupted";
    default: return "unknown error";
    }
}
