/*
 * Limits on the work a small input may ask for (docs/limits.md), through the command line: each
 * bomb is written here (by the project's writers where it has one) and must end in exit 2 with
 * one line naming the file and the limit, quickly (the wall time is printed; a generous 20 s bound
 * only catches a hang).  Also: messages escape control bytes, an upper-case SOLID STL is ASCII.
 */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "grecosim/cmd.h"
#include "grecosim/nurbs_model.h"
#include "grecosim/targets.h"

static char out[1 << 16];
static const char *cli;

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int one_line(const char *s) { return s[0] && strchr(s, '\n') == s + strlen(s) - 1; }

/* Run "grecosim ARGS"; check exit 2, one line holding each of want (NULL-terminated). */
static void bomb(const char *what, const char *args, const char *const *want)
{
    char cmd[20000];
    double t0 = now_s(), dt;
    int rc, ok = 1, k;
    snprintf(cmd, sizeof cmd, "%s %s", cli, args);
    rc = gt_run(cmd, out, sizeof out);
    dt = now_s() - t0;
    for (k = 0; want[k]; k++)
        ok &= strstr(out, want[k]) != NULL;
    gt_check(rc == 2 && one_line(out) && ok && dt < 20, "%s: exit %d (2) after %.2f s, one line: %.300s", what, rc, dt,
             out);
}

/* An IGES file (cptr.igs's trimmed plane, four lines in a composite curve) whose loop is a
 * composite of composites: reps[0] copies of the four lines, then each level lists the one below
 * reps[k] times. */
static void write_iges_bomb(const char *path, const int *reps, int nreps)
{
    static char par[64][16384];
    int type[64], n = 0, k, r, de, total_p = 0, line;
    FILE *f = fopen(path, "w");
    if (!f)
        return;
    type[n] = 128, snprintf(par[n++], sizeof par[0], "128,1,1,1,1,0,0,1,0,0,0.,0.,1.,1.,0.,0.,1.,1.,1.,1.,1.,1.,0.0,0.0,"
                                                     "0.0,100.0,0.0,0.0,0.0,100.0,0.0,100.0,100.0,0.0,0.,1.,0.,1.;");
    type[n] = 110, snprintf(par[n++], sizeof par[0], "110,10.0,20.0,0.0,90.0,20.0,0.0;");
    type[n] = 110, snprintf(par[n++], sizeof par[0], "110,90.0,20.0,0.0,90.0,80.0,0.0;");
    type[n] = 110, snprintf(par[n++], sizeof par[0], "110,90.0,80.0,0.0,10.0,80.0,0.0;");
    type[n] = 110, snprintf(par[n++], sizeof par[0], "110,10.0,80.0,0.0,10.0,20.0,0.0;");
    for (k = 0; k < nreps; k++) {
        size_t len;
        type[n] = 102;
        len = (size_t)snprintf(par[n], sizeof par[0], "102,%d", k ? reps[k] : 4 * reps[0]);
        for (r = 0; r < reps[k]; r++)
            len += (size_t)snprintf(par[n] + len, sizeof par[0] - len, k ? ",%d" : ",3,5,7,9", 2 * n - 1);
        snprintf(par[n] + len, sizeof par[0] - len, ";");
        n++;
    }
    type[n] = 142, snprintf(par[n], sizeof par[0], "142,0,1,0,%d,2;", 2 * n - 1), n++;
    type[n] = 144, snprintf(par[n], sizeof par[0], "144,1,1,0,%d;", 2 * n - 1), n++;
    fprintf(f, "%-72sS      1\n", "grecosim test_limits: a composite curve bomb");
    fprintf(f, "%-72sG      1\n", "1H,,1H;,4Htest,8Htest.igs,4Htest,4Htest,32,38,6,308,15,4Htest,1.0,2,");
    fprintf(f, "%-72sG      2\n", "2HMM,1,0.001,15H20261213.200000,1.0E-9,100.0,,,11,0,15H20261213.200000;");
    /* parameter lines of each entity: tokens packed into 64 columns */
    {
        int plines[64], pstart[64];
        for (k = 0; k < n; k++) {
            const char *s = par[k];
            int col = 0;
            plines[k] = 1;
            while (*s) {
                size_t t = strcspn(s, ",;") + 1;
                if (col + (int)t > 64)
                    plines[k]++, col = 0;
                col += (int)t;
                s += t;
            }
            pstart[k] = total_p + 1;
            total_p += plines[k];
        }
        for (k = 0; k < n; k++) {
            de = 2 * k + 1;
            fprintf(f, "%8d%8d%8d%8d%8d%8d%8d%8d%8s", type[k], pstart[k], 0, 0, 0, 0, 0, 0, k == n - 1 ? "00000000" : "00010000");
            fprintf(f, "D%7d\n", de);
            fprintf(f, "%8d%8d%8d%8d%8d%32sD%7d\n", type[k], 0, 0, plines[k], 0, "", de + 1);
        }
        line = 0;
        for (k = 0; k < n; k++) {
            const char *s = par[k];
            char buf[80];
            int col = 0;
            de = 2 * k + 1;
            while (*s) {
                size_t t = strcspn(s, ",;") + 1;
                if (col + (int)t > 64) {
                    fprintf(f, "%-64.*s %7dP%7d\n", col, buf, de, ++line);
                    col = 0;
                }
                memcpy(buf + col, s, t);
                col += (int)t;
                s += t;
            }
            fprintf(f, "%-64.*s %7dP%7d\n", col, buf, de, ++line);
        }
        fprintf(f, "S%7dG%7dD%7dP%7d%40sT      1\n", 1, 2, 2 * n, total_p, "");
    }
    fclose(f);
}

