/* noise_sc.c - the simplex and cellular point functions (thin wrappers over teanoise_core.h). */
#include "internal.h"
#include "noise_internal.h"

tn_core_cellular tn__cellular_of(const tn_noise_params *p)
{
    tn_core_cellular c;
    c.ret = (tn_u32)p->cell_return;
    c.metric = (tn_u32)p->distance;
    c.jitter = p->jitter;
    return c;
}

tn_status tn__cellular_check(const tn_noise_params *p)
{
    if ((unsigned)p->cell_return > TN_CELL_VALUE || (unsigned)p->distance > TN_DIST_CHEBYSHEV)
        return TN_ERR_INVALID_ARGUMENT;
    if (!(p->jitter >= 0.0f && p->jitter <= 1.0f))
        return TN_ERR_INVALID_ARGUMENT;
    return TN_OK;
}

static tn_deriv deriv_of(tn_core_deriv d)
{
    tn_deriv r;
    r.v = d.v;
    r.dx = d.dx;
    r.dy = d.dy;
    r.dz = d.dz;
    return r;
}

float tn_simplex2(const tn_noise_params *p, float x, float y)
{
    return tn_core_simplex2(x, y, tn__ckey(&p->key), tn__noise_rounds(p));
}

float tn_simplex3(const tn_noise_params *p, float x, float y, float z)
{
    return tn_core_simplex3(x, y, z, tn__ckey(&p->key), tn__noise_rounds(p));
}

float tn_simplex4(const tn_noise_params *p, float x, float y, float z, float w)
{
    return tn_core_simplex4(x, y, z, w, tn__ckey(&p->key), tn__noise_rounds(p));
}

tn_deriv tn_simplex2_deriv(const tn_noise_params *p, float x, float y)
{
    return deriv_of(tn_core_simplex2_deriv(x, y, tn__ckey(&p->key), tn__noise_rounds(p)));
}

tn_deriv tn_simplex3_deriv(const tn_noise_params *p, float x, float y, float z)
{
    return deriv_of(tn_core_simplex3_deriv(x, y, z, tn__ckey(&p->key), tn__noise_rounds(p)));
}

float tn_cellular2(const tn_noise_params *p, float x, float y)
{
    return tn_core_cellular2(x, y, tn__ckey(&p->key), tn__noise_rounds(p), p->period, p->period,
                             tn__cellular_of(p));
}

float tn_cellular3(const tn_noise_params *p, float x, float y, float z)
{
    return tn_core_cellular3(x, y, z, tn__ckey(&p->key), tn__noise_rounds(p), p->period,
                             p->period, p->period, tn__cellular_of(p));
}
