/* noise.c - noise parameters and the point functions (thin wrappers over teanoise_core.h). */
#include <math.h>

#include "internal.h"
#include "noise_internal.h"

void tn_noise_params_default(tn_noise_params *p)
{
    if (!p)
        return;
    p->key = tn_key_fixed;
    p->rounds = TN_ROUNDS_NOISE_DEFAULT;
    p->octaves = 6;
    p->lacunarity = 2.0f;
    p->gain = 0.5f;
    p->period = 0;
    p->cell_return = TN_CELL_F1;
    p->distance = TN_DIST_EUCLIDEAN;
    p->jitter = 1.0f;
}

tn_status tn_noise_params_check(const tn_noise_params *p)
{
    if (!p)
        return TN_ERR_INVALID_ARGUMENT;
    if (!tn__rounds_ok(p->rounds))
        return TN_ERR_ROUNDS;
    if (p->octaves < 1 || p->octaves > 32)
        return TN_ERR_INVALID_ARGUMENT;
    if (!(p->lacunarity > 0.0f) || !(p->gain > 0.0f) || !isfinite(p->lacunarity) ||
        !isfinite(p->gain))
        return TN_ERR_INVALID_ARGUMENT;
    {
        /* Amplitudes and frequencies must stay finite over all octaves, and the normalisation
         * positive, or samples would come out as inf or NaN instead of in [-1, 1]. */
        float amp = 1.0f, freq = 1.0f, total = 0.0f;
        unsigned o;
        for (o = 0; o < p->octaves; o++) {
            total += amp;
            if (!isfinite(amp) || !isfinite(freq) || !isfinite(total))
                return TN_ERR_INVALID_ARGUMENT;
            amp *= p->gain;
            freq *= p->lacunarity;
        }
        if (!(1.0f / total > 0.0f))
            return TN_ERR_INVALID_ARGUMENT;
    }
    TN_TRY(tn__cellular_check(p));
    if (p->period != 0) {
        uint64_t per = p->period;
        unsigned o;
        if (p->lacunarity != floorf(p->lacunarity) || p->lacunarity > 65536.0f)
            return TN_ERR_INVALID_ARGUMENT;
        for (o = 1; o < p->octaves; o++) {
            per *= (uint64_t)p->lacunarity;
            if (per > 0x7fffffffu)
                return TN_ERR_OVERFLOW;
        }
        if (per > 0x7fffffffu)
            return TN_ERR_OVERFLOW;
    }
    return TN_OK;
}

tn_status tn__noise_request_check(const tn_noise_params *p, tn_noise_kind kind, const tn_grid *g,
                                  const float *out)
{
    TN_TRY(tn_noise_params_check(p));
    if (!g || !out)
        return TN_ERR_INVALID_ARGUMENT;
    if (kind != TN_NOISE_WHITE && kind != TN_NOISE_GRADIENT && kind != TN_NOISE_FBM &&
        kind != TN_NOISE_SIMPLEX && kind != TN_NOISE_CELLULAR)
        return TN_ERR_INVALID_ARGUMENT;
    /* The skewed simplex lattice has no period per axis. */
    if (kind == TN_NOISE_SIMPLEX && p->period != 0)
        return TN_ERR_INVALID_ARGUMENT;
    if (g->dims != 2 && g->dims != 3)
        return TN_ERR_INVALID_ARGUMENT;
    if (g->width == 0 || g->height == 0)
        return TN_ERR_INVALID_ARGUMENT;
    if (g->width > TN_GRID_SIDE_MAX || g->height > TN_GRID_SIDE_MAX ||
        (uint64_t)g->width * g->height > TN_GRID_SAMPLES_MAX ||
        (uint64_t)g->width * g->height > SIZE_MAX / sizeof(float))
        return TN_ERR_OVERFLOW;
    return TN_OK;
}

tn_core_fbm tn__fbm_of(const tn_noise_params *p)
{
    return tn_core_fbm_make(p->octaves, p->lacunarity, p->gain, p->period);
}

unsigned tn__noise_rounds(const tn_noise_params *p)
{
    if (p->rounds < TN_ROUNDS_MIN)
        return TN_ROUNDS_MIN;
    return p->rounds > TN_ROUNDS_MAX ? TN_ROUNDS_MAX : p->rounds;
}

float tn_white2(const tn_noise_params *p, float x, float y)
{
    return tn_core_white2(x, y, tn__ckey(&p->key), tn__noise_rounds(p), p->period);
}

float tn_white3(const tn_noise_params *p, float x, float y, float z)
{
    return tn_core_white3(x, y, z, tn__ckey(&p->key), tn__noise_rounds(p), p->period);
}

float tn_gradient2(const tn_noise_params *p, float x, float y)
{
    return tn_core_gradient2(x, y, tn__ckey(&p->key), tn__noise_rounds(p), p->period);
}

float tn_gradient3(const tn_noise_params *p, float x, float y, float z)
{
    return tn_core_gradient3(x, y, z, tn__ckey(&p->key), tn__noise_rounds(p), p->period);
}

float tn_fbm2(const tn_noise_params *p, float x, float y)
{
    return tn_core_fbm_eval(x, y, 0.0f, 2u, tn__ckey(&p->key), tn__noise_rounds(p),
                            tn__fbm_of(p));
}

float tn_fbm3(const tn_noise_params *p, float x, float y, float z)
{
    return tn_core_fbm_eval(x, y, z, 3u, tn__ckey(&p->key), tn__noise_rounds(p), tn__fbm_of(p));
}

tn_grid tn_grid_make(uint32_t width, uint32_t height, float scale)
{
    tn_grid g;
    g.width = width;
    g.height = height;
    g.x0 = 0.0f;
    g.y0 = 0.0f;
    g.dx = scale;
    g.dy = scale;
    g.dims = 2;
    g.z = 0.0f;
    return g;
}