int main(void)
{
    char path[4200], args[16384], p2[4200];
    const char *dir = gt_tmpdir();
    gs_err err;
    cli = gt_build_path("grecosim");
    if (!gt_exists(cli))
        return gt_check(0, "%s exists (run make first)", cli), gt_finish("test_limits");

    { /* IGES expansion: 400 x 1000 x 1000 curves from an 11 KB file */
        static const int ok_reps[] = {1}, reps[] = {100, 1000, 1000};
        snprintf(path, sizeof path, "%s/ok.igs", dir);
        write_iges_bomb(path, ok_reps, 1);
        snprintf(args, sizeof args, "%s info --model %s", cli, path);
        gt_check(gt_run(args, out, sizeof out) == 0 && strstr(out, "faces 1"), "the bomb's generator, one level: a valid file: %.200s", out);
        snprintf(path, sizeof path, "%s/bomb.igs", dir);
        write_iges_bomb(path, reps, 3);
        snprintf(args, sizeof args, "info --model %s", path);
        {
            const char *w[] = {"bomb.igs:", "expand to more than", "per entity", NULL};
            bomb("IGES composite of composites (4e8 curves)", args, w);
        }
    }
    { /* tessellation: 100 faces on one sphere, each under the limit, all together over it */
        gs_nurbs_model md;
        gs_nurbs_face f;
        int k, ok = 1;
        gs_nurbs_model_init(&md);
        for (k = 0; k < 100 && ok; k++) {
            gs_nurbs_face_init(&f);
            ok = !gs_nurbs_surface_sphere(&f.surf, gs_v3(0, 0, 0), gs_v3(0, 0, 1), 1, &err) &&
                 !gs_nurbs_model_add_face(&md, &f, &err);
        }
        snprintf(path, sizeof path, "%s/spheres.igs", dir);
        ok = ok && !gs_iges_write(path, &md, &err);
        gs_nurbs_model_release(&md);
        gt_check(ok, "100 faces on one sphere written");
        snprintf(args, sizeof args, "rcs --model %s --freq 1e10 --theta 0", path);
        {
            const char *w[] = {"triangles", "in all", NULL};
            bomb("IGES, 100 faces sharing a unit sphere at 10 GHz (lambda/300)", args, w);
        }
    }
    { /* the fuzzer's hang: a cylinder whose control point moved to 0 (2 M boundary samples) */
        snprintf(args, sizeof args, "rcs --model tests/data/fuzz/iges_tess/hang-cylinder-cp-zero.igs --freq 1e9");
        {
            const char *w[] = {"hang-cylinder-cp-zero.igs: nurbs tessellation: face 0", NULL};
            bomb("IGES cylinder with a control point moved to 0", args, w);
        }
    }
    { /* trace: 60 CLEARs of an 8192 x 8192 frame in 404 bytes */
        gs_cmdbuf b;
        int k;
        gs_cmdbuf_init(&b);
        gt_cmd_viewport(&b, 8192, 8192, 1);
        for (k = 0; k < 60; k++)
            gt_cmd_op(&b, GS_CMD_CLEAR, 0, 0);
        gt_cmd_op(&b, GS_CMD_FINISH, 0, 0);
        snprintf(path, sizeof path, "%s/clears.trace", dir);
        gt_check(gs_trace_write(path, &b, &err) == GS_OK, "trace of 60 clears written");
        printf("     (%ld bytes)\n", gt_file_size(path));
        gs_cmdbuf_release(&b);
        snprintf(p2, sizeof p2, "%s/c.ppm", dir);
        snprintf(args, sizeof args, "render --trace %s --colour %s", path, p2);
        {
            const char *w[] = {"clears.trace", "pixels of work", NULL};
            bomb("trace of 60 clears at 8192^2", args, w);
        }
        gt_check(!gt_exists(p2), "no colour file after the refused trace");
    }
    { /* EXR: a 611-byte header claiming 2^27 x 1 pixels x 16 float channels (8.6 GB) */
        FILE *f;
        int k;
        snprintf(path, sizeof path, "%s/bomb.exr", dir);
        if ((f = fopen(path, "wb"))) {
            static const unsigned char magic[] = {0x76, 0x2f, 0x31, 0x01, 2, 0, 0, 0};
            int32_t v4[4];
            fwrite(magic, 1, 8, f);
#define ATTR(name, type, size)                                                                                        \
    do {                                                                                                              \
        int32_t sz = (size);                                                                                          \
        fwrite(name, 1, strlen(name) + 1, f);                                                                         \
        fwrite(type, 1, strlen(type) + 1, f);                                                                         \
        fwrite(&sz, 4, 1, f);                                                                                         \
    } while (0)
            ATTR("channels", "chlist", 16 * 20 + 1);
            for (k = 0; k < 16; k++) {
                char nm[4];
                int32_t t[4] = {2, 0, 1, 1};
                snprintf(nm, sizeof nm, "c%02d", k);
                fwrite(nm, 1, 4, f);
                fwrite(&t[0], 4, 1, f);
                fwrite("\0\0\0\0", 1, 4, f);
                fwrite(&t[2], 4, 2, f);
            }
            fputc(0, f);
            ATTR("compression", "compression", 1);
            fputc(0, f);
            v4[0] = 0, v4[1] = 0, v4[2] = (1 << 27) - 1, v4[3] = 0;
            ATTR("dataWindow", "box2i", 16);
            fwrite(v4, 4, 4, f);
            ATTR("displayWindow", "box2i", 16);
            fwrite(v4, 4, 4, f);
            ATTR("lineOrder", "lineOrder", 1);
            fputc(0, f);
            {
                float one = 1, z2[2] = {0, 0};
                ATTR("pixelAspectRatio", "float", 4);
                fwrite(&one, 4, 1, f);
                ATTR("screenWindowCenter", "v2f", 8);
                fwrite(z2, 4, 2, f);
                ATTR("screenWindowWidth", "float", 4);
                fwrite(&one, 4, 1, f);
            }
#undef ATTR
            fputc(0, f);
            {
                uint64_t off = (uint64_t)ftell(f) + 8;
                int32_t chunk[2] = {0, 16};
                fwrite(&off, 8, 1, f);
                fwrite(chunk, 4, 2, f);
                fwrite("\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0", 1, 16, f);
            }
            fclose(f);
        }
        snprintf(args, sizeof args, "info %s", path);
        {
            const char *w[] = {"bomb.exr", "would decode to", NULL};
            bomb("EXR header claiming 8.6 GB of pixels", args, w);
        }
    }
    { /* coordinates: an STL of two triangles 1e18 m across */
        gs_mesh m;
        uint32_t a, b, c, d;
        gs_mesh_init(&m);
        snprintf(path, sizeof path, "%s/huge.stl", dir);
        gt_check(!gs_mesh_add_vertex(&m, gs_v3(0, 0, 0), gs_v3(0, 0, 1), &a) &&
                     !gs_mesh_add_vertex(&m, gs_v3(1e18, 0, 0), gs_v3(0, 0, 1), &b) &&
                     !gs_mesh_add_vertex(&m, gs_v3(0, 1e18, 0), gs_v3(0, 0, 1), &c) &&
                     !gs_mesh_add_vertex(&m, gs_v3(1e18, 1e18, 0), gs_v3(0, 0, 1), &d) && !gs_mesh_add_face(&m, a, b, c, 0) &&
                     !gs_mesh_add_face(&m, b, d, c, 0) && !gs_stl_write(path, &m, &err),
                 "1e18 m STL written");
        gs_mesh_release(&m);
        snprintf(args, sizeof args, "rcs --model %s --freq 1e9 --theta 10", path);
        {
            const char *w[] = {"huge.stl", "beyond", NULL};
            bomb("STL 1e18 m across", args, w);
        }
    }
    { /* materials: 5000 usemtl names, a 5000-line material file */
        FILE *f;
        int k;
        snprintf(path, sizeof path, "%s/many.obj", dir);
        snprintf(p2, sizeof p2, "%s/many.mat", dir);
        if ((f = fopen(path, "w"))) {
            fprintf(f, "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
            for (k = 0; k < 5000; k++)
                fprintf(f, "usemtl m%d\nf 1 2 3\n", k);
            fclose(f);
        }
        if ((f = fopen(p2, "w"))) {
            for (k = 0; k < 5000; k++)
                fprintf(f, "m%d = pec\n", k);
            fclose(f);
        }
        snprintf(args, sizeof args, "rcs --model %s --freq 1e9", path);
        {
            const char *w[] = {"many.obj:", "4096", NULL};
            bomb("OBJ with 5000 usemtl names", args, w);
        }
        snprintf(args, sizeof args, "rcs --target sphere --freq 1e9 --materials %s", p2);
        {
            const char *w[] = {"many.mat:4097:", "4096", NULL};
            bomb("material file of 5000 entries", args, w);
        }
    }
    { /* a control byte from a file is escaped */
        snprintf(path, sizeof path, "%s/ctl.mat", dir);
        gt_write_file(path, "a = bogus\001kind\033[31m\n");
        snprintf(args, sizeof args, "rcs --target sphere --freq 1e9 --materials %s", path);
        {
            const char *w[] = {"ctl.mat:1:", "\\x01", "\\x1b", NULL};
            bomb("material file with control bytes", args, w);
        }
    }
    { /* SOLID in upper case is an ASCII STL */
        snprintf(path, sizeof path, "%s/upper.stl", dir);
        gt_write_file(path, "SOLID T\nFACET NORMAL 0 0 1\nOUTER LOOP\nVERTEX 0 0 0\nVERTEX 1 0 0\nVERTEX 0 1 0\nENDLOOP\n"
                            "ENDFACET\nENDSOLID T\n");
        snprintf(args, sizeof args, "%s info --model %s", cli, path);
        gt_check(gt_run(args, out, sizeof out) == 0 && strstr(out, "1 triangles"), "upper-case SOLID STL read as ASCII: %.200s",
                 out);
    }
    gt_cleanup_tmpdir();
    return gt_finish("test_limits");
}
