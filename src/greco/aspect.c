/*
 * The aspect pipeline (include/grecosim/aspect.h): the chain of terms and its evaluation.
 */
#include "term.h"

#include "grecosim/mec.h"
#include "grecosim/sbr.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* The chain, in order.  A new term: one file term_NAME.c and one line here. */
static const gs_term *const chain[] = {
    &gs_term_facets,    &gs_term_po,        &gs_term_silhouette, &gs_term_subpixel_edges, &gs_term_materials,
    &gs_term_go_check,  &gs_term_sbr,        &gs_term_edge_currents,
};
#define NTERM (sizeof chain / sizeof chain[0])

struct gs_aspect {
    const gs_mesh *mesh;
    double size_m;             /* the target's largest bounding-box side, m (PO's size check) */
    gs_aspect_opts o;
    int on[NTERM];             /* the term is active */
    void *state[NTERM];
    gs_aspect_ctx ctx;
};

void gs_aspect_opts_init(gs_aspect_opts *o)
{
    memset(o, 0, sizeof *o);
    o->facets.mode = GS_FACETS_AUTO;
    o->po.quad = GS_QUAD_SINC;
    o->po.compute = GS_COMPUTE_C;
    o->po.sweep_direct = 0;
    o->silhouette.on = 1;
    o->subpixel_edges.on = 1;
    o->materials.mats = NULL;
    o->go_check.on = 0;
    o->sbr.bounces = 1;
    o->sbr.tracer = 0; /* GS_TRACER_AUTO */
    o->sbr.rays_per_wavelength = GS_SBR_RAYS_PER_WAVELENGTH;
    o->edge_currents.mode = GS_EDGES_MEC;
    o->edge_currents.first_order = 0;
}

const char *const *gs_aspect_term_names(void)
{
    static const char *names[NTERM + 1];
    size_t i;
    for (i = 0; i < NTERM; i++)
        names[i] = chain[i]->name;
    names[NTERM] = NULL;
    return names;
}

/* ---- warnings ---- */

static const char *const warn_names[GS_WARN_COUNT] = {"po_size", "po_ppw", "silhouette_kr", "subpixel_ppw", "po_res"};

const char *gs_warn_name(int i) { return i >= 0 && i < GS_WARN_COUNT ? warn_names[i] : "?"; }

void gs_warn_join(unsigned w, const char *sep, char *buf, size_t n)
{
    size_t len = 0;
    int i;
    if (n)
        buf[0] = 0;
    for (i = 0; i < GS_WARN_COUNT && len < n; i++)
        if (w & (1u << i))
            len += (size_t)snprintf(buf + len, n - len, "%s%s", len ? sep : "", warn_names[i]);
}

void gs_warn_describe(int i, double x, char *buf, size_t n)
{
    switch (i) {
    case 0:
        snprintf(buf, n, "PO: the target is %.3g wavelengths across (PO holds from %g): results are PO's, not the target's",
                 x, GS_PO_MIN_SIZE_WAVELENGTHS);
        break;
    case 1:
        snprintf(buf, n, "PO pixel sum: %.3g pixels per wavelength used (holds from %g)", x, GS_PO_MIN_PPW);
        break;
    case 2:
        snprintf(buf, n, "silhouette term: k R down to %.3g (holds from %g): faded out below it, to none at %g", x,
                 GS_SIL_KR1, GS_SIL_KR0);
        break;
    case 3:
        snprintf(buf, n, "sub-pixel edges: %.3g pixels per wavelength (hold from %g): dropped", x, GS_SUBPIX_MIN_PPW);
        break;
    case 4:
        snprintf(buf, n, "PO pixel sum: the frame is %.3g pixels across (under %d): drawn again at %d", x,
                 GS_PO_MIN_RES, GS_ASPECT_FINE_RES);
        break;
    default:
        snprintf(buf, n, "unknown warning %d", i);
        break;
    }
}

void gs_aspect_measures_init(gs_aspect_measures *m)
{
    m->warnings = 0;
    m->size_wavelengths = m->ppw = m->sil_kr = m->px = INFINITY;
}

void gs_aspect_measures_merge(gs_aspect_measures *into, const gs_aspect_measures *from)
{
    into->warnings |= from->warnings;
    into->size_wavelengths = fmin(into->size_wavelengths, from->size_wavelengths);
    into->ppw = fmin(into->ppw, from->ppw);
    into->sil_kr = fmin(into->sil_kr, from->sil_kr);
    into->px = fmin(into->px, from->px);
}

double gs_aspect_measures_value(const gs_aspect_measures *m, int i)
{
    switch (i) {
    case 0: return m->size_wavelengths;
    case 1:
    case 3: return m->ppw;
    case 2: return m->sil_kr;
    case 4: return m->px;
    default: return NAN;
    }
}

