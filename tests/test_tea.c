/* test_tea.c - TEA against published vectors and the frozen reference; key derivation; keys
 * as text. */
#include <stdlib.h>
#include <string.h>

#include "teanoise.h"
#include "tn_test.h"

/* Published 32-round TEA vectors (Simon Shepherd's reference C, as used by Bouncy Castle):
 * key, plaintext, ciphertext as big-endian words. */
static const uint32_t published[4][8] = {
    {0, 0, 0, 0, 0x00000000, 0x00000000, 0x41ea3a0a, 0x94baa940},
    {0, 0, 0, 0, 0x01020304, 0x05060708, 0x6a2f9cf3, 0xfccf3c55},
    {0x01234567, 0x12345678, 0x23456789, 0x3456789a, 0x00000000, 0x00000000, 0x34e943b0,
     0x900f5dcb},
    {0x01234567, 0x12345678, 0x23456789, 0x3456789a, 0x01020304, 0x05060708, 0x773dc179,
     0x878a81c0},
};

START_TEST(published_vectors)
{
    const uint32_t *t = published[_i];
    tn_key k = {{t[0], t[1], t[2], t[3]}};
    uint32_t v[2] = {t[4], t[5]}, e[2], d[2];
    ck_assert_int_eq(tn_tea(v, e, &k, 32), TN_OK);
    ck_assert_uint_eq(e[0], t[6]);
    ck_assert_uint_eq(e[1], t[7]);
    ck_assert_int_eq(tn_tea_decrypt(e, d, &k, 32), TN_OK);
    ck_assert_uint_eq(d[0], v[0]);
    ck_assert_uint_eq(d[1], v[1]);
}
END_TEST

START_TEST(frozen_all_rounds)
{
    FILE *f = tn_test_open_src("tests/kat/vectors.txt");
    char rest[512];
    int n = 0, seen[65] = {0};
    ck_assert_msg(f != NULL, "tests/kat/vectors.txt not found (set TN_SRCDIR)");
    while (tn_test_kat_next(f, "tea", rest, sizeof rest)) {
        unsigned r;
        tn_key k;
        uint32_t v[2], e[2], got[2], back[2];
        ck_assert_int_eq(sscanf(rest, "%u %x %x %x %x %x %x %x %x", &r, &k.k[0], &k.k[1],
                                &k.k[2], &k.k[3], &v[0], &v[1], &e[0], &e[1]),
                         9);
        ck_assert_int_eq(tn_tea(v, got, &k, r), TN_OK);
        ck_assert_msg(got[0] == e[0] && got[1] == e[1], "rounds %u: %08x %08x != %08x %08x", r,
                      got[0], got[1], e[0], e[1]);
        ck_assert_int_eq(tn_tea_decrypt(got, back, &k, r), TN_OK);
        ck_assert_uint_eq(back[0], v[0]);
        ck_assert_uint_eq(back[1], v[1]);
        seen[r] = 1;
        n++;
    }
    fclose(f);
    ck_assert_int_ge(n, 64 * 3);
    for (n = 1; n <= 64; n++)
        ck_assert_msg(seen[n], "no vector for rounds %d", n);
}
END_TEST

/* The readers pick lines by their tag and pass over the rest, so a line with a mistyped tag
 * would go untested unnoticed: every line must be a comment or one of the known kinds, and the
 * legend must name each kind's columns. */
