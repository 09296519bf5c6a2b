/* tn_test.c - shared helpers for the Check test programs. */
#define _POSIX_C_SOURCE 200809L
#include "tn_test.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

int tn_test_run(Suite *s)
{
    SRunner *sr = srunner_create(s);
    int failed;
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}

const char *tn_test_teagen(void)
{
    const char *p = getenv("TN_TEAGEN");
    return p && *p ? p : "./cli/teagen";
}

int tn_test_sh(const char *cmdline, char *err, size_t errcap)
{
    char errfile[] = "/tmp/tn_test_errXXXXXX";
    int fd = -1, status;
    pid_t pid;
    if (err && errcap) {
        err[0] = '\0';
        fd = mkstemp(errfile);
        if (fd < 0)
            return -1;
    }
    fflush(NULL);
    pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        /* bash, not sh: tests use pipefail. stderr goes to the capture file. */
        int i;
        if (fd >= 0 && dup2(fd, STDERR_FILENO) < 0)
            _exit(127);
        /* Nothing else of the test process: a GPU driver's open device files, inherited, can
         * hide the GPU from the child's own driver. */
        for (i = 3; i < 1024; i++)
            close(i);
        execl("/bin/bash", "bash", "-c", cmdline, (char *)NULL);
        _exit(127);
    }
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR)
            return -1;
    if (fd >= 0) {
        ssize_t n = pread(fd, err, errcap - 1, 0);
        err[n > 0 ? n : 0] = '\0';
        close(fd);
        remove(errfile);
    }
    if (!WIFEXITED(status))
        return -1;
    return WEXITSTATUS(status);
}

char *tn_test_tmpdir(void)
{
    const char *base = getenv("TMPDIR");
    char buf[4096];
    char *d;
    snprintf(buf, sizeof buf, "%s/tn_testXXXXXX", base && *base ? base : "/tmp");
    d = mkdtemp(buf);
    return d ? strdup(d) : NULL;
}

void tn_test_rmdir(char *dir)
{
    char cmd[4200];
    if (!dir)
        return;
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        fprintf(stderr, "warning: could not remove %s\n", dir);
    free(dir);
}

unsigned char *tn_test_slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    unsigned char *buf = NULL;
    size_t cap = 0, n = 0;
    ck_assert_msg(f != NULL, "cannot open %s: %s", path, strerror(errno));
    for (;;) {
        size_t k;
        if (n == cap) {
            cap = cap ? 2 * cap : 65536;
            buf = realloc(buf, cap);
            ck_assert_ptr_nonnull(buf);
        }
        k = fread(buf + n, 1, cap - n, f);
        n += k;
        if (k == 0)
            break;
    }
    ck_assert(!ferror(f));
    fclose(f);
    *len = n;
    return buf;
}

uint32_t tn_test_bits(float f)
{
    uint32_t b;
    memcpy(&b, &f, sizeof b);
    return b;
}

float tn_test_float(uint32_t b)
{
    float f;
    memcpy(&f, &b, sizeof f);
    return f;
}

void tn_test_cl_noise_case(int i, tn_noise_params *p, tn_grid *g)
{
    tn_noise_params_default(p);
    if (i == 1) {
        p->key = tn_device_key(3, 5);
        p->rounds = 7;
        p->octaves = 5;
        p->lacunarity = 2.0f;
        p->gain = 0.6f;
        p->period = 8;
    } else if (i == 2) {
        p->rounds = 32;
        p->octaves = 3;
        p->lacunarity = 2.7f;
        p->gain = 0.45f;
    }
    g->x0 = -3.7f;
    g->y0 = 5.1f;
    g->dy = 0.29f;
    g->z = 2.5f;
}

char *tn_test_dir;

void tn_test_dir_setup(void)
{
    tn_test_dir = tn_test_tmpdir();
    ck_assert_ptr_nonnull(tn_test_dir);
}

void tn_test_dir_teardown(void)
{
    tn_test_rmdir(tn_test_dir);
    tn_test_dir = NULL;
}

int tn_test_lines(const char *s)
{
    int n = 0;
    for (; *s; s++)
        n += *s == '\n';
    return n;
}

void tn_test_assert_rejected(const char *args, int rc, int want, const char *err,
                             const char *needle, const char *dir)
{
    ck_assert_msg(rc == want, "'%s' exited %d, not %d (stderr: %s)", args, rc, want, err);
    ck_assert_msg(tn_test_lines(err) == 1 && strncmp(err, "teagen: ", 8) == 0,
                  "'%s' should print one 'teagen: ' line, printed: %s", args, err);
    if (needle)
        ck_assert_msg(strstr(err, needle) != NULL, "'%s': '%s' not in: %s", args, needle, err);
    ck_assert_msg(tn_test_count_entries(dir) == 0, "'%s' left a file behind", args);
}

int tn_test_count_entries(const char *dir)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = 0;
    if (!d)
        return -1;
    while ((e = readdir(d)) != NULL)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0)
            n++;
    closedir(d);
    return n;
}

FILE *tn_test_open_src(const char *relpath)
{
    const char *src = getenv("TN_SRCDIR");
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", src && *src ? src : ".", relpath);
    return fopen(path, "r");
}

int tn_test_kat_next(FILE *f, const char *tag, char *rest, size_t cap)
{
    char line[1024];
    size_t tl = strlen(tag);
    while (fgets(line, sizeof line, f)) {
        if (strncmp(line, tag, tl) == 0 && line[tl] == ' ') {
            snprintf(rest, cap, "%s", line + tl + 1);
            return 1;
        }
    }
    return 0;
}

