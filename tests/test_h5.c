/* rcs --out FILE.h5: the HDF5 file read back by h5dump holds the same numbers as the CSV of the
 * same run (S re/im to the CSV's 10 digits, each aspect's theta and phi, the frequencies, the
 * warning bits from the CSV's names), its attributes (version, command line, settings, job hash),
 * /S chunked with shuffle and deflate, no temporary left beside it, and an unwritable path one line
 * and exit 2.  Through h5py as well when python3 can import it.  Without HDF5 in the build: the
 * one-line error, then a skip. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grecosim/h5.h"
#include "testutil.h"

static char out[1 << 20];

static int one_line(const char *s)
{
    const char *nl = strchr(s, '\n');
    return nl && nl[1] == 0;
}

/* The numbers of the first DATA block of an h5dump -y -m %.17g listing into v (at most max). */
static size_t dump_values(const char *text, double *v, size_t max)
{
    const char *p = strstr(text, "DATA {");
    size_t n = 0;
    if (!p)
        return 0;
    p += 6;
    while (*p && *p != '}' && n < max) {
        char *end;
        double x = strtod(p, &end);
        if (end == p) {
            p++;
            continue;
        }
        v[n++] = x;
        p = end;
    }
    return n;
}

static unsigned warn_bits(const char *names)
{
    static const char *tab[] = {"po_size", "po_ppw", "silhouette_kr", "subpixel_ppw", "po_res"};
    unsigned b = 0, i;
    for (i = 0; i < 5; i++)
        if (strstr(names, tab[i]))
            b |= 1u << i;
    return b;
}

#define NROW 144 /* 4 theta x 3 phi x 3 freq x 4 pol */

