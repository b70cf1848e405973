/* report_html.c - DIR/REPORT.html from DIR/REPORT.md (report.h).
 *
 * The Markdown is rendered by libcmark-gfm with its table extension (the
 * template's pipe tables), not by hand. The page is self-contained so that it
 * opens from the file system with nothing else installed: every figure the
 * Markdown links is inlined as a data: URI, and so are the figures of every
 * analysis in the sections after the report. Interactive charts (zoom by
 * dragging, values on hover, traces toggled in the legend) come from uPlot,
 * which the set-up installs with npm (.ci/deps.sh, pinned version); its
 * script, style sheet and licence are inlined too. Without it the page says
 * so and shows the static figures only.
 */
#define _POSIX_C_SOURCE 200809L
#include "analyses/report.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/fileio.h"
#include "base/rd_status.h"
#include "io/csv.h"

#ifdef RD_HAVE_CMARK_GFM
#include <cmark-gfm-core-extensions.h>
#include <cmark-gfm.h>
#endif

#ifndef RD_UPLOT_DIR
#define RD_UPLOT_DIR ""
#endif

#define CHART_MAX_ROWS 4000 /* rows of a chart; longer CSVs are thinned by a stride */
#define CHART_MAX_SERIES 8

static void esc(FILE *out, const char *s)
{
    for (; s && *s; s++) {
        switch (*s) {
        case '<': fputs("&lt;", out); break;
        case '>': fputs("&gt;", out); break;
        case '&': fputs("&amp;", out); break;
        case '"': fputs("&quot;", out); break;
        default: fputc(*s, out);
        }
    }
}