static float bits_to_float(uint32_t b)
{
    float f;
    memcpy(&f, &b, 4);
    return f;
}

int tn_test_kat_stream(const char *rest, tn_stream *s, uint64_t *idx, uint32_t *want)
{
    unsigned long long c, i;
    if (sscanf(rest, "%u %x %x %x %x %llx %llx %x", &s->rounds, &s->key.k[0], &s->key.k[1],
               &s->key.k[2], &s->key.k[3], &c, &i, want) != 8)
        return 0;
    s->counter = c;
    *idx = i;
    return 1;
}

int tn_test_kat_noise(const char *rest, tn_test_noise_kat *v)
{
    unsigned dims;
    uint32_t lac, gain, x, y, z;
    tn_noise_params_default(&v->p);
    if (sscanf(rest, "%15s %u %u %x %x %x %x %u %u %x %x %x %x %x %x", v->name, &dims,
               &v->p.rounds, &v->p.key.k[0], &v->p.key.k[1], &v->p.key.k[2], &v->p.key.k[3],
               &v->p.period, &v->p.octaves, &lac, &gain, &x, &y, &z, &v->want) != 15)
        return 0;
    v->p.lacunarity = bits_to_float(lac);
    v->p.gain = bits_to_float(gain);
    if (strcmp(v->name, "white") == 0)
        v->kind = TN_NOISE_WHITE;
    else if (strcmp(v->name, "gradient") == 0)
        v->kind = TN_NOISE_GRADIENT;
    else if (strcmp(v->name, "fbm") == 0)
        v->kind = TN_NOISE_FBM;
    else
        return 0;
    v->g = tn_grid_make(1, 1, 1.0f);
    v->g.x0 = bits_to_float(x);
    v->g.y0 = bits_to_float(y);
    v->g.z = bits_to_float(z);
    v->g.dims = (int)dims;
    return 1;
}

int tn_test_kat_noisex(const char *rest, tn_test_noise_kat *v)
{
    static const char *const fractals[] = {"none", "fbm", "ridged", "billow", "pingpong"};
    char fr[16];
    unsigned dims, f;
    long long c[4];
    uint32_t lac, gain, wgt, pp, wamp, wfreq, x, y, z, w;
    tn_noise_params_default(&v->p);
    if (sscanf(rest,
               "%15s %15s %u %u %x %x %x %x %u %u %u %u %lld %lld %lld %lld %u %x %x %x %x %x %x "
               "%u %u %x %x %x %x %x",
               v->name, fr, &dims, &v->p.rounds, &v->p.key.k[0], &v->p.key.k[1], &v->p.key.k[2],
               &v->p.key.k[3], &v->p.periods[0], &v->p.periods[1], &v->p.periods[2],
               &v->p.periods[3], &c[0], &c[1], &c[2], &c[3], &v->p.octaves, &lac, &gain, &wgt,
               &pp, &wamp, &wfreq, &v->p.warp_octaves, &v->p.derivative, &x, &y, &z, &w,
               &v->want) != 30)
        return 0;
    v->p.lacunarity = bits_to_float(lac);
    v->p.gain = bits_to_float(gain);
    v->p.weighted = bits_to_float(wgt);
    v->p.pingpong = bits_to_float(pp);
    v->p.warp_amp = bits_to_float(wamp);
    v->p.warp_freq = bits_to_float(wfreq);
    for (f = 0; f < 5; f++)
        if (strcmp(fr, fractals[f]) == 0)
            break;
    if (f == 5)
        return 0;
    v->p.fractal = (tn_fractal)f;
    if (strcmp(v->name, "white") == 0)
        v->kind = TN_NOISE_WHITE;
    else if (strcmp(v->name, "gradient") == 0)
        v->kind = TN_NOISE_GRADIENT;
    else if (strcmp(v->name, "value") == 0)
        v->kind = TN_NOISE_VALUE;
    else
        return 0;
    v->g = tn_grid_make(1, 1, 1.0f);
    v->g.x0 = bits_to_float(x);
    v->g.y0 = bits_to_float(y);
    v->g.z = bits_to_float(z);
    v->g.w = bits_to_float(w);
    v->g.dims = (int)dims;
    for (f = 0; f < 4; f++)
        v->g.cell[f] = c[f];
    return 1;
}

int tn_test_variants(const char *run[8], const char *notrun[8], int *nnot)
{
    unsigned i;
    int n = 0;
    *nnot = 0;
    for (i = 0; i < 8; i++) {
        const char *v = tn_isa_variant(i);
        if (!v)
            continue;
        if (tn_isa_available(v) == 1)
            run[n++] = v;
        else
            notrun[(*nnot)++] = v;
    }
    return n;
}

void tn_test_report_variants(const char *what)
{
    const char *run[8], *notrun[8];
    int nnot, n = tn_test_variants(run, notrun, &nnot), i;
    printf("%s: vector variants compared:", what);
    for (i = 0; i < n; i++)
        printf(" %s", run[i]);
    if (nnot > 0) {
        printf(" (not run, the CPU lacks them:");
        for (i = 0; i < nnot; i++)
            printf(" %s", notrun[i]);
        printf(")");
    }
    printf("\n");
    fflush(stdout);
}
