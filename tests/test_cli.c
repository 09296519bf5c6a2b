/* test_cli.c - teagen end to end: exit codes, one-line errors, no partial files, output bytes. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "teanoise.h"
#include "tn_test.h"

static char err[4096];

/* Run "teagen ARGS" (ARGS may hold shell redirections); returns the exit status. */
static int teagen(const char *args)
{
    char cmd[16384];
    snprintf(cmd, sizeof cmd, "%s %s", tn_test_teagen(), args);
    return tn_test_sh(cmd, err, sizeof err);
}

/* An error of status code: one line on stderr naming teagen, nothing left in the folder. */
static void expect_error(const char *args, int code, const char *needle)
{
    int rc = teagen(args);
    tn_test_assert_rejected(args, rc, code, err, needle, tn_test_dir);
}


START_TEST(top_level)
{
    ck_assert_int_eq(teagen("--help >/dev/null"), 0);
    ck_assert_int_eq(teagen("--version >/dev/null"), 0);
    expect_error("", 2, NULL);
    expect_error("frobnicate", 2, "unknown command");
    ck_assert_int_eq(teagen("raw --help >/dev/null"), 0);
    ck_assert_int_eq(teagen("noise --help >/dev/null"), 0);
    ck_assert_int_eq(teagen("key --help >/dev/null"), 0);
}
END_TEST

/* teagen render is listed exactly when this build has the renderer (Embree); without, the
 * command is named as unavailable (a usage error), not unknown. */
START_TEST(render_only_with_embree)
{
    char cmd[4200];
    int listed;
    snprintf(cmd, sizeof cmd, "%s --help | grep -q '^  render '", tn_test_teagen());
    listed = tn_test_sh(cmd, NULL, 0) == 0;
    ck_assert_int_eq(listed, TN_WITH_EMBREE);
#if !TN_WITH_EMBREE
    expect_error("render -o a.png", 2, "render is not available: this teagen was built without "
                                       "Embree (WITH_EMBREE=0)");
#endif
}
END_TEST

START_TEST(raw_bad_input)
{
    char a[4200];
    expect_error("raw --rounds 0 --bytes 8 >/dev/null", 2, "--rounds");
    expect_error("raw --rounds 65 --bytes 8 >/dev/null", 2, "--rounds");
    expect_error("raw --rounds 8x --bytes 8 >/dev/null", 2, "--rounds");
    expect_error("raw --bytes 0 >/dev/null", 2, "--bytes");
    expect_error("raw --bytes 99999999999999999999 >/dev/null", 2, "--bytes");
    expect_error("raw --bytes 17179869184T >/dev/null", 2, "--bytes"); /* 2^34 * 2^40 */
    expect_error("raw --bytes 12Q >/dev/null", 2, "--bytes");
    expect_error("raw --bytes -5 >/dev/null", 2, "--bytes");
    expect_error("raw --counter -1 --bytes 8 >/dev/null", 2, "--counter");
    expect_error("raw --counter 18446744073709551616 --bytes 8 >/dev/null", 2, "--counter");
    expect_error("raw --seed 4294967296 --bytes 8 >/dev/null", 2, "--seed");
    expect_error("raw --key nope --bytes 8 >/dev/null", 2, "--key");
    expect_error("raw --key fixed --seed 3 --bytes 8 >/dev/null", 2, "--key derived");
    expect_error("raw --threads 0 --bytes 8 >/dev/null", 2, "--threads");
    expect_error("raw --backend gpu --bytes 8 >/dev/null", 2, "--backend");
    expect_error("raw --bytes 8 extra >/dev/null", 2, "unexpected");
    snprintf(a, sizeof a, "raw -o %s/endless.bin", tn_test_dir);
    expect_error(a, 2, "--bytes");
    snprintf(a, sizeof a, "raw --bytes 64 -o %s/no/such/dir/x.bin", tn_test_dir);
    expect_error(a, 1, NULL);
    expect_error("raw --bytes 1M -o /dev/full", 1, "no space");
    expect_error("raw --bytes 1M > /dev/full", 1, "no space left on device");
}
END_TEST