/* ---- the evaluator ---- */

gs_status gs_aspect_open(gs_aspect **out, const gs_mesh *mesh, const gs_aspect_opts *o, const gs_tracer *tracer,
                         gs_err *err)
{
    gs_aspect *a;
    gs_status st;
    size_t i;

    *out = NULL;
    if (o->edge_currents.mode != GS_EDGES_NONE && o->edge_currents.mode != GS_EDGES_MEC &&
        o->edge_currents.mode != GS_EDGES_BITMAP)
        return gs_err_set(err, GS_ERR_ARG, "aspect: unknown edge-current mode %d", o->edge_currents.mode);
    if (o->po.quad != GS_QUAD_SINC && o->po.quad != GS_QUAD_PLAIN)
        return gs_err_set(err, GS_ERR_ARG, "aspect: unknown quadrature %d", (int)o->po.quad);
    if (o->facets.mode != GS_FACETS_AUTO && o->facets.mode != GS_FACETS_EXACT && o->facets.mode != GS_FACETS_PIXELS)
        return gs_err_set(err, GS_ERR_ARG, "aspect: unknown facet mode %d", o->facets.mode);
    if (o->po.compute != GS_COMPUTE_C && o->po.compute != GS_COMPUTE_OPENCL)
        return gs_err_set(err, GS_ERR_ARG, "aspect: unknown compute back end %d", o->po.compute);
    if (o->sbr.bounces > GS_SBR_MAX_BOUNCES)
        return gs_err_set(err, GS_ERR_ARG, "--bounces: %d is more than %d", o->sbr.bounces, GS_SBR_MAX_BOUNCES);
    if (o->sbr.bounces >= 2 && !tracer)
        return gs_err_set(err, GS_ERR_ARG, "aspect: %d bounces need a tracer", o->sbr.bounces);
    a = calloc(1, sizeof *a);
    if (!a)
        return gs_err_set(err, GS_ERR_NOMEM, "aspect: out of memory");
    a->mesh = mesh;
    {
        gs_vec3 lo, hi;
        gs_mesh_bounds(mesh, &lo, &hi);
        a->size_m = fmax(hi.x - lo.x, fmax(hi.y - lo.y, hi.z - lo.z));
    }
    a->o = *o;
    a->ctx.mesh = mesh;
    a->ctx.o = &a->o;
    a->ctx.tracer = tracer;
    gs_po_frame_init(&a->ctx.pf);
    gs_po_frame_init(&a->ctx.pf_plain);
    for (i = 0; i < NTERM; i++) {
        a->on[i] = chain[i]->active(&a->o, mesh);
        if (!a->on[i])
            continue;
        if (chain[i]->state_size && !(a->state[i] = calloc(1, chain[i]->state_size))) {
            st = gs_err_set(err, GS_ERR_NOMEM, "aspect: out of memory");
            goto fail;
        }
        if (chain[i]->open && (st = chain[i]->open(a->state[i], mesh, &a->o, err))) {
            goto fail;
        }
    }
    *out = a;
    return GS_OK;
fail:
    gs_aspect_close(a);
    return st;
}

void gs_aspect_close(gs_aspect *a)
{
    size_t i;
    if (!a)
        return;
    for (i = 0; i < NTERM; i++) {
        if (a->state[i] && chain[i]->release)
            chain[i]->release(a->state[i]);
        free(a->state[i]);
    }
    gs_po_frame_release(&a->ctx.pf);
    gs_po_frame_release(&a->ctx.pf_plain);
    free(a->ctx.sil_fade);
    free(a->ctx.subpix_on);
    free(a->ctx.ipo);
    free(a->ctx.freqs);
    free(a->ctx.ibi);
    free(a);
}

unsigned gs_aspect_frames_wanted(const gs_aspect *a)
{
    unsigned w = GS_FRAME_NORMAL;
    int all_facets = 0, colours = 0;
    size_t i;
    for (i = 0; i < NTERM; i++) {
        if (chain[i] == &gs_term_materials && a->on[i] && gs_term_materials_classes(a->state[i], NULL) > 1)
            w |= GS_FRAME_ID;
        if (chain[i] == &gs_term_facets && a->on[i] && gs_term_facets_wants_frame(a->state[i])) {
            w |= GS_FRAME_FACES;
            all_facets = gs_term_facets_covers_all(a->state[i], &a->o);
        }
        /* the terms that read the GRECO frame's colours (normals), not only its depth */
        if (a->on[i] && (chain[i] == &gs_term_materials || chain[i] == &gs_term_go_check ||
                         (chain[i] == &gs_term_sbr && a->o.sbr.bounces >= 2) ||
                         (chain[i] == &gs_term_edge_currents && a->o.edge_currents.mode == GS_EDGES_BITMAP)))
            colours = 1;
    }
    /* every face on the facet path and no term reading normals: the face-ID frame's depth (the
     * GRECO frame's, bit for bit) is all the chain needs */
    if (all_facets && !colours)
        w &= ~GS_FRAME_NORMAL;
    return w;
}

