/* fuzz_netlist.c - libFuzzer harness: the bytes as a netlist, through the
 * whole `rotordyn check` path (rd_run with check_only: YAML, netlist,
 * blocks, model build, every analysis's parse). Any crash, sanitizer report,
 * leak or hang is a defect; bad input must only give diagnostics. */
#include <stddef.h>
#include <stdint.h>

#include "analyses/analysis.h"
#include "blocks/blocks.h"
#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    rd_run_opts o = {.netlist_path = rd_fuzz_file("netlist.yaml", data, size),
                     .types = rd_blocks_builtin(),
                     .outdir = rd_fuzz_dir(),
                     .no_plots = true,
                     .quiet = true,
                     .check_only = true};
    rd_run(&o);
    return 0;
}
