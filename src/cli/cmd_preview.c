/*
 * grecosim preview: the frame buffer as the machine's colour table shows it, live in a GLFW
 * window, with the RCS of the aspect on screen.
 *
 * Window layout (framebuffer pixels, GL window coordinates: x right, y up, row 0 at the bottom):
 * the top PREVIEW_BAND rows hold the readout; the rest, rows 0 .. H - PREVIEW_BAND - 1, is the
 * image area, of A_w = W by A_h = H - PREVIEW_BAND pixels.  A frame of w x h pixels is shown at an
 * integer magnification s = max(1, min(floor(A_w / w), floor(A_h / h))) when it fits (k = 1), or
 * else every k-th frame pixel at s = 1 with k = max(ceil(w / A_w), ceil(h / A_h)).  Shown size
 * dw = s ceil(w / k), dh = s ceil(h / k), lower-left corner ox = (A_w - dw) / 2, oy = (A_h - dh) / 2
 * (integer division).  Window pixel (X, Y) with ox <= X < ox + dw, oy <= Y < oy + dh shows frame
 * pixel (i, j) = (k floor((X - ox) / s), k floor((Y - oy) / s)) (frame row 0 bottom, as the
 * buffers); the rest of the image area is PREVIEW_BG.  A screenshot is the whole window, top row
 * first, so window row Y is screenshot row H - 1 - Y.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grecosim/run.h"
#include "cli.h"
#include "grecosim/io.h"
#include "grecosim/render.h"
#include "grecosim/sim.h"
#include "grecosim/targets.h"

/* Declared in cli.h once the command is wired in; repeated here so this file stands alone. */

#ifdef GS_HAVE_GLFW
#include <GLFW/glfw3.h>

#include "preview_font.h"
#endif

static cli_opt preview_opts[] = {
    {"target", "SPEC", "built-in target, e.g. almond (see 'grecosim targets')", NULL, NULL},
    {"model", "FILE", "model file: .stl or .obj (metres, or --unit), or .igs/.iges (IGES NURBS, its units)", NULL, NULL},
    CLI_UNIT_OPTS,
    {"freq", "F", "frequency, Hz (default 9.92e9): RCS, PO view, pixel size with --ppw, chordal error", NULL, NULL},
    {"ppw", "P", "pixels per wavelength at --freq (default 16; scrolling changes it)", NULL, NULL},
    {"res", "N", "pixels across the larger projected extent instead of --ppw (scrolling changes it)", NULL, NULL},
    {"max-res", "N", "largest image width or height, pixels (default 4096, at most 8192)", NULL, NULL},
    {"chord", "M", "chordal error of built-in targets, m (default wavelength/300)", NULL, NULL},
    {"machine", "NAME|FILE", "accelerator description: a name (vgx: machines/vgx.ini in the data folders) or a file (default hw/machines/default.ini, built in)", NULL, NULL},
    {"renderer", "R", "fast (the functional path, default) or sim (the cycle-level model)", NULL, NULL},
    {"theta", "T", "theta of the radar direction, degrees (default 90)", NULL, NULL},
    {"phi", "P", "phi of the radar direction, degrees (default 0)", NULL, NULL},
    {"size", "WxH", "window size, pixels (default 1024x720)", NULL, NULL},
    {"view", "V", "first view: colour, depth or po (default colour)", NULL, NULL},
    {"frames", "N", "render N updates (phi + 1 degree each after the first), print the rate, exit", NULL, NULL},
    {"screenshot", "FILE", "with --frames: save the window after the last update as binary PPM", NULL, NULL},
    {"json", "FILE", "with --frames: write the last update's readout as JSON (theta_deg, phi_deg, freq_hz, rcs_dbsm VV and HH, warnings)", NULL, NULL},
    CLI_TERM_OPTS,
    {NULL, NULL, NULL, NULL, NULL}};

