/* OpenEXR images of a frame, and a general scanline EXR reader (OpenEXRCore's C API). */
#include "grecosim/exr.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "grecosim/io.h"

#ifdef GS_HAVE_OPENEXR
#include <openexr.h>
#endif

#define NO_EXR "OpenEXR: this build has no OpenEXR (install libopenexr-dev)"

int gs_exr_available(void)
{
#ifdef GS_HAVE_OPENEXR
    return 1;
#else
    return 0;
#endif
}

const char *gs_exr_type_name(gs_exr_type t)
{
    switch (t) {
    case GS_EXR_UINT: return "uint";
    case GS_EXR_HALF: return "half";
    case GS_EXR_FLOAT: return "float";
    }
    return "?";
}

const gs_exr_channel *gs_exr_find(const gs_exr_image *img, const char *name)
{
    int c;
    for (c = 0; c < img->nchannels; c++)
        if (strcmp(img->channels[c].name, name) == 0)
            return &img->channels[c];
    return NULL;
}

void gs_exr_image_release(gs_exr_image *img)
{
    int c;
    if (!img)
        return;
    for (c = 0; c < img->nchannels; c++) {
        free(img->channels[c].name);
        free(img->channels[c].data);
    }
    free(img->channels);
    memset(img, 0, sizeof *img);
}

#ifndef GS_HAVE_OPENEXR

gs_status gs_exr_write_frame(const char *path, const gs_frame *fb, const gs_view *v, const double complex *po,
                             gs_err *err)
{
    (void)path, (void)fb, (void)v, (void)po;
    return gs_err_set(err, GS_ERR_ARG, NO_EXR);
}

gs_status gs_exr_write_image(const char *path, int w, int h, int nch, const char *const *names,
                             const float *const *planes, gs_err *err)
{
    (void)path, (void)w, (void)h, (void)nch, (void)names, (void)planes;
    return gs_err_set(err, GS_ERR_ARG, NO_EXR);
}

gs_status gs_exr_read(const char *path, gs_exr_image *img, gs_err *err)
{
    (void)path;
    if (img)
        memset(img, 0, sizeof *img);
    return gs_err_set(err, GS_ERR_ARG, NO_EXR);
}

#else

/* The custom stream of a context and the last message OpenEXRCore reported. */
typedef struct exr_stream {
    FILE *f;          /* writing: the outfile's stream */
    int fd;           /* reading */
    int64_t size;     /* reading: file size */
    int io_errno;     /* first errno of a failed read or write */
    char msg[256];    /* last error message from the library */
} exr_stream;

static void on_error(exr_const_context_t ctxt, exr_result_t code, const char *msg)
{
    void *ud = NULL;
    (void)code;
    if (exr_get_user_data(ctxt, &ud) == EXR_ERR_SUCCESS && ud) {
        exr_stream *s = ud;
        snprintf(s->msg, sizeof s->msg, "%s", msg ? msg : "");
    }
}

static int64_t on_write(exr_const_context_t ctxt, void *ud, const void *buf, uint64_t sz, uint64_t off,
                        exr_stream_error_func_ptr_t error_cb)
{
    exr_stream *s = ud;
    (void)ctxt, (void)error_cb;
    if (off > (uint64_t)INT64_MAX || fseeko(s->f, (off_t)off, SEEK_SET) != 0 || fwrite(buf, 1, sz, s->f) != sz) {
        if (!s->io_errno)
            s->io_errno = errno ? errno : EIO;
        return -1;
    }
    return (int64_t)sz;
}

static int64_t on_read(exr_const_context_t ctxt, void *ud, void *buf, uint64_t sz, uint64_t off,
                       exr_stream_error_func_ptr_t error_cb)
{
    exr_stream *s = ud;
    uint64_t got = 0;
    (void)ctxt, (void)error_cb;
    if (off > (uint64_t)INT64_MAX)
        return -1;
    while (got < sz) {
        ssize_t n = pread(s->fd, (char *)buf + got, (size_t)(sz - got), (off_t)(off + got));
        if (n < 0) {
            if (errno == EINTR)
                continue;
            if (!s->io_errno)
                s->io_errno = errno;
            return -1;
        }
        if (n == 0)
            break;
        got += (uint64_t)n;
    }
    return (int64_t)got;
}