/* RFC 4648 base64 of n bytes. */
static void base64(FILE *out, const unsigned char *p, size_t n)
{
    static const char tab[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (size_t i = 0; i < n; i += 3) {
        unsigned v = (unsigned)p[i] << 16;
        if (i + 1 < n)
            v |= (unsigned)p[i + 1] << 8;
        if (i + 2 < n)
            v |= p[i + 2];
        fputc(tab[(v >> 18) & 63], out);
        fputc(tab[(v >> 12) & 63], out);
        fputc(i + 1 < n ? tab[(v >> 6) & 63] : '=', out);
        fputc(i + 2 < n ? tab[v & 63] : '=', out);
    }
}

static const char *mime_of(const char *path)
{
    const char *dot = strrchr(path, '.');
    if (dot && strcmp(dot, ".svg") == 0)
        return "image/svg+xml";
    if (dot && strcmp(dot, ".pdf") == 0)
        return "application/pdf";
    return "image/png";
}

/* src as a data: URI when it is a file below outdir; false when unreadable. */
static bool put_data_uri(FILE *out, const char *outdir, const char *src)
{
    char *path = rd_path_join(outdir, src);
    size_t len = 0;
    char *bytes = path ? rd_file_read(path, &len) : NULL;
    if (bytes) {
        fprintf(out, "data:%s;base64,", mime_of(src));
        base64(out, (const unsigned char *)bytes, len);
    }
    free(bytes);
    free(path);
    return bytes != NULL;
}

/* Copy html, every <img src="RELATIVE"> replaced by its data: URI (a file
 * that cannot be read keeps its name, so the browser test sees it broken). */
static void inline_images(FILE *out, const char *html, const char *outdir)
{
    static const char tag[] = "<img src=\"";
    for (const char *p = html; *p;) {
        const char *q = strstr(p, tag);
        if (!q) {
            fputs(p, out);
            return;
        }
        q += sizeof(tag) - 1;
        fwrite(p, 1, (size_t)(q - p), out);
        const char *end = strchr(q, '"');
        if (!end) {
            fputs(q, out);
            return;
        }
        char *src = malloc((size_t)(end - q) + 1);
        if (src) {
            memcpy(src, q, (size_t)(end - q));
            src[end - q] = '\0';
        }
        bool remote = !src || strstr(src, "://") || strncmp(src, "data:", 5) == 0;
        if (remote || !put_data_uri(out, outdir, src))
            fwrite(q, 1, (size_t)(end - q), out);
        free(src);
        p = end;
    }
}

static const char *rel(const char *path, const char *outdir)
{
    size_t n = strlen(outdir);
    return strncmp(path, outdir, n) == 0 && path[n] == '/' ? path + n + 1 : path;
}

static bool is_figure(const rd_report_file *f)
{
    const char *dot = strrchr(f->path, '.');
    return dot && (strcmp(dot, ".png") == 0 || strcmp(dot, ".svg") == 0);
}

static bool is_csv(const rd_report_file *f)
{
    size_t n = strlen(f->path);
    return n > 4 && strcmp(f->path + n - 4, ".csv") == 0;
}

/* ---- interactive charts ------------------------------------------------- */

typedef struct uplot_lib {
    char *js, *css, *licence;
} uplot_lib;

static void uplot_load(uplot_lib *u)
{
    const char *dir = getenv("RD_UPLOT_DIR");
    dir = dir && *dir ? dir : RD_UPLOT_DIR;
    memset(u, 0, sizeof(*u));
    if (!*dir)
        return;
    static const char *const names[3] = {"dist/uPlot.iife.min.js", "dist/uPlot.min.css", "LICENSE"};
    char **slot[3] = {&u->js, &u->css, &u->licence};
    for (int k = 0; k < 3; k++) {
        char *p = rd_path_join(dir, names[k]);
        *slot[k] = p ? rd_file_read(p, NULL) : NULL;
        free(p);
    }
    if (!u->js || !u->css) {
        free(u->js);
        free(u->css);
        free(u->licence);
        memset(u, 0, sizeof(*u));
    }
}

static void uplot_free(uplot_lib *u)
{
    free(u->js);
    free(u->css);
    free(u->licence);
}

/* Numeric columns of the CSV with the unit of the first numeric y column
 * (one y axis per chart), at most CHART_MAX_SERIES. */
static size_t chart_cols(const rd_csv *c, size_t *cols)
{
    size_t n = 0;
    char unit0[64] = "", name[128], unit[64];
    for (size_t k = 1; k < c->ncols && n < CHART_MAX_SERIES; k++) {
        double v;
        if (c->nrows == 0 || !rd_csv_try_number(c, 0, k, &v))
            continue;
        rd_csv_split_unit(c->names[k], name, sizeof(name), unit, sizeof(unit));
        if (n == 0)
            snprintf(unit0, sizeof(unit0), "%s", unit);
        if (strcmp(unit, unit0) == 0)
            cols[n++] = k;
    }
    return n;
}

static void json_num(FILE *out, const rd_csv *c, size_t r, size_t k)
{
    double v;
    if (rd_csv_try_number(c, r, k, &v) && isfinite(v))
        fprintf(out, "%.6g", v);
    else
        fputs("null", out);
}

/* One chart of the analysis's first CSV with a numeric first column: a div
 * and the data as a JSON array of columns in a <script> (SI values, units in
 * the labels). Returns true when a chart was written. */
static bool chart(FILE *out, const rd_an_report *r, size_t idx)
{
    for (size_t i = 0; i < r->nfiles; i++) {
        if (!is_csv(&r->files[i]))
            continue;
        rd_csv c;
        if (rd_csv_read(r->files[i].path, &c, NULL) != RD_OK)
            continue;
        size_t cols[CHART_MAX_SERIES], n = 0;
        double v;
        if (c.nrows > 1 && rd_csv_try_number(&c, 0, 0, &v))
            n = chart_cols(&c, cols);
        if (n == 0) {
            rd_csv_free(&c);
            continue;
        }
        size_t stride =
            c.nrows > CHART_MAX_ROWS ? (c.nrows + CHART_MAX_ROWS - 1) / CHART_MAX_ROWS : 1;
        fprintf(out,
                "<div class=\"chart\" id=\"chart%zu\"></div>\n<script>rdCharts.push({id:"
                "\"chart%zu\",title:\"",
                idx, idx);
        const char *base = strrchr(r->files[i].path, '/');
        esc(out, r->name);
        fputs(": ", out);
        esc(out, base ? base + 1 : r->files[i].path);
        fputs("\",labels:[", out);
        fputc('"', out);
        esc(out, c.names[0]);
        fputc('"', out);
        for (size_t k = 0; k < n; k++) {
            fputs(",\"", out);
            esc(out, c.names[cols[k]]);
            fputc('"', out);
        }
        fputs("],data:[[", out);
        for (size_t row = 0; row < c.nrows; row += stride) {
            fputs(row ? "," : "", out);
            json_num(out, &c, row, 0);
        }
        fputc(']', out);
        for (size_t k = 0; k < n; k++) {
            fputs(",[", out);
            for (size_t row = 0; row < c.nrows; row += stride) {
                fputs(row ? "," : "", out);
                json_num(out, &c, row, cols[k]);
            }
            fputc(']', out);
        }
        fputs("]});</script>\n", out);
        rd_csv_free(&c);
        return true;
    }
    return false;
}

/* The script that draws rdCharts with uPlot: drag to zoom, double-click to
 * reset, hover for values, click a legend entry to hide its trace. */
static void chart_driver(FILE *out)
{
    fputs("<script>\n"
          "(function(){var pal=['#0072b2','#d55e00','#009e73','#cc79a7','#e69f00','#56b4e9',"
          "'#808080','#990000'];\n"
          "rdCharts.forEach(function(c){var el=document.getElementById(c.id);"
          "var w=Math.min(960,el.clientWidth||960);\n"
          "var series=[{label:c.labels[0]}];for(var k=1;k<c.labels.length;k++)"
          "series.push({label:c.labels[k],stroke:pal[(k-1)%pal.length],width:1.5});\n"
          "new uPlot({title:c.title,width:w,height:360,scales:{x:{time:false}},series:series,"
          "axes:[{label:c.labels[0]},{}]},c.data,el);el.setAttribute('data-drawn','1');});"
          "})();\n</script>\n",
          out);
}

/* ---- page --------------------------------------------------------------- */

static const char *const g_style =
    "body{font-family:system-ui,sans-serif;margin:0;display:flex;color:#222}"
    "nav{position:sticky;top:0;height:100vh;overflow:auto;min-width:14em;max-width:18em;"
    "background:#f4f4f4;padding:1em;box-sizing:border-box;font-size:90%}"
    "nav a{display:block;color:#0055aa;text-decoration:none;margin:.2em 0}"
    "main{padding:1em 2em;max-width:70em}img{max-width:100%;height:auto}"
    "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:.2em .5em;"
    "font-size:90%}th{background:#eee}pre{background:#f8f8f8;padding:1em;overflow:auto;"
    "font-size:85%}.note{background:#fff6d5;border-left:4px solid #e6b800;padding:.5em 1em}"
    ".warn{color:#990000}figure{margin:1em 0}figcaption{font-size:85%;color:#555}";

static void nav(FILE *out, const rd_an_report *reps, size_t n)
{
    fputs("<nav><strong>rotordyn report</strong><a href=\"#report\">Report</a>", out);
    for (size_t i = 0; i < n; i++) {
        fprintf(out, "<a href=\"#an-%zu\">", i);
        esc(out, reps[i].name);
        fprintf(out, " <small>(%s)</small></a>", reps[i].status ? reps[i].status : "");
    }
    fputs("<a href=\"#solver\">Solver statistics</a><a href=\"#netlist\">Netlist</a></nav>\n", out);
}

static void results_table(FILE *out, const rd_an_report *r)
{
    if (r->nres == 0)
        return;
    fputs("<table><tr><th>result</th><th>value</th><th>unit</th></tr>\n", out);
    for (size_t k = 0; k < r->nres; k++) {
        const rd_report_value *v = &r->res[k];
        fputs("<tr><td>", out);
        esc(out, v->key);
        fputs("</td><td>", out);
        if (v->is_str)
            esc(out, v->str);
        else
            fprintf(out, "%.6g", v->num);
        fputs("</td><td>", out);
        esc(out, strcmp(v->unit, "1") == 0 ? "" : v->unit);
        fputs("</td></tr>\n", out);
    }
    fputs("</table>\n", out);
}

static void analysis_section(FILE *out, const rd_an_report *r, size_t idx, const char *outdir,
                             bool charts)
{
    fprintf(out, "<section id=\"an-%zu\"><h2>", idx);
    esc(out, r->name);
    fputs(" <small>(", out);
    esc(out, r->type);
    fprintf(out, ", %s, %.1f s)</small></h2>\n", r->status ? r->status : "", r->wall_s);
    if (r->message) {
        fputs("<p class=\"warn\">", out);
        esc(out, r->message);
        fputs("</p>\n", out);
    }
    for (size_t k = 0; k < r->nwarn; k++) {
        fputs("<p class=\"warn\">warning: ", out);
        esc(out, r->warnings[k]);
        fputs("</p>\n", out);
    }
    results_table(out, r);
    if (charts)
        chart(out, r, idx);
    for (size_t k = 0; k < r->nfiles; k++) {
        if (!is_figure(&r->files[k]))
            continue;
        const char *src = rel(r->files[k].path, outdir);
        fputs("<figure><img src=\"", out);
        if (!put_data_uri(out, outdir, src))
            esc(out, src);
        fputs("\" alt=\"", out);
        esc(out, src);
        fputs("\"><figcaption>", out);
        esc(out, src);
        fputs("</figcaption></figure>\n", out);
    }
    fputs("</section>\n", out);
}

static void solver_section(FILE *out, const rd_an_report *reps, size_t n)
{
    fputs("<section id=\"solver\"><h2>Solver statistics</h2>\n<table><tr><th>analysis</th>"
          "<th>steps</th><th>residuals</th><th>Jacobians</th><th>error test fails</th>"
          "<th>Newton fails</th><th>h min [s]</th><th>h max [s]</th><th>linear solver</th>"
          "<th>unknowns</th></tr>\n",
          out);
    for (size_t i = 0; i < n; i++) {
        const rd_an_report *r = &reps[i];
        if (!r->has_stats)
            continue;
        const rd_sim_stats *s = &r->stats;
        fputs("<tr><td>", out);
        esc(out, r->name);
        fprintf(out,
                "</td><td>%ld</td><td>%ld</td><td>%ld</td><td>%ld</td><td>%ld</td><td>%.3g</td>"
                "<td>%.3g</td><td>%s</td><td>%zu</td></tr>\n",
                s->steps, s->res_evals, s->jac_evals, s->err_fails, s->nl_fails, s->h_min, s->h_max,
                s->linear ? s->linear : "", s->unknowns);
    }
    fputs("</table></section>\n", out);
}

static void netlist_section(FILE *out, const rd_report_html_opts *o)
{
    fputs("<section id=\"netlist\"><h2>Netlist</h2>\n", out);
    if (o->netlist_path) {
        fputs("<p><code>", out);
        esc(out, o->netlist_path);
        fputs("</code>", out);
        for (size_t k = 0; k < o->nset; k++) {
            fputs(k ? ", " : " with <code>--set</code> ", out);
            fputs("<code>", out);
            esc(out, o->set[k].target);
            fputc('=', out);
            esc(out, o->set[k].value);
            fputs("</code>", out);
        }
        fputs("</p>\n", out);
    }
    char *text = o->netlist_path ? rd_file_read(o->netlist_path, NULL) : NULL;
    fputs("<pre>", out);
    esc(out, text ? text : "(the netlist file could not be read)");
    fputs("</pre></section>\n", out);
    free(text);
}

#ifdef RD_HAVE_CMARK_GFM
/* The Markdown as an HTML fragment by libcmark-gfm with the GFM table and
 * strikethrough extensions; malloc'ed, NULL on failure. */
static char *render_md(const char *md)
{
    cmark_gfm_core_extensions_ensure_registered();
    cmark_parser *p = cmark_parser_new(CMARK_OPT_DEFAULT);
    if (!p)
        return NULL;
    static const char *const ext[] = {"table", "strikethrough", "autolink"};
    for (size_t k = 0; k < sizeof(ext) / sizeof(ext[0]); k++) {
        cmark_syntax_extension *e = cmark_find_syntax_extension(ext[k]);
        if (e)
            cmark_parser_attach_syntax_extension(p, e);
    }
    cmark_parser_feed(p, md, strlen(md));
    cmark_node *doc = cmark_parser_finish(p);
    char *html =
        doc ? cmark_render_html(doc, CMARK_OPT_DEFAULT, cmark_parser_get_syntax_extensions(p))
            : NULL;
    /* cmark allocates with the default memory functions (malloc) */
    if (doc)
        cmark_node_free(doc);
    cmark_parser_free(p);
    return html;
}
#endif

bool rd_report_html_available(void)
{
#ifdef RD_HAVE_CMARK_GFM
    return true;
#else
    return false;
#endif
}

static void page(FILE *out, const char *frag, const char *outdir, const rd_an_report *reps,
                 size_t n, const rd_report_html_opts *o, const uplot_lib *u)
{
    fputs("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>", out);
    esc(out, o->title ? o->title : "rotordyn report");
    fprintf(out, "</title>\n<style>%s</style>\n", g_style);
    if (u->js) {
        fputs("<!-- uPlot (npm package uplot), inlined; its licence:\n", out);
        /* "--" may not appear in an HTML comment */
        for (const char *p = u->licence ? u->licence : "MIT"; *p; p++)
            fputc(p[0] == '-' && p[1] == '-' ? '=' : p[0], out);
        fprintf(out, "\n-->\n<style>%s</style>\n<script>%s</script>\n", u->css, u->js);
    }
    fputs("<script>var rdCharts=[];</script>\n</head><body>\n", out);
    nav(out, reps, n);
    fputs("<main><section id=\"report\">\n", out);
    if (!u->js)
        fputs("<p class=\"note\" id=\"no-charts\">Interactive charts are not available: the "
              "uPlot package was not installed (<code>.ci/deps.sh</code> installs it with npm). "
              "The figures below are the static PNG figures.</p>\n",
              out);
    inline_images(out, frag, outdir);
    fputs("</section>\n", out);
    for (size_t i = 0; i < n; i++)
        analysis_section(out, &reps[i], i, outdir, u->js != NULL);
    solver_section(out, reps, n);
    netlist_section(out, o);
    fputs("</main>\n", out);
    if (u->js)
        chart_driver(out);
    fputs("</body></html>\n", out);
}

int rd_report_html(const char *outdir, const rd_an_report *reps, size_t n,
                   const rd_report_html_opts *o, const rd_sink *sink)
{
#ifndef RD_HAVE_CMARK_GFM
    (void)outdir;
    (void)reps;
    (void)n;
    (void)o;
    rd_sink_emit(sink, RD_SEV_NOTE, NULL, 0, 0,
                 "REPORT.html not written: rotordyn was built without libcmark-gfm "
                 "(apt-get install libcmark-gfm-dev libcmark-gfm-extensions-dev, then rebuild)");
    return RD_EUNSUP;
#else
    char *mdpath = rd_path_join(outdir, "REPORT.md"), *path = rd_path_join(outdir, "REPORT.html");
    char *md = mdpath ? rd_file_read(mdpath, NULL) : NULL;
    char *frag = md ? render_md(md) : NULL;
    int rc = frag && path ? RD_OK : RD_ENOMEM;
    if (!md)
        rc = RD_EIO;
    uplot_lib u;
    uplot_load(&u);
    rd_afile f;
    if (rc == RD_OK)
        rc = rd_afile_open(&f, path, sink);
    if (rc == RD_OK) {
        page(f.fp, frag, outdir, reps, n, o, &u);
        rc = rd_afile_commit(&f);
    }
    if (rc == RD_OK)
        rd_sink_emit(sink, RD_SEV_INFO, NULL, 0, 0, "report in %s%s", path,
                     u.js ? "" : " (static figures only: uPlot is not installed)");
    else
        rd_sink_emit(sink, RD_SEV_ERROR, NULL, 0, 0, "cannot write %s",
                     path ? path : "REPORT.html");
    uplot_free(&u);
    free(frag);
    free(md);
    free(mdpath);
    free(path);
    return rc;
#endif
}
