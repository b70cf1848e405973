/* fuzz_util.h - what the libFuzzer harnesses of tests/fuzz share: a private
 * scratch folder and writing one input into a file there (the netlist and
 * fit-spec loaders read files; their relative references resolve in that
 * folder). */
#ifndef RD_FUZZ_UTIL_H
#define RD_FUZZ_UTIL_H

#include <stddef.h>
#include <stdint.h>

/* rd_fuzz_dir - the scratch folder of this process ($TMPDIR or /tmp;
 * made on the first call,
 * with a link `data` to examples/fit/data so that the fit specs of the seed
 * corpus find their CSV files); static string. Aborts when it cannot be made:
 * a harness without its folder would test nothing. */
const char *rd_fuzz_dir(void);

/* rd_fuzz_file - write the size bytes at data to rd_fuzz_dir()/name and
 * return that path (static buffer). Aborts on a write error. */
const char *rd_fuzz_file(const char *name, const uint8_t *data, size_t size);

#endif