static int64_t on_size(exr_const_context_t ctxt, void *ud)
{
    (void)ctxt;
    return ((exr_stream *)ud)->size;
}

/* "what: OpenEXR: why" from the library's last message or the result code. */
static gs_status exr_error(gs_err *err, gs_status st, const char *path, exr_result_t rv, const exr_stream *s)
{
    const char *why = s->msg[0] ? s->msg : exr_get_default_error_message(rv);
    return gs_err_set(err, st, "%s: OpenEXR: %s", path, why);
}

/* ---- writing ---- */

enum { CH_NX, CH_NY, CH_NZ, CH_Z, CH_A, CH_RE, CH_IM, CH_N };
static const char *const ch_names[CH_N] = {"N.x", "N.y", "N.z", "Z", "A", "re", "im"};

/* nch float planes (w x h, top row first) named names[] into path, one scanline part, ZIP; the
 * view's attributes when v is not NULL. */
static gs_status write_planes(const char *path, size_t w, size_t h, int nch, const char *const *names,
                              const float *const *planes, const gs_view *v, gs_err *err)
{
    gs_outfile o;
    exr_stream s;
    exr_context_t ctxt = NULL;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    exr_encode_pipeline_t enc = EXR_ENCODE_PIPELINE_INITIALIZER;
    int have_enc = 0, part = 0, c;
    exr_result_t rv = EXR_ERR_SUCCESS;
    gs_status st;
    int32_t lpc = 0, y;

    if ((st = gs_outfile_open(&o, path, err)))
        return st;
    memset(&s, 0, sizeof s);
    s.f = o.f;
    s.fd = -1;
    init.user_data = &s;
    init.write_fn = on_write;
    init.error_handler_fn = on_error;

#define TRY(call)                                                                                                      \
    do {                                                                                                               \
        if ((rv = (call)) != EXR_ERR_SUCCESS)                                                                          \
            goto exr_fail;                                                                                             \
    } while (0)

    TRY(exr_start_write(&ctxt, path, EXR_WRITE_FILE_DIRECTLY, &init));
    TRY(exr_add_part(ctxt, NULL, EXR_STORAGE_SCANLINE, &part));
    TRY(exr_initialize_required_attr_simple(ctxt, part, (int32_t)w, (int32_t)h, EXR_COMPRESSION_ZIP));
    for (c = 0; c < nch; c++)
        TRY(exr_add_channel(ctxt, part, names[c], EXR_PIXEL_FLOAT, EXR_PERCEPTUALLY_LINEAR, 1, 1));
    if (v) {
        TRY(exr_attr_set_double(ctxt, part, "grecosim.pixel_m", v->pixel_m));
        TRY(exr_attr_set_double(ctxt, part, "grecosim.theta_deg", v->theta_rad * 180.0 / GS_PI));
        TRY(exr_attr_set_double(ctxt, part, "grecosim.phi_deg", v->phi_rad * 180.0 / GS_PI));
        TRY(exr_attr_set_double(ctxt, part, "grecosim.hmin_m", v->hmin_m));
        TRY(exr_attr_set_double(ctxt, part, "grecosim.hmax_m", v->hmax_m));
    }
    TRY(exr_write_header(ctxt));
    TRY(exr_get_scanlines_per_chunk(ctxt, part, &lpc));
    if (lpc < 1) {
        rv = EXR_ERR_INVALID_ARGUMENT;
        goto exr_fail;
    }
    for (y = 0; (size_t)y < h; y += lpc) {
        exr_chunk_info_t ci;
        int k;
        TRY(exr_write_scanline_chunk_info(ctxt, part, y, &ci));
        TRY(exr_encoding_initialize(ctxt, part, &ci, &enc));
        have_enc = 1;
        for (k = 0; k < enc.channel_count; k++) {
            exr_coding_channel_info_t *ch = &enc.channels[k];
            for (c = 0; c < nch; c++)
                if (strcmp(ch->channel_name, names[c]) == 0)
                    break;
            if (c == nch) {
                rv = EXR_ERR_INVALID_ARGUMENT;
                goto exr_fail;
            }
            ch->encode_from_ptr = (const uint8_t *)(planes[c] + (size_t)(ci.start_y) * w);
            ch->user_pixel_stride = (int32_t)sizeof(float);
            ch->user_line_stride = (int32_t)(w * sizeof(float));
            ch->user_data_type = EXR_PIXEL_FLOAT;
            ch->user_bytes_per_element = (int16_t)sizeof(float);
        }
        TRY(exr_encoding_choose_default_routines(ctxt, part, &enc));
        TRY(exr_encoding_run(ctxt, part, &enc));
        have_enc = 0;
        TRY(exr_encoding_destroy(ctxt, &enc));
    }
    rv = exr_finish(&ctxt);
    ctxt = NULL;
    if (rv != EXR_ERR_SUCCESS)
        goto exr_fail;
#undef TRY
    if (s.io_errno) {
        gs_outfile_abort(&o);
        return gs_err_set(err, GS_ERR_IO, "%s: write failed: %s", path, strerror(s.io_errno));
    }
    return gs_outfile_commit(&o, err);

exr_fail:
    if (have_enc)
        exr_encoding_destroy(ctxt, &enc);
    if (ctxt)
        exr_finish(&ctxt);
    gs_outfile_abort(&o);
    if (s.io_errno)
        return gs_err_set(err, GS_ERR_IO, "%s: write failed: %s", path, strerror(s.io_errno));
    return exr_error(err, rv == EXR_ERR_OUT_OF_MEMORY ? GS_ERR_NOMEM : GS_ERR_INTERNAL, path, rv, &s);
}

