/* The two tracers of the multiple reflections agree: the own BVH and Embree give the same RCS
 * (within 0.01 dB on every row within 40 dB of the sweep's strongest, both polarisations, and the
 * multiple-bounce terms alone likewise) on the dihedral, both trihedrals and the almond, with 2
 * and 3 bounces; and the same hits on random rays against the almond's mesh.  Skipped (77)
 * where the build has no Embree. */
#include "grecosim/run.h"
#include "physics.h"
#include "sbrtest.h"
#include "testutil.h"

static void compare(const gs_machine *mach, const char *spec, double f, const char *th, const char *ph, int bounces)
{
    gs_mesh m;
    gs_rcs_row *rb, *re, *r1;
    size_t nb = 0, ne = 0, n1 = 0, i;
    double top = -INFINITY, worst = 0, worst_term = 0, top_term = -INFINITY;
    int pol, cnt = 0, cnt_term = 0;
    if (ph_target(spec, f, &m))
        return;
    rb = sbrt_run(&m, mach, th, ph, f, bounces, GS_TRACER_BVH, NULL, &nb);
    re = sbrt_run(&m, mach, th, ph, f, bounces, GS_TRACER_EMBREE, NULL, &ne);
    r1 = sbrt_run(&m, mach, th, ph, f, 1, GS_TRACER_BVH, NULL, &n1);
    if (!gt_check(rb && re && r1 && nb == ne && nb == n1, "%s: sweeps ran with both tracers", spec))
        goto done;
    for (i = 0; i < nb; i++)
        for (pol = 0; pol < 2; pol++) {
            if (sbrt_db(rb[i].S.s[pol]) > top)
                top = sbrt_db(rb[i].S.s[pol]);
            if (sbrt_db(rb[i].S.s[pol] - r1[i].S.s[pol]) > top_term)
                top_term = sbrt_db(rb[i].S.s[pol] - r1[i].S.s[pol]);
        }
    for (i = 0; i < nb; i++)
        for (pol = 0; pol < 2; pol++) {
            double e = sbrt_db(re[i].S.s[pol]) - sbrt_db(rb[i].S.s[pol]);
            double complex tb = rb[i].S.s[pol] - r1[i].S.s[pol], te = re[i].S.s[pol] - r1[i].S.s[pol];
            if (sbrt_db(rb[i].S.s[pol]) >= top - 40) {
                cnt++;
                if (fabs(e) > fabs(worst))
                    worst = e;
            }
            if (sbrt_db(tb) >= top_term - 40) {
                double et = sbrt_db(te) - sbrt_db(tb);
                cnt_term++;
                if (fabs(et) > fabs(worst_term))
                    worst_term = et;
            }
        }
    gt_check(cnt > 0 && fabs(worst) <= 0.01,
             "%s, %d bounces, theta %s phi %s: Embree vs own BVH, worst %+.5f dB over %d rows within 40 dB of %.2f dBsm (<= 0.01)",
             spec, bounces, th, ph, worst, cnt, top);
    if (top_term > -INFINITY)
        gt_check(fabs(worst_term) <= 0.01,
                 "%s, %d bounces: the multiple-bounce terms alone, worst %+.5f dB over %d rows within 40 dB of %.2f dBsm (<= 0.01)",
                 spec, bounces, worst_term, cnt_term, top_term);
    else
        printf("     %s: no multiple-bounce term at these aspects (convex)\n", spec);
done:
    free(rb);
    free(re);
    free(r1);
    gs_mesh_release(&m);
}

static void random_rays(void)
{
    gs_mesh m;
    gs_err err;
    gs_tracer *tb = NULL, *te = NULL;
    uint64_t st = 0x9e3779b97f4a7c15ULL;
    int i, n = 20000, same = 0, hits = 0, occ_same = 0;
    double worst_t = 0;
    if (ph_target("almond", 7e9, &m))
        return;
    if (!gt_check(gs_tracer_open(&tb, &m, GS_TRACER_BVH, &err) == GS_OK &&
                      gs_tracer_open(&te, &m, GS_TRACER_EMBREE, &err) == GS_OK,
                  "almond (%zu faces): both tracers built", m.nfaces))
        goto done;
    gt_check(gs_tracer_kind_of(te) == GS_TRACER_EMBREE && gs_tracer_kind_of(tb) == GS_TRACER_BVH,
             "tracer kinds: %s and %s", gs_tracer_kind_name(gs_tracer_kind_of(tb)), gs_tracer_kind_name(gs_tracer_kind_of(te)));
    for (i = 0; i < n; i++) {
        gs_vec3 o = gs_v3(gt_urange(&st, -0.3, 0.3), gt_urange(&st, -0.3, 0.3), gt_urange(&st, -0.3, 0.3));
        gs_vec3 aim = gs_v3(gt_urange(&st, -0.1, 0.14), gt_urange(&st, -0.04, 0.04), gt_urange(&st, -0.015, 0.015));
        gs_vec3 d = gs_v3_unit(gs_v3_sub(aim, o));
        gs_ray_hit h1, h2;
        int a = gs_tracer_intersect(tb, o, d, INFINITY, &h1), b = gs_tracer_intersect(te, o, d, INFINITY, &h2);
        if (a == b && (!a || (h1.face == h2.face || fabs(h1.t - h2.t) < 1e-6)))
            same++;
        if (a && b && fabs(h1.t - h2.t) > worst_t)
            worst_t = fabs(h1.t - h2.t);
        occ_same += gs_tracer_occluded(tb, o, d, INFINITY) == gs_tracer_occluded(te, o, d, INFINITY);
        hits += a;
    }
    /* single-precision traversal may decide a ray through an edge the other way: allow 1 in 1000 */
    gt_check(same >= n - n / 1000, "almond: Embree and own BVH agree on %d of %d random rays (%d hit), worst |dt| %.2e m", same, n,
             hits, worst_t);
    gt_check(occ_same >= n - n / 1000, "almond: any-hit agrees on %d of %d rays", occ_same, n);
done:
    gs_tracer_close(tb);
    gs_tracer_close(te);
    gs_mesh_release(&m);
}

int main(void)
{
    gs_machine mach;
    if (!gs_tracer_have_embree())
        return gt_skip("this build has no Embree (install libembree-dev and rebuild): nothing to compare the own BVH with");
    gs_machine_default(&mach);
    compare(&mach, "dihedral:a=1.5,b=1.5", 3e9, "90", "0:90:5", 2);
    compare(&mach, "dihedral:a=0.5,b=0.3", 10e9, "60:90:15", "10:80:10", 3);
    compare(&mach, "trihedral:a=1.5", 3e9, "40:70:10", "30:60:10", 3);
    compare(&mach, "trihedral:a=1.5,shape=square", 3e9, "45:65:10", "35:55:10", 3);
    compare(&mach, "almond", 7e9, "90", "0:180:30", 3);
    random_rays();
    return gt_finish("test_sbr_embree");
}