START_TEST(frozen_file_lines)
{
    static const char *const tags[] = {"tea ", "key ", "stream ", "noise ", "noisex ",
                                       /* distributions */
                                       "normal_f32 ", "normal_f64 ", "exponential_f32 ",
                                       "exponential_f64 ", "uniform_f32 ", "uniform_f64 ",
                                       "integer_i32 ", "integer_i64 ",
                                       /* simplex and cellular noise */
                                       "simplex ", "simplex_deriv ", "cellular "};
    enum { NTAGS = sizeof tags / sizeof tags[0] };
    FILE *f = tn_test_open_src("tests/kat/vectors.txt");
    char line[1024];
    int lineno = 0, legend[NTAGS] = {0}, body = 0;
    size_t t;
    ck_assert_ptr_nonnull(f);
    while (fgets(line, sizeof line, f)) {
        lineno++;
        ck_assert_msg(strchr(line, '\n') != NULL, "line %d too long", lineno);
        for (t = 0; t < NTAGS; t++)
            if (strncmp(line, tags[t], strlen(tags[t])) == 0)
                break;
        if (line[0] == '#') {
            ck_assert_msg(!body, "line %d: a comment after the vectors", lineno);
            for (t = 0; t < NTAGS; t++)
                if (strncmp(line + 2, tags[t], strlen(tags[t])) == 0)
                    legend[t] = 1;
        } else {
            ck_assert_msg(t < NTAGS, "line %d: unknown kind: %s", lineno, line);
            body++;
        }
    }
    fclose(f);
    ck_assert_int_ge(body, 1600);
    for (t = 0; t < NTAGS; t++)
        ck_assert_msg(legend[t], "the legend does not describe '%s' lines", tags[t]);
}
END_TEST

START_TEST(rounds_checked)
{
    tn_key k = TN_KEY_FIXED;
    uint32_t v[2] = {1, 2}, e[2] = {7, 7};
    ck_assert_int_eq(tn_tea(v, e, &k, 0), TN_ERR_ROUNDS);
    ck_assert_int_eq(tn_tea(v, e, &k, 65), TN_ERR_ROUNDS);
    ck_assert_int_eq(tn_tea_decrypt(v, e, &k, 0), TN_ERR_ROUNDS);
    ck_assert_uint_eq(e[0], 7); /* untouched on error */
    ck_assert_int_eq(tn_tea(NULL, e, &k, 8), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_tea(v, NULL, &k, 8), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_tea(v, e, NULL, 8), TN_ERR_INVALID_ARGUMENT);
    /* in and out may alias */
    ck_assert_int_eq(tn_tea(v, v, &k, 64), TN_OK);
    ck_assert_int_eq(tn_tea_decrypt(v, v, &k, 64), TN_OK);
    ck_assert_uint_eq(v[0], 1);
    ck_assert_uint_eq(v[1], 2);
}
END_TEST

START_TEST(fixed_key_value)
{
    ck_assert_uint_eq(TN_KEY_FIXED.k[0], 0xA341316Cu);
    ck_assert_uint_eq(TN_KEY_FIXED.k[1], 0xC8013EA4u);
    ck_assert_uint_eq(TN_KEY_FIXED.k[2], 0xAD90777Du);
    ck_assert_uint_eq(TN_KEY_FIXED.k[3], 0x7E95761Eu);
}
END_TEST

START_TEST(key_derivation_frozen)
{
    FILE *f = tn_test_open_src("tests/kat/vectors.txt");
    char rest[512];
    int n = 0;
    ck_assert_ptr_nonnull(f);
    while (tn_test_kat_next(f, "key", rest, sizeof rest)) {
        tn_key ik, want, got;
        uint32_t d0, d1;
        ck_assert_int_eq(sscanf(rest, "%x %x %x %x %x %x %x %x %x %x", &ik.k[0], &ik.k[1],
                                &ik.k[2], &ik.k[3], &d0, &d1, &want.k[0], &want.k[1],
                                &want.k[2], &want.k[3]),
                         10);
        got = tn_generate_key(ik, d0, d1);
        ck_assert_mem_eq(got.k, want.k, sizeof want.k);
        if (memcmp(ik.k, TN_KEY_FIXED.k, sizeof ik.k) == 0) {
            got = tn_device_key(d0, d1);
            ck_assert_mem_eq(got.k, want.k, sizeof want.k);
        }
        n++;
    }
    fclose(f);
    ck_assert_int_ge(n, 18);
}
END_TEST