START_TEST(raw_bytes_match_library)
{
    char a[8192], path[2048];
    static unsigned char want[70001], got[70001];
    tn_stream s;
    FILE *f;
    size_t n;
    s.key = tn_device_key(1, 1234567);
    s.rounds = 5;
    s.counter = 0xFFFFFFFFull;
    ck_assert_int_eq(tn_fill_bytes(&s, 0, want, sizeof want, 1), TN_OK);
    snprintf(path, sizeof path, "%s/s.bin", tn_test_dir);
    snprintf(a, sizeof a,
             "raw --rounds 5 --key derived --device 1 --seed 1234567 --counter 4294967295 "
             "--bytes 70001 --threads 3 -o %s",
             path);
    ck_assert_int_eq(teagen(a), 0);
    ck_assert_str_eq(err, "");
    f = fopen(path, "rb");
    ck_assert_ptr_nonnull(f);
    n = fread(got, 1, sizeof got, f);
    ck_assert_int_eq(fgetc(f), EOF);
    fclose(f);
    ck_assert_uint_eq(n, sizeof want);
    ck_assert_mem_eq(got, want, sizeof want);
    /* The same to stdout, with the hex key form and the default rounds (8). */
    s.key = TN_KEY_FIXED;
    s.rounds = 8;
    s.counter = 0;
    ck_assert_int_eq(tn_fill_bytes(&s, 0, want, 4096, 1), TN_OK);
    snprintf(a, sizeof a, "raw --key a341316cc8013ea4ad90777d7e95761e --bytes 4K > %s", path);
    ck_assert_int_eq(teagen(a), 0);
    f = fopen(path, "rb");
    ck_assert_ptr_nonnull(f);
    ck_assert_uint_eq(fread(got, 1, sizeof got, f), 4096);
    fclose(f);
    ck_assert_mem_eq(got, want, 4096);
}
END_TEST

START_TEST(raw_into_head_is_quiet)
{
    char cmd[8192];
    int rc;
    /* Endless stream; head stops reading; teagen must end with status 0 and say nothing. */
    snprintf(cmd, sizeof cmd, "set -o pipefail; %s raw | head -c 100 > /dev/null",
             tn_test_teagen());
    rc = tn_test_sh(cmd, err, sizeof err);
    ck_assert_int_eq(rc, 0);
    ck_assert_str_eq(err, "");
    snprintf(cmd, sizeof cmd, "set -o pipefail; %s raw --bytes 1G | head -c 5000 > /dev/null",
             tn_test_teagen());
    ck_assert_int_eq(tn_test_sh(cmd, err, sizeof err), 0);
    ck_assert_str_eq(err, "");
}
END_TEST


/* The seed a run announced ("... seed N (from the OS; repeat with --seed N)"). */
static unsigned long announced_seed(void)
{
    const char *p = strstr(err, "seed ");
    char *end;
    unsigned long v;
    ck_assert_msg(p != NULL, "no seed announced: %s", err);
    v = strtoul(p + 5, &end, 10);
    ck_assert_msg(end != p + 5 && strstr(err, "(from the OS; repeat with --seed ") != NULL,
                  "stderr: %s", err);
    return v;
}

/* Without --seed a derived key takes its seed from the OS (not the clock: two runs in the same
 * second differ) and says which, so that --seed repeats the run. */
