/* rcs --out with --resume: a sweep killed with SIGKILL at 20 random moments (start-up, mid-sweep,
 * while writing the output), each time resumed, ends in a CSV identical byte for byte to an
 * uninterrupted run's; after every kill the journal FILE.part has a whole first line naming the
 * job and the output file is either absent or complete (never half-written).  --resume refuses a
 * journal of other settings and a damaged one (exit 2, one line, journal untouched) and takes one
 * whose flags come in another order or with another --threads.  HDF5 (when built): a killed and
 * resumed .h5 holds the uninterrupted run's S. */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "grecosim/h5.h"
#include "testutil.h"

static char out[1 << 16];

static void nap_ms(int ms)
{
    struct timespec ts = {ms / 1000, (long)(ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

#define MAXARG 40
/* Start grecosim with the words of args (space separated) plus extra; returns the pid. */
static pid_t spawn(const char *cli, const char *args, const char *extra)
{
    static char buf[4096];
    char *argv[MAXARG], *tok, *save = NULL;
    int n = 0;
    pid_t pid;
    snprintf(buf, sizeof buf, "rcs %s %s", args, extra);
    argv[n++] = (char *)cli;
    for (tok = strtok_r(buf, " ", &save); tok && n < MAXARG - 1; tok = strtok_r(NULL, " ", &save))
        argv[n++] = tok;
    argv[n] = NULL;
    fflush(stdout);
    pid = fork();
    if (pid == 0) {
        freopen("/dev/null", "w", stdout);
        freopen("/dev/null", "w", stderr);
        execv(cli, argv);
        _exit(127);
    }
    return pid;
}

static int wait_rc(pid_t pid)
{
    int status = 0;
    if (waitpid(pid, &status, 0) != pid)
        return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

static char *slurp(const char *path, long *n)
{
    FILE *f = fopen(path, "rb");
    char *b;
    *n = gt_file_size(path);
    if (!f || *n < 0) {
        if (f)
            fclose(f);
        return NULL;
    }
    b = malloc((size_t)*n + 1);
    if (b && fread(b, 1, (size_t)*n, f) != (size_t)*n) {
        free(b);
        b = NULL;
    }
    fclose(f);
    return b;
}

static int same_file(const char *a, const char *b)
{
    long na, nb;
    char *x = slurp(a, &na), *y = slurp(b, &nb);
    int same = x && y && na == nb && memcmp(x, y, (size_t)na) == 0;
    free(x);
    free(y);
    return same;
}

/* The journal's whole aspects from its first line and size, -1 if the line is not whole. */
static long journal_aspects(const char *path)
{
    FILE *f = fopen(path, "rb");
    char line[512];
    unsigned long long na, nf, rec, ks;
    char hash[32], order[8];
    long size = gt_file_size(path), hl;
    if (!f)
        return -1;
    if (!fgets(line, sizeof line, f) || !strchr(line, '\n') ||
        sscanf(line, "grecosim-journal 1 job=%16s aspects=%llu freqs=%llu record=%llu order=%7s settings=%llu", hash, &na,
               &nf, &rec, order, &ks) != 6) {
        fclose(f);
        return -1;
    }
    fclose(f);
    hl = (long)strlen(line) + (long)ks + 1;
    if (size < hl)
        return 0;
    return (long)((unsigned long long)(size - hl) / rec / nf);
}

int main(void)
{
    const char *cli = gt_build_path("grecosim"), *dir = gt_tmpdir();
    const char *args = "--target sphere:r=0.3 --freq 10e9:11e9:0.5e9 --theta 0:90:3 --phi 0 --pol all --threads 2";
    char ref[1024], res[1024], part[1024], cmd[4096], extra[1200];
    uint64_t seed = 0x5eed2026ull;
    double t0, tref;
    int k, rc, mid = 0, after = 0, torn = 0, bad_file = 0;
    long jmax = 0;

    snprintf(ref, sizeof ref, "%s/ref.csv", dir);
    snprintf(res, sizeof res, "%s/res.csv", dir);
    snprintf(part, sizeof part, "%s/res.csv.part", dir);
    t0 = now_s();
    snprintf(extra, sizeof extra, "--out %s --quiet", ref);
    rc = wait_rc(spawn(cli, args, extra));
    tref = now_s() - t0;
    if (!gt_check(rc == 0 && gt_exists(ref), "uninterrupted run: exit %d, %.2f s", rc, tref))
        return gt_finish("test_resume");

    snprintf(extra, sizeof extra, "--out %s --quiet --resume", res);
    for (k = 0; k < 20; k++) {
        double wait_s = gt_urange(&seed, 0.0, 0.6 * tref);
        struct timespec ts;
        pid_t pid = spawn(cli, args, extra);
        long ja;
        ts.tv_sec = (time_t)wait_s;
        ts.tv_nsec = (long)((wait_s - (double)ts.tv_sec) * 1e9);
        nanosleep(&ts, NULL);
        kill(pid, SIGKILL);
        rc = wait_rc(pid);
        ja = gt_exists(part) ? journal_aspects(part) : -2;
        if (ja == -1)
            torn++;
        if (ja > jmax)
            jmax = ja;
        if (rc == 128 + SIGKILL && ja > 0 && ja < 31)
            mid++;
        if (gt_exists(res)) {
            after++;
            if (!same_file(res, ref))
                bad_file++;
            remove(res); /* the next run sweeps anew, so the kills keep landing in sweeps */
        }
        printf("  kill %2d at %.3f s: %s, journal %s%ld aspects\n", k + 1, wait_s, rc == 128 + SIGKILL ? "killed" : "had ended",
               ja == -2 ? "absent " : "", ja < 0 ? 0 : ja);
    }
    gt_check(torn == 0, "after every kill the journal's first line is whole (%d torn)", torn);
    gt_check(bad_file == 0, "the output, where a kill came after it was written, is complete (%d of %d differ)", bad_file,
             after);
    gt_check(mid >= 3, "%d kills landed mid-sweep with finished aspects in the journal (up to %ld of 31)", mid, jmax);
    printf("  the last run resumes after %ld aspects\n", gt_exists(part) ? journal_aspects(part) : 0L);
    rc = wait_rc(spawn(cli, args, extra));
    gt_check(rc == 0 && same_file(res, ref) && !gt_exists(part),
             "resumed after 20 kills: exit %d, the CSV identical to the uninterrupted run's, journal removed", rc);

    /* a journal of other settings, a damaged one */
    {
        pid_t pid;
        long before, ja;
        remove(res);
        snprintf(extra, sizeof extra, "--out %s --quiet", res);
        pid = spawn(cli, args, extra);
        for (ja = 0, t0 = now_s(); now_s() - t0 < 10 * tref + 5; nap_ms(20))
            if (gt_exists(part) && (ja = journal_aspects(part)) >= 2)
                break;
        kill(pid, SIGKILL);
        wait_rc(pid);
        before = gt_file_size(part);
        snprintf(cmd, sizeof cmd, "%s rcs %s --out %s --resume --quiet --ppw 12", cli, args, res);
        rc = gt_run(cmd, out, sizeof out);
        gt_check(rc == 2 && strstr(out, "other settings") && gt_count_lines(out) == 1 && gt_file_size(part) == before &&
                     !gt_exists(res),
                 "--resume with another --ppw: exit %d (2), one line, journal kept (%ld bytes, %ld aspects): %s", rc, before,
                 ja, out);
        /* the same job, flags in another order and another thread count: taken */
        snprintf(cmd, sizeof cmd,
                 "%s rcs --threads 1 --phi 0 --theta 0:90:3 --pol all --freq 10e9:11e9:0.5e9 --target sphere:r=0.3 --out %s "
                 "--resume --quiet",
                 cli, res);
        rc = gt_run(cmd, out, sizeof out);
        gt_check(rc == 0 && same_file(res, ref), "--resume with the flags reordered and --threads 1: exit %d, the same CSV",
                 rc);
        gt_write_file(part, "grecosim-journal 1 job=zz\n");
        before = gt_file_size(part);
        snprintf(cmd, sizeof cmd, "%s rcs %s --out %s --resume --quiet", cli, args, res);
        rc = gt_run(cmd, out, sizeof out);
        gt_check(rc == 2 && strstr(out, "not a grecosim journal") && gt_count_lines(out) == 1 && gt_file_size(part) == before,
                 "--resume on a damaged journal: exit %d (2), one line, journal kept: %s", rc, out);
        remove(part);
        snprintf(cmd, sizeof cmd, "%s rcs %s --resume", cli, args);
        rc = gt_run(cmd, out, sizeof out);
        gt_check(rc == 2 && strstr(out, "--resume") && gt_count_lines(out) == 1, "--resume without --out: exit %d (2): %s",
                 rc, out);
    }

    /* HDF5: one kill mid-sweep, resumed, against the uninterrupted file's /S */
    if (gs_h5_available() && system("h5dump --version >/dev/null 2>&1") == 0) {
        char h5a[1100], h5b[1100], h5part[1200];
        static char da[1 << 16], db[1 << 16];
        pid_t pid;
        long ja = 0;
        const char *s1, *s2;
        snprintf(h5a, sizeof h5a, "%s/a.h5", dir);
        snprintf(h5b, sizeof h5b, "%s/b.h5", dir);
        snprintf(h5part, sizeof h5part, "%s.part", h5b);
        snprintf(extra, sizeof extra, "--out %s --quiet", h5a);
        wait_rc(spawn(cli, args, extra));
        snprintf(extra, sizeof extra, "--out %s --quiet", h5b);
        pid = spawn(cli, args, extra);
        for (t0 = now_s(); now_s() - t0 < 10 * tref + 5; nap_ms(20))
            if (gt_exists(h5part) && (ja = journal_aspects(h5part)) >= 3)
                break;
        kill(pid, SIGKILL);
        wait_rc(pid);
        snprintf(extra, sizeof extra, "--out %s --quiet --resume", h5b);
        rc = wait_rc(spawn(cli, args, extra));
        snprintf(cmd, sizeof cmd, "h5dump -d /S -d /warnings -d /theta_deg -d /freq_hz -m %%.17g %s | tail -n +2", h5a);
        gt_run(cmd, da, sizeof da);
        snprintf(cmd, sizeof cmd, "h5dump -d /S -d /warnings -d /theta_deg -d /freq_hz -m %%.17g %s | tail -n +2", h5b);
        gt_run(cmd, db, sizeof db);
        s1 = strstr(da, "DATASET");
        s2 = strstr(db, "DATASET");
        gt_check(rc == 0 && s1 && s2 && strcmp(s1, s2) == 0 && !gt_exists(h5part),
                 "HDF5 killed after %ld aspects and resumed: exit %d, /S, /warnings, /theta_deg, /freq_hz equal the "
                 "uninterrupted file's (h5dump, 17 digits)",
                 ja, rc);
    } else
        printf("  HDF5 part skipped (no HDF5 or no h5dump)\n");
    gt_cleanup_tmpdir();
    return gt_finish("test_resume");
}
