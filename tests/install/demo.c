/* demo.c - a program built against an installed rotordyn (tests/install/run.sh):
 * loads a netlist with the built-in block types, builds its model, prints the
 * number of DOFs, then runs the netlist's analyses without figures.
 * Usage: demo NETLIST OUTDIR. Exit 0 on success. */
#include <rotordyn/analyses/analysis.h>
#include <rotordyn/base/diag.h>
#include <rotordyn/base/rd_status.h>
#include <rotordyn/blocks/blocks.h>
#include <rotordyn/model/model.h>
#include <rotordyn/netlist/netlist.h>

#include <stdio.h>

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: demo NETLIST OUTDIR\n");
        return 2;
    }
    rd_diag d;
    rd_diag_init(&d);
    rd_netlist *nl =
        rd_netlist_load(argv[1], rd_blocks_builtin(), rd_analysis_names(), NULL, 0, &d);
    rd_model *m = nl ? rd_model_build(nl, &d) : NULL;
    if (!m) {
        fprintf(stderr, "demo: %zu error(s) in %s\n", d.nerrors, argv[1]);
        rd_diag_free(&d);
        return 2;
    }
    printf("dofs %zu\n", m->ndof);
    rd_model_free(&m);
    rd_diag_free(&d);
    rd_run_opts o = {.types = rd_blocks_builtin(),
                     .netlist_path = argv[1],
                     .outdir = argv[2],
                     .no_plots = true,
                     .quiet = true};
    return rd_run(&o);
}