cli_cmd cli_cmd_preview = {"preview",
                           "(--target SPEC | --model FILE) [--freq F] [--machine NAME|FILE] [--renderer fast|sim]\n"
                           "                        [--theta T --phi P] [--ppw P | --res N] [--size WxH]\n"
                           "                        [--frames N [--screenshot FILE.ppm]]",
                           "a live window on the frame buffer through the colour table, with the RCS",
                           "Open a window showing the frame buffer as it leaves the machine's colour table, with\n"
                           "theta, phi, frequency, the RCS (VV, HH, dBsm; the rcs command's default chain) and the\n"
                           "frame time.  Drag to turn the aspect, scroll to zoom, 'h' lists the keys.  --frames N\n"
                           "renders N updates and exits (a benchmark; --screenshot saves the window).  Needs a\n"
                           "display: under no X server, run it under xvfb-run.",
                           preview_opts,
                           cmd_preview};

#ifndef GS_HAVE_GLFW

int cmd_preview(cli_cmd *cmd)
{
    (void)cmd;
    return cli_usage_error("preview: this build has no GLFW");
}

#else

/* Layout, framebuffer pixels (see the top of the file). */
#define PREVIEW_TEXT_SCALE 2
#define PREVIEW_LINE (PREVIEW_CELL_H * PREVIEW_TEXT_SCALE)
#define PREVIEW_LINES 4
#define PREVIEW_BAND (PREVIEW_LINES * PREVIEW_LINE + 8)
static const uint8_t PREVIEW_BG[3] = {40, 40, 48};
static const uint8_t BAND_BG[3] = {0, 0, 0};
static const uint8_t TEXT_FG[3] = {255, 255, 160};

enum { VIEW_COLOUR, VIEW_DEPTH, VIEW_PO, NVIEW };
static const char *view_names[NVIEW] = {"colour (normals)", "depth", "PO |term| dB"};
enum { MAP_MACHINE, MAP_JET, MAP_HOT, MAP_BANDS, MAP_INVERT, NMAP };
static const char *map_names[NMAP] = {"machine", "jet", "hot", "bands", "inverted"};

/* PO view range: 0 dB is a pixel of D^2 (a flat pixel facing the radar), -PO_DB_RANGE the floor. */
#define PO_DB_RANGE 40.0

typedef struct preview {
    /* inputs */
    gs_mesh mesh;
    gs_machine mach;
    gs_renderer_fn render;
    int sim;
    double freq_hz, theta_deg, phi_deg, ppw, res;
    int use_res, max_res;
    double theta0, phi0, ppw0, res0; /* what 'r' resets to */
    int view, map;
    int help;
    /* per update: the aspect through the rcs command's chain (gs_eval) */
    gs_rcs_job job;
    gs_eval *ev;
    gs_rcs_row row;        /* the readout */
    const gs_view *vp;     /* the evaluator's view and frame */
    const gs_frame *fbp;
    int capped;
    gs_frame disp;         /* a scalar view's codes in all three channels */
    double complex *pot;   /* the PO view: each pixel's term */
    size_t pot_cap;
    gs_colourtable ct;
    double t_render, t_decode, t_sum, t_host, sim_frame_s;
    uint8_t *img;      /* the frame through the colour table, top row first, w*h*3 */
    size_t img_cap;
    uint8_t *win;      /* the window, row 0 bottom, W*H*3 */
    size_t win_cap;
    int W, H;
    int s, k, ox, oy;  /* the frame's placement in the image area */
    /* mouse */
    int dragging;
    double mx, my;
    int dirty;
} preview;

static char glfw_msg[256];
static void on_glfw_error(int code, const char *desc)
{
    (void)code;
    snprintf(glfw_msg, sizeof glfw_msg, "%s", desc ? desc : "");
}

/* Pseudo-colour maps of u in [0, 1]. */
static void map_colour(int map, double u, uint8_t rgb[3])
{
    double r, g, b;
    switch (map) {
    case MAP_JET:
        r = 1.5 - fabs(4 * u - 3);
        g = 1.5 - fabs(4 * u - 2);
        b = 1.5 - fabs(4 * u - 1);
        break;
    case MAP_HOT:
        r = 3 * u;
        g = 3 * u - 1;
        b = 3 * u - 2;
        break;
    case MAP_BANDS: { /* 8 cycles of a hue wheel: contours of the value */
        double hsv = fmod(u * 8, 1.0) * 6;
        r = fabs(hsv - 3) - 1;
        g = 2 - fabs(hsv - 2);
        b = 2 - fabs(hsv - 4);
        break;
    }
    case MAP_INVERT:
    default:
        r = g = b = 1 - u;
        break;
    }
#define CL(x) ((uint8_t)lround(255 * ((x) < 0 ? 0 : (x) > 1 ? 1 : (x))))
    rgb[0] = CL(r);
    rgb[1] = CL(g);
    rgb[2] = CL(b);
#undef CL
}