void gs_aspect_id_classes(const gs_aspect *a, const uint16_t **face_class, int *nclass)
{
    size_t i;
    *face_class = NULL;
    *nclass = 1;
    for (i = 0; i < NTERM; i++)
        if (chain[i] == &gs_term_materials && a->on[i])
            *nclass = gs_term_materials_classes(a->state[i], face_class);
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Per-row validity of the chain as a whole: the target's size L (m) against the wavelength. */
static void po_size_check(gs_aspect_ctx *c, double L)
{
    size_t f;
    for (f = 0; f < c->in->nfreq; f++) {
        double size = L * c->in->freq_hz[f] / GS_C0;
        if (size < GS_PO_MIN_SIZE_WAVELENGTHS) {
            c->rows[f].warnings |= GS_WARN_PO_SIZE;
            c->out->meas.size_wavelengths = fmin(c->out->meas.size_wavelengths, size);
        }
    }
}

gs_status gs_aspect_eval(gs_aspect *a, const gs_aspect_in *in, gs_rcs_row *rows, gs_aspect_out *out, gs_err *err)
{
    gs_aspect_ctx *c = &a->ctx;
    gs_aspect_out tmp;
    size_t i, f, nf = in->nfreq;
    gs_status st;
    double t0, t;
    int done_s = 0;

    if (!out)
        out = &tmp;
    memset(out, 0, sizeof *out);
    gs_aspect_measures_init(&out->meas);
    if (nf > c->cap) {
        double *sf = realloc(c->sil_fade, nf * sizeof *sf);
        unsigned char *so;
        double complex *ip, *bi;
        double *fr;
        if (sf)
            c->sil_fade = sf;
        so = realloc(c->subpix_on, nf * sizeof *so);
        if (so)
            c->subpix_on = so;
        ip = realloc(c->ipo, nf * sizeof *ip);
        if (ip)
            c->ipo = ip;
        fr = realloc(c->freqs, nf * sizeof *fr);
        if (fr)
            c->freqs = fr;
        bi = realloc(c->ibi, 4 * nf * sizeof *bi);
        if (bi)
            c->ibi = bi;
        if (!sf || !so || !ip || !fr || !bi)
            return gs_err_set(err, GS_ERR_NOMEM, "aspect: out of memory");
        c->cap = nf;
    }
    memcpy(c->freqs, in->freq_hz, nf * sizeof *c->freqs);
    c->nfreq = nf;
    c->in = in;
    c->rows = rows;
    c->out = out;
    c->model = a->o.po.quad == GS_QUAD_SINC;
    c->rim = NULL;
    c->ef = NULL;
    c->sil_partial = 0;
    c->has_plain = 0;
    c->pixmap = NULL;
    c->all_flat = 0;
    c->facet_face = NULL;
    c->facet_state = NULL;
    c->polarimetric = 0;
    /* a receiver at the transmitter is the monostatic aspect */
    c->bistatic = in->bistatic && !(in->rx_theta_deg == in->theta_deg && in->rx_phi_deg == in->phi_deg);
    if (c->bistatic) {
        const char *mono = gs_aspect_monostatic_only(a);
        if (mono)
            return gs_err_set(err, GS_ERR_ARG, "bistatic: the %s term is monostatic-only (turn it off)", mono);
        if (!in->fb_rx || !in->v_rx)
            return gs_err_set(err, GS_ERR_ARG, "bistatic: no receiver frame");
    }
    for (f = 0; f < nf; f++) {
        c->sil_fade[f] = 1.0;
        c->subpix_on[f] = 1;
        c->ipo[f] = 0;
        memset(&rows[f], 0, sizeof rows[f]); /* padding too: rows compare bytewise */
        rows[f].theta_deg = in->theta_deg;
        rows[f].phi_deg = in->phi_deg;
        rows[f].freq_hz = in->freq_hz[f];
        rows[f].go_m2 = NAN;
        rows[f].go_kind = 0;
        rows[f].rx_theta_deg = in->bistatic ? in->rx_theta_deg : in->theta_deg;
        rows[f].rx_phi_deg = in->bistatic ? in->rx_phi_deg : in->phi_deg;
        if (c->bistatic) {
            int p;
            for (p = 0; p < GS_NPOL; p++)
                c->ibi[4 * f + (size_t)p] = 0;
        }
    }
    po_size_check(c, a->size_m);
    /* every term prepares before any adds */
    for (i = 0; i < NTERM; i++) {
        if (!a->on[i] || !chain[i]->prepare)
            continue;
        t0 = now_s();
        if ((st = chain[i]->prepare(a->state[i], c, err)))
            return st;
        t = now_s() - t0;
        if (chain[i] == &gs_term_sbr)
            out->times.trace_s += t;
        else
            out->times.prepare_s += t;
    }
    t0 = now_s();
    for (i = 0; i <= NTERM; i++) {
        if (!done_s && (i == NTERM || chain[i]->stage == GS_TERM_S)) {
            /* the surface integral becomes S, in one place */
            for (f = 0; f < nf; f++) {
                if (c->bistatic) {
                    /* S_pq = -j (2 sqrt(pi) / lambda) I_pq (include/grecosim/bistatic.h) */
                    double complex scale = -I * 2.0 * sqrt(GS_PI) * in->freq_hz[f] / GS_C0;
                    int p;
                    for (p = 0; p < GS_NPOL; p++)
                        rows[f].S.s[p] = scale * c->ibi[4 * f + (size_t)p];
                } else {
                    gs_po_smatrix_pec(c->ipo[f], in->freq_hz[f], &rows[f].S);
                }
            }
            done_s = 1;
        }
        if (i == NTERM)
            break;
        if (a->on[i] && chain[i]->add && (st = chain[i]->add(a->state[i], c, err)))
            return st;
    }
    out->times.add_s = now_s() - t0;
    for (f = 0; f < nf; f++)
        out->meas.warnings |= rows[f].warnings;
    return GS_OK;
}

void gs_aspect_opts_bistatic(gs_aspect_opts *o)
{
    o->facets.mode = GS_FACETS_PIXELS;
    o->silhouette.on = 0;
    o->materials.mats = NULL;
    o->go_check.on = 0;
    o->sbr.bounces = 1;
    o->edge_currents.mode = GS_EDGES_NONE;
}

const char *gs_aspect_monostatic_only(const gs_aspect *a)
{
    size_t i;
    for (i = 0; i < NTERM; i++)
        if (a->on[i] && chain[i] != &gs_term_po && chain[i] != &gs_term_subpixel_edges &&
            !(chain[i] == &gs_term_facets && a->o.facets.mode == GS_FACETS_PIXELS))
            return chain[i]->name;
    return NULL;
}

gs_status gs_aspect_plain_frame(gs_aspect_ctx *c, const gs_po_frame **pf, gs_err *err)
{
    gs_status st;
    if (!c->has_plain) {
        if ((st = gs_aspect_decode(c, &c->pf_plain, 0, err)))
            return st;
        c->has_plain = 1;
    }
    *pf = &c->pf_plain;
    return GS_OK;
}

gs_status gs_aspect_decode(gs_aspect_ctx *c, gs_po_frame *pf, int window, gs_err *err)
{
    /* flat faces are never tapered: a mesh whose faces are all flat has no window at all */
    return gs_po_frame_decode_map_mt(pf, c->in->fb, c->in->v, window && !c->all_flat, c->pixmap, c->in->threads, err);
}

const gs_po_frame *gs_aspect_po_frame(const gs_aspect *a) { return &a->ctx.pf; }

void gs_aspect_pixel_terms(const gs_aspect *a, double freq_hz, double complex *po)
{
    const gs_aspect_ctx *c = &a->ctx;
    const gs_po_frame *pf = &c->pf;
    double s = 1.0;
    size_t i;
    /* the window as the last evaluation faded it: at the frequency nearest freq_hz */
    if (c->sil_partial && c->nfreq) {
        size_t f, best = 0;
        for (f = 1; f < c->nfreq; f++)
            if (fabs(c->freqs[f] - freq_hz) < fabs(c->freqs[best] - freq_hz))
                best = f;
        s = c->sil_fade[best];
    }
    if (s < 1.0 && c->has_plain) {
        const gs_po_frame *pp = &c->pf_plain;
        for (i = 0; i < pf->n; i++)
            po[pf->pix[i]] = s * gs_po_pixel_term(pf, a->o.po.quad, freq_hz, i);
        for (i = 0; i < pp->n; i++)
            po[pp->pix[i]] += (1.0 - s) * gs_po_pixel_term(pp, a->o.po.quad, freq_hz, i);
        return;
    }
    for (i = 0; i < pf->n; i++)
        po[pf->pix[i]] = gs_po_pixel_term(pf, a->o.po.quad, freq_hz, i);
}
