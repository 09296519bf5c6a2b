/* fuzz_key.c - libFuzzer harness for key text: tn_key_parse() against an independent reading
 * of its grammar (an optional 0x, then 32 hex digits, or four words of 8 separated by one ','
 * or one ':' used throughout), the round trip through tn_key_format(), and teagen's --key
 * option (fixed, derived or a key) on the same text. */
#include <ctype.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "teanoise.h"

#define CHECK(cond)                                                                           \
    do {                                                                                      \
        if (!(cond)) {                                                                        \
            fprintf(stderr, "fuzz_key: %s failed for '%s'\n", #cond, s);                      \
            abort();                                                                          \
        }                                                                                     \
    } while (0)

static int hexdigits(const char *p, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (!isxdigit((unsigned char)p[i]))
            return 0;
    return 1;
}

/* The 32 digits of a valid key text into out[33], or 0. */
static int ref_parse(const char *s, char out[33])
{
    size_t n;
    int i;
    if (s[0] == '0' && (s[1] == 'x' || s[1] == 'X'))
        s += 2;
    n = strlen(s);
    if (n == 32 && hexdigits(s, 32)) {
        memcpy(out, s, 32);
        out[32] = '\0';
        return 1;
    }
    if (n != 35 || (s[8] != ',' && s[8] != ':'))
        return 0;
    for (i = 0; i < 4; i++) {
        if (!hexdigits(s + 9 * i, 8) || (i < 3 && s[9 * i + 8] != s[8]))
            return 0;
        memcpy(out + 8 * i, s + 9 * i, 8);
    }
    out[32] = '\0';
    return 1;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char s[128], digits[33], hex[33];
    tn_key k, k2;
    cli_keyopt ko;
    int ok, i;
    if (size >= sizeof s)
        return 0;
    memcpy(s, data, size);
    s[size] = '\0';
    if (strlen(s) != size)
        return 0;
    ok = tn_key_parse(s, &k) == TN_OK;
    CHECK(ok == ref_parse(s, digits));
    if (ok) {
        tn_key_format(&k, hex);
        for (i = 0; i < 32; i++)
            CHECK(hex[i] == tolower((unsigned char)digits[i]));
        CHECK(tn_key_parse(hex, &k2) == TN_OK && memcmp(&k, &k2, sizeof k) == 0);
    }
    /* --key TEXT --seed 1: derived and fixed by name, else exactly the keys tn_key_parse takes
     * (a rejected one prints its usage line, which goes to stderr). */
    memset(&ko, 0, sizeof ko);
    ko.key = s;
    ko.have_seed = strcmp(s, "derived") == 0;
    ko.seed = 1;
    if (strcmp(s, "fixed") == 0 || strcmp(s, "derived") == 0)
        CHECK(cli_resolve_key(&ko, &k2) == CLI_OK);
    else
        CHECK((cli_resolve_key(&ko, &k2) == CLI_OK) == ok);
    return 0;
}