/* The colour table: the machine's (its ramp and gamma), or a pseudo-colour map loaded into its
 * entries (the gamma map stays the machine's). */
static void load_table(preview *p)
{
    int e;
    gs_colourtable_init(&p->ct, &p->mach);
    if (p->map == MAP_MACHINE)
        return;
    for (e = 0; e < p->ct.entries; e++) {
        uint8_t c[3];
        map_colour(p->map, (double)e / (p->ct.entries - 1), c);
        gs_colourtable_set(&p->ct, e, c[0], c[1], c[2]);
    }
}

static void preview_req(const preview *p, gs_view_req *req)
{
    req->freq_hz = p->freq_hz;
    req->ppw = p->ppw;
    req->res = p->use_res ? (int)lround(p->res) : 0;
    req->max_res = p->max_res;
    req->margin_px = 2;
}

/* Render the aspect and compute the RCS with the rcs command's chain (gs_eval: the same view,
 * frames and terms as gs_rcs_run), from the one frame. */
static gs_status update_frame(preview *p, gs_err *err)
{
    gs_view_req req;
    gs_rcs_times tm;
    gs_status st;
    preview_req(p, &req);
    if ((st = gs_eval_aspect(p->ev, p->theta_deg, p->phi_deg, &req, &p->row, &tm, err)))
        return st;
    p->vp = gs_eval_view(p->ev);
    p->fbp = gs_eval_frame(p->ev);
    p->capped = tm.capped;
    p->t_render = tm.render_s;
    p->t_decode = tm.decode_s;
    p->t_sum = tm.sum_s;
    p->sim_frame_s = tm.sim_frame_s;
    return GS_OK;
}

static int grow(uint8_t **buf, size_t *cap, size_t n)
{
    if (n <= *cap)
        return 0;
    free(*buf);
    *buf = malloc(n);
    *cap = *buf ? n : 0;
    return *buf ? 0 : -1;
}

/* The frame through the colour table into p->img (top row first): the colour buffer itself, or
 * a scalar view written as one code into all three channels (the table's entry then gives the
 * pseudo-colour): depth 1 + round((2^b - 2)(1 - d)) (near bright), PO magnitude
 * 1 + round((2^b - 2)(1 + dB / 40)) clamped, dB = 20 log10(|term| / D^2); uncovered pixels 0. */
static gs_status frame_image(preview *p, gs_err *err)
{
    const gs_frame *fb = p->fbp;
    size_t n = (size_t)fb->width * (size_t)fb->height, i;
    unsigned cmax = (1u << fb->colour_bits) - 1;
    if (grow(&p->img, &p->img_cap, 3 * n))
        return gs_err_set(err, GS_ERR_NOMEM, "preview: out of memory");
    if (p->view == VIEW_COLOUR) {
        gs_colourtable_image(&p->ct, fb, p->img);
        return GS_OK;
    }
    if (p->disp.width != fb->width || p->disp.height != fb->height || p->disp.colour_bits != fb->colour_bits) {
        gs_frame_release(&p->disp);
        if (gs_frame_alloc(&p->disp, fb->width, fb->height, &p->mach))
            return gs_err_set(err, GS_ERR_NOMEM, "preview: out of memory");
    }
    memset(p->disp.rgb, 0, 3 * n * sizeof *p->disp.rgb);
    if (p->view == VIEW_DEPTH) {
        for (i = 0; i < n; i++)
            if (gs_frame_covered(fb, i)) {
                double d = gs_hw_decode_depth(fb, fb->z[i]);
                unsigned c = 1 + (unsigned)lround((cmax - 1) * (1 - d));
                p->disp.rgb[3 * i] = p->disp.rgb[3 * i + 1] = p->disp.rgb[3 * i + 2] = (uint16_t)c;
            }
    } else {
        double d2 = p->vp->pixel_m * p->vp->pixel_m;
        if (n > p->pot_cap) {
            free(p->pot);
            p->pot = malloc(n * sizeof *p->pot);
            p->pot_cap = p->pot ? n : 0;
            if (!p->pot)
                return gs_err_set(err, GS_ERR_NOMEM, "preview: out of memory");
        }
        memset(p->pot, 0, n * sizeof *p->pot);
        gs_aspect_pixel_terms(gs_eval_chain(p->ev), p->freq_hz, p->pot);
        for (i = 0; i < n; i++) {
            double a, db, u;
            unsigned c;
            if (!gs_frame_covered(fb, i))
                continue;
            a = cabs(p->pot[i]) / d2;
            db = a > 0 ? 20 * log10(a) : -PO_DB_RANGE;
            u = 1 + db / PO_DB_RANGE;
            u = u < 0 ? 0 : u > 1 ? 1 : u;
            c = 1 + (unsigned)lround((cmax - 1) * u);
            p->disp.rgb[3 * i] = p->disp.rgb[3 * i + 1] = p->disp.rgb[3 * i + 2] = (uint16_t)c;
        }
    }
    gs_colourtable_image(&p->ct, &p->disp, p->img);
    return GS_OK;
}

