/* fuzz_fluid.c - libFuzzer harness: the bytes as a fluid file (YAML from
 * memory, then rd_fluid_parse: laws, B-H curve, yield-stress tables). */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include "io/node.h"
#include "netlist/fluid_file.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    rd_diag d;
    rd_diag_init(&d);
    rd_node *root = rd_yaml_load_string("fluid.yaml", (const char *)data, size, &d);
    if (root) {
        rd_mr_fluid f;
        char *name = NULL, *source = NULL;
        rd_fluid_parse(root, &f, &name, &source, &d);
        free(name);
        free(source);
        rd_node_free(&root);
    }
    rd_diag_free(&d);
    return 0;
}