START_TEST(derived_key_without_seed_says_it)
{
    char a[8192], pa[2048], pb[2048];
    unsigned long s1, s2;
    unsigned char *x, *y;
    size_t nx, ny;
    snprintf(pa, sizeof pa, "%s/a.bin", tn_test_dir);
    snprintf(pb, sizeof pb, "%s/b.bin", tn_test_dir);
    snprintf(a, sizeof a, "raw --key derived --bytes 64 -o %s", pa);
    ck_assert_int_eq(teagen(a), 0);
    ck_assert_int_eq(tn_test_lines(err), 1);
    ck_assert_ptr_nonnull(strstr(err, "teagen: derived key: seed "));
    s1 = announced_seed();
    ck_assert_int_eq(teagen("raw --key derived --bytes 16 > /dev/null"), 0);
    s2 = announced_seed();
    ck_assert_msg(s1 != s2, "two runs took the same seed %lu", s1); /* odds 2^-32 */
    snprintf(a, sizeof a, "raw --key derived --seed %lu --bytes 64 -o %s", s1, pb);
    ck_assert_int_eq(teagen(a), 0);
    ck_assert_str_eq(err, "");
    x = tn_test_slurp(pa, &nx);
    y = tn_test_slurp(pb, &ny);
    ck_assert_uint_eq(nx, 64);
    ck_assert_uint_eq(ny, 64);
    ck_assert_mem_eq(x, y, 64);
    free(x);
    free(y);
    ck_assert_int_eq(teagen("key > /dev/null"), 0); /* teagen key too */
    ck_assert_int_eq(tn_test_lines(err), 1);
    announced_seed();
}
END_TEST

/* teagen noise white takes 6 rounds unless told; gradient and fBm stay at 4. */
START_TEST(white_noise_defaults_to_6_rounds)
{
    static float want6[16 * 8], want4[16 * 8];
    char a[8192], path[2048];
    unsigned char *got;
    size_t n;
    tn_noise_params p;
    tn_grid g = tn_grid_make(16, 8, 1.0f);
    tn_noise_params_default(&p);
    ck_assert_uint_eq(p.rounds, 4); /* the library's default stays */
    p.rounds = 6;
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_WHITE, &g, want6, 1), TN_OK);
    p.rounds = 4;
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_WHITE, &g, want4, 1), TN_OK);
    ck_assert(memcmp(want4, want6, sizeof want6) != 0);
    snprintf(path, sizeof path, "%s/w.raw", tn_test_dir);
    snprintf(a, sizeof a, "noise white --size 16x8 --backend cpu -o %s", path);
    ck_assert_int_eq(teagen(a), 0);
    got = tn_test_slurp(path, &n);
    ck_assert_uint_eq(n, sizeof want6);
    ck_assert_mem_eq(got, want6, sizeof want6); /* float32 LE on this (little-endian) host */
    free(got);
    snprintf(a, sizeof a, "noise white --size 16x8 --rounds 4 --backend cpu -o %s", path);
    ck_assert_int_eq(teagen(a), 0);
    got = tn_test_slurp(path, &n);
    ck_assert_mem_eq(got, want4, sizeof want4);
    free(got);
}
END_TEST

/* -o - with --format: the same bytes as the file. */
START_TEST(images_to_stdout)
{
    static const char *const fmts[] = {"png", "exr", "pgm", "npy", "raw"};
    char a[8192], p1[2048], p2[2048];
    size_t i, n1, n2;
    for (i = 0; i < 5; i++) {
        unsigned char *x, *y;
        snprintf(p1, sizeof p1, "%s/a.%s", tn_test_dir, fmts[i]);
        snprintf(p2, sizeof p2, "%s/piped", tn_test_dir);
        snprintf(a, sizeof a, "noise fbm --size 40x24 -o %s && %s noise fbm --size 40x24 "
                 "--format %s -o - | cat > %s", p1, tn_test_teagen(), fmts[i], p2);
        ck_assert_int_eq(teagen(a), 0);
        ck_assert_str_eq(err, "");
        x = tn_test_slurp(p1, &n1);
        y = tn_test_slurp(p2, &n2);
        ck_assert_uint_gt(n1, 0);
        ck_assert_uint_eq(n1, n2);
        ck_assert_mem_eq(x, y, n1);
        free(x);
        free(y);
        remove(p1);
        remove(p2);
    }
    /* A reader that stops early (head): a quiet end with status 0. */
    snprintf(a, sizeof a, "noise white --size 2048x2048 --format raw -o - | head -c 10 "
             "> /dev/null; exit ${PIPESTATUS[0]}");
    ck_assert_int_eq(teagen(a), 0);
    ck_assert_str_eq(err, "");
    ck_assert_int_eq(tn_test_count_entries(tn_test_dir), 0);
}
END_TEST