static void fill_rect(preview *p, int x0, int y0, int x1, int y1, const uint8_t c[3])
{
    int x, y;
    for (y = y0 < 0 ? 0 : y0; y < y1 && y < p->H; y++)
        for (x = x0 < 0 ? 0 : x0; x < x1 && x < p->W; x++) {
            uint8_t *q = p->win + 3 * ((size_t)y * p->W + x);
            q[0] = c[0];
            q[1] = c[1];
            q[2] = c[2];
        }
}

static void text_line(preview *p, int line, const char *s)
{
    preview_text(p->win, p->W, p->H, 6, 4 + line * PREVIEW_LINE, PREVIEW_TEXT_SCALE, s, TEXT_FG);
}

static const char *help_lines[] = {"keys:",
                                   "  drag         turn the aspect (theta, phi)",
                                   "  arrows       phi / theta by 1 degree",
                                   "  scroll + -   zoom (pixels per wavelength)",
                                   "  1 2 3 v      view: colour, depth, PO dB",
                                   "  m            colour table map",
                                   "  r            reset the aspect and zoom",
                                   "  h            this help",
                                   "  q Esc        quit",
                                   NULL};

/* The whole window into p->win (row 0 bottom). */
static gs_status compose(preview *p, gs_err *err)
{
    int w = p->fbp->width, h = p->fbp->height, aw = p->W, ah = p->H - PREVIEW_BAND, dw, dh, X, Y;
    char line[256];
    double dbv, dbh;
    const gs_smatrix S = p->row.S;
    if (ah < 1)
        ah = 1;
    if (grow(&p->win, &p->win_cap, 3 * (size_t)p->W * (size_t)p->H))
        return gs_err_set(err, GS_ERR_NOMEM, "preview: out of memory");
    if (w <= aw && h <= ah) {
        p->k = 1;
        p->s = aw / w < ah / h ? aw / w : ah / h;
        if (p->s < 1)
            p->s = 1;
    } else {
        int kx = (w + aw - 1) / aw, ky = (h + ah - 1) / ah;
        p->s = 1;
        p->k = kx > ky ? kx : ky;
    }
    dw = p->s * ((w + p->k - 1) / p->k);
    dh = p->s * ((h + p->k - 1) / p->k);
    p->ox = (aw - dw) / 2;
    p->oy = (ah - dh) / 2;
    fill_rect(p, 0, 0, p->W, ah, PREVIEW_BG);
    fill_rect(p, 0, ah, p->W, p->H, BAND_BG);
    for (Y = p->oy < 0 ? 0 : p->oy; Y < p->oy + dh && Y < ah; Y++) {
        int j = p->k * ((Y - p->oy) / p->s);
        const uint8_t *src = p->img + 3 * (size_t)(h - 1 - j) * (size_t)w;
        uint8_t *dst = p->win + 3 * (size_t)Y * (size_t)p->W;
        for (X = p->ox < 0 ? 0 : p->ox; X < p->ox + dw && X < aw; X++) {
            int i = p->k * ((X - p->ox) / p->s);
            memcpy(dst + 3 * X, src + 3 * i, 3);
        }
    }
    dbv = gs_dbsm(creal(S.s[GS_POL_VV]) * creal(S.s[GS_POL_VV]) + cimag(S.s[GS_POL_VV]) * cimag(S.s[GS_POL_VV]));
    dbh = gs_dbsm(creal(S.s[GS_POL_HH]) * creal(S.s[GS_POL_HH]) + cimag(S.s[GS_POL_HH]) * cimag(S.s[GS_POL_HH]));
    snprintf(line, sizeof line, "theta %.1f  phi %.1f  f %.4g GHz", p->theta_deg, p->phi_deg, p->freq_hz / 1e9);
    text_line(p, 0, line);
    snprintf(line, sizeof line, "RCS VV %.2f dBsm  HH %.2f dBsm", dbv, dbh);
    text_line(p, 1, line);
    if (p->sim)
        snprintf(line, sizeof line, "frame %.1f ms host, %.3g ms simulated", 1e3 * p->t_host, 1e3 * p->sim_frame_s);
    else
        snprintf(line, sizeof line, "frame %.1f ms host (render %.1f, PO %.1f)", 1e3 * p->t_host, 1e3 * p->t_render,
                 1e3 * (p->t_decode + p->t_sum));
    text_line(p, 2, line);
    snprintf(line, sizeof line, "%dx%d px, %.3g ppw%s%s  %s / %s  h: keys", w, h, GS_C0 / p->freq_hz / p->vp->pixel_m,
             p->capped ? " (capped)" : "", p->k > 1 ? " (1:k)" : "", view_names[p->view], map_names[p->map]);
    text_line(p, 3, line);
    if (p->help) {
        static const uint8_t box[3] = {0, 0, 0};
        int n, y0;
        for (n = 0; help_lines[n]; n++)
            ;
        y0 = ah - 10 - (n * PREVIEW_LINE + 12);
        fill_rect(p, 10, y0, 10 + 46 * PREVIEW_CELL_W * PREVIEW_TEXT_SCALE, ah - 10, box);
        for (n = 0; help_lines[n]; n++)
            preview_text(p->win, p->W, p->H, 16, PREVIEW_BAND + 16 + n * PREVIEW_LINE, PREVIEW_TEXT_SCALE, help_lines[n],
                         TEXT_FG);
    }
    return GS_OK;
}