int main(void)
{
    const char *cli = gt_build_path("grecosim"), *dir = gt_tmpdir();
    const char *args = "--target plate:a=0.2,b=0.3 --freq 8e9:10e9:1e9 --theta 0:30:10 --phi 0:90:45 --pol all --ppw 3";
    char cmd[4096], csv[1024], h5[1024];
    static char re[NROW][32], im[NROW][32], wn[NROW][64];
    static double th[NROW], ph[NROW], fr[NROW], v[4 * NROW];
    size_t n, i, bad = 0;
    int rc;
    FILE *f;
    char line[512];

    snprintf(h5, sizeof h5, "%s/t.h5", dir);
    snprintf(csv, sizeof csv, "%s/t.csv", dir);
    if (!gs_h5_available()) {
        snprintf(cmd, sizeof cmd, "%s rcs %s --out %s", cli, args, h5);
        rc = gt_run(cmd, out, sizeof out);
        gt_check(rc == 2 && one_line(out) && strstr(out, "HDF5") && !gt_exists(h5),
                 "--out .h5 without HDF5: exit %d (2), one line naming HDF5, no file: %s", rc, out);
        gt_finish("test_h5");
        return gt_skip("this build has no HDF5 (install libhdf5-dev and rebuild): the round trip is skipped");
    }
    if (system("h5dump --version >/dev/null 2>&1") != 0)
        return gt_skip("h5dump not found (hdf5-tools)");
    snprintf(cmd, sizeof cmd, "%s rcs %s --out %s --quiet && %s rcs %s --out %s --quiet", cli, args, csv, cli, args, h5);
    rc = gt_run(cmd, out, sizeof out);
    if (!gt_check(rc == 0, "rcs --out .csv and --out .h5: exit %d: %s", rc, out))
        return gt_finish("test_h5");
    gt_check(gt_count_files(dir) == 2, "no temporary left beside the outputs (%d files, 2)", gt_count_files(dir));

    /* the CSV */
    f = fopen(csv, "r");
    n = 0;
    if (f && fgets(line, sizeof line, f))
        while (n < NROW && fgets(line, sizeof line, f)) {
            /* theta,phi,freq,pol,rcs_m2,rcs_dbsm (empty for a zero cross-section),re,im,warnings */
            char *fld[16], *c = line;
            int nf = 0;
            line[strcspn(line, "\n")] = 0;
            fld[nf++] = c;
            for (; *c && nf < 16; c++)
                if (*c == ',') {
                    *c = 0;
                    fld[nf++] = c + 1;
                }
            if (nf == 9) {
                th[n] = strtod(fld[0], NULL);
                ph[n] = strtod(fld[1], NULL);
                fr[n] = strtod(fld[2], NULL);
                snprintf(re[n], sizeof re[n], "%s", fld[6]);
                snprintf(im[n], sizeof im[n], "%s", fld[7]);
                snprintf(wn[n], sizeof wn[n], "%s", fld[8]);
                n++;
            }
        }
    if (f)
        fclose(f);
    gt_check(n == NROW, "CSV rows %zu (%d)", n, NROW);

    /* /S against the CSV's re, im: the CSV's rows are S's order (aspect, frequency, polarisation) */
    snprintf(cmd, sizeof cmd, "h5dump -y -w 0 -m %%.17g -d /S %s", h5);
    gt_run(cmd, out, sizeof out);
    i = dump_values(out, v, 4 * NROW);
    gt_check(i == 2 * NROW, "h5dump /S: %zu values (%d = 36 x 4 x 2)", i, 2 * NROW);
    for (i = 0; i < n && i < NROW; i++) {
        char a[32], b[32];
        snprintf(a, sizeof a, "%.10e", v[2 * i]);
        snprintf(b, sizeof b, "%.10e", v[2 * i + 1]);
        if (strcmp(a, re[i]) || strcmp(b, im[i])) {
            if (bad++ < 3)
                printf("  row %zu: h5 %s %s, CSV %s %s\n", i, a, b, re[i], im[i]);
        }
    }
    gt_check(bad == 0, "S re, im of all %d rows: HDF5 (h5dump, 17 digits, printed as the CSV's %%.10e) equal the CSV's (%zu differ)",
             NROW, bad);
    printf("  first row: h5 %.17g %.17g, CSV %s %s\n", v[0], v[1], re[0], im[0]);

    /* the aspects' directions and the frequencies */
    {
        static const char *name[2] = {"theta_deg", "phi_deg"};
        const double *col[2] = {th, ph};
        int d;
        for (d = 0; d < 2; d++) {
            snprintf(cmd, sizeof cmd, "h5dump -y -w 0 -m %%.17g -d /%s %s", name[d], h5);
            gt_run(cmd, out, sizeof out);
            i = dump_values(out, v, 64);
            bad = i != 12;
            for (i = 0; !bad && i < 12; i++)
                bad = v[i] != col[d][i * 12];
            gt_check(!bad, "/%s: 12 aspects, each the CSV's value on its rows (%g .. %g)", name[d], v[0], v[11]);
        }
    }
    snprintf(cmd, sizeof cmd, "h5dump -y -w 0 -m %%.17g -d /freq_hz %s", h5);
    gt_run(cmd, out, sizeof out);
    i = dump_values(out, v, 64);
    gt_check(i == 3 && v[0] == fr[0] && v[1] == fr[4] && v[2] == fr[8], "/freq_hz: %zu values %g %g %g (the CSV's)", i,
             v[0], v[1], v[2]);
    snprintf(cmd, sizeof cmd, "h5dump -y -w 0 -d /warnings %s", h5);
    gt_run(cmd, out, sizeof out);
    i = dump_values(out, v, 4 * NROW);
    bad = i != 36;
    for (i = 0; !bad && i < 36; i++)
        bad = (unsigned)v[i] != warn_bits(wn[4 * i]);
    gt_check(!bad, "/warnings: 36 bit sets equal the CSV's names (first %u from '%s')", (unsigned)v[0], wn[0]);

    /* attributes, layout */
    snprintf(cmd, sizeof cmd, "h5dump -A %s", h5);
    gt_run(cmd, out, sizeof out);
    gt_check(strstr(out, "grecosim_version") && strstr(out, "command_line") && strstr(out, "rcs --target plate:a=0.2,b=0.3") &&
                 strstr(out, "settings") && strstr(out, "ppw=3") && strstr(out, "job_hash") && strstr(out, "conventions") &&
                 strstr(out, "\"units\"") && strstr(out, "\"target\""),
             "attributes: version, command line, settings (ppw=3), job hash, conventions, units, target");
    snprintf(cmd, sizeof cmd, "h5dump -y -w 0 -d /pol %s", h5);
    gt_run(cmd, out, sizeof out);
    gt_check(strstr(out, "\"VV\", \"HH\", \"HV\", \"VH\"") != NULL, "/pol: VV, HH, HV, VH");
    snprintf(cmd, sizeof cmd, "h5dump -p -H -d /S %s", h5);
    gt_run(cmd, out, sizeof out);
    gt_check(strstr(out, "CHUNKED") && strstr(out, "SHUFFLE") && strstr(out, "DEFLATE") && strstr(out, "( 12, 3, 4, 2 )"),
             "/S is [12][3][4][2], chunked, shuffled and deflated");

    /* h5py, where python3 has it */
    if (system("python3 -c 'import h5py' >/dev/null 2>&1") == 0) {
        snprintf(cmd, sizeof cmd,
                 "python3 -c \"import h5py; f = h5py.File('%s', 'r'); S = f['S'][...,0] + 1j * f['S'][...,1]; "
                 "print('%%.10e %%.10e' %% (S[0,0,0].real, S[0,0,0].imag))\"",
                 h5);
        rc = gt_run(cmd, out, sizeof out);
        {
            char want[80];
            snprintf(want, sizeof want, "%s %s\n", re[0], im[0]);
            gt_check(rc == 0 && strcmp(out, want) == 0, "h5py reads S[0,0,VV] = %s (CSV %s)", out, want);
        }
    } else
        printf("  h5py: not importable here, that part skipped\n");

    snprintf(cmd, sizeof cmd, "%s rcs %s --out %s/no/such/dir/t.h5", cli, args, dir);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 2 && one_line(out), "--out in a missing folder: exit %d (2), one line: %s", rc, out);
    snprintf(cmd, sizeof cmd, "%s rcs --help", cli);
    gt_run(cmd, out, sizeof out);
    gt_check(strstr(out, "FILE.h5") && strstr(out, "--resume"), "rcs --help lists --out FILE.h5 and --resume");
    gt_cleanup_tmpdir();
    return gt_finish("test_h5");
}
