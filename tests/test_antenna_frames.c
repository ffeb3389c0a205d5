/*
 * The feed's view: the accelerator's perspective mode.
 *  - Fast and cycle-level renderers give bit-identical frames (depth and colour) on every machine
 *    file of hw/machines, for a paraboloid seen from its focus with a strut that passes behind the
 *    eye (its far end has w < 0, so the near plane cuts it) and with the near plane moved into the
 *    reflector (so that the clipper cuts the reflector too); the cut triangles are counted.
 *  - Every pixel decodes (eye depth along its ray) to a point on the paraboloid: |z - rho^2/(4f)|
 *    within the tessellation's chordal error plus the depth step, and the decoded normal within
 *    the colour quantisation of the paraboloid's exact normal there.
 *  - The perspective cycle cost: the same frame with [perspective] cycles_per_vertex raised takes
 *    more geometry-engine cycles.
 */
#include "grecosim/antenna.h"
#include "grecosim/driver.h"
#include "grecosim/sim.h"
#include "testutil.h"

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int frames_equal(const gs_frame *a, const gs_frame *b)
{
    size_t n = (size_t)a->width * (size_t)a->height;
    return a->width == b->width && a->height == b->height && memcmp(a->z, b->z, n * sizeof *a->z) == 0 &&
           memcmp(a->rgb, b->rgb, 3 * n * sizeof *a->rgb) == 0;
}

static size_t covered(const gs_frame *f)
{
    size_t i, n = 0;
    for (i = 0; i < (size_t)f->width * (size_t)f->height; i++)
        n += gs_frame_covered(f, i);
    return n;
}

