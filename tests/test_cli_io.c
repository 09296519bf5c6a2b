/* test_cli_io.c - teagen's outputs where they are hard to get right: signals, links, descriptor
 * names, devices, terminals, FIFOs and closed standard descriptors. Every case runs teagen as a
 * child (fork and exec) with the descriptors and signal dispositions set exactly; /dev/stdout
 * as root only inside a private mount namespace whose /dev is a folder of ours (or as an
 * unprivileged child), so that the real /dev can never be touched. */
#define _GNU_SOURCE /* unshare, CLONE_NEWNS, mount */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include "teanoise.h"
#include "tn_test.h"

#define CLOSED (-1) /* a standard descriptor left closed in the child */



static char *path_in(const char *d, const char *name)
{
    size_t n = strlen(d) + strlen(name) + 2;
    char *p = malloc(n);
    ck_assert_ptr_nonnull(p);
    snprintf(p, n, "%s/%s", d, name);
    return p;
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void nap(double s)
{
    struct timespec ts;
    ts.tv_sec = (time_t)s;
    ts.tv_nsec = (long)((s - (double)ts.tv_sec) * 1e9);
    while (nanosleep(&ts, &ts) != 0 && errno == EINTR)
        ;
}

/* How a child starts: its descriptors 0-2 (an open descriptor of ours, or CLOSED), a signal it
 * inherits as ignored (0: none), an extra environment variable, a uid to drop to (0: none). */
typedef struct child_opts {
    int fd[3];
    int ignore_sig;
    const char *env;
    uid_t uid;
} child_opts;

static child_opts std_to(int in, int out, int errfd)
{
    child_opts o;
    memset(&o, 0, sizeof o);
    o.fd[0] = in;
    o.fd[1] = out;
    o.fd[2] = errfd;
    return o;
}

/* In the child: descriptors as asked, default signal handling, then exec teagen args. */
static void child_exec(const child_opts *o, const char *const *args)
{
    const char *argv[64];
    sigset_t none;
    int i, moved[3];
    argv[0] = tn_test_teagen();
    for (i = 0; args[i] && i < 62; i++)
        argv[i + 1] = args[i];
    argv[i + 1] = NULL;
    for (i = 0; i < 3; i++) /* above 2 first, so that no dup2 clobbers another's source */
        moved[i] = o->fd[i] >= 0 ? fcntl(o->fd[i], F_DUPFD, 10) : -1;
    for (i = 0; i < 3; i++) {
        if (moved[i] >= 0) {
            if (dup2(moved[i], i) < 0)
                _exit(126);
        } else {
            close(i);
        }
    }
    for (i = 3; i < 1024; i++)
        close(i);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    signal(SIGHUP, SIG_DFL);
    signal(SIGPIPE, SIG_DFL);
    if (o->ignore_sig)
        signal(o->ignore_sig, SIG_IGN);
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, NULL);
    if (o->env && putenv((char *)o->env) != 0)
        _exit(126);
    if (o->uid && (setgid(o->uid) != 0 || setuid(o->uid) != 0))
        _exit(125);
    execv(argv[0], (char *const *)argv);
    _exit(127);
}

static pid_t spawn(const child_opts *o, const char *const *args)
{
    pid_t pid;
    fflush(NULL);
    pid = fork();
    ck_assert_int_ge(pid, 0);
    if (pid == 0)
        child_exec(o, args);
    return pid;
}

/* The child's wait status, killing it after `limit` seconds (a failure). */
static int reap(pid_t pid, double limit)
{
    double end = now() + limit;
    int status;
    for (;;) {
        pid_t r = waitpid(pid, &status, WNOHANG);
        if (r == pid)
            return status;
        ck_assert_int_eq(r, 0);
        if (now() > end) {
            kill(pid, SIGKILL);
            waitpid(pid, &status, 0);
            ck_abort_msg("teagen did not finish within %.0f s", limit);
        }
        nap(0.01);
    }
}

/* Exit status of a child that ended normally (-1 otherwise). */
static int run_status(const child_opts *o, const char *const *args)
{
    int st = reap(spawn(o, args), 120);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* An anonymous file to collect a child's stderr (or stdout). */
static int capture(void)
{
    FILE *f = tmpfile();
    int fd;
    ck_assert_ptr_nonnull(f);
    fd = dup(fileno(f));
    fclose(f);
    ck_assert_int_ge(fd, 0);
    return fd;
}

/* Empty the capture file for the next child (the offset too: the child shares it). */
static void rewind_fd(int fd)
{
    ck_assert_int_eq(ftruncate(fd, 0), 0);
    ck_assert_int_eq(lseek(fd, 0, SEEK_SET), 0);
}

static size_t captured(int fd, char *buf, size_t cap)
{
    ssize_t n = pread(fd, buf, cap - 1, 0);
    ck_assert_int_ge(n, 0);
    buf[n] = '\0';
    return (size_t)n;
}

static int devnull(int flags)
{
    int fd = open("/dev/null", flags);
    ck_assert_int_ge(fd, 0);
    return fd;
}


static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    ck_assert_ptr_nonnull(f);
    ck_assert(fputs(text, f) >= 0);
    ck_assert_int_eq(fclose(f), 0);
}

static void assert_file(const char *path, const void *want, size_t n)
{
    size_t len;
    unsigned char *got = tn_test_slurp(path, &len);
    ck_assert_msg(len == n, "%s: %zu bytes, want %zu", path, len, n);
    ck_assert_msg(memcmp(got, want, n) == 0, "%s: other bytes", path);
    free(got);
}

