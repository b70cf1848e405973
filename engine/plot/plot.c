/* plot.c - rd_plot_result: result CSV -> figures of its kind (schema §7).
 *
 * The kind comes from the caller (an analysis knows what it wrote) or from
 * the header, for `rotordyn plot RESULT.csv`; its drawer from the table of
 * plot_registry.c. Figures go next to the CSV, or
 * into opts->out_dir, as BASE.EXT and BASE_SUFFIX.EXT.
 */
#include "plot/plot_impl.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/fileio.h"
#include "base/rd_status.h"
#include "base/rd_string.h"

static bool has(const char *const *names, size_t n, const char *name)
{
    for (size_t k = 0; k < n; k++)
        if (strcmp(names[k], name) == 0)
            return true;
    return false;
}

static bool has_suffix(const char *const *names, size_t n, const char *suffix)
{
    size_t ls = strlen(suffix);
    for (size_t k = 0; k < n; k++) {
        size_t ln = strlen(names[k]);
        if (ln > ls && strcmp(names[k] + ln - ls, suffix) == 0)
            return true;
    }
    return false;
}

static const char *infer_speed(const char *const *nm, size_t n)
{
    if (has(nm, n, "time") && has(nm, n, "frequency") && has(nm, n, "order"))
        return "waterfall";
    if (has(nm, n, "track"))
        return "campbell";
    if (has(nm, n, "node") && has(nm, n, "z"))
        return "modes";
    if (has(nm, n, "mode") && has(nm, n, "frequency"))
        return "modal";
    if (has_suffix(nm, n, ".amplitude") && has_suffix(nm, n, ".phase"))
        return "unbalance";
    if (has(nm, n, "rev"))
        return "bifurcation";
    if (has(nm, n, "class"))
        return "sweep";
    if (n == 2 && has(nm, n, "amplitude"))
        return "envelope";
    if (has(nm, n, "amplitude"))
        return "sweep";
    return NULL;
}

const char *rd_plot_infer_kind(const char *const *nm, size_t n)
{
    if (!nm || n < 2)
        return NULL;
    if (strcmp(nm[0], "time") == 0)
        return "transient";
    if (strcmp(nm[0], "speed") == 0 && n > 1 && strcmp(nm[1], "frequency") == 0)
        return "frf";
    if (strcmp(nm[0], "frequency") == 0 && has(nm, n, "amplitude"))
        return "spectrum";
    if (strcmp(nm[0], "rev") == 0)
        return "poincare";
    if (strcmp(nm[0], "strategy") == 0 && has(nm, n, "amplitude") && has(nm, n, "current"))
        return "control_compare";
    if (has(nm, n, "model") && has(nm, n, "residual"))
        return "fit";
    if (n > 3 && strcmp(nm[0], "field") == 0 && strncmp(nm[3], "model_", 6) == 0)
        return "fit_compare";
    if (strcmp(nm[0], "speed") == 0)
        return infer_speed(nm, n);
    if (has(nm, n, "theta") && has(nm, n, "p"))
        return has(nm, n, "z") ? "field" : "midplane";
    if (has(nm, n, "theta") && has(nm, n, "y_lower"))
        return "yield_surface";
    if (has(nm, n, "K_eq") || has(nm, n, "p_max"))
        return "mrd";
    if (strcmp(nm[0], "point") == 0 && has(nm, n, "status"))
        return "study";
    if (has(nm, n, "peak_speed") || has(nm, n, "peak_amplitude"))
        return "parameter_sweep";
    if (has(nm, n, "rev"))
        return "bifurcation";
    if (has(nm, n, "d_outer") && has(nm, n, "level_b"))
        return "rotor";
    if (has(nm, n, "shear_y") && has(nm, n, "moment_y"))
        return "shear_moment";
    if (has(nm, n, "shaft") && has(nm, n, "z") && has(nm, n, "ty"))
        return "deflection";
    if (has(nm, n, "stiffness") && has(nm, n, "intersection"))
        return "critical_speed_map";
    return NULL;
}

/* ---- figure naming ----------------------------------------------------- */

static char *base_path(const char *csv_path, const char *out_dir)
{
    const char *slash = strrchr(csv_path, '/');
    const char *file = slash ? slash + 1 : csv_path;
    size_t n = strlen(file);
    if (n > 4 && strcmp(file + n - 4, ".csv") == 0)
        n -= 4;
    char *stem = rd_strdup_len(file, n);
    if (!stem)
        return NULL;
    char *dir = out_dir ? NULL : rd_path_dir(csv_path);
    char *p = rd_path_join(out_dir ? out_dir : dir, stem);
    free(dir);
    free(stem);
    return p;
}

