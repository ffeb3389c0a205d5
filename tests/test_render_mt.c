/* gs_render_fast_mt against gs_render_fast: on 2, 3 and 7 threads the same frame (every depth and
 * colour code) and the same counts, bit for bit, for smooth built-in targets, a flat mesh, a
 * 100,000-triangle wavy mesh, oblique and grazing views; a face with a vertex index out of range
 * is reported by number, as by the one-thread renderer.  And gs_po_frame_decode_mt against
 * gs_po_frame_decode on each frame, with and without the silhouette window: the same pixels,
 * heights, slopes and weights in the same order, bit for bit; on two synthetic frames split into
 * two colours, also the tapered band's width against the crease map's definition. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grecosim/greco.h"
#include "grecosim/render.h"
#include "grecosim/targets.h"
#include "testutil.h"
#include "../tools/benchutil.h" /* bench_wavy_grid, the benchmark meshes */

static void compare(const char *name, const gs_mesh *m, double th, double ph, int res)
{
    static const int counts[] = {2, 3, 7};
    gs_machine mach;
    gs_view v;
    gs_view_req req = {0, 0, res, 4096, 2};
    gs_frame f1 = {0}, fn = {0};
    gs_render_stats s1, sn;
    gs_err err;
    size_t c;
    gs_machine_default(&mach);
    if (gs_view_fit(&v, m, th * GS_PI / 180, ph * GS_PI / 180, &req, NULL, &err) ||
        gs_render_fast(&mach, m, &v, &f1, &s1, &err)) {
        gt_check(0, "%s: one-thread frame: %s", name, err.msg);
        return;
    }
    for (c = 0; c < sizeof counts / sizeof *counts; c++) {
        size_t npix = (size_t)f1.width * (size_t)f1.height, zd = 0, cd = 0, i;
        if (gs_render_fast_mt(&mach, m, &v, &fn, &sn, counts[c], &err)) {
            gt_check(0, "%s: %d threads: %s", name, counts[c], err.msg);
            continue;
        }
        for (i = 0; i < npix; i++) {
            zd += fn.z[i] != f1.z[i];
            cd += memcmp(fn.rgb + 3 * i, f1.rgb + 3 * i, 3 * sizeof *fn.rgb) != 0;
        }
        gt_check(fn.width == f1.width && fn.height == f1.height && zd == 0 && cd == 0 && sn.tris_setup == s1.tris_setup &&
                     sn.fragments == s1.fragments && sn.writes == s1.writes && sn.tris_in == s1.tris_in,
                 "%s (%g, %g) %dx%d, %zu faces: %d threads: %zu depth and %zu colour codes differ; set up %llu/%llu, "
                 "fragments %llu/%llu, writes %llu/%llu",
                 name, th, ph, f1.width, f1.height, m->nfaces, counts[c], zd, cd, (unsigned long long)sn.tris_setup,
                 (unsigned long long)s1.tris_setup, (unsigned long long)sn.fragments, (unsigned long long)s1.fragments,
                 (unsigned long long)sn.writes, (unsigned long long)s1.writes);
    }
    /* the decode of the one-thread frame */
    {
        int win;
        for (win = 0; win < 2; win++) {
            gs_po_frame p1, pn;
            gs_po_frame_init(&p1);
            gs_po_frame_init(&pn);
            if (gs_po_frame_decode(&p1, &f1, &v, win, &err)) {
                gt_check(0, "%s: decode: %s", name, err.msg);
            } else {
                for (c = 0; c < sizeof counts / sizeof *counts; c++) {
                    int same;
                    size_t nw = 0, i;
                    if (gs_po_frame_decode_mt(&pn, &f1, &v, win, counts[c], &err)) {
                        gt_check(0, "%s: decode on %d threads: %s", name, counts[c], err.msg);
                        continue;
                    }
                    same = pn.n == p1.n && pn.has_w == p1.has_w && pn.pixel_m == p1.pixel_m &&
                           (p1.n == 0 || (!memcmp(pn.h_m, p1.h_m, p1.n * sizeof *p1.h_m) &&
                                          !memcmp(pn.sx, p1.sx, p1.n * sizeof *p1.sx) &&
                                          !memcmp(pn.sy, p1.sy, p1.n * sizeof *p1.sy) &&
                                          !memcmp(pn.w, p1.w, p1.n * sizeof *p1.w) &&
                                          !memcmp(pn.pix, p1.pix, p1.n * sizeof *p1.pix)));
                    for (i = 0; i < p1.n; i++)
                        nw += p1.w[i] < 1.0;
                    gt_check(same, "%s: decode%s on %d threads (%s): %zu pixels (%zu tapered) the same as on one (%zu)", name,
                             win ? " with the window" : "", counts[c],
                             (size_t)f1.width * f1.height >= 65536 && f1.height / 8 >= 2 ? "in bands" : "small frame: one thread",
                             pn.n, nw, p1.n);
                }
            }
            gs_po_frame_release(&p1);
            gs_po_frame_release(&pn);
        }
    }
    gs_frame_release(&f1);
    gs_frame_release(&fn);
}

/* A frame split into two flat colours (normals 15 degrees apart, both leaning past the window's
 * GS_PO_WIN_NZ1) at column `split` (vertical = 0) or row `split` (vertical = 1): the window's
 * crease map marks the two pixels beside the split in each line and dilates them by 2, so exactly
 * the 6 lines split - 3 .. split + 2 are tapered, in the one-thread decode and in the banded one. */
