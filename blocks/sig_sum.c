/* sig_sum.c - `sum`: out = ka a + kb b + kc c (netlist-schema §9, signal blocks). */
#include <stddef.h>

#include "netlist/block.h"
#include "blocks/blocks.h"

typedef struct sig_sum {
    double k[3];
} sig_sum;

static const rd_param_spec params[] = {
    RD_PARAM_REAL_SPEC(.name = "ka", .unit = "", .offset = offsetof(sig_sum, k[0]), .def = 1.0,
                       .doc = "weight of a [1]"),
    RD_PARAM_REAL_SPEC(.name = "kb", .unit = "", .offset = offsetof(sig_sum, k[1]), .def = 1.0,
                       .doc = "weight of b [1]"),
    RD_PARAM_REAL_SPEC(.name = "kc", .unit = "", .offset = offsetof(sig_sum, k[2]), .def = 1.0,
                       .doc = "weight of c [1]"),
    {NULL}};

static const rd_signal_spec signals[] = {{"out", "1", "ka a + kb b + kc c"}, {NULL}};

static const rd_input_spec inputs[] = {{.name = "a", .unit = "1", .doc = "first term [0]"},
                                       {.name = "b", .unit = "1", .doc = "second term [0]"},
                                       {.name = "c", .unit = "1", .doc = "third term [0]"},
                                       {NULL}};

static int residual(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *r)
{
    (void)b, (void)c, (void)q, (void)v, (void)a, (void)r;
    return 0;
}

static int output(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                  const double *a, double *out)
{
    const sig_sum *s = b->inst;
    (void)c, (void)q, (void)v, (void)a;
    out[0] = 0;
    for (size_t j = 0; j < 3; j++)
        out[0] += s->k[j] * rd_block_in(b, j, 0.0);
    return 0;
}

static int output_jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                           const double *a, double *Dq, double *Dv, double *Da, double *Du)
{
    const sig_sum *s = b->inst;
    (void)c, (void)q, (void)v, (void)a, (void)Dq, (void)Dv, (void)Da;
    for (size_t j = 0; j < 3; j++)
        Du[j] = s->k[j];
    return 0;
}

const rd_block_type rd_block_sig_sum = {
    .abi = RD_BLOCK_ABI,
    .name = "sum",
    .doc = "Weighted sum of up to three signals: out = ka a + kb b + kc c (unwired terms are 0; "
           "direct feedthrough).",
    .params = params,
    .ports = (const rd_port_spec[]){{NULL}},
    .signals = signals,
    .inst_size = sizeof(sig_sum),
    .residual = residual,
    .output = output,
    .inputs = inputs,
    .output_jacobian = output_jacobian,
};
