/* noise_sc.c - the simplex and cellular point functions and cellular noise's parameters. */
#include <math.h>

#include "internal.h"
#include "noise_internal.h"

tn_status tn__cellular_check(const tn_noise_params *p)
{
    if ((unsigned)p->cell_return > TN_CELL_VALUE || (unsigned)p->distance > TN_DISTANCE_CHEBYSHEV)
        return TN_ERR_INVALID_ARGUMENT;
    if (!(p->jitter >= 0.0f && p->jitter <= 1.0f))
        return TN_ERR_INVALID_ARGUMENT;
    return TN_OK;
}

void tn__cellular_put(tn_core_base *b, const tn_noise_params *p)
{
    b->cell_ret = (tn_u32)p->cell_return;
    b->cell_metric = (tn_u32)p->distance;
    b->cell_jitter = p->jitter;
}

float tn_simplex2(const tn_noise_params *p, float x, float y)
{
    if (!p)
        return NAN;
    return tn_core_simplex2(x, y, tn__ckey(&p->key), tn__noise_rounds(p));
}

float tn_simplex3(const tn_noise_params *p, float x, float y, float z)
{
    if (!p)
        return NAN;
    return tn_core_simplex3(x, y, z, tn__ckey(&p->key), tn__noise_rounds(p));
}

float tn_simplex4(const tn_noise_params *p, float x, float y, float z, float w)
{
    if (!p)
        return NAN;
    return tn_core_simplex4(x, y, z, w, tn__ckey(&p->key), tn__noise_rounds(p));
}

float tn_cellular2(const tn_noise_params *p, float x, float y)
{
    if (!p)
        return NAN;
    return tn_core_cellular_at(2u, x, y, 0.0f, tn__plain_base(p));
}

float tn_cellular3(const tn_noise_params *p, float x, float y, float z)
{
    if (!p)
        return NAN;
    return tn_core_cellular_at(3u, x, y, z, tn__plain_base(p));
}
