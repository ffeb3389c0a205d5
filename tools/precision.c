/*
 * Precision knobs and what they cost (docs/precision.md): `make precision` or
 * `build/precision [MACHINE.ini]`.  Starting from a machine file (default hw/machines/vgx.ini),
 * vary the z bits, the colour bits per channel and the sub-pixel bits one at a time and measure,
 * at X band: the RCS error against the closed forms (sphere: exact PO; plate: the PO pattern
 * within 25 dB of its peak, theta 0..50 deg), the simulated frame time of the sphere's GRECO
 * frame at 512 x 512 on the cycle-level model, and the frame-buffer memory at 1280 x 1024.
 * The closed forms are the tests' own (tests/physics.h).
 */
#include <stdio.h>
#include <string.h>

#include "grecosim/render.h"
#include "grecosim/sim.h"
#include "physics.h"

#define F_HZ 10e9

static double sphere_err(const gs_mesh *m, double r, const gs_machine *mach)
{
    static const double asp[][2] = {{0, 0}, {37, 121}, {120, 250}};
    double ka = 2 * PH_PI * F_HZ / PH_C0 * r, ref = PH_PI * r * r * ph_sphere_po(ka), worst = 0;
    size_t a;
    for (a = 0; a < 3; a++) {
        double e = ph_db(ph_rcs(m, asp[a][0], asp[a][1], F_HZ, 16, GS_QUAD_SINC, mach)) - ph_db(ref);
        if (fabs(e) > fabs(worst))
            worst = e;
    }
    return worst;
}

static double plate_err(const gs_mesh *m, double a, const gs_machine *mach)
{
    double lambda = PH_C0 / F_HZ, peak = ph_plate(a, a, lambda, 0), t, worst = 0;
    for (t = 0; t <= 50 + 1e-9; t += 0.5) {
        double ref = ph_plate(a, a, lambda, t * PH_PI / 180), e;
        if (ph_db(ref) < ph_db(peak) - 25)
            continue;
        e = fabs(ph_db(ph_rcs(m, t, 0, F_HZ, 16, GS_QUAD_SINC, mach)) - ph_db(ref));
        if (e > worst)
            worst = e;
    }
    return worst;
}

static double frame_ms(const gs_mesh *m, const gs_machine *mach)
{
    gs_view v;
    gs_view_req req = {F_HZ, 16, 512, GS_HW_MAX_VIEWPORT, 2};
    gs_frame fb = {0};
    gs_render_stats rs;
    gs_err err;
    int capped;
    if (gs_view_fit(&v, m, 30 * PH_PI / 180, 40 * PH_PI / 180, &req, &capped, &err) ||
        gs_render_sim(mach, m, &v, &fb, &rs, &err)) {
        printf("sim: %s\n", err.msg);
        return NAN;
    }
    gs_frame_release(&fb);
    return rs.sim_frame_s * 1e3;
}

static void row(const char *knob, int value, const gs_machine *mach, const gs_mesh *sph, const gs_mesh *big,
                const gs_mesh *plate)
{
    double mem = 1280.0 * 1024.0 * (mach->z_bits + 3.0 * mach->colour_bits) / 8.0 / (1024.0 * 1024.0);
    printf("| %s | %d | %+.3f | %+.3f | %.3f | %.3f | %.2f |\n", knob, value, sphere_err(sph, 0.3, mach),
           sphere_err(big, 1.5, mach), plate_err(plate, 0.5, mach), frame_ms(sph, mach), mem);
}

int main(int argc, char **argv)
{
    const char *file = argc > 1 ? argv[1] : "hw/machines/vgx.ini";
    static const int zb[] = {16, 20, 24, 32}, cb[] = {4, 6, 8, 10, 12}, sb[] = {0, 1, 2, 4, 8};
    gs_machine base, m;
    gs_mesh sph, big, plate;
    gs_err err;
    size_t i;
    if (gs_machine_load(&base, file, &err)) {
        fprintf(stderr, "precision: %s\n", err.msg);
        return 2;
    }
    if (ph_target("sphere:r=0.3", F_HZ, &sph) || ph_target("sphere:r=1.5", F_HZ, &big) ||
        ph_target("plate:a=0.5,b=0.5", F_HZ, &plate))
        return 1;
    printf("# precision study on %s (%s): %d-bit z, %d-bit colour, %d sub-pixel bits as built; 10 GHz, 16 px/lambda\n\n",
           file, base.name, base.z_bits, base.colour_bits, base.subpixel_bits);
    printf("| knob | value | sphere r = 0.3 m, dB | sphere r = 1.5 m, dB | plate 0.5 m, worst dB | frame ms (sphere r=0.3 m, 512 px) | "
           "frame buffer MiB at 1280 x 1024 |\n| --- | ---: | ---: | ---: | ---: | ---: | ---: |\n");
    for (i = 0; i < sizeof zb / sizeof *zb; i++) {
        m = base;
        m.z_bits = zb[i];
        row("z bits", zb[i], &m, &sph, &big, &plate);
    }
    for (i = 0; i < sizeof cb / sizeof *cb; i++) {
        m = base;
        m.colour_bits = cb[i];
        row("colour bits", cb[i], &m, &sph, &big, &plate);
    }
    for (i = 0; i < sizeof sb / sizeof *sb; i++) {
        m = base;
        m.subpixel_bits = sb[i];
        row("sub-pixel bits", sb[i], &m, &sph, &big, &plate);
    }
    gs_mesh_release(&sph);
    gs_mesh_release(&big);
    gs_mesh_release(&plate);
    return 0;
}
