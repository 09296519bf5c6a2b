/* tea.c - the TEA block function, its inverse and the paper's key derivation. */
#include "internal.h"

const tn_key tn_key_fixed = TN_KEY_FIXED_INIT;

tn_status tn_tea(const uint32_t in[2], uint32_t out[2], const tn_key *key, unsigned rounds)
{
    tn_core_pair r;
    if (!in || !out || !key)
        return TN_ERR_INVALID_ARGUMENT;
    if (!tn__rounds_ok(rounds))
        return TN_ERR_ROUNDS;
    r = tn_core_tea(in[0], in[1], tn__ckey(key), rounds);
    out[0] = r.x;
    out[1] = r.y;
    return TN_OK;
}

tn_status tn_tea_decrypt(const uint32_t in[2], uint32_t out[2], const tn_key *key,
                         unsigned rounds)
{
    uint32_t v0, v1, sum;
    const uint32_t *k;
    unsigned i;
    if (!in || !out || !key)
        return TN_ERR_INVALID_ARGUMENT;
    if (!tn__rounds_ok(rounds))
        return TN_ERR_ROUNDS;
    k = key->k;
    v0 = in[0];
    v1 = in[1];
    sum = (uint32_t)(TN_CORE_DELTA * rounds);
    for (i = 0; i < rounds; i++) {
        v1 -= ((v0 << 4) + k[2]) ^ (v0 + sum) ^ ((v0 >> 5) + k[3]);
        v0 -= ((v1 << 4) + k[0]) ^ (v1 + sum) ^ ((v1 >> 5) + k[1]);
        sum -= TN_CORE_DELTA;
    }
    out[0] = v0;
    out[1] = v1;
    return TN_OK;
}

tn_key tn_generate_key(tn_key ik, uint32_t d0, uint32_t d1)
{
    tn_core_key k = tn_core_generate_key(tn__ckey(&ik), d0, d1);
    tn_key r;
    r.k[0] = k.k0;
    r.k[1] = k.k1;
    r.k[2] = k.k2;
    r.k[3] = k.k3;
    return r;
}

tn_key tn_device_key(uint32_t device, uint32_t seed)
{
    return tn_generate_key(tn_key_fixed, device, seed);
}

uint32_t tn_device_id(const char *identity)
{
    uint32_t h = 2166136261u;
    for (; *identity; identity++) {
        h ^= (unsigned char)*identity;
        h *= 16777619u;
    }
    return h;
}