int main(void)
{
    const double D = 6, fl = 2.4, chord = 0.002;
    gs_reflector r;
    gs_mesh mesh, strut;
    gs_nurbs_model md;
    gs_view v, vnear;
    gs_view_req req;
    gs_err err;
    gs_machine m;
    gs_frame ff, fs;
    DIR *d;
    struct dirent *de;
    int files = 0;

    memset(&req, 0, sizeof req);
    req.res = 160;
    req.margin_px = 1;
    gs_mesh_init(&mesh);
    gs_mesh_init(&strut);
    gs_nurbs_model_init(&md);
    if (gs_reflector_parse("paraboloid:d=6,f=2.4", &r, &err) || gs_reflector_build(&r, chord, &mesh, &err) ||
        gs_view_fit_persp(&v, &mesh, gs_v3(0, 0, fl), gs_v3(0, 0, -1), &req, NULL, &err) ||
        gs_strut_add("from=3,0,0.9375,to=-0.5,0,3.5,w=0.1", &md, &err) ||
        gs_nurbs_model_tessellate(&md, chord, &strut, NULL, &err) || gs_mesh_append(&mesh, &strut)) {
        gt_check(0, "build: %s", err.msg);
        return gt_finish("test_antenna_frames");
    }
    vnear = v;
    vnear.near_m = 0.5 * (v.near_m + v.far_m);

    /* fast == sim on every machine file, both views */
    memset(&ff, 0, sizeof ff);
    memset(&fs, 0, sizeof fs);
    d = opendir("hw/machines");
    while (d && (de = readdir(d))) {
        char path[512];
        size_t len = strlen(de->d_name);
        int k;
        if (len < 5 || strcmp(de->d_name + len - 4, ".ini") != 0)
            continue;
        snprintf(path, sizeof path, "hw/machines/%s", de->d_name);
        if (gs_machine_load(&m, path, &err)) {
            gt_check(0, "%s: %s", path, err.msg);
            continue;
        }
        files++;
        for (k = 0; k < 2; k++) {
            const gs_view *vv = k ? &vnear : &v;
            gs_render_stats sf, ss;
            int eq;
            if (gs_render_fast(&m, &mesh, vv, &ff, &sf, &err) || gs_render_sim(&m, &mesh, vv, &fs, &ss, &err)) {
                gt_check(0, "%s: render: %s", path, err.msg);
                continue;
            }
            eq = frames_equal(&ff, &fs);
            gt_check(eq && covered(&ff) > 1000 && sf.tris_setup == ss.tris_setup,
                     "%s, %s: fast and cycle-level feed's-view frames %s (%zu pixels covered, %llu / %llu triangles "
                     "set up, %llu cycles)",
                     de->d_name, k ? "near plane inside the reflector" : "fitted near plane",
                     eq ? "identical bit for bit" : "DIFFER", covered(&ff), (unsigned long long)sf.tris_setup,
                     (unsigned long long)ss.tris_setup, (unsigned long long)ss.sim_cycles);
        }
    }
    if (d)
        closedir(d);
    gt_check(files >= 6, "%d machine files", files);

    /* the near plane cuts: the clipped view covers fewer pixels, and the stream's triangles are
     * counted as clipped by the command processor (through the functional interpreter) */
    {
        gs_cmdbuf b;
        gs_exec_stats es0, es1;
        gs_frame fe;
        size_t c0, c1;
        gs_machine_default(&m);
        memset(&fe, 0, sizeof fe);
        gs_cmdbuf_init(&b);
        gs_render_fast(&m, &mesh, &v, &ff, NULL, &err);
        c0 = covered(&ff);
        gs_render_fast(&m, &mesh, &vnear, &ff, NULL, &err);
        c1 = covered(&ff);
        memset(&es0, 0, sizeof es0);
        memset(&es1, 0, sizeof es1);
        if (gs_driver_encode(&mesh, &v, &b, &err) || gs_hw_execute(&m, &b, &fe, &es0, &err)) {
            gt_check(0, "execute: %s", err.msg);
        } else {
            gs_render_fast(&m, &mesh, &v, &ff, NULL, &err);
            gt_check(frames_equal(&fe, &ff), "functional interpreter of the driver's stream == fast renderer (perspective)");
        }
        b.n = 0;
        if (!gs_driver_encode(&mesh, &vnear, &b, &err) && !gs_hw_execute(&m, &b, &fe, &es1, &err))
            gt_check(es1.tris_setup != es0.tris_setup && c1 < c0,
                     "near plane moved into the reflector: %zu -> %zu pixels covered, %llu -> %llu triangles set up",
                     c0, c1, (unsigned long long)es0.tris_setup, (unsigned long long)es1.tris_setup);
        gs_cmdbuf_release(&b);
        gs_frame_release(&fe);
    }

    /* decoded points on the paraboloid, normals the exact ones */
    {
        gs_mesh refl;
        double worst_z = 0, worst_n = 0, zstep;
        size_t n = 0;
        int x, y;
        gs_mesh_init(&refl);
        gs_machine_default(&m);
        gs_reflector_build(&r, chord, &refl, &err);
        gs_render_fast(&m, &refl, &v, &ff, NULL, &err);
        /* one depth code's step in eye depth at the far plane: w^2 (f - n) / (n f) / 2^24 */
        zstep = v.far_m * v.far_m * (v.far_m - v.near_m) / (v.near_m * v.far_m) / ldexp(1, m.z_bits);
        for (y = 0; y < v.height; y++)
            for (x = 0; x < v.width; x++) {
                size_t q = (size_t)y * (size_t)v.width + (size_t)x;
                gs_vec3 s, p, nx;
                double sec, w, ns[3], rho2, dev, ang;
                if (!gs_frame_covered(&ff, q))
                    continue;
                gs_view_pixel_ray(&v, x, y, &s, &sec);
                w = gs_view_eye_depth(&v, &ff, ff.z[q]);
                p = gs_v3_add(v.eye_m, gs_v3_scale(s, w * sec));
                rho2 = p.x * p.x + p.y * p.y;
                if (rho2 > 0.98 * 0.25 * D * D)
                    continue; /* the rim's partly covered pixels */
                dev = fabs(p.z - rho2 / (4 * fl)) / sqrt(1 + rho2 / (4 * fl * fl));
                worst_z = fmax(worst_z, dev);
                gs_hw_decode_normal(&ff, q, ns);
                nx = gs_v3_unit(gs_v3(-p.x / (2 * fl), -p.y / (2 * fl), 1));
                ang = acos(fmin(1.0, fabs(gs_v3_dot(nx, gs_v3_add(gs_v3_add(gs_v3_scale(v.ex, ns[0]),
                                                                           gs_v3_scale(v.ey, ns[1])),
                                                                   gs_v3_scale(v.ez, ns[2]))))));
                worst_n = fmax(worst_n, ang);
                n++;
            }
        gt_check(n > 10000 && worst_z < chord + 4 * zstep + 1e-6 * D,
                 "%zu pixels decode to points on z = rho^2/(4f): largest normal distance %.2e m (tol: chord %.1e + 4 "
                 "depth steps %.1e + float 1e-6 D)",
                 n, worst_z, chord, 4 * zstep);
        gt_check(worst_n < 0.012, "decoded normals within %.4f rad of the exact normal (tol 0.012: 8-bit colour, "
                                  "interpolated across a facet)", worst_n);
        gs_mesh_release(&refl);
    }

    /* the perspective cost is the machine's [perspective] cycles_per_vertex */
    {
        gs_render_stats s0, s1;
        gs_machine_default(&m);
        m.perspective.cycles_per_vertex = 0;
        gs_render_sim(&m, &mesh, &v, &fs, &s0, &err);
        m.perspective.cycles_per_vertex = 2000;
        gs_render_sim(&m, &mesh, &v, &fs, &s1, &err);
        gt_check(s1.sim_cycles > s0.sim_cycles, "[perspective] cycles_per_vertex 0 -> 2000: %llu -> %llu cycles",
                 (unsigned long long)s0.sim_cycles, (unsigned long long)s1.sim_cycles);
    }
    gs_frame_release(&ff);
    gs_frame_release(&fs);
    gs_mesh_release(&mesh);
    gs_mesh_release(&strut);
    gs_nurbs_model_release(&md);
    return gt_finish("test_antenna_frames");
}
