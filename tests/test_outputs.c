/*
 * Output files (src/util/outfile.c and the commands that write): created 0666 & ~umask (umask 022
 * gives 0644, 077 gives 0600), written through a symbolic link (the link kept, its target
 * replaced; a dangling link refused), every output checked before the work (a bad --out is
 * noticed before the sweep and removes nothing another flag named), no partial file or
 * temporary after SIGTERM or SIGINT mid-write (profile --vcd --csv-every), and a full disk (a
 * 16 KiB tmpfs, where this test may mount one) or an unwritable folder: one line, exit 2, nothing
 * left.
 */
#include "testutil.h"

#include <dirent.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "grecosim/file.h"

static char out[1 << 16];

static int one_line(const char *s) { return s[0] && strchr(s, '\n') == s + strlen(s) - 1; }

static int mode_of(const char *path)
{
    struct stat s;
    return stat(path, &s) == 0 ? (int)(s.st_mode & 0777) : -1;
}

/* Files in dir whose name holds ".tmp". */
static int temps_in(const char *dir)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = 0;
    if (!d)
        return -1;
    while ((e = readdir(d)))
        n += strstr(e->d_name, ".tmp") != NULL;
    closedir(d);
    return n;
}

static int write_one(const char *path)
{
    gs_outfile o;
    gs_err e;
    if (gs_outfile_open(&o, path, &e))
        return -1;
    fputs("x\n", o.f);
    return gs_outfile_commit(&o, &e) ? -1 : 0;
}

/* Run the profile command with its own SIGINT/SIGTERM at their defaults, send sig once its
 * temporaries exist; 1 if it was killed by sig. */
static int kill_mid_write(const char *cli, const char *dir, int sig)
{
    char vcd[4300], csv[4300];
    pid_t pid;
    int st, k;
    snprintf(vcd, sizeof vcd, "%s/p.vcd", dir);
    snprintf(csv, sizeof csv, "%s/p.csv", dir);
    pid = fork();
    if (pid == 0) {
        int fd = open("/dev/null", 1);
        signal(SIGINT, SIG_DFL);
        signal(SIGTERM, SIG_DFL);
        dup2(fd, 1);
        execl(cli, cli, "profile", "--target", "almond", "--machine", "hw/machines/vgx.ini", "--res", "2048", "--vcd", vcd,
              "--csv-every", "1", csv, (char *)NULL);
        _exit(127);
    }
    for (k = 0; k < 2000 && temps_in(dir) < 2; k++) {
        struct timespec ts = {0, 5000000};
        nanosleep(&ts, NULL);
    }
    {
        struct timespec ts = {0, 100000000}; /* well into the writing */
        nanosleep(&ts, NULL);
    }
    kill(pid, sig);
    waitpid(pid, &st, 0);
    return WIFSIGNALED(st) && WTERMSIG(st) == sig;
}

