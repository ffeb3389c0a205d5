/* Images of the read-back buffers: PPM/PGM always, PNG with libpng. */
#include "grecosim/io.h"

#include <stdlib.h>
#include <string.h>

#ifdef GS_HAVE_PNG
#include <png.h>
#include <setjmp.h>
#endif

int gs_image_have_png(void)
{
#ifdef GS_HAVE_PNG
    return 1;
#else
    return 0;
#endif
}

/* What an image file is written from: w x h pixels of chans channels at bits bits, sample(ud,
 * i, top_row, c, maxv) giving channel c of pixel i of the row counted from the top, 0..maxv. */
typedef struct img_src img_src;
struct img_src {
    int w, h, chans, bits;
    unsigned (*sample)(const img_src *src, int i, int top_row, int c, unsigned maxv);
    const void *ud;            /* what sample reads: the frame, or the RGB buffer */
};

/* Sample of channel c (0..2) of pixel (i, row from top) scaled to 0..maxv; channel 3 = depth. */
static unsigned sample(const gs_frame *fb, int i, int top_row, int c, unsigned maxv)
{
    size_t p = (size_t)(fb->height - 1 - top_row) * fb->width + i;
    if (c < 3) {
        unsigned cmax = (1u << fb->colour_bits) - 1;
        return (unsigned)(((uint64_t)fb->rgb[3 * p + c] * maxv + cmax / 2) / cmax);
    } else {
        uint32_t zc = gs_frame_zclear(fb);
        double d;
        if (fb->z[p] == zc)
            return 0;
        d = gs_hw_decode_depth(fb, fb->z[p]);
        return 1u + (unsigned)((maxv - 1) * (1.0 - d) + 0.5);
    }
}
static unsigned sample_colour(const img_src *src, int i, int top_row, int c, unsigned maxv)
{
    return sample(src->ud, i, top_row, c, maxv);
}
static unsigned sample_depth(const img_src *src, int i, int top_row, int c, unsigned maxv)
{
    (void)c;
    return sample(src->ud, i, top_row, 3, maxv);
}
/* An 8-bit RGB buffer, top row first. */
static unsigned sample_rgb8(const img_src *src, int i, int top_row, int c, unsigned maxv)
{
    (void)maxv;
    return ((const uint8_t *)src->ud)[((size_t)top_row * (size_t)src->w + (size_t)i) * 3 + (size_t)c];
}

#ifdef GS_HAVE_PNG
static gs_status write_png(gs_outfile *o, const img_src *src, gs_err *err)
{
    png_structp png = NULL;
    png_infop info = NULL;
    int bits = src->bits;
    int chans = src->chans;
    size_t rowbytes = (size_t)src->w * chans * (bits / 8);
    unsigned char *volatile row = malloc(rowbytes);
    unsigned maxv = (1u << bits) - 1;
    int j;

    if (!row)
        return gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", o->path);
    png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    if (png)
        info = png_create_info_struct(png);
    if (!png || !info) {
        png_destroy_write_struct(&png, &info);
        free(row);
        return gs_err_set(err, GS_ERR_NOMEM, "%s: libpng could not start", o->path);
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        free(row);
        return gs_err_set(err, GS_ERR_IO, "%s: libpng failed to write", o->path);
    }
    png_init_io(png, o->f);
    png_set_IHDR(png, info, (png_uint_32)src->w, (png_uint_32)src->h, bits,
                 chans == 1 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (j = 0; j < src->h; j++) {
        int i, c;
        unsigned char *q = row;
        for (i = 0; i < src->w; i++)
            for (c = 0; c < chans; c++) {
                unsigned s = src->sample(src, i, j, c, maxv);
                if (bits == 16) {
                    *q++ = (unsigned char)(s >> 8);
                    *q++ = (unsigned char)(s & 255);
                } else {
                    *q++ = (unsigned char)s;
                }
            }
        png_write_row(png, row);
    }
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    free(row);
    return GS_OK;
}
#endif

static gs_status write_pnm(gs_outfile *o, const img_src *src, gs_err *err)
{
    int i, j, c;
    unsigned maxv = src->chans == 1 ? 65535u : 255u; /* P6 8 bits, P5 16 bits */
    fprintf(o->f, "%s\n%d %d\n%u\n", src->chans == 1 ? "P5" : "P6", src->w, src->h, maxv);
    for (j = 0; j < src->h; j++)
        for (i = 0; i < src->w; i++)
            for (c = 0; c < src->chans; c++) {
                unsigned s = src->sample(src, i, j, c, maxv);
                if (maxv > 255)
                    fputc((int)(s >> 8), o->f);
                fputc((int)(s & 255), o->f);
            }
    (void)err;
    return GS_OK;
}

/* path: .png (with libpng) or the netpbm extension pnm (".ppm" or ".pgm"); what names the image. */
static gs_status write_image(const char *path, const img_src *src, const char *what, const char *pnm, gs_err *err)
{
    gs_outfile o;
    gs_status st;
    int png = gs_path_has_ext(path, ".png");
    if (!png && !gs_path_has_ext(path, pnm))
        return gs_err_set(err, GS_ERR_ARG, "%s: %s image must be %s or .png", path, what, pnm);
#ifndef GS_HAVE_PNG
    if (png)
        return gs_err_set(err, GS_ERR_ARG, "%s: this build has no PNG support (libpng missing); use %s", path, pnm);
#endif
    if (src->w <= 0 || src->h <= 0)
        return gs_err_set(err, GS_ERR_ARG, "%s: empty image", path);
    st = gs_outfile_open(&o, path, err);
    if (st)
        return st;
#ifdef GS_HAVE_PNG
    if (png)
        st = write_png(&o, src, err);
    else
#endif
        st = write_pnm(&o, src, err);
    if (st) {
        gs_outfile_abort(&o);
        return st;
    }
    return gs_outfile_commit(&o, err);
}

static gs_status write_frame(const char *path, const gs_frame *fb, int depth, gs_err *err)
{
    img_src src;
    if (!fb->z || !fb->rgb || fb->width <= 0 || fb->height <= 0)
        return gs_err_set(err, GS_ERR_ARG, "%s: empty frame", path);
    src.w = fb->width;
    src.h = fb->height;
    src.chans = depth ? 1 : 3;
    src.bits = depth ? 16 : (fb->colour_bits > 8 ? 16 : 8);
    src.sample = depth ? sample_depth : sample_colour;
    src.ud = fb;
    return write_image(path, &src, depth ? "depth" : "colour", depth ? ".pgm" : ".ppm", err);
}

gs_status gs_image_write_rgb8(const char *path, int w, int h, const uint8_t *rgb, gs_err *err)
{
    img_src src;
    src.w = w;
    src.h = h;
    src.chans = 3;
    src.bits = 8;
    src.sample = sample_rgb8;
    src.ud = rgb;
    return write_image(path, &src, "RGB", ".ppm", err);
}

gs_status gs_image_write_colour(const char *path, const gs_frame *fb, gs_err *err)
{
    return write_frame(path, fb, 0, err);
}

gs_status gs_image_write_depth(const char *path, const gs_frame *fb, gs_err *err)
{
    return write_frame(path, fb, 1, err);
}
