/* embed.c - a program of one's own over the installed embedding API only
 * (tests/install/run.sh): #include <rotordyn/api/rd_api.h>, linked with
 * `pkg-config --libs rotordyn` against librotordyn.so by the C compiler.
 * Loads NETLIST, lists it, runs ANALYSIS in memory and prints the size of its
 * first table and the first error of a bad netlist (with its position).
 * Usage: embed NETLIST ANALYSIS. Exit 0 on success. */
#include <rotordyn/api/rd_api.h>

#include <stdio.h>
#include <string.h>

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: embed NETLIST ANALYSIS\n");
        return 2;
    }
    rd_api_model *m = rd_api_model_new();
    if (!m || rd_api_load_file(m, argv[1]) != 0) {
        for (size_t i = 0; m && i < rd_api_ndiag(m); i++)
            fprintf(stderr, "%s\n", rd_api_diag(m, i)->msg);
        return 2;
    }
    printf("version %s, %zu blocks, %zu signals, %zu analyses\n", rd_api_version(),
           rd_api_nblocks(m), rd_api_nsignals(m), rd_api_nanalyses(m));
    rd_api_result *r = NULL;
    int rc = rd_api_run(m, argv[2], NULL, &r);
    if (rc != 0 || !r || rd_api_result_ntables(r) == 0) {
        fprintf(stderr, "embed: run %s failed (%d)\n", argv[2], rc);
        return 1;
    }
    printf("%s %s: %s, table %s %zu x %zu, %s = %.6g %s\n", rd_api_result_type(r),
           rd_api_result_name(r), rd_api_result_status(r), rd_api_table_name(r, 0),
           rd_api_table_nrows(r, 0), rd_api_table_ncols(r, 0), rd_api_table_col_name(r, 0, 1),
           rd_api_table_column(r, 0, 1)[0], rd_api_table_col_unit(r, 0, 1));
    rd_api_result_free(&r);
    static const char bad[] = "netlist: 1\nblocks:\n  - {name: a, type: nosuch}\n";
    if (rd_api_load_text(m, "bad.yaml", bad, strlen(bad), NULL) == 0)
        return 1;
    const rd_diag_item *it = rd_api_diag(m, 0);
    printf("error at %s:%d:%d\n", it->file, it->line, it->col);
    rd_api_model_free(&m);
    return 0;
}