int main(void)
{
    const char *cli = gt_build_path("grecosim"), *dir = gt_tmpdir();
    char clibuf[4096];
    char a[4200], b[4200], cmd[16384], p[4200], link[4200];
    mode_t old;
    int rc;
    snprintf(clibuf, sizeof clibuf, "%s", cli); /* gt_build_path's buffer is static */
    cli = clibuf;

    /* ---- modes ---- */
    snprintf(a, sizeof a, "%s/m022.txt", dir);
    snprintf(b, sizeof b, "%s/m077.txt", dir);
    old = umask(022);
    write_one(a);
    umask(077);
    write_one(b);
    umask(old);
    gt_check(mode_of(a) == 0644 && mode_of(b) == 0600, "new files: umask 022 -> %o (0644), 077 -> %o (0600)", mode_of(a),
             mode_of(b));
    old = umask(022);
    snprintf(cmd, sizeof cmd, "%s rcs --target sphere --freq 1e9 --out %s/r.csv --plot %s/r.svg", cli, dir, dir);
    rc = gt_run(cmd, out, sizeof out);
    snprintf(a, sizeof a, "%s/r.csv", dir);
    snprintf(b, sizeof b, "%s/r.svg", dir);
    gt_check(rc == 0 && mode_of(a) == 0644 && mode_of(b) == 0644, "rcs --out --plot under umask 022: %o %o (0644)", mode_of(a),
             mode_of(b));
    umask(old);

    /* ---- symbolic links ---- */
    snprintf(a, sizeof a, "%s/target.csv", dir);
    snprintf(link, sizeof link, "%s/link.csv", dir);
    gt_write_file(a, "old\n");
    gt_check(symlink("target.csv", link) == 0, "symlink made");
    snprintf(cmd, sizeof cmd, "%s rcs --target sphere --freq 1e9 --out %s", cli, link);
    rc = gt_run(cmd, out, sizeof out);
    {
        struct stat ls;
        gt_check(rc == 0 && lstat(link, &ls) == 0 && S_ISLNK(ls.st_mode) && gt_file_size(a) > 10,
                 "--out through a symlink: the link kept, its target rewritten (%ld bytes)", gt_file_size(a));
    }
    snprintf(link, sizeof link, "%s/dangling.csv", dir);
    gt_check(symlink("nowhere/x.csv", link) == 0, "dangling symlink made");
    snprintf(cmd, sizeof cmd, "%s rcs --target sphere --freq 1e9 --out %s", cli, link);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 2 && one_line(out) && strstr(out, "symbolic link") && temps_in(dir) == 0,
             "--out to a dangling symlink: exit %d (2), one line: %s", rc, out);

    /* ---- outputs checked first; a failure removes nothing another flag named ---- */
    snprintf(p, sizeof p, "%s/p.svg", dir);
    gt_write_file(p, "old plot\n");
    snprintf(cmd, sizeof cmd, "%s rcs --target sphere --freq 1e9 --phi 0:180:1 --plot %s --out /nonexistent/x.csv", cli, p);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 2 && one_line(out) && strstr(out, "/nonexistent/x.csv") && gt_file_size(p) == 9,
             "rcs --plot p.svg --out /nonexistent/x.csv: exit %d (2), p.svg untouched (%ld bytes, 9): %s", rc,
             gt_file_size(p), out);
    snprintf(a, sizeof a, "%s/c.ppm", dir);
    snprintf(cmd, sizeof cmd, "%s render --target sphere --colour %s --depth /nonexistent/d.pgm", cli, a);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 2 && one_line(out) && !gt_exists(a), "render --depth /nonexistent/d.pgm: exit %d (2), no colour file: %s",
             rc, out);
    snprintf(cmd, sizeof cmd, "%s ssi --a sphere:r=1 --b plate:a=3,b=3 --eps 1e-3 --plot %s --out /nonexistent/x.csv", cli, p);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 2 && one_line(out) && gt_file_size(p) == 9, "ssi --plot p.svg --out /nonexistent/x.csv: exit %d (2), "
             "p.svg untouched: %s", rc, out);

    /* ---- signals mid-write ---- */
    {
        char sd[4100];
        int k;
        static const int sigs[] = {SIGTERM, SIGINT};
        for (k = 0; k < 2; k++) {
            int killed;
            snprintf(sd, sizeof sd, "%.4000s/sig%d", dir, k);
            mkdir(sd, 0777);
            killed = kill_mid_write(cli, sd, sigs[k]);
            gt_check(killed && gt_count_files(sd) == 0, "profile --vcd --csv-every killed by %s mid-write: %d files left (0)",
                     sigs[k] == SIGTERM ? "SIGTERM" : "SIGINT", gt_count_files(sd));
        }
    }

    /* ---- unwritable folder, full disk ---- */
    {
        char ro[4200];
        snprintf(ro, sizeof ro, "%s/ro", dir);
        mkdir(ro, 0555);
        if (geteuid() == 0)
            snprintf(ro, sizeof ro, "/proc/self"); /* root writes anywhere else */
        snprintf(cmd, sizeof cmd, "%s rcs --target sphere --freq 1e9 --out %s/x.csv", cli, ro);
        rc = gt_run(cmd, out, sizeof out);
        gt_check(rc == 2 && one_line(out) && temps_in(ro) <= 0, "--out in an unwritable folder (%s): exit %d (2): %s", ro, rc,
                 out);
    }
    {
        char full[4200];
        snprintf(full, sizeof full, "%s/full", dir);
        mkdir(full, 0777);
        if (mount("tmpfs", full, "tmpfs", 0, "size=16k") != 0) {
            printf("skip full-disk check: cannot mount a tmpfs here (not root or no CAP_SYS_ADMIN)\n");
        } else {
            snprintf(cmd, sizeof cmd, "%s rcs --target sphere --freq 1e9 --phi 0:359:1 --pol all --out %s/x.csv", cli, full);
            rc = gt_run(cmd, out, sizeof out);
            {
                /* the journal of the finished aspects (x.csv.part) stays for --resume by design
                 * (docs/formats.md, The journal); no output and no temporary may */
                char part[4300];
                int left;
                snprintf(part, sizeof part, "%s/x.csv.part", full);
                left = gt_count_files(full) - gt_exists(part);
                gt_check(rc == 2 && one_line(out) && strstr(out, "No space") && left == 0 && temps_in(full) == 0,
                         "--out on a full 16 KiB tmpfs: exit %d (2), %d files left besides the journal (journal %s): %s",
                         rc, left, gt_exists(part) ? "kept for --resume" : "none", out);
            }
            umount(full);
        }
    }
    gt_cleanup_tmpdir();
    return gt_finish("test_outputs");
}