static void split_frame(int vertical)
{
    enum { W = 512, H = 256 };
    static const int counts[] = {2, 3, 7};
    gs_machine mach;
    gs_frame fb = {0};
    gs_view v;
    gs_po_frame p1, pn;
    gs_err err;
    int split = vertical ? 101 : 301, i, j, c;
    size_t k, nw = 0, nline = 0;
    double na[3] = {0.85, 0.0, 0.0}, nb[3] = {0.80, 0.25, 0.0};
    na[2] = sqrt(1 - na[0] * na[0]);
    nb[2] = sqrt(1 - nb[0] * nb[0] - nb[1] * nb[1]);
    gs_machine_default(&mach);
    if (gs_frame_alloc(&fb, W, H, &mach)) {
        gt_check(0, "split frame: allocation");
        return;
    }
    memset(&v, 0, sizeof v);
    v.pixel_m = 1e-3;
    v.width = W;
    v.height = H;
    v.hmin_m = 0;
    v.hmax_m = 1;
    for (j = 0; j < H; j++)
        for (i = 0; i < W; i++) {
            size_t p = (size_t)j * W + i;
            const double *n = (vertical ? j : i) < split ? na : nb;
            fb.z[p] = 1000;
            for (c = 0; c < 3; c++)
                fb.rgb[3 * p + c] = (uint16_t)lround((n[c] + 1) / 2 * ((1 << fb.colour_bits) - 1));
        }
    gs_po_frame_init(&p1);
    gs_po_frame_init(&pn);
    if (gs_po_frame_decode(&p1, &fb, &v, 1, &err)) {
        gt_check(0, "split frame: decode: %s", err.msg);
    } else {
        for (k = 0; k < p1.n; k++) {
            int line = vertical ? (int)(p1.pix[k] / W) : (int)(p1.pix[k] % W);
            nw += p1.w[k] < 1.0;
            nline += p1.w[k] < 1.0 && line >= split - 3 && line <= split + 2;
        }
        gt_check(nw == (size_t)6 * (vertical ? W : H) && nline == nw,
                 "split frame (%s): %zu pixels tapered, %zu of them in the 6 lines beside the split (expected %d)",
                 vertical ? "rows" : "columns", nw, nline, 6 * (vertical ? W : H));
        for (k = 0; k < sizeof counts / sizeof *counts; k++) {
            int same = gs_po_frame_decode_mt(&pn, &fb, &v, 1, counts[k], &err) == GS_OK && pn.n == p1.n &&
                       !memcmp(pn.w, p1.w, p1.n * sizeof *p1.w) && !memcmp(pn.pix, p1.pix, p1.n * sizeof *p1.pix) &&
                       !memcmp(pn.sx, p1.sx, p1.n * sizeof *p1.sx) && !memcmp(pn.h_m, p1.h_m, p1.n * sizeof *p1.h_m);
            gt_check(same, "split frame (%s): decode with the window on %d threads the same as on one", vertical ? "rows" : "columns",
                     counts[k]);
        }
    }
    gs_po_frame_release(&p1);
    gs_po_frame_release(&pn);
    gs_frame_release(&fb);
}

int main(void)
{
    split_frame(0);
    split_frame(1);
    static const char *targets[] = {"almond", "sphere:r=1", "trihedral:a=0.3", "cylinder:r=0.2,l=1", "ogive"};
    gs_mesh m;
    gs_err err;
    size_t t;
    for (t = 0; t < sizeof targets / sizeof *targets; t++) {
        gs_mesh_init(&m);
        if (gs_target_build(targets[t], 3e8 / 10e9 / 300, &m, &err)) {
            gt_check(0, "build %s: %s", targets[t], err.msg);
            continue;
        }
        compare(targets[t], &m, 90, 30, 512);
        compare(targets[t], &m, 37, 211, 301);
        compare(targets[t], &m, 89.5, 0, 256);
        /* flat caps nearly edge-on beside a curved side: the window's crease map decides which cap
         * pixels near the side are tapered */
        compare(targets[t], &m, 82, 30, 600);
        gs_mesh_release(&m);
    }
    if (bench_wavy_grid(&m, 224) == 0) {
        compare("wavy 100k", &m, 20, 30, 1024);
        compare("wavy 100k, grazing", &m, 88, 10, 700);
        gs_mesh_release(&m);
    } else {
        gt_check(0, "wavy mesh");
    }
    /* flat: no vertex normals, each face lit by its own normal */
    if (bench_wavy_grid(&m, 40) == 0) {
        free(m.nrm);
        m.nrm = NULL;
        compare("wavy 3200, flat", &m, 30, 60, 400);
        /* a bad index in face 2000: the same error on one thread and on three */
        {
            gs_machine mach;
            gs_view v;
            gs_view_req req = {0, 0, 200, 4096, 2};
            gs_frame fb = {0};
            gs_err e1, e3;
            gs_status s1, s3;
            gs_machine_default(&mach);
            gs_view_fit(&v, &m, 0.3, 0.2, &req, NULL, &err);
            m.tri[2000][1] = (uint32_t)m.nverts + 5;
            s1 = gs_render_fast(&mach, &m, &v, &fb, NULL, &e1);
            s3 = gs_render_fast_mt(&mach, &m, &v, &fb, NULL, 3, &e3);
            gt_check(s1 == GS_ERR_ARG && s3 == GS_ERR_ARG && strcmp(e1.msg, e3.msg) == 0,
                     "bad face: one thread '%s', three '%s'", e1.msg, e3.msg);
            gs_frame_release(&fb);
        }
        gs_mesh_release(&m);
    } else {
        gt_check(0, "flat mesh");
    }
    return gt_finish("test_render_mt");
}