int rd_plot_open_fig(rd_plot_ctx *c, rd_plot_fig *fig, const char *suffix, int nx, int ny)
{
    const char *ext = rd_plot_format_ext(c->opts->format);
    size_t n = strlen(c->base) + (suffix ? strlen(suffix) : 0) + strlen(ext) + 4;
    char *path = malloc(n);
    if (!path)
        return RD_ENOMEM;
    snprintf(path, n, "%s%s%s.%s", c->base, suffix ? "_" : "", suffix ? suffix : "", ext);
    int rc = rd_plot_fig_open(fig, path, c->opts, nx, ny);
    free(path);
    return rc;
}

int rd_plot_close_fig(rd_plot_ctx *c, rd_plot_fig *fig)
{
    size_t n = fig->path ? strlen(fig->path) + 1 : 1;
    char *path = malloc(n);
    if (path)
        memcpy(path, fig->path ? fig->path : "", n);
    int rc = rd_plot_fig_close(fig);
    if (rc == RD_OK) {
        c->nfig++;
        if (!c->opts->quiet && path)
            rd_sink_emit(&c->opts->sink, RD_SEV_INFO, NULL, 0, 0, "wrote %s", path);
    }
    free(path);
    return rc;
}

void rd_plot_title(const rd_plot_ctx *c, const char *what, char *out, size_t len)
{
    if (what && *what)
        snprintf(out, len, "%s: %s", c->title, what);
    else
        snprintf(out, len, "%s", c->title);
}

/* ---- entry ------------------------------------------------------------- */

static const char *infer_from_table(const rd_plot_table *t)
{
    const char **names = malloc((t->ncol + 1) * sizeof(*names));
    if (!names)
        return NULL;
    for (size_t k = 0; k < t->ncol; k++)
        names[k] = t->col[k].name;
    const char *kind = rd_plot_infer_kind(names, t->ncol);
    free(names);
    return kind;
}

static char *default_title(const char *csv_path)
{
    const char *slash = strrchr(csv_path, '/');
    return rd_strdup(slash ? slash + 1 : csv_path);
}

static int check_opts(const rd_plot_opts *o)
{
    const char *lu = o->length_unit, *su = o->speed_unit;
    if (lu && strcmp(lu, "m") != 0 && strcmp(lu, "mm") != 0 && strcmp(lu, "um") != 0 &&
        strcmp(lu, "auto") != 0) {
        rd_sink_emit(&o->sink, RD_SEV_ERROR, NULL, 0, 0,
                     "length unit '%s': expected auto, mm, um or m", lu);
        return RD_EINVAL;
    }
    if (su && strcmp(su, "rad/s") != 0 && strcmp(su, "rpm") != 0) {
        rd_sink_emit(&o->sink, RD_SEV_ERROR, NULL, 0, 0, "speed unit '%s': expected rad/s or rpm",
                     su);
        return RD_EINVAL;
    }
    if ((unsigned)o->format > RD_PLOT_PDF) {
        rd_sink_emit(&o->sink, RD_SEV_ERROR, NULL, 0, 0, "unknown plot format %d", (int)o->format);
        return RD_EINVAL;
    }
    if (!rd_plot_device_for(o->format)) {
        rd_sink_emit(&o->sink, RD_SEV_ERROR, NULL, 0, 0, "no PLplot device for %s output",
                     rd_plot_format_ext(o->format));
        return RD_EUNSUP;
    }
    return RD_OK;
}

int rd_plot_result(const char *csv_path, const char *kind, const rd_plot_opts *opts)
{
    rd_plot_opts def;
    if (!opts) {
        rd_plot_opts_default(&def);
        opts = &def;
    }
    if (!csv_path)
        return RD_EINVAL;
    int rc = check_opts(opts);
    if (rc != RD_OK)
        return rc;
    if (kind && !rd_plot_kind_find(kind)) {
        rd_sink_emit(&opts->sink, RD_SEV_ERROR, NULL, 0, 0, "unknown plot kind '%s'", kind);
        return RD_EINVAL;
    }
    rd_plot_table t;
    rc = rd_plot_table_read(&t, csv_path, &opts->sink);
    if (rc != RD_OK)
        return rc;
    char *base = NULL, *title = NULL;
    rc = rd_plot_select_columns(&t, opts->columns);
    if (rc != RD_OK)
        goto out;
    if (!kind)
        kind = infer_from_table(&t);
    if (!kind) {
        rd_plot_table_msg(&t, RD_SEV_ERROR, "cannot tell the kind of result from the header");
        rc = RD_EINVAL;
        goto out;
    }
    if (t.nrow == 0) {
        rd_plot_table_msg(&t, RD_SEV_ERROR, "no data rows to plot");
        rc = RD_EINVAL;
        goto out;
    }
    base = base_path(csv_path, opts->out_dir);
    title = opts->title ? NULL : default_title(csv_path);
    if (!base || (!opts->title && !title)) {
        rc = RD_ENOMEM;
        goto out;
    }
    rd_plot_ctx c = {&t, opts, base, opts->title ? opts->title : title, 0, csv_path};
    rc = rd_plot_kind_find(kind)->draw(&c);
out:
    free(base);
    free(title);
    rd_plot_table_free(&t);
    return rc;
}
