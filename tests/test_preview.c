/*
 * grecosim preview: the window shows the frame buffer through the machine's colour table.
 * Runs 'grecosim preview --frames 3 --screenshot' (under xvfb-run when DISPLAY is unset), renders
 * the final aspect through the library and the colour table here, and compares the screenshot's
 * image area with it pixel for pixel (the readout band at the top left out).  Layout as in
 * docs/tools-preview.md and src/cli/cmd_preview.c.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grecosim/greco.h"
#include "grecosim/machine.h"
#include "grecosim/targets.h"
#include "testutil.h"

#ifndef GS_HAVE_GLFW
int main(void)
{
    return gt_skip("this build has no GLFW (preview is compiled out)");
}
#else

#define WIN_W 640
#define WIN_H 480
#define BAND 80 /* the readout band: 4 lines of 18 pixels + 8 (PREVIEW_BAND) */
static const unsigned char BG[3] = {40, 40, 48};

static char out[1 << 16];

static unsigned char *read_ppm(const char *path, int *w, int *h)
{
    FILE *f = fopen(path, "rb");
    int maxv = 0;
    unsigned char *px;
    if (!f)
        return NULL;
    if (fscanf(f, "P6 %d %d %d", w, h, &maxv) != 3 || maxv != 255 || fgetc(f) == EOF || *w < 1 || *h < 1) {
        fclose(f);
        return NULL;
    }
    px = malloc(3 * (size_t)*w * (size_t)*h);
    if (px && fread(px, 3, (size_t)*w * (size_t)*h, f) != (size_t)*w * (size_t)*h) {
        free(px);
        px = NULL;
    }
    fclose(f);
    return px;
}