gs_status gs_exr_write_frame(const char *path, const gs_frame *fb, const gs_view *v, const double complex *po,
                             gs_err *err)
{
    int c, use[CH_N];
    float *plane[CH_N] = {NULL};
    size_t w, h, npix, p;
    gs_status st;
    int32_t y;

    if (!fb || !fb->z || !fb->rgb || fb->width <= 0 || fb->height <= 0)
        return gs_err_set(err, GS_ERR_ARG, "%s: empty frame", path ? path : "EXR");
    if (v && (v->width != fb->width || v->height != fb->height))
        return gs_err_set(err, GS_ERR_ARG, "%s: view is %d x %d but the frame is %d x %d", path, v->width, v->height,
                          fb->width, fb->height);
    w = (size_t)fb->width;
    h = (size_t)fb->height;
    npix = w * h;
    for (c = 0; c < CH_N; c++)
        use[c] = (c == CH_Z && !v) || ((c == CH_RE || c == CH_IM) && !po) ? 0 : 1;
    for (c = 0; c < CH_N; c++)
        if (use[c] && !(plane[c] = malloc(npix * sizeof(float)))) {
            for (c = 0; c < CH_N; c++)
                free(plane[c]);
            return gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", path);
        }
    /* file row r (top first) is frame row h-1-r */
    for (y = 0; (size_t)y < h; y++) {
        size_t i;
        for (i = 0; i < w; i++) {
            size_t q = (size_t)y * w + i;
            p = (h - 1 - (size_t)y) * w + i;
            if (gs_frame_covered(fb, p)) {
                double n[3];
                gs_hw_decode_normal(fb, p, n);
                plane[CH_NX][q] = (float)n[0];
                plane[CH_NY][q] = (float)n[1];
                plane[CH_NZ][q] = (float)n[2];
                plane[CH_A][q] = 1.0f;
                if (v)
                    plane[CH_Z][q] = (float)gs_view_height(v, fb, fb->z[p]);
                if (po) {
                    plane[CH_RE][q] = (float)creal(po[p]);
                    plane[CH_IM][q] = (float)cimag(po[p]);
                }
            } else {
                for (c = 0; c < CH_N; c++)
                    if (use[c])
                        plane[c][q] = 0.0f;
            }
        }
    }

    {
        const char *names[CH_N];
        const float *planes[CH_N];
        int n = 0;
        for (c = 0; c < CH_N; c++)
            if (use[c]) {
                names[n] = ch_names[c];
                planes[n++] = plane[c];
            }
        st = write_planes(path, w, h, n, names, planes, v, err);
    }
    for (c = 0; c < CH_N; c++)
        free(plane[c]);
    return st;
}

