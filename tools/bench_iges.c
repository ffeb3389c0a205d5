/*
 * IGES read and write speed: a model of 400 faces, each a 16 x 16 bicubic patch trimmed by a
 * four-line outer loop and a circular hole (so every entity type the writer makes is there), is
 * written with gs_iges_write and read back with gs_iges_read; medians of 5 runs of each, in MB/s
 * of the file and in faces/s.  The file goes to $TMPDIR (or /tmp).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "benchutil.h"
#include "grecosim/nurbs_model.h"

#define NFACES 400
#define NET 16
#define RUNS 5

static int build(gs_nurbs_model *md)
{
    int f, i, j;
    gs_err e;
    gs_nurbs_model_init(md);
    for (f = 0; f < NFACES; f++) {
        gs_nurbs_face face;
        gs_nurbs_face_init(&face);
        if (gs_nurbs_surface_alloc(&face.surf, 3, 3, NET, NET, &e))
            return -1;
        for (j = 0; j < NET; j++)
            for (i = 0; i < NET; i++) {
                double x = (f % 20) + (double)i / (NET - 1), y = (f / 20) + (double)j / (NET - 1);
                gs_nurbs_surface_set_point(&face.surf, i, j, gs_v3(x, y, 0.1 * sin(3 * x) * cos(2 * y)), 1);
            }
        face.nloops = 2;
        face.loops = calloc(2, sizeof *face.loops);
        face.loops[0].ncurves = 4;
        face.loops[0].curves = calloc(4, sizeof(gs_nurbs_curve));
        face.loops[1].ncurves = 1;
        face.loops[1].curves = calloc(1, sizeof(gs_nurbs_curve));
        gs_nurbs_curve_line(&face.loops[0].curves[0], gs_v3(0, 0, 0), gs_v3(1, 0, 0), NULL);
        gs_nurbs_curve_line(&face.loops[0].curves[1], gs_v3(1, 0, 0), gs_v3(1, 1, 0), NULL);
        gs_nurbs_curve_line(&face.loops[0].curves[2], gs_v3(1, 1, 0), gs_v3(0, 1, 0), NULL);
        gs_nurbs_curve_line(&face.loops[0].curves[3], gs_v3(0, 1, 0), gs_v3(0, 0, 0), NULL);
        if (gs_nurbs_curve_arc(&face.loops[1].curves[0], gs_v3(0.5, 0.5, 0), gs_v3(1, 0, 0), gs_v3(0, 1, 0), 0.25, 0,
                               2 * GS_PI, &e) ||
            gs_nurbs_model_add_face(md, &face, &e))
            return -1;
    }
    return 0;
}

int main(void)
{
    gs_nurbs_model md;
    char path[1024];
    const char *tmp = getenv("TMPDIR");
    double tw[RUNS], tr[RUNS], mb;
    long size;
    FILE *f;
    int k;
    gs_err e;
    snprintf(path, sizeof path, "%s/bench_iges_%d.igs", tmp && *tmp ? tmp : "/tmp", (int)getpid());
    if (build(&md)) {
        fprintf(stderr, "bench_iges: cannot build the model\n");
        return 1;
    }
    for (k = 0; k < RUNS; k++) {
        gs_nurbs_model back;
        double t0 = now_s();
        if (gs_iges_write(path, &md, &e)) {
            fprintf(stderr, "bench_iges: %s\n", e.msg);
            return 1;
        }
        tw[k] = now_s() - t0;
        gs_nurbs_model_init(&back);
        t0 = now_s();
        if (gs_iges_read(path, &back, NULL, NULL, NULL, &e)) {
            fprintf(stderr, "bench_iges: %s\n", e.msg);
            return 1;
        }
        tr[k] = now_s() - t0;
        gs_nurbs_model_release(&back);
    }
    f = fopen(path, "rb");
    fseek(f, 0, SEEK_END);
    size = ftell(f);
    fclose(f);
    unlink(path);
    mb = size / 1e6;
    printf("bench_iges: %d faces (16 x 16 bicubic, 4-line loop + circular hole), file %.2f MB\n", NFACES, mb);
    printf("  write: median %.3f s of %d = %.1f MB/s, %.0f faces/s\n", median(tw, RUNS), RUNS, mb / median(tw, RUNS),
           NFACES / median(tw, RUNS));
    printf("  read:  median %.3f s of %d = %.1f MB/s, %.0f faces/s\n", median(tr, RUNS), RUNS, mb / median(tr, RUNS),
           NFACES / median(tr, RUNS));
    gs_nurbs_model_release(&md);
    return 0;
}