START_TEST(one_line_even_with_a_derived_key)
{
    /* The clock-seed note must not pile onto an error: still exactly one line. */
    char a[8192];
    expect_error("raw --key derived --bytes 16 --backend bogus > /dev/null", 2, "--backend");
    snprintf(a, sizeof a, "raw --key derived --bytes 16 -o %s/missing/x.bin", tn_test_dir);
    expect_error(a, 1, NULL);
    snprintf(a, sizeof a, "noise fbm --key derived --gain 1e20 -o %s/x.png", tn_test_dir);
    expect_error(a, 2, NULL);
}
END_TEST

START_TEST(numbers_are_decimal_or_hex)
{
    char path[2048], cmd[8192], a[64], b[64];
    FILE *f;
    /* 010 is ten, not octal eight; 0x10 is sixteen. */
    snprintf(path, sizeof path, "%s/k", tn_test_dir);
    snprintf(cmd, sizeof cmd, "key --seed 010 > %s.a && %s key --seed 10 > %s.b", path,
             tn_test_teagen(), path);
    ck_assert_int_eq(teagen(cmd), 0);
    snprintf(cmd, sizeof cmd, "%s.a", path);
    f = fopen(cmd, "r");
    ck_assert_ptr_nonnull(f);
    ck_assert_ptr_nonnull(fgets(a, sizeof a, f));
    fclose(f);
    remove(cmd);
    snprintf(cmd, sizeof cmd, "%s.b", path);
    f = fopen(cmd, "r");
    ck_assert_ptr_nonnull(f);
    ck_assert_ptr_nonnull(fgets(b, sizeof b, f));
    fclose(f);
    remove(cmd);
    ck_assert_str_eq(a, b);
    expect_error("key --seed ' 5'", 2, "--seed");
    expect_error("key --seed 0x", 2, "--seed");
    expect_error("raw --bytes 1KBB > /dev/null", 2, "--bytes");
    ck_assert_int_eq(teagen("raw --bytes 1KiB > /dev/null"), 0);
    ck_assert_int_eq(teagen("raw --rounds 0x10 --bytes 16 > /dev/null"), 0);
    /* an underflow (strtod's ERANGE) is still the nearest number: 0 or a subnormal */
    ck_assert_int_eq(teagen("noise gradient --size 4x4 --x0 1e-400 --format raw -o - "
                            "> /dev/null"), 0);
    ck_assert_str_eq(err, "");
    ck_assert_int_eq(teagen("sample normal --count 4 --mean 1e-320 -o - > /dev/null"), 0);
    ck_assert_str_eq(err, "");
    expect_error("noise gradient --size 4x4 --scale 1e-400 --format raw -o - > /dev/null", 2,
                 "--scale: expected a positive number, got '1e-400'");
}
END_TEST

START_TEST(output_is_a_folder)
{
    char a[8192];
    snprintf(a, sizeof a, "raw --bytes 64 -o %s", tn_test_dir);
    ck_assert_int_eq(teagen(a), 1);
    ck_assert_int_eq(tn_test_lines(err), 1);
    snprintf(a, sizeof a, "noise white --size 8x8 -o %s/.png", tn_test_dir);
    ck_assert_int_eq(teagen(a), 0); /* a hidden file named .png is a file, not a folder */
    remove(strcat(strcpy(a, tn_test_dir), "/.png"));
    ck_assert_int_eq(tn_test_count_entries(tn_test_dir), 0);
}
END_TEST

