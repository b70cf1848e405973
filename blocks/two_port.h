/* two_port.h - the stamp shared by the linear two-port blocks (spring.linear,
 * damper.linear, spring.squirrel_cage): a 2x2 stiffness k and damping c
 * between ring2 ports a (local DOFs 0, 1) and b (2, 3). Internal to blocks/. */
#ifndef RD_TWO_PORT_H
#define RD_TWO_PORT_H

#include <stddef.h>

/* rd__two_port_residual - r_a = k (q_a - q_b) + c (v_a - v_b), r_b = -r_a
 * (engine/netlist/block.h: r = -(force on the port)). k or c (row-major 2x2) may be
 * NULL for none. */
static inline void rd__two_port_residual(const double *k, const double *c, const double *q,
                                         const double *v, double *r)
{
    const double d[2] = {q[0] - q[2], q[1] - q[3]};
    const double dd[2] = {v[0] - v[2], v[1] - v[3]};
    for (int i = 0; i < 2; i++) {
        double f = 0.0;
        if (k)
            f += k[2 * i] * d[0] + k[2 * i + 1] * d[1];
        if (c)
            f += c[2 * i] * dd[0] + c[2 * i + 1] * dd[1];
        r[i] = f;
        r[2 + i] = -f;
    }
}

/* rd__two_port_stamp - J = [m -m; -m m] (4x4 row-major) for a 2x2 m: dr/dq of
 * k or dr/dv of c. */
static inline void rd__two_port_stamp(const double *m, double *J)
{
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            const double mij = m[2 * i + j];
            J[i * 4 + j] = J[(2 + i) * 4 + 2 + j] = mij;
            J[i * 4 + 2 + j] = J[(2 + i) * 4 + j] = -mij;
        }
}

#endif
