/* state_file.c - model state files (state_file.h). */
#include "model/state_file.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/fileio.h"
#include "base/rd_status.h"

static const char *const dof_names[] = {"x", "y", "tx", "ty"};

/* "x" for q of a translation, "vx" for its velocity, ... */
static void unknown_name(const rd_model *m, size_t k, char *buf, size_t len)
{
    size_t i = k / 2;
    snprintf(buf, len, "%s%s", k % 2 ? "v" : "", dof_names[m->dof_kind[i]]);
}

int rd_state_write(const char *path, const rd_model *m, double t, double phi, double omega,
                   const double *y, const double *yp, const rd_sink *sink)
{
    rd_afile f;
    int rc = rd_afile_open(&f, path, sink);
    if (rc != RD_OK)
        return rc;
    size_t n = 2 * m->ndof;
    fprintf(f.fp, "# rotordyn state 1: t=%.17g s, phi=%.17g rad, omega=%.17g rad/s, unknowns=%zu\n",
            t, phi, omega, n);
    fprintf(f.fp, "unknown,net,dof,y,yp\n");
    for (size_t k = 0; k < n; k++) {
        char dn[8];
        unknown_name(m, k, dn, sizeof(dn));
        fprintf(f.fp, "%zu,%s,%s,%.17g,%.17g\n", k, m->nets[m->dof_net[k / 2]].label, dn, y[k],
                yp[k]);
    }
    return rd_afile_commit(&f);
}

/* The reason names the line of the state file; it is told at *at, the place
 * in the netlist that asked for the file. */
static int fail(rd_diag *d, const rd_diag_at *at, int rc, const char *path, int line,
                const char *what)
{
    rd_diag_add_at(d, RD_SEV_ERROR, at, "%s:%d: %s", path, line, what);
    return rc;
}

int rd_state_read(const char *path, const rd_model *m, rd_state *s, rd_diag *d,
                  const rd_diag_at *at)
{
    memset(s, 0, sizeof(*s));
    FILE *fp = rd_file_open_input(path, NULL);
    if (!fp)
        return fail(d, at, RD_EIO, path, 0, "cannot read the state file");
    char line[1024];
    size_t n = 0, expect = 2 * m->ndof;
    int ln = 0, rc = RD_OK;
    /* line 1: magic with t, phi, omega and the count; line 2: the header */
    if (!fgets(line, sizeof(line), fp) ||
        sscanf(line, "# rotordyn state 1: t=%lf s, phi=%lf rad, omega=%lf rad/s, unknowns=%zu",
               &s->t, &s->phi, &s->omega, &n) != 4)
        rc = fail(d, at, RD_EINVAL, path, 1,
                  "not a rotordyn state file (expected '# rotordyn state 1: t=... s, phi=... rad, "
                  "omega=... rad/s, unknowns=...')");
    /* a broken model (rd_model_build_all) lacks the blocks in error: only the
     * file itself is checked against it */
    if (rc == RD_OK && n != expect && !m->broken) {
        rd_diag_add_at(d, RD_SEV_ERROR, at, "%s:1: the state has %zu unknowns, this model has %zu",
                       path, n, expect);
        rc = RD_EINVAL;
    }
    if (rc == RD_OK && !fgets(line, sizeof(line), fp))
        rc = fail(d, at, RD_EINVAL, path, 2, "missing the header unknown,net,dof,y,yp");
    ln = 2;
    s->y = rc == RD_OK ? calloc(n + 1, sizeof(double)) : NULL;
    s->yp = rc == RD_OK ? calloc(n + 1, sizeof(double)) : NULL;
    if (rc == RD_OK && (!s->y || !s->yp))
        rc = RD_ENOMEM;
    for (size_t k = 0; rc == RD_OK && k < n; k++) {
        char net[128], dof[16], want[8];
        size_t idx;
        ln++;
        if (!fgets(line, sizeof(line), fp) ||
            sscanf(line, "%zu,%127[^,],%15[^,],%lf,%lf", &idx, net, dof, &s->y[k], &s->yp[k]) !=
                5 ||
            idx != k || !isfinite(s->y[k]) || !isfinite(s->yp[k])) {
            rc = fail(d, at, RD_EINVAL, path, ln, "expected unknown,net,dof,y,yp");
            break;
        }
        if (m->broken || k >= expect)
            continue;
        unknown_name(m, k, want, sizeof(want));
        if (strcmp(net, m->nets[m->dof_net[k / 2]].label) != 0 || strcmp(dof, want) != 0) {
            rd_diag_add_at(d, RD_SEV_ERROR, at,
                           "%s:%d: unknown %zu is %s.%s in the file but %s.%s in this model "
                           "(a state of another netlist?)",
                           path, ln, k, net, dof, m->nets[m->dof_net[k / 2]].label, want);
            rc = RD_EINVAL;
        }
    }
    s->n = n;
    fclose(fp);
    if (rc != RD_OK)
        rd_state_free(s);
    return rc;
}

void rd_state_free(rd_state *s)
{
    if (!s)
        return;
    free(s->y);
    free(s->yp);
    memset(s, 0, sizeof(*s));
}