/* One update: render, RCS, image, window. */
static gs_status update(preview *p, GLFWwindow *w, gs_err *err)
{
    gs_status st;
    double t0 = cli_now();
    glfwGetFramebufferSize(w, &p->W, &p->H);
    if (p->W < 1 || p->H < 1)
        return GS_OK;
    if ((st = update_frame(p, err)) || (st = frame_image(p, err)))
        return st;
    p->t_host = cli_now() - t0;
    if ((st = compose(p, err)))
        return st;
    glViewport(0, 0, p->W, p->H);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glRasterPos2f(-1, -1);
    glDrawPixels(p->W, p->H, GL_RGB, GL_UNSIGNED_BYTE, p->win);
    return GS_OK;
}

/* The readout of the last update as JSON. */
static gs_status write_json(const preview *p, const char *path, gs_err *err)
{
    gs_outfile o;
    gs_status st;
    char w[256];
    int q;
    if ((st = gs_outfile_open(&o, path, err)))
        return st;
    fprintf(o.f, "{\"theta_deg\": %.10g, \"phi_deg\": %.10g, \"freq_hz\": %.10g, \"rcs_dbsm\": {", p->row.theta_deg,
            p->row.phi_deg, p->row.freq_hz);
    for (q = 0; q < 2; q++) {
        double complex x = p->row.S.s[q == 0 ? GS_POL_VV : GS_POL_HH];
        double db = gs_dbsm(creal(x) * creal(x) + cimag(x) * cimag(x));
        if (isfinite(db))
            fprintf(o.f, "%s\"%s\": %.10g", q ? ", " : "", q ? "HH" : "VV", db);
        else
            fprintf(o.f, "%s\"%s\": null", q ? ", " : "", q ? "HH" : "VV");
    }
    gs_warn_join(p->row.warnings, "\", \"", w, sizeof w);
    fprintf(o.f, "}, \"warnings\": [%s%s%s]}\n", w[0] ? "\"" : "", w, w[0] ? "\"" : "");
    return gs_outfile_commit(&o, err);
}