START_TEST(derived_keys_differ)
{
    /* Distinct devices and seeds give distinct keys (a property the paper relies on). */
    tn_key a = tn_device_key(0, 99), b = tn_device_key(1, 99), c = tn_device_key(0, 100);
    ck_assert(memcmp(&a, &b, sizeof a) != 0);
    ck_assert(memcmp(&a, &c, sizeof a) != 0);
    ck_assert(memcmp(&a, &TN_KEY_FIXED, sizeof a) != 0);
}
END_TEST

START_TEST(device_id_fnv1a)
{
    /* FNV-1a-32's published values; a byte above 0x7F counts as unsigned. */
    ck_assert_uint_eq(tn_device_id(""), 0x811C9DC5u);
    ck_assert_uint_eq(tn_device_id("a"), 0xE40C292Cu);
    ck_assert_uint_eq(tn_device_id("foobar"), 0xBF9CF968u);
    ck_assert_uint_eq(tn_device_id("\xff"), 0x7A0B824Eu);
    ck_assert_uint_eq(tn_device_id("uuid:00112233-4455-6677-8899-aabbccddeeff"), 0xCD4AD1F4u);
}
END_TEST

START_TEST(key_text)
{
    tn_key k;
    char buf[33];
    ck_assert_int_eq(tn_key_parse("a341316cc8013ea4ad90777d7e95761e", &k), TN_OK);
    ck_assert_mem_eq(k.k, TN_KEY_FIXED.k, sizeof k.k);
    ck_assert_int_eq(tn_key_parse("0xA341316C:C8013EA4:AD90777D:7E95761E", &k), TN_OK);
    ck_assert_mem_eq(k.k, TN_KEY_FIXED.k, sizeof k.k);
    ck_assert_int_eq(tn_key_parse("00000001,00000002,00000003,00000004", &k), TN_OK);
    ck_assert_uint_eq(k.k[0], 1);
    ck_assert_uint_eq(k.k[3], 4);
    tn_key_format(&k, buf);
    ck_assert_str_eq(buf, "00000001000000020000000300000004");
    tn_key_format(NULL, buf); /* no key: an empty text, no crash */
    ck_assert_str_eq(buf, "");
    tn_key_format(&k, NULL);
    ck_assert_int_eq(tn_key_parse("a341316cc8013ea4ad90777d7e95761", &k), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_key_parse("a341316cc8013ea4ad90777d7e95761e0", &k),
                     TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_key_parse("g341316cc8013ea4ad90777d7e95761e", &k),
                     TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_key_parse("a341,316cc8013ea4ad90777d7e95761e", &k),
                     TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_key_parse("", &k), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_key_parse(NULL, &k), TN_ERR_INVALID_ARGUMENT);
    /* Separators: one between each pair of words, the same each time, or none at all. */
    {
        static const char *const bad[] = {
            "a341316c,,c8013ea4,ad90777d,7e95761e", "a341316c:::c8013ea4:ad90777d:7e95761e",
            "a341316c,c8013ea4,ad90777d,7e95761e,", ",a341316c,c8013ea4,ad90777d,7e95761e",
            "a341316c,c8013ea4ad90777d7e95761e",    "a341316c,c8013ea4:ad90777d,7e95761e",
            "0x,a341316cc8013ea4ad90777d7e95761e",  " a341316cc8013ea4ad90777d7e95761e",
            "a341316cc8013ea4ad90777d7e95761e ",    "0x0xa341316cc8013ea4ad90777d7e9576",
            "a341316c, c8013ea4, ad90777d, 7e95761e"};
        size_t i;
        for (i = 0; i < sizeof bad / sizeof bad[0]; i++)
            ck_assert_msg(tn_key_parse(bad[i], &k) == TN_ERR_INVALID_ARGUMENT, "'%s' accepted",
                          bad[i]);
    }
}
END_TEST

/* TEA's equivalent keys, as the header documents them: bit 31 of k0 and k1 flipped together,
 * or of k2 and k3, gives the same stream and noise; one of them alone does not. */
