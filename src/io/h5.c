/* RCS tables as HDF5 (include/grecosim/h5.h): datasets, attributes, chunks, deflate. */
#include "grecosim/h5.h"
#include "grecosim/file.h"

#include <stdlib.h>
#include <string.h>

#ifdef GS_HAVE_HDF5
#include <hdf5.h>

int gs_h5_available(void) { return 1; }

#define H5_CHUNK_VALUES 65536 /* doubles per chunk of /S: 512 KiB */

static int put_str_attr(hid_t obj, const char *name, const char *value)
{
    hid_t t = H5Tcopy(H5T_C_S1), sp = H5Screate(H5S_SCALAR), a = -1;
    int bad = t < 0 || sp < 0;
    if (!bad) {
        H5Tset_size(t, strlen(value) + 1 > 1 ? strlen(value) + 1 : 1);
        H5Tset_strpad(t, H5T_STR_NULLTERM);
        H5Tset_cset(t, H5T_CSET_UTF8);
        a = H5Acreate2(obj, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
        bad = a < 0 || H5Awrite(a, t, value) < 0;
    }
    if (a >= 0)
        H5Aclose(a);
    if (sp >= 0)
        H5Sclose(sp);
    if (t >= 0)
        H5Tclose(t);
    return bad ? -1 : 0;
}

static int put_u64_attr(hid_t obj, const char *name, unsigned long long v)
{
    hid_t sp = H5Screate(H5S_SCALAR), a = -1;
    int bad = sp < 0;
    if (!bad) {
        a = H5Acreate2(obj, name, H5T_STD_U64LE, sp, H5P_DEFAULT, H5P_DEFAULT);
        bad = a < 0 || H5Awrite(a, H5T_NATIVE_ULLONG, &v) < 0;
    }
    if (a >= 0)
        H5Aclose(a);
    if (sp >= 0)
        H5Sclose(sp);
    return bad ? -1 : 0;
}

/* A 1-D float64 dataset of n values, with its units. */
static int put_vec(hid_t f, const char *name, const double *v, size_t n, const char *units)
{
    hsize_t dim = n;
    hid_t sp = H5Screate_simple(1, &dim, NULL), d = -1;
    int bad = sp < 0;
    if (!bad) {
        d = H5Dcreate2(f, name, H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        bad = d < 0 || H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0 ||
              (units && put_str_attr(d, "units", units));
    }
    if (d >= 0)
        H5Dclose(d);
    if (sp >= 0)
        H5Sclose(sp);
    return bad ? -1 : 0;
}

/* Chunked, shuffled, deflated dataset creation properties for rank dims with chunk c. */
static hid_t chunked(int rank, const hsize_t *c)
{
    hid_t p = H5Pcreate(H5P_DATASET_CREATE);
    if (p < 0)
        return -1;
    if (H5Pset_chunk(p, rank, c) < 0 || H5Pset_shuffle(p) < 0 || H5Pset_obj_track_times(p, 0) < 0 ||
        (H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0 && H5Pset_deflate(p, 4) < 0)) {
        H5Pclose(p);
        return -1;
    }
    return p;
}

/* The hyperslab start, count (the first rank dimensions) of dataset ds from buf. */
static int put_block(hid_t ds, int rank, const hsize_t *start, const hsize_t *count, hid_t memtype, const void *buf)
{
    hid_t ms = H5Screate_simple(rank, count, NULL), fs = H5Dget_space(ds);
    int bad = ms < 0 || fs < 0 || H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL) < 0 ||
              H5Dwrite(ds, memtype, ms, fs, H5P_DEFAULT, buf) < 0;
    if (ms >= 0)
        H5Sclose(ms);
    if (fs >= 0)
        H5Sclose(fs);
    return bad ? -1 : 0;
}

/* /S and /warnings, written a block of whole chunks of aspects at a time. */
static int put_s(hid_t f, const gs_h5_rcs *d)
{
    size_t per = d->nfreq * (size_t)d->npol * 2, ca, nfc, a0, a, k;
    hsize_t dims[4] = {d->naspect, d->nfreq, (hsize_t)d->npol, 2}, ch[4], wd[2] = {d->naspect, d->nfreq}, wch[2];
    hid_t sp = -1, ds = -1, pl = -1, wsp = -1, wds = -1, wpl = -1;
    double *buf = NULL;
    uint32_t *wbuf = NULL;
    int bad = 1, p;

    ca = per >= H5_CHUNK_VALUES ? 1 : H5_CHUNK_VALUES / per;
    if (ca > d->naspect)
        ca = d->naspect;
    nfc = per <= H5_CHUNK_VALUES ? d->nfreq : H5_CHUNK_VALUES / ((size_t)d->npol * 2);
    if (nfc < 1)
        nfc = 1;
    ch[0] = ca;
    ch[1] = nfc;
    ch[2] = (hsize_t)d->npol;
    ch[3] = 2;
    wch[0] = ca;
    wch[1] = nfc;
    if (!(buf = malloc(ca * per * sizeof *buf)) || !(wbuf = malloc(ca * d->nfreq * sizeof *wbuf)))
        goto done;
    if ((sp = H5Screate_simple(4, dims, NULL)) < 0 || (pl = chunked(4, ch)) < 0 ||
        (ds = H5Dcreate2(f, "S", H5T_IEEE_F64LE, sp, H5P_DEFAULT, pl, H5P_DEFAULT)) < 0)
        goto done;
    if ((wsp = H5Screate_simple(2, wd, NULL)) < 0 || (wpl = chunked(2, wch)) < 0 ||
        (wds = H5Dcreate2(f, "warnings", H5T_STD_U32LE, wsp, H5P_DEFAULT, wpl, H5P_DEFAULT)) < 0)
        goto done;
    for (a0 = 0; a0 < d->naspect; a0 += ca) {
        size_t na = d->naspect - a0 < ca ? d->naspect - a0 : ca;
        hsize_t start[4] = {a0, 0, 0, 0}, count[4] = {na, d->nfreq, (hsize_t)d->npol, 2};
        for (a = 0; a < na; a++)
            for (k = 0; k < d->nfreq; k++) {
                const gs_rcs_row *r = &d->rows[(a0 + a) * d->nfreq + k];
                for (p = 0; p < d->npol; p++) {
                    buf[((a * d->nfreq + k) * (size_t)d->npol + (size_t)p) * 2] = creal(r->S.s[d->pol[p]]);
                    buf[((a * d->nfreq + k) * (size_t)d->npol + (size_t)p) * 2 + 1] = cimag(r->S.s[d->pol[p]]);
                }
                wbuf[a * d->nfreq + k] = r->warnings;
            }
        if (put_block(ds, 4, start, count, H5T_NATIVE_DOUBLE, buf) ||
            put_block(wds, 2, start, count, H5T_NATIVE_UINT32, wbuf))
            goto done;
    }
    {
        char pols[4 * GS_NPOL] = "";
        for (p = 0; p < d->npol; p++) {
            if (p)
                strcat(pols, ",");
            strncat(pols, d->pol_name[p], 2);
        }
        if (put_str_attr(ds, "units", "m") || put_str_attr(ds, "pol", pols) ||
            put_str_attr(ds, "layout", "S[aspect][freq][pol][0 = re, 1 = im]; sigma_pq = re^2 + im^2, m^2") ||
            put_str_attr(ds, "definition",
                         "scattering amplitude S_pq (p receive, q transmit), sigma = |S|^2; e^{+j w t}; "
                         "docs/conventions.md") ||
            put_str_attr(wds, "bits", d->warning_bits ? d->warning_bits : ""))
            goto done;
    }
    bad = 0;
done:
    if (ds >= 0)
        H5Dclose(ds);
    if (pl >= 0)
        H5Pclose(pl);
    if (sp >= 0)
        H5Sclose(sp);
    if (wds >= 0)
        H5Dclose(wds);
    if (wpl >= 0)
        H5Pclose(wpl);
    if (wsp >= 0)
        H5Sclose(wsp);
    free(buf);
    free(wbuf);
    return bad ? -1 : 0;
}

static int put_pols(hid_t f, const gs_h5_rcs *d)
{
    hsize_t n = (hsize_t)d->npol;
    char names[GS_NPOL][3];
    hid_t t = H5Tcopy(H5T_C_S1), sp = H5Screate_simple(1, &n, NULL), ds = -1;
    int bad = t < 0 || sp < 0, p;
    for (p = 0; p < d->npol; p++) {
        memset(names[p], 0, 3);
        strncpy(names[p], d->pol_name[p], 2);
    }
    if (!bad) {
        H5Tset_size(t, 3);
        ds = H5Dcreate2(f, "pol", t, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        bad = ds < 0 || H5Dwrite(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, names) < 0;
    }
    if (ds >= 0)
        H5Dclose(ds);
    if (sp >= 0)
        H5Sclose(sp);
    if (t >= 0)
        H5Tclose(t);
    return bad ? -1 : 0;
}

static int put_go(hid_t f, const gs_h5_rcs *d)
{
    double *g = malloc(d->naspect * sizeof *g);
    unsigned char *kind = malloc(d->naspect);
    hsize_t n = d->naspect;
    hid_t sp = -1, ds = -1;
    size_t a;
    int bad = !g || !kind;
    for (a = 0; !bad && a < d->naspect; a++) {
        g[a] = d->rows[a * d->nfreq].go_m2;
        kind[a] = (unsigned char)d->rows[a * d->nfreq].go_kind;
    }
    bad = bad || put_vec(f, "go_m2", g, d->naspect, "m^2");
    if (!bad) {
        sp = H5Screate_simple(1, &n, NULL);
        ds = sp < 0 ? -1 : H5Dcreate2(f, "go_kind", H5T_STD_U8LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        bad = ds < 0 || H5Dwrite(ds, H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, kind) < 0 ||
              put_str_attr(ds, "values", d->go_kinds ? d->go_kinds : "");
    }
    if (ds >= 0)
        H5Dclose(ds);
    if (sp >= 0)
        H5Sclose(sp);
    free(g);
    free(kind);
    return bad ? -1 : 0;
}

gs_status gs_h5_write_rcs(const char *path, const gs_h5_rcs *d, gs_err *err)
{
    gs_outfile o;
    gs_status st;
    hid_t f;
    size_t i;
    int bad;

    if (d->naspect == 0 || d->nfreq == 0 || d->npol < 1 || d->npol > GS_NPOL)
        return gs_err_set(err, GS_ERR_ARG, "%s: nothing to write", path);
    if ((st = gs_outfile_open_named(&o, path, err)))
        return st;
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL); /* our own one-line messages, not HDF5's stack */
    f = H5Fcreate(o.tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (f < 0) {
        gs_outfile_abort(&o);
        return gs_err_set(err, GS_ERR_IO, "%s: HDF5 cannot create the file", path);
    }
    bad = put_vec(f, "theta_deg", d->theta_deg, d->naspect, "deg") ||
          put_vec(f, "phi_deg", d->phi_deg, d->naspect, "deg") ||
          (d->rx_theta_deg && put_vec(f, "rx_theta_deg", d->rx_theta_deg, d->naspect, "deg")) ||
          (d->rx_phi_deg && put_vec(f, "rx_phi_deg", d->rx_phi_deg, d->naspect, "deg")) ||
          put_vec(f, "freq_hz", d->freq_hz, d->nfreq, "Hz") || put_pols(f, d) || put_s(f, d) ||
          (d->go && put_go(f, d));
    for (i = 0; !bad && i < d->nattrs; i++)
        bad = put_str_attr(f, d->attrs[i].name, d->attrs[i].value);
    if (!bad && d->ntheta && d->nphi)
        bad = put_u64_attr(f, "grid_ntheta", d->ntheta) || put_u64_attr(f, "grid_nphi", d->nphi);
    bad |= H5Fclose(f) < 0;
    if (bad) {
        gs_outfile_abort(&o);
        return gs_err_set(err, GS_ERR_IO, "%s: HDF5 write failed", path);
    }
    return gs_outfile_commit_named(&o, err);
}

#else

int gs_h5_available(void) { return 0; }

gs_status gs_h5_write_rcs(const char *path, const gs_h5_rcs *d, gs_err *err)
{
    (void)d;
    return gs_err_set(err, GS_ERR_ARG, "%s: this build has no HDF5 (install libhdf5-dev and rebuild)", path);
}

#endif
