/* rd_test_plot.h - what the figure tests share (tests/test_plot*.c, tests/support):
 * the folder of their CSVs and figures, the figure checks, and the layout hook
 * that checks every panel a kind draws from its rd_plot_layout.
 *
 * The hook (rd_test_plot_check, installed by rd_test_plot_opts) asserts what
 * every panel must satisfy: axis labels name a quantity and carry a unit,
 * every drawn point lies inside the ranges (unless the range was asked for),
 * the legend box holds no point and is crossed by no segment, equal axes have
 * one unit and one scale, a colour scale covers every colour value; for a
 * contour panel, the ranges hold the grid and the colour levels every finite
 * value. It then records the panel in rd_test_panels[] for the test's own
 * checks (rd_test_npanels of them; reset it before a plot).
 */
#ifndef RD_TEST_PLOT_H
#define RD_TEST_PLOT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "plot/plot.h"

#ifndef RD_BINARY_DIR
#define RD_BINARY_DIR "."
#endif
#define RD_TEST_PLOT_OUT RD_BINARY_DIR "/tests/plot_out"

/* A 1000x750 white PNG page with nothing drawn compresses to 3950 bytes (measured; checked
 * in test_blank_page_is_small); the smallest figure of these suites with axes, labels and a
 * curve is over 12 kB (a one-panel PDF), the PNGs over 20 kB. 8 kB separates the two. */
#define RD_TEST_MIN_BYTES 8000

#define RD_TEST_MAX_PANELS 64
typedef struct rd_test_panel {
    char xlabel[192], ylabel[192], title[256];
    double xlo, xhi, ylo, yhi;
    bool legend, x_given;
    char labels[512];          /* "|label|label|..." of the labelled series */
    char clabel[64];           /* the colour bar's label ("" = none; a contour's zlabel) */
    char tags[512];            /* "|tag|tag|..." of every tagged point */
    double max_turn;           /* polar panels: largest angle about the origin of a drawn segment */
    size_t nline;              /* points of the first series */
    size_t ns;                 /* series drawn */
    double bx0, bx1, by0, by1; /* bounding box of the first series' finite points */
    bool contour;              /* a filled contour panel: */
    double clo, chi;           /* its colour levels' range */
    size_t gnx, gny;           /* its grid */
    double lx0, lx1, ly0, ly1; /* the legend box (legend true) */
    double ypoints;            /* the sum of the first series' y values (histogram counts) */
} rd_test_panel;

/* The folder of the CSVs and figures [RD_TEST_PLOT_OUT]; a runner of its own
 * sets its own (test_plot checks that no temporary file is left in its). */
extern const char *rd_test_plot_dir;
extern rd_test_panel rd_test_panels[RD_TEST_MAX_PANELS];
extern int rd_test_npanels;

/* rd_test_plot_path - rd_test_plot_dir/name in one of 8 rotating static buffers. */
char *rd_test_plot_path(const char *name);
/* rd_test_plot_csv - name in the folder opened for writing (the folder created). */
FILE *rd_test_plot_csv(const char *name);
/* rd_test_file_size - bytes of path, -1 when it does not exist. */
long rd_test_file_size(const char *path);
/* rd_test_plot_signature - path starts with the signature of fmt. */
void rd_test_plot_signature(const char *path, rd_plot_format fmt);
/* rd_test_plot_figure - name (in the folder) has fmt's signature and more than RD_TEST_MIN_BYTES.
 */
void rd_test_plot_figure(const char *name, rd_plot_format fmt);
/* rd_test_plot_label_ok - the label names a quantity and a unit (or is dimensionless). */
bool rd_test_plot_label_ok(const char *l);
/* rd_test_plot_check - the on_panel hook described above. */
void rd_test_plot_check(void *ctx, const rd_plot_layout *l);
/* rd_test_panel_with_ylabel - the recorded panel with that y label, or NULL. */
const rd_test_panel *rd_test_panel_with_ylabel(const char *ylabel);
/* rd_test_plot_opts - defaults, quiet, errors to the test log, the check hook, title "Test rotor".
 */
rd_plot_opts rd_test_plot_opts(void);
/* rd_test_plot_infers - the header of name.csv infers kind (rd_plot_infer_kind). */
void rd_test_plot_infers(const char *name, const char *kind);
/* rd_test_plot_inferred - name.csv's inferred kind is kind; it draws with the
 * hook, its first panel titled "Test rotor", and name.png is a figure. */
void rd_test_plot_inferred(const char *name, const char *kind);

#endif