/* The first n bytes of the default stream (fixed key, 8 rounds, counter 0). */
static void stream_bytes(unsigned char *out, size_t n)
{
    tn_stream s;
    s.key = TN_KEY_FIXED;
    s.rounds = 8;
    s.counter = 0;
    ck_assert_int_eq(tn_fill_bytes(&s, 0, out, n, 1), TN_OK);
}

/* Temporary files (".NAME.tmp.XXXXXX") in a folder. */
static int temp_files(const char *d)
{
    DIR *dd = opendir(d);
    struct dirent *e;
    int n = 0;
    ck_assert_ptr_nonnull(dd);
    while ((e = readdir(dd)) != NULL)
        if (e->d_name[0] == '.' && strstr(e->d_name, ".tmp."))
            n++;
    closedir(dd);
    return n;
}

/* Wait until the folder holds a temporary file (the child is writing): 1, or 0 if the child
 * ended first or none came within `limit` seconds. */
static int await_temp(pid_t pid, const char *d, double limit)
{
    double end = now() + limit;
    while (now() < end) {
        int status;
        if (temp_files(d) > 0)
            return 1;
        if (waitpid(pid, &status, WNOHANG) == pid)
            ck_abort_msg("teagen ended (status %d) before writing", status);
        nap(0.005);
    }
    return 0;
}

static int has_opencl_device(void)
{
    static const char *const args[] = {"devices", NULL};
    char buf[256];
    int out = capture(), nul = devnull(O_WRONLY), rc;
    child_opts o = std_to(CLOSED, out, nul);
    rc = run_status(&o, args);
    captured(out, buf, sizeof buf);
    close(out);
    close(nul);
    return rc == 0 && strncmp(buf, "device 0:", 9) == 0;
}

/* ---- signals ----------------------------------------------------------------------------- */

/* Start a writing command, wait for its temporary file, send sig: the child dies of sig, its
 * temporary file is gone and `keep` (if not NULL) still holds "old". */
static void interrupt(const char *const *args, int sig, const char *keep, double limit)
{
    int nul = devnull(O_WRONLY), errfd = capture();
    child_opts o = std_to(CLOSED, nul, errfd);
    char msg[4096];
    pid_t pid;
    int status;
    if (keep)
        write_file(keep, "old");
    pid = spawn(&o, args);
    ck_assert_msg(await_temp(pid, tn_test_dir, limit), "%s: no temporary file appeared", args[0]);
    ck_assert_int_eq(kill(pid, sig), 0);
    status = reap(pid, 60);
    captured(errfd, msg, sizeof msg);
    ck_assert_msg(WIFSIGNALED(status) && WTERMSIG(status) == sig,
                  "%s: status %d, not killed by signal %d (stderr: %s)", args[0], status, sig,
                  msg);
    ck_assert_msg(temp_files(tn_test_dir) == 0, "%s: the temporary file was left behind", args[0]);
    if (keep)
        assert_file(keep, "old", 3);
    close(nul);
    close(errfd);
}

START_TEST(signal_raw)
{
    static const int sigs[] = {SIGINT, SIGTERM, SIGHUP};
    char *out = path_in(tn_test_dir, "big.bin");
    const char *args[] = {"raw", "--bytes", "1T", "--threads", "1", "-o", out, NULL};
    size_t i;
    for (i = 0; i < 3; i++)
        interrupt(args, sigs[i], out, 30);
    free(out);
}
END_TEST

START_TEST(signal_noise)
{
    char *out = path_in(tn_test_dir, "n.png");
    const char *args[] = {"noise", "fbm", "--size", "4096x4096", "--backend", "cpu", "--threads",
                          "1", "-o", out, NULL};
    interrupt(args, SIGTERM, out, 30);
    free(out);
}
END_TEST

START_TEST(signal_sample)
{
    char *out = path_in(tn_test_dir, "s.npy");
    const char *args[] = {"sample", "normal", "--count", "64G", "--backend", "cpu", "--threads",
                          "1", "-o", out, NULL};
    interrupt(args, SIGTERM, out, 30);
    interrupt(args, SIGINT, out, 30);
    free(out);
}
END_TEST

START_TEST(signal_render)
{
#if TN_WITH_EMBREE
    char *out = path_in(tn_test_dir, "r.png");
    const char *args[] = {"render", "--width", "1080", "--height", "720", "--threads", "1",
                          "-o", out, NULL};
    interrupt(args, SIGINT, out, 60);
    free(out);
#else
    fprintf(stderr, "test_cli_io: built without Embree: signal_render skipped\n");
#endif
}
END_TEST

/* Between the frames of --frames: every frame written is whole, the one in progress leaves
 * nothing. */