int main(void)
{
    const char *disp = getenv("DISPLAY"), *spec = "sphere:r=1"; /* k a 63: no term faded */
    const double freq = 3e9, theta = 60, phi0 = 10;
    const int frames = 3;
    char cmd[8192], shot[1024], prefix[256] = "", env[1200] = "";
    int rc, w = 0, h = 0, s, k, ox, oy, ps = -1, pk = -1, pox = -1, poy = -1, aw, ah, dw, dh, X, Y;
    unsigned char *img, *ref;
    size_t compared = 0, bad = 0, bgbad = 0, text = 0;
    gs_mesh mesh;
    gs_machine mach;
    gs_view v;
    gs_view_req req = {freq, 16, 100, 4096, 2};
    gs_frame fb = {0};
    gs_err err = {{0}};
    static gs_colourtable ct;
    int capped = 0;
    const char *at;

    if (!disp || !*disp) {
        if (system("command -v xvfb-run >/dev/null 2>&1") != 0)
            return gt_skip("no DISPLAY and no xvfb-run: cannot open the preview window");
        snprintf(prefix, sizeof prefix, "xvfb-run -a -s \"-screen 0 1024x768x24\" ");
    }
    /* Under the sanitizer build, LeakSanitizer reports what the dlopen'ed GL driver keeps until
     * exit, from a module already unloaded when it reports (no suppression can name it): leak
     * checking is off for the preview process only (address and undefined checks stay on). */
    snprintf(env, sizeof env, "ASAN_OPTIONS=\"detect_leaks=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}\" ");
    snprintf(shot, sizeof shot, "%s/shot.ppm", gt_tmpdir());
    snprintf(cmd, sizeof cmd,
             "%s%s%s preview --target %s --freq %g --res 100 --size %dx%d --theta %g --phi %g --frames %d --screenshot %s",
             env, prefix, gt_build_path("grecosim"), spec, freq, WIN_W, WIN_H, theta, phi0, frames, shot);
    rc = gt_run(cmd, out, sizeof out);
    printf("%s\n%s", cmd, out);
    if (strstr(out, "unknown command 'preview'")) {
        gt_check(0, "grecosim has no 'preview' command: cli_cmd_preview is not in src/cli/main.c's table yet");
        return gt_finish("test_preview");
    }
    if (!gt_check(rc == 0 && gt_exists(shot), "preview --frames %d --screenshot: exit %d, screenshot written", frames, rc))
        return gt_finish("test_preview");
    gt_check(strstr(out, "updates/s") != NULL, "preview prints the updates per second");

    /* the final aspect: phi0 + (frames - 1) degrees, through the library and the colour table */
    gs_mesh_init(&mesh);
    gs_machine_default(&mach);
    if (gs_target_build(spec, GS_C0 / freq * GS_DEFAULT_CHORD_WAVELENGTHS, &mesh, &err) ||
        gs_view_fit(&v, &mesh, theta * GS_PI / 180, (phi0 + frames - 1) * GS_PI / 180, &req, &capped, &err) ||
        gs_render_fast(&mach, &mesh, &v, &fb, NULL, &err)) {
        gt_check(0, "reference frame: %s", err.msg);
        return gt_finish("test_preview");
    }
    gs_colourtable_init(&ct, &mach);
    ref = malloc(3 * (size_t)fb.width * (size_t)fb.height);
    img = read_ppm(shot, &w, &h);
    if (!gt_check(ref && img && w == WIN_W && h == WIN_H, "screenshot is a %dx%d P6 (want %dx%d)", w, h, WIN_W, WIN_H))
        return gt_finish("test_preview");
    gs_colourtable_image(&ct, &fb, ref); /* top row first */

    /* the documented placement */
    aw = WIN_W;
    ah = WIN_H - BAND;
    if (fb.width <= aw && fb.height <= ah) {
        k = 1;
        s = aw / fb.width < ah / fb.height ? aw / fb.width : ah / fb.height;
        if (s < 1)
            s = 1;
    } else {
        int kx = (fb.width + aw - 1) / aw, ky = (fb.height + ah - 1) / ah;
        s = 1;
        k = kx > ky ? kx : ky;
    }
    dw = s * ((fb.width + k - 1) / k);
    dh = s * ((fb.height + k - 1) / k);
    ox = (aw - dw) / 2;
    oy = (ah - dh) / 2;
    if ((at = strstr(out, "scale ")))
        sscanf(at, "scale %d, step %d, at %d,%d", &ps, &pk, &pox, &poy);
    gt_check(ps == s && pk == k && pox == ox && poy == oy,
             "frame %dx%d placed at magnification %d, step %d, lower-left %d,%d (preview says %d, %d, %d,%d)", fb.width,
             fb.height, s, k, ox, oy, ps, pk, pox, poy);

    /* window pixel (X, Y), Y up, is screenshot row WIN_H - 1 - Y */
    for (Y = 0; Y < ah; Y++)
        for (X = 0; X < aw; X++) {
            const unsigned char *got = img + 3 * ((size_t)(WIN_H - 1 - Y) * WIN_W + X);
            if (X >= ox && X < ox + dw && Y >= oy && Y < oy + dh) {
                int i = k * ((X - ox) / s), j = k * ((Y - oy) / s);
                const unsigned char *want = ref + 3 * ((size_t)(fb.height - 1 - j) * fb.width + i);
                compared++;
                if (memcmp(got, want, 3)) {
                    if (bad < 5)
                        printf("  pixel window %d,%d (frame %d,%d): got %d,%d,%d want %d,%d,%d\n", X, Y, i, j, got[0], got[1],
                               got[2], want[0], want[1], want[2]);
                    bad++;
                }
            } else if (memcmp(got, BG, 3)) {
                bgbad++;
            }
        }
    for (Y = ah; Y < WIN_H; Y++)
        for (X = 0; X < WIN_W; X++) {
            const unsigned char *got = img + 3 * ((size_t)(WIN_H - 1 - Y) * WIN_W + X);
            text += got[0] || got[1] || got[2];
        }
    gt_check(compared == (size_t)dw * dh && bad == 0,
             "image area: %zu window pixels (%d x %d frame pixels at %dx) compared with the frame through the colour "
             "table, %zu differ",
             compared, fb.width, fb.height, s, bad);
    gt_check(bgbad == 0, "image area outside the frame: %zu pixels not the background", bgbad);
    gt_check(text > 100, "readout band: %zu pixels of text", text);
    free(img);
    free(ref);
    gs_frame_release(&fb);
    gs_mesh_release(&mesh);
    rc = gt_finish("test_preview");
    if (!rc)
        gt_cleanup_tmpdir();
    return rc;
}
#endif