gs_status gs_exr_write_image(const char *path, int w, int h, int nch, const char *const *names,
                             const float *const *planes, gs_err *err)
{
    if (w <= 0 || h <= 0 || nch <= 0)
        return gs_err_set(err, GS_ERR_ARG, "%s: empty image", path ? path : "EXR");
    return write_planes(path, (size_t)w, (size_t)h, nch, names, planes, NULL, err);
}

/* ---- reading ---- */

#define EXR_READ_MAX_PIXELS ((int64_t)1 << 28)

gs_status gs_exr_read(const char *path, gs_exr_image *img, gs_err *err)
{
    exr_stream s;
    exr_context_t ctxt = NULL;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    exr_decode_pipeline_t dec = EXR_DECODE_PIPELINE_INITIALIZER;
    int have_dec = 0, nparts = 0, c;
    exr_storage_t storage;
    exr_attr_box2i_t dw;
    const exr_attr_chlist_t *cl = NULL;
    exr_result_t rv = EXR_ERR_SUCCESS;
    struct stat sb;
    int64_t w64, h64;
    int32_t lpc = 0;
    int64_t y;
    gs_status st = GS_OK;

    memset(img, 0, sizeof *img);
    memset(&s, 0, sizeof s);
    s.fd = open(path, O_RDONLY);
    if (s.fd < 0)
        return gs_err_set(err, GS_ERR_IO, "%s: %s", path, strerror(errno));
    if (fstat(s.fd, &sb) != 0) {
        int e = errno;
        close(s.fd);
        return gs_err_set(err, GS_ERR_IO, "%s: %s", path, strerror(e));
    }
    if (!S_ISREG(sb.st_mode)) {
        close(s.fd);
        return gs_err_set(err, GS_ERR_IO, "%s: %s", path, S_ISDIR(sb.st_mode) ? "is a directory" : "not a regular file");
    }
    s.size = (int64_t)sb.st_size;
    init.user_data = &s;
    init.read_fn = on_read;
    init.size_fn = on_size;
    init.error_handler_fn = on_error;
    init.flags = EXR_CONTEXT_FLAG_DISABLE_CHUNK_RECONSTRUCTION;

#define TRY(call)                                                                                                      \
    do {                                                                                                               \
        if ((rv = (call)) != EXR_ERR_SUCCESS)                                                                          \
            goto exr_fail;                                                                                             \
    } while (0)
#define BAD(...)                                                                                                       \
    do {                                                                                                               \
        st = gs_err_set(err, GS_ERR_PARSE, __VA_ARGS__);                                                               \
        goto fail;                                                                                                     \
    } while (0)

    if (s.size < 8)
        BAD("%s: not an OpenEXR file (%lld bytes)", path, (long long)s.size);
    TRY(exr_start_read(&ctxt, path, &init));
    TRY(exr_get_count(ctxt, &nparts));
    if (nparts < 1)
        BAD("%s: no image part", path);
    TRY(exr_get_storage(ctxt, 0, &storage));
    if (storage != EXR_STORAGE_SCANLINE)
        BAD("%s: only scanline images are read (this one is %s)", path,
            storage == EXR_STORAGE_TILED ? "tiled" : "deep");
    TRY(exr_get_data_window(ctxt, 0, &dw));
    w64 = (int64_t)dw.max.x - dw.min.x + 1;
    h64 = (int64_t)dw.max.y - dw.min.y + 1;
    if (w64 < 1 || h64 < 1)
        BAD("%s: empty data window", path);
    if (w64 > EXR_READ_MAX_PIXELS / h64)
        BAD("%s: %lld x %lld pixels is too large", path, (long long)w64, (long long)h64);
    TRY(exr_get_channels(ctxt, 0, &cl));
    if (!cl || cl->num_channels < 1)
        BAD("%s: no channels", path);
    if (cl->num_channels > 1024)
        BAD("%s: %d channels is too many", path, cl->num_channels);
    img->width = (int)w64;
    img->height = (int)h64;
    img->channels = calloc((size_t)cl->num_channels, sizeof *img->channels);
    if (!img->channels) {
        st = gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", path);
        goto fail;
    }
    for (c = 0; c < cl->num_channels; c++) {
        const exr_attr_chlist_entry_t *e = &cl->entries[c];
        gs_exr_channel *ch = &img->channels[c];
        size_t len = e->name.str ? (size_t)(e->name.length > 0 ? e->name.length : 0) : 0;
        img->nchannels = c + 1;
        if (e->x_sampling != 1 || e->y_sampling != 1)
            BAD("%s: channel '%.*s' is subsampled (%d x %d): not supported", path, (int)len, e->name.str ? e->name.str : "",
                e->x_sampling, e->y_sampling);
        if (e->pixel_type != EXR_PIXEL_UINT && e->pixel_type != EXR_PIXEL_HALF && e->pixel_type != EXR_PIXEL_FLOAT)
            BAD("%s: channel %d has an unknown pixel type %d", path, c, (int)e->pixel_type);
        ch->type = (gs_exr_type)e->pixel_type;
        ch->name = malloc(len + 1);
        ch->data = calloc((size_t)(w64 * h64), sizeof(float));
        if (!ch->name || !ch->data) {
            st = gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", path);
            goto fail;
        }
        if (len)
            memcpy(ch->name, e->name.str, len);
        ch->name[len] = 0;
    }
    TRY(exr_get_scanlines_per_chunk(ctxt, 0, &lpc));
    if (lpc < 1)
        BAD("%s: bad scanlines per chunk %d", path, (int)lpc);
    for (y = dw.min.y; y <= dw.max.y; y += lpc) {
        exr_chunk_info_t ci;
        int k;
        TRY(exr_read_scanline_chunk_info(ctxt, 0, (int)y, &ci));
        if (ci.start_y < dw.min.y || (int64_t)ci.start_y + ci.height - 1 > dw.max.y || ci.width != w64)
            BAD("%s: chunk at line %lld does not fit the data window", path, (long long)y);
        TRY(exr_decoding_initialize(ctxt, 0, &ci, &dec));
        have_dec = 1;
        for (k = 0; k < dec.channel_count; k++) {
            exr_coding_channel_info_t *ch = &dec.channels[k];
            gs_exr_channel *gc = NULL;
            for (c = 0; c < img->nchannels; c++)
                if (strcmp(img->channels[c].name, ch->channel_name) == 0) {
                    gc = &img->channels[c];
                    break;
                }
            if (!gc || ch->height > ci.height || ch->width != ci.width)
                BAD("%s: chunk at line %lld: unexpected channel layout", path, (long long)y);
            ch->decode_to_ptr = (uint8_t *)(gc->data + (size_t)(ci.start_y - dw.min.y) * (size_t)w64);
            ch->user_pixel_stride = (int32_t)sizeof(float);
            ch->user_line_stride = (int32_t)(w64 * (int64_t)sizeof(float));
            ch->user_data_type = EXR_PIXEL_FLOAT;
            ch->user_bytes_per_element = (int16_t)sizeof(float);
        }
        TRY(exr_decoding_choose_default_routines(ctxt, 0, &dec));
        TRY(exr_decoding_run(ctxt, 0, &dec));
        have_dec = 0;
        TRY(exr_decoding_destroy(ctxt, &dec));
    }
    if (s.io_errno) {
        st = gs_err_set(err, GS_ERR_IO, "%s: read failed: %s", path, strerror(s.io_errno));
        goto fail;
    }
    rv = exr_finish(&ctxt);
    ctxt = NULL;
    close(s.fd);
    if (rv != EXR_ERR_SUCCESS) {
        gs_exr_image_release(img);
        return exr_error(err, GS_ERR_PARSE, path, rv, &s);
    }
    return GS_OK;
#undef TRY
#undef BAD

exr_fail:
    if (s.io_errno)
        st = gs_err_set(err, GS_ERR_IO, "%s: read failed: %s", path, strerror(s.io_errno));
    else
        st = exr_error(err, rv == EXR_ERR_OUT_OF_MEMORY ? GS_ERR_NOMEM : GS_ERR_PARSE, path, rv, &s);
fail:
    if (have_dec)
        exr_decoding_destroy(ctxt, &dec);
    if (ctxt)
        exr_finish(&ctxt);
    close(s.fd);
    gs_exr_image_release(img);
    return st;
}

#endif
