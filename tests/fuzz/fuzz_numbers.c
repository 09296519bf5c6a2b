/* fuzz_numbers.c - libFuzzer harness for teagen's number parsers (cli/cli_util.c): each input,
 * as text, goes to every parser, and what they accept is checked against an independent
 * reading of the grammar: decimal or 0x hex digits only for integers, digits and one K/M/G/T
 * (B, iB) suffix for sizes, no leading white space and a finite value for floats. Any
 * disagreement aborts, which libFuzzer reports with the input. */
#include <ctype.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

#define CHECK(cond)                                                                           \
    do {                                                                                      \
        if (!(cond)) {                                                                        \
            fprintf(stderr, "fuzz_numbers: %s failed for '%s'\n", #cond, s);                  \
            abort();                                                                          \
        }                                                                                     \
    } while (0)

/* The grammar's integer value, or -1 if the text is not an integer that fits 64 bits. */
static int ref_u64(const char *s, uint64_t *out)
{
    unsigned base = 10;
    uint64_t v = 0;
    if (s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
        base = 16;
        s += 2;
    }
    if (!*s)
        return -1;
    for (; *s; s++) {
        unsigned d;
        if (*s >= '0' && *s <= '9')
            d = (unsigned)(*s - '0');
        else if (base == 16 && isxdigit((unsigned char)*s))
            d = (unsigned)(tolower((unsigned char)*s) - 'a' + 10);
        else
            return -1;
        if (v > (UINT64_MAX - d) / base)
            return -1;
        v = v * base + d;
    }
    *out = v;
    return 0;
}

static int ref_size(const char *s, uint64_t *out)
{
    char digits[32];
    size_t n = strspn(s, "0123456789");
    const char *suf = s + n;
    unsigned shift = 0;
    uint64_t v;
    if (n == 0 || n >= sizeof digits)
        return -1;
    memcpy(digits, s, n);
    digits[n] = '\0';
    if (ref_u64(digits, &v))
        return -1;
    if (*suf) {
        const char *units = "KMGT", *u = strchr(units, toupper((unsigned char)*suf));
        if (!u || !*u)
            return -1;
        shift = 10u * (unsigned)(u - units + 1);
        suf++;
        if (strcmp(suf, "") && strcmp(suf, "B") && strcmp(suf, "iB"))
            return -1;
    }
    if (shift && v > (UINT64_MAX >> shift))
        return -1;
    *out = v << shift;
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char s[256];
    uint64_t a, b;
    uint32_t w, h;
    unsigned u;
    float f, v[3];
    int ok;
    if (size >= sizeof s)
        return 0;
    memcpy(s, data, size);
    s[size] = '\0';
    if (strlen(s) != size) /* an argument cannot hold a NUL */
        return 0;

    ok = cli_parse_u64(s, &a) == 0;
    CHECK(ok == (ref_u64(s, &b) == 0));
    if (ok)
        CHECK(a == b);
    ok = cli_parse_u32(s, &w) == 0;
    CHECK(ok == (ref_u64(s, &b) == 0 && b <= UINT32_MAX));
    if (ok)
        CHECK(w == b);
    ok = cli_parse_uint(s, 3, 1000, &u) == 0;
    CHECK(ok == (ref_u64(s, &b) == 0 && b >= 3 && b <= 1000));
    if (ok)
        CHECK(u == b);
    ok = cli_parse_size(s, &a) == 0;
    CHECK(ok == (ref_size(s, &b) == 0));
    if (ok)
        CHECK(a == b);
    ok = cli_parse_float(s, &f) == 0;
    if (ok)
        CHECK(size > 0 && !isspace((unsigned char)s[0]) && isfinite(f));
    if (size > 0 && isspace((unsigned char)s[0]))
        CHECK(!ok);
    if (cli_parse_dims(s, &w, &h) == 0)
        CHECK(w >= 1 && h >= 1 && w <= (1u << 24) && h <= (1u << 24) && strchr(s, 'x'));
    if (cli_parse_vec3(s, v) == 0)
        CHECK(isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]) && strchr(s, ',') &&
              strchr(strchr(s, ',') + 1, ',') && !strchr(strrchr(s, ',') + 1, ','));
    return 0;
}