START_TEST(signal_render_frames)
{
#if TN_WITH_EMBREE
    char *out = path_in(tn_test_dir, "f.png"), *first = path_in(tn_test_dir, "f_0000.png");
    const char *args[] = {"render", "--width", "160", "--height", "120", "--threads", "1",
                          "--frames", "1000", "-o", out, NULL};
    int nul = devnull(O_WRONLY);
    child_opts o = std_to(CLOSED, nul, nul);
    pid_t pid = spawn(&o, args);
    double end = now() + 120;
    DIR *d;
    struct dirent *e;
    int status, frames = 0;
    while (access(first, F_OK) != 0 || temp_files(tn_test_dir) == 0) {
        ck_assert_msg(now() < end, "no second frame started");
        ck_assert_int_eq(waitpid(pid, &status, WNOHANG), 0);
        nap(0.005);
    }
    ck_assert_int_eq(kill(pid, SIGHUP), 0);
    status = reap(pid, 60);
    ck_assert(WIFSIGNALED(status) && WTERMSIG(status) == SIGHUP);
    ck_assert_int_eq(temp_files(tn_test_dir), 0);
    d = opendir(tn_test_dir);
    ck_assert_ptr_nonnull(d);
    while ((e = readdir(d)) != NULL) {
        static const unsigned char iend[8] = {'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
        unsigned char *b;
        size_t len;
        char *p;
        if (e->d_name[0] == '.')
            continue;
        p = path_in(tn_test_dir, e->d_name);
        b = tn_test_slurp(p, &len);
        ck_assert_msg(len > 16 && memcmp(b, "\x89PNG", 4) == 0 &&
                          memcmp(b + len - 8, iend, 8) == 0,
                      "%s is not a whole PNG", e->d_name);
        free(b);
        free(p);
        frames++;
    }
    closedir(d);
    ck_assert_int_ge(frames, 1);
    close(nul);
    free(out);
    free(first);
#else
    fprintf(stderr, "test_cli_io: built without Embree: signal_render_frames skipped\n");
#endif
}
END_TEST

START_TEST(signal_per_device)
{
    char *prefix = path_in(tn_test_dir, "dev");
    const char *args[] = {"raw", "--per-device", prefix, "--seed", "1", "--bytes", "1T", NULL};
    if (!has_opencl_device()) {
        fprintf(stderr, "test_cli_io: no OpenCL device: signal_per_device skipped\n");
        free(prefix);
        return;
    }
    interrupt(args, SIGTERM, NULL, 120);
    ck_assert_int_eq(tn_test_count_entries(tn_test_dir), 0);
    free(prefix);
}
END_TEST

/* bench --csv replaces FILE only when the run completes. */
START_TEST(signal_bench_csv)
{
    char *csv = path_in(tn_test_dir, "b.csv");
    const char *args[] = {"bench", "--quick", "--only", "noise", "--threads", "1", "--csv", csv,
                          NULL};
    interrupt(args, SIGINT, csv, 30);
    ck_assert_int_eq(tn_test_count_entries(tn_test_dir), 1);
    free(csv);
}
END_TEST

/* A signal ignored when teagen starts (nohup) stays ignored; the others still clean up. */
START_TEST(signal_ignored_stays_ignored)
{
    char *out = path_in(tn_test_dir, "big.bin");
    const char *args[] = {"raw", "--bytes", "1T", "--threads", "1", "-o", out, NULL};
    int nul = devnull(O_WRONLY), status;
    child_opts o = std_to(CLOSED, nul, nul);
    pid_t pid;
    o.ignore_sig = SIGHUP;
    pid = spawn(&o, args);
    ck_assert(await_temp(pid, tn_test_dir, 30));
    ck_assert_int_eq(kill(pid, SIGHUP), 0);
    nap(0.3);
    ck_assert_int_eq(waitpid(pid, &status, WNOHANG), 0); /* still running */
    ck_assert_int_eq(kill(pid, SIGTERM), 0);
    status = reap(pid, 60);
    ck_assert(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM);
    ck_assert_int_eq(tn_test_count_entries(tn_test_dir), 0);
    close(nul);
    free(out);
}
END_TEST

/* ---- links ------------------------------------------------------------------------------- */

START_TEST(symlink_written_through)
{
    char *real = path_in(tn_test_dir, "real.bin"), *link = path_in(tn_test_dir, "link.bin");
    const char *args[] = {"raw", "--bytes", "16", "-o", link, NULL};
    const char *img[] = {"noise", "white", "--size", "4x4", "--format", "pgm", "-o", link, NULL};
    unsigned char want[16], buf[64];
    struct stat st;
    int errfd = capture();
    child_opts o = std_to(CLOSED, CLOSED, errfd);
    stream_bytes(want, sizeof want);
    write_file(real, "old");
    ck_assert_int_eq(chmod(real, 0600), 0);
    ck_assert_int_eq(symlink("real.bin", link), 0);
    ck_assert_int_eq(run_status(&o, args), 0);
    ck_assert_int_eq(lstat(link, &st), 0);
    ck_assert_msg(S_ISLNK(st.st_mode), "the link was replaced by a file");
    assert_file(real, want, sizeof want);
    ck_assert_int_eq(stat(real, &st), 0);
    ck_assert_uint_eq(st.st_mode & 0777, 0600); /* the replaced file's mode */
    ck_assert_int_eq(run_status(&o, img), 0); /* tn_write_image's path too */
    ck_assert_int_eq(lstat(link, &st), 0);
    ck_assert(S_ISLNK(st.st_mode));
    {
        size_t len;
        unsigned char *b = tn_test_slurp(real, &len);
        ck_assert(len > 3 && memcmp(b, "P5\n", 3) == 0);
        free(b);
    }
    ck_assert_int_eq(tn_test_count_entries(tn_test_dir), 2);
    ck_assert_uint_eq(captured(errfd, (char *)buf, sizeof buf), 0);
    close(errfd);
    free(real);
    free(link);
}
END_TEST

/* teagen sample's output too: through the link, into the file it names. */
START_TEST(symlink_sample)
{
    char *real = path_in(tn_test_dir, "real.npy"), *link = path_in(tn_test_dir, "link.npy");
    const char *args[] = {"sample", "uniform", "--count", "4", "-o", link, NULL};
    struct stat st;
    size_t len;
    unsigned char *b;
    int errfd = capture();
    char buf[64];
    child_opts o = std_to(CLOSED, CLOSED, errfd);
    write_file(real, "old");
    ck_assert_int_eq(symlink("real.npy", link), 0);
    ck_assert_int_eq(run_status(&o, args), 0);
    ck_assert_int_eq(lstat(link, &st), 0);
    ck_assert_msg(S_ISLNK(st.st_mode), "the link was replaced by a file");
    b = tn_test_slurp(real, &len);
    ck_assert_uint_eq(len, 128 + 4 * 8); /* the 128-byte header, 4 doubles */
    ck_assert_mem_eq(b, "\x93NUMPY", 6);
    free(b);
    ck_assert_int_eq(tn_test_count_entries(tn_test_dir), 2);
    ck_assert_uint_eq(captured(errfd, buf, sizeof buf), 0);
    close(errfd);
    free(real);
    free(link);
}
END_TEST

/* ---- descriptor names -------------------------------------------------------------------- */

/* Descriptors 0 and 2 for the children of descriptor_cases, opened before /dev is replaced
 * (a closed one would need /dev/null). */
static int side_in = -1, side_err = -1;

/* Runs in a child: teagen with stdout on fd out, exit status. */
static int run_to(int out, const char *const *args)
{
    child_opts o = std_to(side_in, out, side_err);
    pid_t pid;
    int status;
    fflush(NULL);
    pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0)
        child_exec(&o, args);
    if (waitpid(pid, &status, 0) != pid)
        return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

static int fd_holds(int fd, const unsigned char *want, size_t n)
{
    unsigned char buf[256];
    struct stat st;
    if (fstat(fd, &st) != 0 || (size_t)st.st_size != n || n > sizeof buf)
        return 0;
    return pread(fd, buf, n, 0) == (ssize_t)n && memcmp(buf, want, n) == 0;
}

/* The cases, in a process whose /dev cannot be the real one (or that may not write it).
 * Returns 0, or the number of the first failed case. */
static int descriptor_cases(int f, int g, const char *fakedev)
{
    static const char *const to_stdout[] = {"raw", "--backend", "cpu", "--bytes", "16", "-o",
                                            "/dev/stdout", NULL};
    static const char *const to_fd1[] = {"raw", "--backend", "cpu", "--bytes", "16", "-o",
                                         "/dev/fd/1", NULL};
    static const char *const to_proc[] = {"raw", "--backend", "cpu", "--bytes", "16", "-o",
                                          "/proc/self/fd/1", NULL};
    static const char *const pgm[] = {"noise", "white", "--backend", "cpu", "--size", "2x2",
                                      "--format", "pgm", "-o", "/dev/stdout", NULL};
    unsigned char want[48], *img;
    struct stat st;
    size_t len;
    stream_bytes(want, 16);
    memcpy(want + 16, want, 16);
    memcpy(want + 32, want, 16);
    /* -o /dev/stdout > f: like -o -, the bytes land in f */
    if (ftruncate(f, 0) != 0 || run_to(f, to_stdout) != 0 || !fd_holds(f, want, 16))
        return 1;
    /* >> f: appended */
    if (run_to(g, to_stdout) != 0 || run_to(g, to_fd1) != 0 || run_to(g, to_proc) != 0 ||
        !fd_holds(g, want, 48))
        return 2;
    if (fakedev) { /* what teagen would have replaced is still the link it was */
        char *p = path_in(fakedev, "stdout");
        int ok = lstat(p, &st) == 0 && S_ISLNK(st.st_mode) && temp_files(fakedev) == 0;
        free(p);
        if (!ok)
            return 3;
    }
    if (ftruncate(f, 0) != 0 || lseek(f, 0, SEEK_SET) != 0 || run_to(f, pgm) != 0 ||
        fstat(f, &st) != 0 || st.st_size != 11 + 4)
        return 4;
    img = malloc(4);
    len = img && pread(f, img, 4, 0) == 4 ? 4 : 0;
    if (len != 4 || memcmp(img, "P5\n2", 4) != 0) {
        free(img);
        return 5;
    }
    free(img);
    return 0;
}

START_TEST(descriptor_names_write_in_place)
{
    char *fpath = path_in(tn_test_dir, "f.bin"), *gpath = path_in(tn_test_dir, "g.bin");
    char *fake = path_in(tn_test_dir, "dev");
    int f, g, status;
    pid_t pid;
    f = open(fpath, O_RDWR | O_CREAT | O_TRUNC, 0666);
    g = open(gpath, O_RDWR | O_CREAT | O_APPEND | O_TRUNC, 0666);
    ck_assert(f >= 0 && g >= 0);
    side_in = devnull(O_RDONLY);
    side_err = capture();
    ck_assert_int_eq(mkdir(fake, 0755), 0);
    fflush(NULL);
    pid = fork();
    ck_assert_int_ge(pid, 0);
    if (pid == 0) {
        char *p;
        if (geteuid() != 0)
            _exit(descriptor_cases(f, g, NULL));
        /* Root: a private mount namespace whose /dev is our folder with the links teagen
         * needs; else drop to nobody, who cannot write /dev. */
        if (unshare(CLONE_NEWNS) == 0 && mount("none", "/", NULL, MS_REC | MS_PRIVATE, NULL) == 0) {
            p = path_in(fake, "stdout");
            if (symlink("/proc/self/fd/1", p) != 0)
                _exit(90);
            free(p);
            p = path_in(fake, "fd");
            if (symlink("/proc/self/fd", p) != 0)
                _exit(90);
            free(p);
            if (mount(fake, "/dev", NULL, MS_BIND, NULL) != 0)
                _exit(91);
            _exit(descriptor_cases(f, g, fake));
        }
        if (setgid(65534) == 0 && setuid(65534) == 0)
            _exit(descriptor_cases(f, g, NULL));
        _exit(77);
    }
    status = reap(pid, 120);
    ck_assert(WIFEXITED(status));
    if (WEXITSTATUS(status) == 77)
        fprintf(stderr, "test_cli_io: neither a mount namespace nor dropping root: "
                        "descriptor_names_write_in_place skipped\n");
    else {
        char msg[4096];
        captured(side_err, msg, sizeof msg);
        ck_assert_msg(WEXITSTATUS(status) == 0, "descriptor case %d failed (stderr: %s)",
                      WEXITSTATUS(status), msg);
    }
    close(side_in);
    close(side_err);
    close(f);
    close(g);
    free(fpath);
    free(gpath);
    free(fake);
}
END_TEST

/* ---- devices, terminals, FIFOs ----------------------------------------------------------- */

/* A pseudo-terminal: the master, and the slave's path; output processing off, so bytes
 * arrive as written. -1 where the system has none to give (no devpts in a container). */
static int open_pty(char *slave, size_t cap)
{
    int m = posix_openpt(O_RDWR | O_NOCTTY), s;
    struct termios t;
    const char *name;
    if (m < 0) {
        fprintf(stderr, "test_cli_io: no pseudo-terminal (%s): terminal cases skipped\n",
                strerror(errno));
        return -1;
    }
    ck_assert_int_eq(grantpt(m), 0);
    ck_assert_int_eq(unlockpt(m), 0);
    name = ptsname(m);
    ck_assert_ptr_nonnull(name);
    snprintf(slave, cap, "%s", name);
    s = open(slave, O_RDWR | O_NOCTTY);
    ck_assert_int_ge(s, 0);
    ck_assert_int_eq(tcgetattr(s, &t), 0);
    t.c_oflag &= ~(tcflag_t)OPOST;
    t.c_lflag &= ~(tcflag_t)(ECHO | ICANON);
    ck_assert_int_eq(tcsetattr(s, TCSANOW, &t), 0);
    close(s);
    return m;
}

/* What the pty master has to read now. */
static size_t drain(int m, char *buf, size_t cap)
{
    size_t n = 0;
    for (;;) {
        struct pollfd p = {m, POLLIN, 0};
        ssize_t k;
        if (n + 1 >= cap || poll(&p, 1, 200) != 1 || !(p.revents & POLLIN))
            break;
        k = read(m, buf + n, cap - 1 - n);
        if (k <= 0)
            break;
        n += (size_t)k;
    }
    buf[n] = '\0';
    return n;
}

START_TEST(terminal_and_device_targets)
{
    static const char *const raw16[] = {"raw", "--bytes", "16", NULL};
    static const char *const forced[] = {"raw", "--bytes", "16", "--force", NULL};
    char slave[256], buf[4096];
    const char *to_tty[] = {"raw", "--bytes", "16", "-o", slave, NULL};
    static const char *const to_null[] = {"raw", "--bytes", "64K", "-o", "/dev/null", NULL};
    unsigned char want[16];
    struct stat st;
    int m = open_pty(slave, sizeof slave), s, errfd;
    child_opts o;
    if (m < 0)
        return;
    errfd = capture();
    stream_bytes(want, sizeof want);
    /* raw refuses a terminal on stdout, unless --force */
    s = open(slave, O_RDWR | O_NOCTTY);
    ck_assert_int_ge(s, 0);
    o = std_to(CLOSED, s, errfd);
    ck_assert_int_eq(run_status(&o, raw16), 2);
    captured(errfd, buf, sizeof buf);
    ck_assert_msg(strncmp(buf, "teagen: stdout is a terminal; use -o FILE or pipe it", 52) == 0,
                  "%s", buf);
    ck_assert_uint_eq(drain(m, buf, sizeof buf), 0);
    ck_assert_int_eq(run_status(&o, forced), 0);
    ck_assert_uint_eq(drain(m, buf, sizeof buf), 16);
    ck_assert(memcmp(buf, want, 16) == 0);
    /* a terminal named with -o is written in place, and stays a terminal */
    ck_assert_int_eq(run_status(&o, to_tty), 0);
    ck_assert_uint_eq(drain(m, buf, sizeof buf), 16);
    ck_assert(memcmp(buf, want, 16) == 0);
    ck_assert_int_eq(stat(slave, &st), 0);
    ck_assert(S_ISCHR(st.st_mode));
    close(s);
    /* /dev/null in place */
    o = std_to(CLOSED, CLOSED, errfd);
    ck_assert_int_eq(run_status(&o, to_null), 0);
    ck_assert_int_eq(stat("/dev/null", &st), 0);
    ck_assert(S_ISCHR(st.st_mode));
    close(errfd);
    close(m);
}
END_TEST

/* mkfifo f; head -c 100 f & teagen raw -o f: the reader stops, teagen ends quietly with 0. A
 * FIFO with no reader at all fails at once. */
START_TEST(fifo_reader_goes_away)
{
    char *fifo = path_in(tn_test_dir, "f");
    const char *endless[] = {"raw", "-o", fifo, NULL};
    const char *image[] = {"noise", "white", "--size", "512x512", "-o", fifo, "--format", "raw",
                           NULL};
    char buf[4096];
    int errfd = capture(), k;
    child_opts o = std_to(CLOSED, CLOSED, errfd);
    ck_assert_int_eq(mkfifo(fifo, 0600), 0);
    for (k = 0; k < 2; k++) {
        const char *const *args = k == 0 ? endless : image;
        int rfd = open(fifo, O_RDONLY | O_NONBLOCK), status;
        size_t got = 0;
        pid_t pid;
        ck_assert_int_ge(rfd, 0);
        rewind_fd(errfd);
        pid = spawn(&o, args);
        while (got < 100) { /* as head -c 100 */
            struct pollfd p = {rfd, POLLIN, 0};
            ssize_t n;
            ck_assert_int_eq(poll(&p, 1, 30000), 1);
            n = read(rfd, buf, 100 - got);
            if (n < 0 && errno == EAGAIN)
                continue;
            ck_assert_int_gt(n, 0);
            got += (size_t)n;
        }
        close(rfd);
        status = reap(pid, 60);
        captured(errfd, buf, sizeof buf);
        ck_assert_msg(WIFEXITED(status) && WEXITSTATUS(status) == 0,
                      "%s: status %d (stderr: %s)", args[0], status, buf);
        ck_assert_msg(buf[0] == '\0', "%s said: %s", args[0], buf);
    }
    ck_assert_int_eq(run_status(&o, endless), 1);
    captured(errfd, buf, sizeof buf);
    ck_assert_ptr_nonnull(strstr(buf, ": no reader on the pipe or FIFO"));
    ck_assert_int_eq(tn_test_count_entries(tn_test_dir), 1);
    close(errfd);
    free(fifo);
}
END_TEST

/* render --frames into a FIFO: the frames one after another into it, as with -o -, not
 * f_0000, f_0001 beside it (nor, for /dev/null, new files in /dev). */
START_TEST(fifo_render_frames)
{
#if TN_WITH_EMBREE
    char *fifo = path_in(tn_test_dir, "f");
    const char *args[] = {"render", "--width", "4", "--height", "4", "--frames", "3",
                          "--format", "raw", "-o", fifo, NULL};
    unsigned char buf[1024];
    int errfd = capture(), rfd, status;
    child_opts o = std_to(CLOSED, CLOSED, errfd);
    size_t got = 0;
    pid_t pid;
    ck_assert_int_eq(mkfifo(fifo, 0600), 0);
    rfd = open(fifo, O_RDONLY | O_NONBLOCK);
    ck_assert_int_ge(rfd, 0);
    pid = spawn(&o, args);
    while (got < 3 * 4 * 4 * 3 * 4) { /* three frames of 4 x 4 RGB float32 */
        struct pollfd p = {rfd, POLLIN, 0};
        ssize_t n;
        ck_assert_int_eq(poll(&p, 1, 30000), 1);
        n = read(rfd, buf + got, sizeof buf - got);
        if (n < 0 && errno == EAGAIN)
            continue;
        ck_assert_int_ge(n, 0);
        if (n == 0) { /* no writer yet, or the writer is done */
            ck_assert_int_eq(waitpid(pid, &status, WNOHANG), 0);
            nap(0.005);
            continue;
        }
        got += (size_t)n;
    }
    status = reap(pid, 60);
    captured(errfd, (char *)buf, sizeof buf);
    ck_assert_msg(WIFEXITED(status) && WEXITSTATUS(status) == 0, "status %d (stderr: %s)",
                  status, (char *)buf);
    ck_assert_int_eq(read(rfd, buf, sizeof buf), 0); /* nothing more */
    close(rfd);
    ck_assert_int_eq(tn_test_count_entries(tn_test_dir), 1);
    close(errfd);
    free(fifo);
#else
    fprintf(stderr, "test_cli_io: built without Embree: fifo_render_frames skipped\n");
#endif
}
END_TEST

/* ---- closed standard descriptors --------------------------------------------------------- */

START_TEST(closed_descriptors)
{
    char *out = path_in(tn_test_dir, "out.bin");
    const char *derived[] = {"raw", "--key", "derived", "--bytes", "64", "-o", out, NULL};
    static const char *const to_stdout[] = {"raw", "--bytes", "16", NULL};
    static const char *const sample[] = {"sample", "normal", "--count", "4", "-o", "-", NULL};
    static const char *const help[] = {"--help", NULL};
    static const char *const version[] = {"--version", NULL};
    static const char *const devices[] = {"devices", NULL};
    char buf[4096];
    int errfd = capture(), k;
    child_opts o;
    struct stat st;
    /* No file may become fd 2: the seed note must not land in the output. */
    for (k = 0; k < 2; k++) {
        o = k == 0 ? std_to(CLOSED, CLOSED, CLOSED) : std_to(devnull(O_RDONLY), devnull(O_WRONLY),
                                                            CLOSED);
        ck_assert_int_eq(run_status(&o, derived), 0);
        ck_assert_int_eq(stat(out, &st), 0);
        ck_assert_int_eq(st.st_size, 64);
        {
            size_t len;
            unsigned char *b = tn_test_slurp(out, &len);
            ck_assert_msg(memcmp(b, "teagen", 6) != 0, "stderr text went into the file");
            free(b);
        }
        if (k == 1) {
            close(o.fd[0]);
            close(o.fd[1]);
        }
    }
    /* Writes to a closed stdout fail: exit 1 and one line. */
    o = std_to(CLOSED, CLOSED, errfd);
    ck_assert_int_eq(run_status(&o, to_stdout), 1);
    captured(errfd, buf, sizeof buf);
    ck_assert_str_eq(buf, "teagen: standard output: bad file descriptor (not open for writing)\n");
    rewind_fd(errfd);
    ck_assert_int_eq(run_status(&o, help), 1);
    captured(errfd, buf, sizeof buf);
    ck_assert_str_eq(buf, "teagen: standard output: bad file descriptor (not open for writing)\n");
    rewind_fd(errfd);
    ck_assert_int_eq(run_status(&o, sample), 1);
    captured(errfd, buf, sizeof buf);
    ck_assert_str_eq(buf, "teagen: standard output: bad file descriptor (not open for writing)\n");
    rewind_fd(errfd);
    ck_assert_int_eq(run_status(&o, version), 1);
    {
        /* a full device: every writer says so in the same words */
        const char *const *full_cmds[] = {to_stdout, sample, help};
        int full = open("/dev/full", O_WRONLY);
        ck_assert_int_ge(full, 0);
        for (k = 0; k < 3; k++) {
            child_opts of = std_to(CLOSED, full, errfd);
            rewind_fd(errfd);
            ck_assert_int_eq(run_status(&of, full_cmds[k]), 1);
            captured(errfd, buf, sizeof buf);
            ck_assert_msg(strcmp(buf, "teagen: standard output: no space left on device\n") == 0,
                          "%s: %s", full_cmds[k][0], buf);
        }
        close(full);
    }
    if (has_opencl_device()) {
        int full = open("/dev/full", O_WRONLY);
        rewind_fd(errfd);
        ck_assert_int_eq(run_status(&o, devices), 1);
        captured(errfd, buf, sizeof buf);
        ck_assert_str_eq(buf, "teagen: standard output: bad file descriptor (not open for writing)\n");
        if (full >= 0) {
            o = std_to(CLOSED, full, errfd);
            rewind_fd(errfd);
            ck_assert_int_eq(run_status(&o, devices), 1);
            captured(errfd, buf, sizeof buf);
            ck_assert_str_eq(buf, "teagen: standard output: no space left on device\n");
            close(full);
        }
    }
    /* A pipe whose reader has gone: not an error, said or not (as `teagen devices | head`). */
    {
        int p[2];
        ck_assert_int_eq(pipe(p), 0);
        ck_assert_int_eq(close(p[0]), 0);
        o = std_to(CLOSED, p[1], errfd);
        rewind_fd(errfd);
        ck_assert_int_eq(run_status(&o, help), 0);
        ck_assert_int_eq(run_status(&o, to_stdout), 0);
        ck_assert_uint_eq(captured(errfd, buf, sizeof buf), 0);
        close(p[1]);
    }
    close(errfd);
    free(out);
}
END_TEST

/* ---- errors that need a setting: permissions, a read-only file system, long names ---------- */

START_TEST(errors_name_their_cause)
{
    char *ro = path_in(tn_test_dir, "ro"), *target = path_in(tn_test_dir, "ro/x.bin"), *mnt = path_in(tn_test_dir, "mnt");
    char *mtarget = path_in(tn_test_dir, "mnt/x.bin"), name[400], buf[4096];
    const char *perm[] = {"raw", "--bytes", "16", "-o", target, NULL};
    const char *rofs[] = {"raw", "--bytes", "16", "-o", mtarget, NULL};
    const char *longname[] = {"raw", "--bytes", "16", "-o", name, NULL};
    int errfd = capture(), status, i;
    child_opts o = std_to(CLOSED, CLOSED, errfd);
    char *deep;
    pid_t pid;
    memset(name, 0, sizeof name);
    snprintf(name, sizeof name, "%s/", tn_test_dir);
    memset(name + strlen(name), 'n', 300);
    ck_assert_int_eq(run_status(&o, longname), 1);
    captured(errfd, buf, sizeof buf);
    ck_assert_msg(strstr(buf, ": file name too long\n") != NULL, "%s", buf);
    /* a path of thousands of characters: the line keeps its start and its reason */
    deep = malloc(4000);
    ck_assert_ptr_nonnull(deep);
    snprintf(deep, 4000, "%s/missing", tn_test_dir);
    for (i = 0; i < 14; i++)
        snprintf(deep + strlen(deep), 4000 - strlen(deep), "/%0200d", i);
    strcat(deep, "/x.bin");
    longname[4] = deep;
    rewind_fd(errfd);
    ck_assert_int_eq(run_status(&o, longname), 1);
    captured(errfd, buf, sizeof buf);
    ck_assert_int_eq(tn_test_lines(buf), 1);
    ck_assert_msg(strncmp(buf, "teagen: /", 9) == 0 && strstr(buf, "...") != NULL &&
                      strstr(buf, "/x.bin: no such file or directory\n") != NULL,
                  "%s", buf);
    longname[4] = name;
    free(deep);
    /* permission: as root, from an unprivileged child */
    ck_assert_int_eq(mkdir(ro, 0555), 0);
    ck_assert_int_eq(chmod(ro, 0555), 0);
    ck_assert_int_eq(chmod(tn_test_dir, 0755), 0);
    if (geteuid() == 0)
        o.uid = 65534;
    rewind_fd(errfd);
    status = run_status(&o, perm);
    captured(errfd, buf, sizeof buf);
    if (status == 125) { /* child_exec could not drop root */
        fprintf(stderr, "test_cli_io: cannot drop root: the permission case skipped\n");
    } else {
        ck_assert_int_eq(status, 1);
        ck_assert_msg(strstr(buf, "ro/x.bin: permission denied\n") != NULL, "%s", buf);
    }
    o.uid = 0;
    /* a read-only file system: a read-only tmpfs in a private mount namespace */
    ck_assert_int_eq(mkdir(mnt, 0755), 0);
    rewind_fd(errfd);
    fflush(NULL);
    pid = fork();
    ck_assert_int_ge(pid, 0);
    if (pid == 0) {
        if (unshare(CLONE_NEWNS) != 0 || mount("none", "/", NULL, MS_REC | MS_PRIVATE, NULL) != 0 ||
            mount("none", mnt, "tmpfs", MS_RDONLY, NULL) != 0)
            _exit(77);
        child_exec(&o, rofs);
    }
    status = reap(pid, 60);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 77) {
        fprintf(stderr, "test_cli_io: no mount namespace: the read-only case skipped\n");
    } else {
        captured(errfd, buf, sizeof buf);
        ck_assert_msg(WIFEXITED(status) && WEXITSTATUS(status) == 1, "status %d", status);
        ck_assert_msg(strstr(buf, "mnt/x.bin: read-only file system\n") != NULL, "%s", buf);
    }
    ck_assert_int_eq(tn_test_count_entries(ro), 0);
    ck_assert_int_eq(chmod(ro, 0755), 0);
    close(errfd);
    free(ro);
    free(target);
    free(mnt);
    free(mtarget);
}
END_TEST