START_TEST(key_command)
{
    char cmd[8192], out[4200];
    FILE *f;
    char path[2048];
    tn_key k = tn_device_key(7, 0xFFFFFFFFu);
    char hex[33];
    tn_key_format(&k, hex);
    snprintf(path, sizeof path, "%s/k.txt", tn_test_dir);
    snprintf(cmd, sizeof cmd, "key --device 7 --seed 4294967295 > %s", path);
    ck_assert_int_eq(teagen(cmd), 0);
    f = fopen(path, "r");
    ck_assert_ptr_nonnull(f);
    ck_assert_ptr_nonnull(fgets(out, sizeof out, f));
    fclose(f);
    remove(path);
    out[strcspn(out, "\n")] = '\0';
    ck_assert_str_eq(out, hex);
    expect_error("key --seed x", 2, "--seed");
    expect_error("key --ik 1234", 2, "--ik");
}
END_TEST

START_TEST(noise_bad_input)
{
    char a[4200];
    snprintf(a, sizeof a, "noise gradient --size 0x5 -o %s/a.png", tn_test_dir);
    expect_error(a, 2, "--size");
    snprintf(a, sizeof a, "noise gradient --size 99999999x2 -o %s/a.png", tn_test_dir);
    expect_error(a, 2, "--size");
    snprintf(a, sizeof a, "noise gradient --size 16777216x16777216 -o %s/a.png", tn_test_dir);
    expect_error(a, 2, "--size");
    snprintf(a, sizeof a, "noise gradient --size 10 -o %s/a.png", tn_test_dir);
    expect_error(a, 2, "--size");
    snprintf(a, sizeof a, "noise gradient --scale 0 -o %s/a.png", tn_test_dir);
    expect_error(a, 2, "--scale");
    snprintf(a, sizeof a, "noise gradient --scale nan -o %s/a.png", tn_test_dir);
    expect_error(a, 2, "--scale");
    snprintf(a, sizeof a, "noise gradient --rounds 65 -o %s/a.png", tn_test_dir);
    expect_error(a, 2, "--rounds");
    snprintf(a, sizeof a, "noise fbm --octaves 0 -o %s/a.png", tn_test_dir);
    expect_error(a, 2, "--octaves");
    snprintf(a, sizeof a, "noise fbm --period 4 --lacunarity 2.5 -o %s/a.png", tn_test_dir);
    expect_error(a, 2, "lacunarity");
    snprintf(a, sizeof a, "noise cloudy -o %s/a.png", tn_test_dir);
    expect_error(a, 2, "cloudy");
    snprintf(a, sizeof a, "noise gradient -o %s/a.jpg", tn_test_dir);
    expect_error(a, 2, "extension");
    snprintf(a, sizeof a, "noise gradient --bits 16 -o %s/a.exr", tn_test_dir);
    expect_error(a, 2, "--bits");
    expect_error("noise gradient", 2, "-o");
    snprintf(a, sizeof a, "noise gradient -o %s/missing/a.png", tn_test_dir);
    expect_error(a, 1, NULL);
    expect_error("noise gradient --size 64x64 -o /dev/full", 2, "extension");
}
END_TEST

START_TEST(noise_to_full_disk)
{
    /* /dev/full has no extension; a symlink with one points at it. */
    char link[2048], a[8192];
    static const char *ext[] = {"png", "exr", "pgm", "npy", "raw"};
    size_t i;
    struct stat st;
    for (i = 0; i < 5; i++) {
        snprintf(link, sizeof link, "%s/full.%s", tn_test_dir, ext[i]);
        ck_assert_int_eq(symlink("/dev/full", link), 0);
        snprintf(a, sizeof a, "noise gradient --size 256x256 -o %s", link);
        ck_assert_int_eq(teagen(a), 1);
        ck_assert_msg(strstr(err, "no space") != NULL, "%s: %s", ext[i], err);
        ck_assert_int_eq(tn_test_lines(err), 1);
        remove(link);
    }
    ck_assert_int_eq(stat("/dev/full", &st), 0);
    ck_assert(S_ISCHR(st.st_mode));
    ck_assert_int_eq(tn_test_count_entries(tn_test_dir), 0);
}
END_TEST

