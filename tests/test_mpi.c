/* rcs under mpirun (a WITH_MPI build, Open MPI's mpirun present): the CSV of np = 1, 2 and 3 ranks
 * (oversubscribed on this machine; one and two threads per rank) identical byte for byte to a
 * plain one-process run, and the HDF5 of np = 3 holding the plain run's S (h5dump); a rank that
 * fails in the sweep stops the job with its error, printed once by rank 0 as "rank K: ...", and no
 * output file (the finished aspects stay in the journal); a rank that fails in its set-up likewise.
 * Running as root: OMPI_ALLOW_RUN_AS_ROOT is set for mpirun. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grecosim/h5.h"
#include "testutil.h"

static char out[1 << 16];

static int same_file(const char *a, const char *b)
{
    char cmd[2200];
    snprintf(cmd, sizeof cmd, "cmp -s '%s' '%s'", a, b);
    return gt_exists(a) && gt_exists(b) && system(cmd) == 0;
}

static int count(const char *s, const char *what)
{
    int n = 0;
    for (s = strstr(s, what); s; s = strstr(s + 1, what))
        n++;
    return n;
}

int main(void)
{
    const char *dir = gt_tmpdir();
    char cli[1024];
    const char *args = "--target sphere:r=0.3 --freq 10e9:11e9:0.5e9 --theta 0:90:6 --phi 0:30:30 --pol all";
    const char *mpirun = "mpirun --oversubscribe";
    char cmd[8192], ref[1024], path[1024], feat[256] = "";
    FILE *f = fopen(gt_build_path("features"), "r");
    int np, rc;

    snprintf(cli, sizeof cli, "%s", gt_build_path("grecosim"));
    if (f) {
        if (!fgets(feat, sizeof feat, f))
            feat[0] = 0;
        fclose(f);
    }
    if (!strstr(feat, "mpi=yes"))
        return gt_skip("this build has no MPI (WITH_MPI=yes with libopenmpi-dev)");
    if (system("mpirun --version >/dev/null 2>&1") != 0)
        return gt_skip("mpirun not found (openmpi-bin)");
    /* root in a container: Open MPI refuses without these; its leaks are not ours (sanitizer builds) */
    setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    {
        const char *o = getenv("ASAN_OPTIONS");
        char asan[512];
        snprintf(asan, sizeof asan, "detect_leaks=0%s%s", o && *o ? ":" : "", o ? o : "");
        setenv("ASAN_OPTIONS", asan, 1);
    }

    snprintf(ref, sizeof ref, "%s/ref.csv", dir);
    snprintf(cmd, sizeof cmd, "%s rcs %s --threads 2 --out %s --quiet", cli, args, ref);
    rc = gt_run(cmd, out, sizeof out);
    if (!gt_check(rc == 0, "one process: exit %d", rc))
        return gt_finish("test_mpi");
    for (np = 1; np <= 3; np++) {
        int thr;
        for (thr = 1; thr <= 2; thr++) {
            snprintf(path, sizeof path, "%s/np%d_t%d.csv", dir, np, thr);
            snprintf(cmd, sizeof cmd, "%s -np %d %s rcs %s --threads %d --out %s", mpirun, np, cli, args, thr, path);
            rc = gt_run(cmd, out, sizeof out);
            gt_check(rc == 0 && same_file(path, ref) && count(out, "wrote ") == 1,
                     "mpirun -np %d, %d thread%s per rank: exit %d, CSV identical to one process's, one summary (%d)", np,
                     thr, thr > 1 ? "s" : "", rc, count(out, "wrote "));
            if (rc)
                printf("%s\n", out);
        }
    }
    if (gs_h5_available() && system("h5dump --version >/dev/null 2>&1") == 0) {
        static char da[1 << 16], db[1 << 16];
        const char *s1, *s2;
        snprintf(path, sizeof path, "%s/one.h5", dir);
        snprintf(cmd, sizeof cmd, "%s rcs %s --out %s --quiet && h5dump -d /S -d /theta_deg -d /phi_deg -m %%.17g %s", cli,
                 args, path, path);
        gt_run(cmd, da, sizeof da);
        snprintf(path, sizeof path, "%s/np3.h5", dir);
        snprintf(cmd, sizeof cmd, "%s -np 3 %s rcs %s --out %s --quiet && h5dump -d /S -d /theta_deg -d /phi_deg -m %%.17g %s",
                 mpirun, cli, args, path, path);
        rc = gt_run(cmd, db, sizeof db);
        s1 = strstr(da, "DATASET");
        s2 = strstr(db, "DATASET");
        gt_check(rc == 0 && s1 && s2 && strcmp(s1, s2) == 0, "mpirun -np 3 --out .h5: /S, /theta_deg, /phi_deg equal one process's (h5dump, 17 digits)");
    }

    /* a rank that fails in the sweep (rank 2 alone asks OpenCL to sum a material, refused when its
     * chain opens), and one that fails in its set-up (rank 2 alone gives two targets) */
    snprintf(path, sizeof path, "%s/fail.csv", dir);
    snprintf(cmd, sizeof cmd,
             "%s -np 2 %s rcs %s --material default=impedance:eta=0.5 --threads 1 --out %s : -np 1 %s rcs %s --material "
             "default=impedance:eta=0.5 --threads 1 --out %s --compute opencl",
             mpirun, cli, args, path, cli, args, path);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc != 0 && count(out, "grecosim: rank 2: --compute opencl") == 1 && count(out, "grecosim:") == 1 &&
                 !gt_exists(path),
             "rank 2 fails in the sweep: exit %d (not 0), its error once from rank 0, no output file", rc);
    snprintf(path, sizeof path, "%s/fail2.csv", dir);
    snprintf(cmd, sizeof cmd, "%s -np 2 %s rcs %s --out %s : -np 1 %s rcs %s --model x.stl --out %s", mpirun, cli, args,
             path, cli, args, path);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 2 && count(out, "grecosim: rank 2: rcs: give exactly one of --target") == 1 &&
                 count(out, "grecosim:") == 1 && !gt_exists(path),
             "rank 2 fails in its set-up: exit %d (2), its error once from rank 0, no output file", rc);
    snprintf(cmd, sizeof cmd, "%s -np 3 %s rcs --target sphere:r=0.3 --freq 10e9 --theta 0:10:x", mpirun, cli);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 2 && count(out, "grecosim:") == 1, "every rank fails alike (a bad --theta): exit %d (2), one message: %s",
             rc, out);
    gt_cleanup_tmpdir();
    return gt_finish("test_mpi");
}
