/* key_text.c - keys as text: 32 hex digits, word 0 first. */
#include <stdio.h>

#include "internal.h"

static int hexval(char c)
{
    if (c >= '0' && c <= '9')
        return c - '0';
    if (c >= 'a' && c <= 'f')
        return c - 'a' + 10;
    if (c >= 'A' && c <= 'F')
        return c - 'A' + 10;
    return -1;
}

tn_status tn_key_parse(const char *text, tn_key *key)
{
    uint32_t w[4] = {0, 0, 0, 0};
    unsigned digits = 0, seps = 0;
    char sep = 0; /* the separator in use, once one was seen */
    int after_sep = 0;
    const char *p = text;
    if (!text || !key)
        return TN_ERR_INVALID_ARGUMENT;
    if (p[0] == '0' && (p[1] == 'x' || p[1] == 'X'))
        p += 2;
    for (; *p; p++) {
        int v = hexval(*p);
        if (v < 0) {
            /* One separator between whole words, the same one each time. */
            if ((*p == ',' || *p == ':') && !after_sep && digits % 8 == 0 && digits > 0 &&
                digits < 32 && (sep == 0 || sep == *p)) {
                sep = *p;
                seps++;
                after_sep = 1;
                continue;
            }
            return TN_ERR_INVALID_ARGUMENT;
        }
        if (digits == 32)
            return TN_ERR_INVALID_ARGUMENT;
        after_sep = 0;
        w[digits / 8] = (w[digits / 8] << 4) | (uint32_t)v;
        digits++;
    }
    /* Separated words are separated throughout: "w0,w1w2w3" is a typo, not a key. */
    if (digits != 32 || (seps != 0 && seps != 3))
        return TN_ERR_INVALID_ARGUMENT;
    key->k[0] = w[0];
    key->k[1] = w[1];
    key->k[2] = w[2];
    key->k[3] = w[3];
    return TN_OK;
}

void tn_key_format(const tn_key *key, char buf[33])
{
    if (!buf)
        return;
    if (!key) {
        buf[0] = '\0';
        return;
    }
    snprintf(buf, 33, "%08lx%08lx%08lx%08lx", (unsigned long)key->k[0], (unsigned long)key->k[1],
             (unsigned long)key->k[2], (unsigned long)key->k[3]);
}