/* ---- the progress line ------------------------------------------------------------------- */

START_TEST(progress_only_on_a_terminal)
{
    char slave[256], buf[8192];
    char *pgm = path_in(tn_test_dir, "w.pgm"), *bin = path_in(tn_test_dir, "r.bin");
    const char *noise[] = {"noise", "white", "--backend", "cpu", "--size", "512x512", "-o", pgm,
                           NULL};
    const char *raw[] = {"raw", "--backend", "cpu", "--bytes", "8M", "-o", bin, NULL};
    int m = open_pty(slave, sizeof slave), s, errfd;
    child_opts o;
    if (m < 0) {
        free(pgm);
        free(bin);
        return;
    }
    s = open(slave, O_RDWR | O_NOCTTY);
    errfd = capture();
    ck_assert_int_ge(s, 0);
    o = std_to(CLOSED, CLOSED, s);
    o.env = "TEAGEN_PROGRESS_AFTER=0";
    ck_assert_int_eq(run_status(&o, noise), 0);
    drain(m, buf, sizeof buf);
    ck_assert_msg(strstr(buf, "\rteagen: noise: computing") != NULL, "%s", buf);
    ck_assert_msg(strstr(buf, "\rteagen: noise: writing: 100%") != NULL, "%s", buf);
    ck_assert_int_eq(run_status(&o, raw), 0);
    drain(m, buf, sizeof buf);
    ck_assert_msg(strstr(buf, "\rteagen: raw: 100%") != NULL, "%s", buf);
    ck_assert_int_eq(buf[strlen(buf) - 1], '\r'); /* the line is blanked at the end */
    /* The same with stderr on a file: not a character. */
    o = std_to(CLOSED, CLOSED, errfd);
    o.env = "TEAGEN_PROGRESS_AFTER=0";
    ck_assert_int_eq(run_status(&o, noise), 0);
    ck_assert_int_eq(run_status(&o, raw), 0);
    ck_assert_uint_eq(captured(errfd, buf, sizeof buf), 0);
    close(s);
    close(m);
    close(errfd);
    free(pgm);
    free(bin);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("cli_io");
    TCase *tc = tcase_create("outputs");
    tcase_set_timeout(tc, 300);
    tcase_add_checked_fixture(tc, tn_test_dir_setup, tn_test_dir_teardown);
    tcase_add_test(tc, signal_raw);
    tcase_add_test(tc, signal_noise);
    tcase_add_test(tc, signal_sample);
    tcase_add_test(tc, signal_render);
    tcase_add_test(tc, signal_render_frames);
    tcase_add_test(tc, fifo_render_frames);
    tcase_add_test(tc, signal_per_device);
    tcase_add_test(tc, signal_bench_csv);
    tcase_add_test(tc, signal_ignored_stays_ignored);
    tcase_add_test(tc, symlink_written_through);
    tcase_add_test(tc, symlink_sample);
    tcase_add_test(tc, descriptor_names_write_in_place);
    tcase_add_test(tc, terminal_and_device_targets);
    tcase_add_test(tc, fifo_reader_goes_away);
    tcase_add_test(tc, closed_descriptors);
    tcase_add_test(tc, errors_name_their_cause);
    tcase_add_test(tc, progress_only_on_a_terminal);
    suite_add_tcase(s, tc);
    return tn_test_run(s);
}
