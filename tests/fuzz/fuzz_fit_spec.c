/* fuzz_fit_spec.c - libFuzzer harness: the bytes as a fit spec, loaded with
 * its data (rd_fit_spec_load: spec keys, the CSV it names relative to its
 * folder, unit conversion, `where:` filters, start values and bounds). */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "base/rd_status.h"
#include "fitting/fit_spec.h"
#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    rd_diag d;
    rd_diag_init(&d);
    rd_fit_spec s;
    rd_fit_problem prob;
    memset(&s, 0, sizeof(s));
    memset(&prob, 0, sizeof(prob));
    if (rd_fit_spec_load(rd_fuzz_file("spec.yaml", data, size), &s, &prob, &d) == RD_OK)
        rd_fit_free(&prob);
    rd_fit_spec_free(&s);
    rd_diag_free(&d);
    return 0;
}