START_TEST(noise_npy_matches_library)
{
    char a[8192], path[2048];
    static float want[96 * 40], got[96 * 40];
    unsigned char hdr[10];
    unsigned hlen;
    tn_noise_params p;
    tn_grid g = tn_grid_make(96, 40, 0.05f);
    FILE *f;
    tn_noise_params_default(&p);
    p.octaves = 3;
    p.rounds = 6;
    /* --x0 is a double origin: its integer part becomes the grid's cell offset. */
    ck_assert_int_eq(tn_grid_origin(&g, 1.5, 0.0, 0.0, 0.0), TN_OK);
    ck_assert(g.x0 == 0.5f && g.cell[0] == 1);
    ck_assert_int_eq(tn_noise_fill(&p, TN_NOISE_FBM, &g, want, 1), TN_OK);
    snprintf(path, sizeof path, "%s/n.npy", tn_test_dir);
    snprintf(a, sizeof a, "noise fbm --size 96x40 --scale 0.05 --x0 1.5 --octaves 3 --rounds 6 "
             "--backend cpu -o %s", path);
    ck_assert_int_eq(teagen(a), 0);
    f = fopen(path, "rb");
    ck_assert_ptr_nonnull(f);
    ck_assert_uint_eq(fread(hdr, 1, 10, f), 10);
    ck_assert_mem_eq(hdr, "\x93NUMPY", 6);
    hlen = hdr[8] | (unsigned)hdr[9] << 8;
    ck_assert_int_eq(fseek(f, (long)(10 + hlen), SEEK_SET), 0);
    ck_assert_uint_eq(fread(got, 4, 96 * 40, f), 96 * 40);
    fclose(f);
    ck_assert_mem_eq(got, want, sizeof want);
    /* A PNG of the same lands whole. */
    snprintf(path, sizeof path, "%s/n.png", tn_test_dir);
    snprintf(a, sizeof a, "noise white --size 33x17 --bits 16 -o %s", path);
    ck_assert_int_eq(teagen(a), 0);
    ck_assert_int_eq(tn_test_count_entries(tn_test_dir), 2);
}
END_TEST

/* TEANOISE_ISA names a variant the run must use: a name the build lacks or the CPU does not
 * run is refused (the library alone would run its best variant); empty means unset. */
START_TEST(isa_from_the_environment)
{
    static const char *const known[] = {"scalar", "baseline", "avx2", "avx512", "neon"};
    char a[8192];
    unsigned i, k;
    snprintf(a, sizeof a, "TEANOISE_ISA=junk %s raw --bytes 8 > /dev/null", tn_test_teagen());
    tn_test_assert_rejected(a, tn_test_sh(a, err, sizeof err), 2, err,
                            "TEANOISE_ISA: unknown variant 'junk' (this build has scalar",
                            tn_test_dir);
    for (k = 0; k < sizeof known / sizeof known[0]; k++) {
        int built = 0;
        for (i = 0; i <= 8; i++)
            built |= tn_isa_variant(i) && strcmp(tn_isa_variant(i), known[k]) == 0;
        snprintf(a, sizeof a, "TEANOISE_ISA=%s %s raw --bytes 8 > /dev/null", known[k],
                 tn_test_teagen());
        if (tn_isa_available(known[k]) == 1) {
            ck_assert_int_eq(tn_test_sh(a, err, sizeof err), 0);
            ck_assert_str_eq(err, "");
        } else {
            tn_test_assert_rejected(a, tn_test_sh(a, err, sizeof err), 2, err,
                                    built ? "does not run on this CPU (it runs scalar"
                                          : "is not in this build (it has scalar",
                                    tn_test_dir);
        }
    }
    snprintf(a, sizeof a, "TEANOISE_ISA= %s raw --bytes 8 > /dev/null", tn_test_teagen());
    ck_assert_int_eq(tn_test_sh(a, err, sizeof err), 0);
    ck_assert_str_eq(err, "");
}
END_TEST

/* teagen bench measures the variant TEANOISE_ISA asks for in every row, not only until the
 * noise table's first comparison with scalar. The first vector variant the CPU runs (baseline
 * on x86-64, not the best one there), which is quicker than scalar itself. */