static gs_status screenshot(preview *p, const char *path, gs_err *err)
{
    gs_outfile o;
    gs_status st;
    uint8_t *buf = malloc(3 * (size_t)p->W * (size_t)p->H);
    int y;
    if (!buf)
        return gs_err_set(err, GS_ERR_NOMEM, "preview: out of memory");
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_BACK);
    glReadPixels(0, 0, p->W, p->H, GL_RGB, GL_UNSIGNED_BYTE, buf);
    if ((st = gs_outfile_open(&o, path, err))) {
        free(buf);
        return st;
    }
    fprintf(o.f, "P6\n%d %d\n255\n", p->W, p->H);
    for (y = p->H - 1; y >= 0; y--)
        fwrite(buf + 3 * (size_t)y * (size_t)p->W, 3, (size_t)p->W, o.f);
    free(buf);
    return gs_outfile_commit(&o, err);
}

static void on_key(GLFWwindow *w, int key, int scancode, int action, int mods)
{
    preview *p = glfwGetWindowUserPointer(w);
    (void)scancode;
    if (action == GLFW_RELEASE)
        return;
    switch (key) {
    case GLFW_KEY_ESCAPE:
    case GLFW_KEY_Q: glfwSetWindowShouldClose(w, 1); return;
    case GLFW_KEY_1: p->view = VIEW_COLOUR; break;
    case GLFW_KEY_2: p->view = VIEW_DEPTH; break;
    case GLFW_KEY_3: p->view = VIEW_PO; break;
    case GLFW_KEY_V: p->view = (p->view + 1) % NVIEW; break;
    case GLFW_KEY_M:
        p->map = (p->map + ((mods & GLFW_MOD_SHIFT) ? NMAP - 1 : 1)) % NMAP;
        load_table(p);
        break;
    case GLFW_KEY_H: p->help = !p->help; break;
    case GLFW_KEY_R:
        p->theta_deg = p->theta0;
        p->phi_deg = p->phi0;
        p->ppw = p->ppw0;
        p->res = p->res0;
        break;
    case GLFW_KEY_LEFT: p->phi_deg -= 1; break;
    case GLFW_KEY_RIGHT: p->phi_deg += 1; break;
    case GLFW_KEY_UP: p->theta_deg -= 1; break;
    case GLFW_KEY_DOWN: p->theta_deg += 1; break;
    case GLFW_KEY_EQUAL:
    case GLFW_KEY_KP_ADD: p->ppw *= 1.25; p->res *= 1.25; break;
    case GLFW_KEY_MINUS:
    case GLFW_KEY_KP_SUBTRACT: p->ppw /= 1.25; p->res /= 1.25; break;
    default: return;
    }
    if (p->theta_deg < 0) p->theta_deg = 0;
    if (p->theta_deg > 180) p->theta_deg = 180;
    p->dirty = 1;
}

static void on_button(GLFWwindow *w, int button, int action, int mods)
{
    preview *p = glfwGetWindowUserPointer(w);
    (void)mods;
    if (button != GLFW_MOUSE_BUTTON_LEFT)
        return;
    p->dragging = action == GLFW_PRESS;
    glfwGetCursorPos(w, &p->mx, &p->my);
}

static void on_cursor(GLFWwindow *w, double x, double y)
{
    preview *p = glfwGetWindowUserPointer(w);
    if (!p->dragging)
        return;
    /* half a degree a pixel: right turns phi up, down turns theta up */
    p->phi_deg -= 0.5 * (x - p->mx);
    p->theta_deg += 0.5 * (y - p->my);
    if (p->theta_deg < 0) p->theta_deg = 0;
    if (p->theta_deg > 180) p->theta_deg = 180;
    p->phi_deg = fmod(p->phi_deg, 360.0);
    p->mx = x;
    p->my = y;
    p->dirty = 1;
}

