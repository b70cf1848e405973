/* fuzz_csv.c - libFuzzer harness: the bytes as a CSV file (rd_csv_parse
 * from memory, then every cell as a number with and without diagnostics and
 * every header split into name and unit). */
#include <stddef.h>
#include <stdint.h>

#include "base/rd_status.h"
#include "io/csv.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    rd_diag d;
    rd_diag_init(&d);
    rd_csv c;
    if (rd_csv_parse("data.csv", (const char *)data, size, &c, &d) == RD_OK) {
        for (size_t j = 0; j < c.ncols; j++) {
            char name[64], unit[32];
            rd_csv_split_unit(c.names[j], name, sizeof(name), unit, sizeof(unit));
        }
        for (size_t r = 0; r < c.nrows && r < 1000; r++)
            for (size_t j = 0; j < c.ncols; j++) {
                double v;
                rd_csv_try_number(&c, r, j, &v);
                if (r < 4)
                    rd_csv_number(&c, r, j, &v, &d);
            }
        rd_csv_free(&c);
    }
    rd_diag_free(&d);
    return 0;
}