START_TEST(bench_keeps_the_variant)
{
    char a[8192], path[2048], want[64];
    const char *v = "scalar";
    unsigned char *out;
    unsigned i;
    size_t n;
    for (i = 1; i <= 8 && strcmp(v, "scalar") == 0; i++)
        if (tn_isa_variant(i) && tn_isa_available(tn_isa_variant(i)) == 1)
            v = tn_isa_variant(i);
    snprintf(path, sizeof path, "%s/bench.txt", tn_test_dir);
    snprintf(a, sizeof a, "TEANOISE_ISA=%s %s bench --quick --only noise --threads 1 > %s", v,
             tn_test_teagen(), path);
    ck_assert_int_eq(tn_test_sh(a, err, sizeof err), 0);
    out = tn_test_slurp(path, &n);
    ck_assert_uint_gt(n, 0);
    out[n - 1] = '\0';
    snprintf(want, sizeof want, "s (%s variant)", v);
    ck_assert_msg(strstr((char *)out, want) != NULL, "%s", (char *)out);
    free(out);
}
END_TEST

/* sample reads the extension as noise and render do: in any case (X.NPY is .npy). */
START_TEST(sample_extension_in_any_case)
{
    char a[8192], p[2200];
    unsigned char *b;
    size_t n;
    snprintf(p, sizeof p, "%s/X.NPY", tn_test_dir);
    snprintf(a, sizeof a, "sample normal --count 4 -o %s", p);
    ck_assert_int_eq(teagen(a), 0);
    b = tn_test_slurp(p, &n);
    ck_assert_uint_gt(n, 6);
    ck_assert_mem_eq(b, "\x93NUMPY", 6);
    free(b);
    snprintf(p, sizeof p, "%s/x.Raw", tn_test_dir);
    snprintf(a, sizeof a, "sample normal --count 4 -o %s", p);
    ck_assert_int_eq(teagen(a), 0);
    b = tn_test_slurp(p, &n);
    ck_assert_uint_eq(n, 4 * 8);
    free(b);
}
END_TEST

/* --frames numbers the file name's last component: a dot in a folder's name is no extension. */
START_TEST(frame_names)
{
#if TN_WITH_EMBREE
    char a[8192], dir[2048], p[2200];
    snprintf(dir, sizeof dir, "%s/out.d", tn_test_dir);
    ck_assert_int_eq(mkdir(dir, 0755), 0);
    snprintf(a, sizeof a, "cd %s && %s render --width 4 --height 4 --frames 2 --format png "
             "-o out.d/f && %s render --width 4 --height 4 --frames 1 --format png -o ./g",
             tn_test_dir, tn_test_teagen(), tn_test_teagen());
    ck_assert_int_eq(tn_test_sh(a, err, sizeof err), 0);
    snprintf(p, sizeof p, "%s/f_0000", dir);
    ck_assert_int_eq(access(p, F_OK), 0);
    snprintf(p, sizeof p, "%s/f_0001", dir);
    ck_assert_int_eq(access(p, F_OK), 0);
    snprintf(p, sizeof p, "%s/g_0000", tn_test_dir);
    ck_assert_int_eq(access(p, F_OK), 0);
    ck_assert_int_eq(tn_test_count_entries(dir), 2);
    ck_assert_int_eq(tn_test_count_entries(tn_test_dir), 2);
#else
    fprintf(stderr, "test_cli: built without Embree: frame_names skipped\n");
#endif
}
END_TEST

/* Whether a usage error's line ends with the hint to a --help. */
static int ends_with_hint(const char *line)
{
    const char *h = strstr(line, "; see 'teagen");
    size_t n = strlen(line);
    return h && n > 9 && strcmp(line + n - 9, " --help'\n") == 0 && strchr(h, '\n') == line + n - 1;
}