static void on_scroll(GLFWwindow *w, double dx, double dy)
{
    preview *p = glfwGetWindowUserPointer(w);
    double f = pow(1.1, dy);
    (void)dx;
    p->ppw *= f;
    p->res *= f;
    if (p->res < 4) p->res = 4;
    if (p->res > p->max_res) p->res = p->max_res;
    if (p->ppw < 0.5) p->ppw = 0.5;
    if (p->ppw > 256) p->ppw = 256;
    p->dirty = 1;
}

static void on_resize(GLFWwindow *w, int width, int height)
{
    preview *p = glfwGetWindowUserPointer(w);
    (void)width;
    (void)height;
    p->dirty = 1;
}

int cmd_preview(cli_cmd *cmd)
{
    static preview pv; /* the colour table is large */
    preview *p = &pv;
    gs_err err = {{0}};
    gs_status st = GS_OK;
    GLFWwindow *win = NULL;
    const char *s, *shot = cli_get(cmd, "screenshot"), *json = cli_get(cmd, "json");
    long frames = 0, maxres = 4096, res = 0, W = 1024, H = 720;
    int rc = CLI_EXIT_OK;

    memset(p, 0, sizeof *p);
    p->freq_hz = 9.92e9;
    p->theta_deg = 90;
    p->ppw = 16;
    if (cli_double(cmd, "freq", 9.92e9, 1, &p->freq_hz) || cli_double(cmd, "ppw", 16, 1, &p->ppw) ||
        cli_long(cmd, "res", 0, 1, 65536, &res) || cli_long(cmd, "max-res", 4096, 8, GS_HW_MAX_VIEWPORT, &maxres) ||
        cli_long(cmd, "frames", 0, 1, 100000000, &frames) || cli_renderer(cmd, &p->render))
        return CLI_EXIT_USAGE;
    if ((s = cli_get(cmd, "theta")) && gs_parse_double(s, &p->theta_deg))
        return cli_usage_error("--theta: '%s' is not a finite number", s);
    if ((s = cli_get(cmd, "phi")) && gs_parse_double(s, &p->phi_deg))
        return cli_usage_error("--phi: '%s' is not a finite number", s);
    if (cli_get(cmd, "ppw") && cli_get(cmd, "res"))
        return cli_usage_error("preview: give --ppw or --res, not both");
    if ((s = cli_get(cmd, "size"))) {
        char x;
        int n = 0;
        if (sscanf(s, "%ld%c%ld%n", &W, &x, &H, &n) != 3 || s[n] || (x != 'x' && x != 'X') || W < 64 || H < PREVIEW_BAND + 16 ||
            W > 8192 || H > 8192)
            return cli_usage_error("--size: '%s' must be WxH, 64..8192 by %d..8192 pixels", s, PREVIEW_BAND + 16);
    }
    if ((s = cli_get(cmd, "view"))) {
        if (strcmp(s, "colour") == 0 || strcmp(s, "color") == 0)
            p->view = VIEW_COLOUR;
        else if (strcmp(s, "depth") == 0)
            p->view = VIEW_DEPTH;
        else if (strcmp(s, "po") == 0)
            p->view = VIEW_PO;
        else
            return cli_usage_error("--view: unknown view '%s' (colour, depth or po)", s);
    }
    if (shot && !cli_get(cmd, "frames"))
        return cli_usage_error("preview: --screenshot needs --frames N");
    if (json && !cli_get(cmd, "frames"))
        return cli_usage_error("preview: --json needs --frames N");
    if (json && !gs_path_has_ext(json, ".json"))
        return cli_usage_error("--json: '%s' must end in .json", json);
    if (shot && !gs_path_has_ext(shot, ".ppm"))
        return cli_usage_error("--screenshot: '%s' must end in .ppm", shot);
    p->sim = p->render == gs_render_sim;
    p->use_res = res > 0;
    p->res = (double)res;
    p->max_res = (int)maxres;
    if ((st = cli_load_machine(cmd, &p->mach, &err)))
        return cli_fail(st, &err);
    gs_mesh_init(&p->mesh);
    gs_rcs_job_init(&p->job, &p->mesh, &p->mach);
    if ((rc = cli_terms(cmd, &p->job.terms)))
        goto done;
    p->job.render = p->render;
    p->job.freq_hz = gs_sweep_point(p->freq_hz);
    preview_req(p, &p->job.req);
    if ((st = cli_load_target(cmd, p->freq_hz, &p->mesh, &err)) || (st = gs_eval_open(&p->ev, &p->job, &err)) ||
        (st = update_frame(p, &err))) {
        rc = cli_fail(st, &err);
        goto done;
    }
    load_table(p);
    p->theta0 = p->theta_deg;
    p->phi0 = p->phi_deg;
    p->ppw0 = p->ppw;
    p->res0 = p->res;

    glfwSetErrorCallback(on_glfw_error);
    if (!glfwInit()) {
        rc = cli_usage_error("preview: no display (set DISPLAY or run under xvfb-run)");
        goto done;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 2);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 1);
    glfwWindowHint(GLFW_RED_BITS, 8);
    glfwWindowHint(GLFW_GREEN_BITS, 8);
    glfwWindowHint(GLFW_BLUE_BITS, 8);
    glfwWindowHint(GLFW_DOUBLEBUFFER, GLFW_TRUE);
    glfwWindowHint(GLFW_RESIZABLE, frames ? GLFW_FALSE : GLFW_TRUE);
    win = glfwCreateWindow((int)W, (int)H, "grecosim preview", NULL, NULL);
    if (!win) {
        rc = cli_usage_error("preview: cannot open a GL 2.1 window: %s", glfw_msg[0] ? glfw_msg : "unknown reason");
        goto done;
    }
    glfwSetWindowUserPointer(win, p);
    glfwMakeContextCurrent(win);
    glfwSwapInterval(0);

    if (frames) {
        long n;
        double t0 = cli_now(), el, host = 0;
        for (n = 0; n < frames; n++) {
            if (n > 0)
                p->phi_deg += 1;
            if ((st = update(p, win, &err)))
                break;
            host += p->t_host;
            if (n == frames - 1 && shot) {
                glFinish();
                if ((st = screenshot(p, shot, &err)))
                    break;
            }
            glfwSwapBuffers(win);
            glfwPollEvents();
        }
        glFinish();
        el = cli_now() - t0;
        if (st) {
            rc = cli_fail(st, &err);
            goto done;
        }
        printf("%ld updates in %.3f s: %.1f updates/s (host render + RCS %.2f ms an update)\n", frames, el, frames / el,
               1e3 * host / frames);
        printf("last: theta %.6g phi %.6g, frame %dx%d, window %dx%d, image area %dx%d below a %d-pixel readout, "
               "scale %d, step %d, at %d,%d\n",
               p->theta_deg, p->phi_deg, p->fbp->width, p->fbp->height, p->W, p->H, p->W, p->H - PREVIEW_BAND, PREVIEW_BAND, p->s, p->k,
               p->ox, p->oy);
        if (json && (st = write_json(p, json, &err))) {
            rc = cli_fail(st, &err);
            goto done;
        }
        if (shot)
            printf("wrote %s\n", shot);
        if (json)
            printf("wrote %s\n", json);
        goto done;
    }

    glfwSetKeyCallback(win, on_key);
    glfwSetMouseButtonCallback(win, on_button);
    glfwSetCursorPosCallback(win, on_cursor);
    glfwSetScrollCallback(win, on_scroll);
    glfwSetFramebufferSizeCallback(win, on_resize);
    p->dirty = 1;
    while (!glfwWindowShouldClose(win)) {
        if (p->dirty) {
            p->dirty = 0;
            if ((st = update(p, win, &err))) {
                rc = cli_fail(st, &err);
                goto done;
            }
            glfwSwapBuffers(win);
        }
        glfwWaitEventsTimeout(0.25);
    }
done:
    if (win)
        glfwDestroyWindow(win);
    glfwTerminate();
    gs_mesh_release(&p->mesh);
    gs_eval_close(p->ev);
    free(p->pot);
    gs_frame_release(&p->disp);
    free(p->img);
    free(p->win);
    return rc;
}

#endif
