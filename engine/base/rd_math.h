/* rd_math.h - constants that strict C11 <math.h> does not define. */
#ifndef RD_MATH_H
#define RD_MATH_H

#include <math.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#endif