static void empty_folder(void)
{
    char cmd[4200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'/* '%s'/.[!.]*", tn_test_dir, tn_test_dir);
    ck_assert_int_eq(tn_test_sh(cmd, NULL, 0), 0);
}

/* The golden table of rejected inputs (tests/cli_reject.txt): every line's exit status, its one
 * line on stderr and an empty folder afterwards. All lines run; the failures are listed. */
START_TEST(reject_table)
{
    FILE *f = tn_test_open_src("tests/cli_reject.txt");
    char line[4096], cmd[8192];
    int lineno = 0, cases = 0, failed = 0;
    ck_assert_msg(f != NULL, "tests/cli_reject.txt not found (TN_SRCDIR?)");
    while (fgets(line, sizeof line, f)) {
        char *sep, *msg, *end;
        long status;
        int rc, ok;
        lineno++;
        line[strcspn(line, "\n")] = '\0';
        if (line[0] == '#' || line[0] == '\0')
            continue;
        sep = strstr(line, " => ");
        ck_assert_msg(sep != NULL, "cli_reject.txt:%d: no ' => '", lineno);
        *sep = '\0';
        status = strtol(sep + 4, &end, 10);
        ck_assert_msg(end != sep + 4 && *end == ' ' && (status == 1 || status == 2),
                      "cli_reject.txt:%d: expected '=> STATUS MESSAGE'", lineno);
        msg = end + 1;
#if !TN_WITH_EMBREE
        /* Without the renderer every render line is the one usage error that says so. */
        if (strncmp(line, "render ", 7) == 0) {
            status = 2;
            msg = "teagen: render is not available";
        }
#endif
        /* stdin and stdout /dev/null unless the line says otherwise: not the terminal */
        snprintf(cmd, sizeof cmd, "cd '%s' && exec </dev/null >/dev/null && %s %s", tn_test_dir,
                 tn_test_teagen(), line);
        rc = tn_test_sh(cmd, err, sizeof err);
        ok = rc == status && tn_test_lines(err) == 1 && strncmp(err, msg, strlen(msg)) == 0 &&
             (status != 2 || ends_with_hint(err)) && tn_test_count_entries(tn_test_dir) == 0;
        if (!ok) {
            fprintf(stderr, "cli_reject.txt:%d: teagen %s\n  want %ld '%s...'\n  got  %d '%s'%s\n",
                    lineno, line, status, msg, rc, err,
                    tn_test_count_entries(tn_test_dir) ? " and left a file" : "");
            failed++;
            empty_folder();
        }
        cases++;
    }
    fclose(f);
    ck_assert_msg(cases >= 150, "only %d cases in tests/cli_reject.txt", cases);
    ck_assert_msg(failed == 0, "%d of %d rejected inputs behaved otherwise (listed above)", failed,
                  cases);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("cli");
    TCase *tc = tcase_create("teagen");
    tcase_set_timeout(tc, 120);
    tcase_add_checked_fixture(tc, tn_test_dir_setup, tn_test_dir_teardown);
    tcase_add_test(tc, top_level);
    tcase_add_test(tc, render_only_with_embree);
    tcase_add_test(tc, raw_bad_input);
    tcase_add_test(tc, raw_bytes_match_library);
    tcase_add_test(tc, raw_into_head_is_quiet);
    tcase_add_test(tc, derived_key_without_seed_says_it);
    tcase_add_test(tc, key_command);
    tcase_add_test(tc, one_line_even_with_a_derived_key);
    tcase_add_test(tc, numbers_are_decimal_or_hex);
    tcase_add_test(tc, output_is_a_folder);
    tcase_add_test(tc, noise_bad_input);
    tcase_add_test(tc, noise_to_full_disk);
    tcase_add_test(tc, noise_npy_matches_library);
    tcase_add_test(tc, reject_table);
    tcase_add_test(tc, white_noise_defaults_to_6_rounds);
    tcase_add_test(tc, images_to_stdout);
    tcase_add_test(tc, isa_from_the_environment);
    tcase_add_test(tc, bench_keeps_the_variant);
    tcase_add_test(tc, sample_extension_in_any_case);
    tcase_add_test(tc, frame_names);
    suite_add_tcase(s, tc);
    return tn_test_run(s);
}