START_TEST(equivalent_keys)
{
    static uint32_t a[256], b[256];
    tn_stream s = {TN_KEY_FIXED_INIT, 8, 12345};
    tn_stream t = s;
    tn_noise_params p, q;
    int pair;
    ck_assert_int_eq(tn_fill_u32(&s, 0, a, 256, 1), TN_OK);
    for (pair = 0; pair < 2; pair++) {
        t = s;
        t.key.k[2 * pair] ^= 0x80000000u;
        t.key.k[2 * pair + 1] ^= 0x80000000u;
        ck_assert_int_eq(tn_fill_u32(&t, 0, b, 256, 1), TN_OK);
        ck_assert_mem_eq(a, b, sizeof a);
        tn_noise_params_default(&p);
        q = p;
        q.key = t.key;
        ck_assert_float_eq(tn_fbm3(&p, 1.3f, 2.7f, -0.4f), tn_fbm3(&q, 1.3f, 2.7f, -0.4f));
        ck_assert_float_eq(tn_white2(&p, 17.0f, 3.0f), tn_white2(&q, 17.0f, 3.0f));
    }
    t = s;
    t.key.k[0] ^= 0x80000000u;
    ck_assert_int_eq(tn_fill_u32(&t, 0, b, 256, 1), TN_OK);
    ck_assert(memcmp(a, b, sizeof a) != 0);
}
END_TEST

START_TEST(status_and_version)
{
    int s, t;
    /* Values are pinned: the file-error statuses follow TN_ERR_DISK_FULL in this order. */
    ck_assert_int_eq(TN_ERR_DISK_FULL, 15);
    ck_assert_int_eq(TN_ERR_NOT_FOUND, 16);
    ck_assert_int_eq(TN_ERR_PERMISSION, 17);
    ck_assert_int_eq(TN_ERR_IS_DIRECTORY, 18);
    ck_assert_int_eq(TN_ERR_NOT_DIRECTORY, 19);
    ck_assert_int_eq(TN_ERR_READ_ONLY, 20);
    ck_assert_int_eq(TN_ERR_NAME_TOO_LONG, 21);
    ck_assert_int_eq(TN_ERR_NO_READER, 22);
    ck_assert_int_eq(TN_ERR_BAD_DESCRIPTOR, 23);
    ck_assert_int_eq(TN_ERR_SYMLINK_LOOP, 24);
    ck_assert_int_eq(TN_ERR_FILE_TOO_LARGE, 25);
    for (s = 0; s <= 25; s++) {
        const char *m = tn_strerror((tn_status)s);
        ck_assert_ptr_nonnull(m);
        ck_assert_str_ne(m, "unknown status");
        for (t = 0; t < s; t++) /* every status says something of its own */
            ck_assert_str_ne(m, tn_strerror((tn_status)t));
    }
    ck_assert_str_eq(tn_strerror((tn_status)26), "unknown status");
    ck_assert_str_eq(tn_strerror((tn_status)999), "unknown status");
    ck_assert_uint_eq(tn_version_number(), TN_VERSION_NUMBER);
    ck_assert_ptr_nonnull(strchr(tn_version_string(), '.'));
}
END_TEST

int main(void)
{
    Suite *s = suite_create("tea");
    TCase *tc = tcase_create("core");
    tcase_add_loop_test(tc, published_vectors, 0, 4);
    tcase_add_test(tc, frozen_all_rounds);
    tcase_add_test(tc, frozen_file_lines);
    tcase_add_test(tc, rounds_checked);
    tcase_add_test(tc, fixed_key_value);
    tcase_add_test(tc, key_derivation_frozen);
    tcase_add_test(tc, derived_keys_differ);
    tcase_add_test(tc, device_id_fnv1a);
    tcase_add_test(tc, key_text);
    tcase_add_test(tc, equivalent_keys);
    tcase_add_test(tc, status_and_version);
    suite_add_tcase(s, tc);
    return tn_test_run(s);
}
