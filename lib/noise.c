/* noise.c - noise parameters, their checks, and the point functions (thin wrappers over
 * teanoise_core.h). */
#include <math.h>

#include "internal.h"
#include "noise_internal.h"

void tn_noise_params_default(tn_noise_params *p)
{
    int a;
    if (!p)
        return;
    p->key = tn_key_fixed;
    p->rounds = TN_ROUNDS_NOISE_DEFAULT;
    p->octaves = 6;
    p->lacunarity = 2.0f;
    p->gain = 0.5f;
    p->period = 0;
    for (a = 0; a < 4; a++)
        p->periods[a] = 0;
    p->fractal = TN_FRACTAL_NONE;
    p->weighted = 0.0f;
    p->pingpong = 2.0f;
    p->warp_amp = 0.0f;
    p->warp_freq = 1.0f;
    p->warp_octaves = 1;
    p->derivative = 0;
    p->cell_return = TN_CELL_F1;
    p->distance = TN_DISTANCE_EUCLIDEAN;
    p->jitter = 1.0f;
}

static uint32_t axis_period(const tn_noise_params *p, int a)
{
    return p->periods[a] ? p->periods[a] : p->period;
}

static int any_tiling(const tn_noise_params *p)
{
    int a;
    for (a = 0; a < 4; a++)
        if (axis_period(p, a))
            return 1;
    return 0;
}

/* Amplitudes and frequencies must stay finite over all octaves, and the normalisation
 * positive, or samples would come out as inf or NaN instead of in [-1, 1]. */
static int octaves_finite(unsigned octaves, float lacunarity, float gain)
{
    float amp = 1.0f, freq = 1.0f, total = 0.0f;
    unsigned o;
    for (o = 0; o < octaves; o++) {
        total += amp;
        if (!isfinite(amp) || !isfinite(freq) || !isfinite(total))
            return 0;
        amp *= gain;
        freq *= lacunarity;
    }
    return 1.0f / total > 0.0f;
}

/* period * mul^(octaves - 1) within 31 bits. */
static tn_status period_fits(uint64_t per, uint64_t mul, unsigned octaves)
{
    unsigned o;
    for (o = 1; o < octaves; o++) {
        per *= mul;
        if (per > 0x7fffffffu)
            return TN_ERR_OVERFLOW;
    }
    return per > 0x7fffffffu ? TN_ERR_OVERFLOW : TN_OK;
}

tn_status tn_noise_params_check(const tn_noise_params *p)
{
    int a;
    if (!p)
        return TN_ERR_INVALID_ARGUMENT;
    if (!tn__rounds_ok(p->rounds))
        return TN_ERR_ROUNDS;
    if (p->octaves < 1 || p->octaves > 32)
        return TN_ERR_INVALID_ARGUMENT;
    if (!(p->lacunarity > 0.0f) || !(p->gain > 0.0f) || !isfinite(p->lacunarity) ||
        !isfinite(p->gain))
        return TN_ERR_INVALID_ARGUMENT;
    if (!octaves_finite(p->octaves, p->lacunarity, p->gain))
        return TN_ERR_INVALID_ARGUMENT;
    if ((unsigned)p->fractal > TN_FRACTAL_PINGPONG)
        return TN_ERR_INVALID_ARGUMENT;
    if (!(p->weighted >= 0.0f && p->weighted <= 1.0f))
        return TN_ERR_INVALID_ARGUMENT;
    if (!(p->pingpong > 0.0f) || !isfinite(p->pingpong) || p->pingpong > 1e6f)
        return TN_ERR_INVALID_ARGUMENT;
    if (!isfinite(p->warp_amp) || !(p->warp_freq > 0.0f) || !isfinite(p->warp_freq))
        return TN_ERR_INVALID_ARGUMENT;
    if (p->warp_octaves < 1 || p->warp_octaves > 32)
        return TN_ERR_INVALID_ARGUMENT;
    if (p->warp_amp != 0.0f && !octaves_finite(p->warp_octaves, p->lacunarity * p->warp_freq,
                                               p->gain))
        return TN_ERR_INVALID_ARGUMENT;
    if (p->derivative > 3)
        return TN_ERR_INVALID_ARGUMENT;
    TN_TRY(tn__cellular_check(p));
    if (p->period > 0x7fffffffu)
        return TN_ERR_OVERFLOW;
    if (any_tiling(p)) {
        /* Octave o tiles with period * lacunarity^o cells, the warp field with period * freq:
         * both must be whole numbers. */
        if (p->lacunarity != floorf(p->lacunarity) || p->lacunarity > 65536.0f)
            return TN_ERR_INVALID_ARGUMENT;
        if (p->warp_amp != 0.0f &&
            (p->warp_freq != floorf(p->warp_freq) || p->warp_freq > 65536.0f))
            return TN_ERR_INVALID_ARGUMENT;
        for (a = 0; a < 4; a++) {
            uint64_t per = axis_period(p, a);
            if (!per)
                continue;
            TN_TRY(period_fits(per, (uint64_t)p->lacunarity, p->octaves));
            if (p->warp_amp != 0.0f)
                TN_TRY(period_fits(per * (uint64_t)p->warp_freq, (uint64_t)p->lacunarity,
                                   p->warp_octaves));
        }
    }
    return TN_OK;
}

/* The kinds this build computes. */
static int kind_built(tn_noise_kind kind)
{
    switch (kind) {
    case TN_NOISE_WHITE:
    case TN_NOISE_GRADIENT:
    case TN_NOISE_FBM:
    case TN_NOISE_VALUE:
    case TN_NOISE_SIMPLEX:
    case TN_NOISE_CELLULAR: return 1;
    }
    return 0;
}

static tn_fractal fractal_of(const tn_noise_params *p, tn_noise_kind kind)
{
    if (kind == TN_NOISE_FBM && p->fractal == TN_FRACTAL_NONE)
        return TN_FRACTAL_FBM;
    return p->fractal;
}

tn_status tn__noise_kind_check(const tn_noise_params *p, tn_noise_kind kind, int dims)
{
    tn_fractal fr;
    if ((unsigned)kind >= TN_NOISE_KIND_COUNT)
        return TN_ERR_INVALID_ARGUMENT;
    if (dims < 2 || dims > 4)
        return TN_ERR_INVALID_ARGUMENT;
    if (!kind_built(kind))
        return TN_ERR_UNSUPPORTED;
    /* The skewed simplex lattice has no period per axis; cellular noise is 2D or 3D. */
    if (kind == TN_NOISE_SIMPLEX && any_tiling(p))
        return TN_ERR_UNSUPPORTED;
    if (kind == TN_NOISE_CELLULAR && dims == 4)
        return TN_ERR_UNSUPPORTED;
    if (p->derivative) {
        /* Analytic derivatives: gradient and simplex noise in 2D and 3D, one octave or plain
         * fBm. */
        fr = fractal_of(p, kind);
        if (kind != TN_NOISE_GRADIENT && kind != TN_NOISE_FBM && kind != TN_NOISE_SIMPLEX)
            return TN_ERR_UNSUPPORTED;
        if (dims == 4 || (fr != TN_FRACTAL_NONE && fr != TN_FRACTAL_FBM) ||
            (fr == TN_FRACTAL_FBM && p->weighted != 0.0f) || p->warp_amp != 0.0f)
            return TN_ERR_UNSUPPORTED;
        if ((int)p->derivative > dims)
            return TN_ERR_INVALID_ARGUMENT;
    }
    return TN_OK;
}

tn_status tn__noise_request_check(const tn_noise_params *p, tn_noise_kind kind, const tn_grid *g,
                                  const float *out)
{
    int a;
    TN_TRY(tn_noise_params_check(p));
    if (!g || !out)
        return TN_ERR_INVALID_ARGUMENT;
    if ((unsigned)kind >= TN_NOISE_KIND_COUNT || g->dims < 2 || g->dims > 4)
        return TN_ERR_INVALID_ARGUMENT;
    if (g->width == 0 || g->height == 0)
        return TN_ERR_INVALID_ARGUMENT;
    for (a = 0; a < 4; a++)
        if (g->cell[a] <= -((int64_t)1 << 31) || g->cell[a] >= ((int64_t)1 << 31))
            return TN_ERR_INVALID_ARGUMENT;
    if (g->width > TN_GRID_SIDE_MAX || g->height > TN_GRID_SIDE_MAX ||
        (uint64_t)g->width * g->height > TN_GRID_SAMPLES_MAX ||
        (uint64_t)g->width * g->height > SIZE_MAX / sizeof(float))
        return TN_ERR_OVERFLOW;
    /* A whole-cell offset is no lattice vector of the skewed simplex lattice. */
    if (kind == TN_NOISE_SIMPLEX)
        for (a = 0; a < 4; a++)
            if (g->cell[a] != 0)
                return TN_ERR_UNSUPPORTED;
    return tn__noise_kind_check(p, kind, g->dims);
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

/* A cell offset as tn_core_lcell wants it: reduced modulo the period when tiling, else the
 * wrapping 32-bit integer. */
static tn_u32 offset_of(int64_t cell, uint32_t period)
{
    if (period) {
        int64_t m = cell % (int64_t)period;
        return (tn_u32)(m < 0 ? m + period : m);
    }
    return (tn_u32)(uint64_t)cell;
}

tn__noise_req tn__noise_req_of(const tn_noise_params *p, tn_noise_kind kind, int dims,
                               const int64_t cell[4])
{
    tn__noise_req r;
    int a;
    r.kind = kind == TN_NOISE_FBM ? TN_CORE_KIND_GRADIENT : (tn_u32)kind;
    r.dims = (tn_u32)dims;
    r.base = tn_core_base_make(tn__ckey(&p->key), tn__noise_rounds(p), 0u);
    for (a = 0; a < 4; a++) {
        r.base.period[a] = axis_period(p, a);
        r.base.offset[a] = offset_of(cell ? cell[a] : 0, r.base.period[a]);
    }
    r.fractal = tn_core_fractal_make((tn_u32)fractal_of(p, kind), p->octaves, p->lacunarity,
                                     p->gain, p->weighted, p->pingpong);
    r.warp.amp = p->warp_amp;
    r.warp.freq = p->warp_freq;
    r.warp.fbm = tn_core_fractal_make(TN_CORE_FRACTAL_FBM, p->warp_octaves, p->lacunarity,
                                      p->gain, 0.0f, p->pingpong);
    r.warp.pmul = any_tiling(p) && p->warp_amp != 0.0f ? (tn_u32)p->warp_freq : 1u;
    r.warp.omul = (p->warp_freq >= 1.0f && p->warp_freq <= 65536.0f &&
                   p->warp_freq == floorf(p->warp_freq))
                      ? (tn_u32)p->warp_freq
                      : 1u;
    r.derivative = p->derivative;
    tn__cellular_put(&r.base, p);
    return r;
}

float tn__noise_req_point(const tn__noise_req *r, float x, float y, float z, float w)
{
    return tn_core_noise_sample(r->kind, r->dims, x, y, z, w, r->base, r->fractal, r->warp,
                                r->derivative);
}

static tn_core_base plain_base(const tn_noise_params *p)
{
    tn_core_base b = tn_core_base_make(tn__ckey(&p->key), tn__noise_rounds(p), 0u);
    int a;
    for (a = 0; a < 4; a++)
        b.period[a] = axis_period(p, a);
    tn__cellular_put(&b, p);
    return b;
}

tn_core_base tn__plain_base(const tn_noise_params *p)
{
    return plain_base(p);
}

float tn_white2(const tn_noise_params *p, float x, float y)
{
    if (!p)
        return NAN;
    return tn_core_white_at(2u, x, y, 0.0f, 0.0f, plain_base(p));
}

float tn_white3(const tn_noise_params *p, float x, float y, float z)
{
    if (!p)
        return NAN;
    return tn_core_white_at(3u, x, y, z, 0.0f, plain_base(p));
}

float tn_gradient2(const tn_noise_params *p, float x, float y)
{
    if (!p)
        return NAN;
    return tn_core_gradient_at(2u, x, y, 0.0f, 0.0f, plain_base(p));
}

float tn_gradient3(const tn_noise_params *p, float x, float y, float z)
{
    if (!p)
        return NAN;
    return tn_core_gradient_at(3u, x, y, z, 0.0f, plain_base(p));
}

static tn_core_fractal plain_fbm(const tn_noise_params *p)
{
    return tn_core_fractal_make(TN_CORE_FRACTAL_FBM, p->octaves, p->lacunarity, p->gain,
                                p->weighted, p->pingpong);
}

float tn_fbm2(const tn_noise_params *p, float x, float y)
{
    if (!p)
        return NAN;
    return tn_core_fractal_eval(TN_CORE_KIND_GRADIENT, 2u, x, y, 0.0f, 0.0f, plain_base(p),
                                plain_fbm(p));
}

float tn_fbm3(const tn_noise_params *p, float x, float y, float z)
{
    if (!p)
        return NAN;
    return tn_core_fractal_eval(TN_CORE_KIND_GRADIENT, 3u, x, y, z, 0.0f, plain_base(p),
                                plain_fbm(p));
}

float tn_noise_point(const tn_noise_params *p, tn_noise_kind kind, int dims, const float x[4],
                     const int64_t cell[4])
{
    tn__noise_req r;
    if (!p || !x || tn__noise_kind_check(p, kind, dims) != TN_OK)
        return NAN;
    if (kind == TN_NOISE_SIMPLEX && cell && (cell[0] || cell[1] || cell[2] || cell[3]))
        return NAN;
    r = tn__noise_req_of(p, kind, dims, cell);
    return tn__noise_req_point(&r, x[0], x[1], dims >= 3 ? x[2] : 0.0f, dims >= 4 ? x[3] : 0.0f);
}

tn_status tn_noise_deriv_point(const tn_noise_params *p, tn_noise_kind kind, int dims,
                               const float x[3], tn_noise_deriv *out)
{
    tn_noise_params q;
    tn__noise_req r;
    tn_core_deriv d;
    if (!p || !x || !out)
        return TN_ERR_INVALID_ARGUMENT;
    TN_TRY(tn_noise_params_check(p));
    q = *p;
    q.derivative = 1;
    if (dims == 4)
        return TN_ERR_UNSUPPORTED;
    TN_TRY(tn__noise_kind_check(&q, kind, dims));
    r = tn__noise_req_of(p, kind, dims, 0);
    d = tn_core_fractal_d(r.kind, r.dims, x[0], x[1], dims == 3 ? x[2] : 0.0f, r.base, r.fractal);
    out->v = d.v;
    out->dx = d.dx;
    out->dy = d.dy;
    out->dz = d.dz;
    return TN_OK;
}

tn_grid tn_grid_make(uint32_t width, uint32_t height, float scale)
{
    tn_grid g;
    int a;
    g.width = width;
    g.height = height;
    g.x0 = 0.0f;
    g.y0 = 0.0f;
    g.dx = scale;
    g.dy = scale;
    g.dims = 2;
    g.z = 0.0f;
    g.w = 0.0f;
    for (a = 0; a < 4; a++)
        g.cell[a] = 0;
    return g;
}

tn_status tn_grid_origin(tn_grid *g, double x0, double y0, double z, double w)
{
    const double v[4] = {x0, y0, z, w};
    float f[4];
    int a;
    if (!g)
        return TN_ERR_INVALID_ARGUMENT;
    for (a = 0; a < 4; a++)
        if (!isfinite(v[a]) || fabs(v[a]) >= 2147483647.0)
            return TN_ERR_INVALID_ARGUMENT;
    for (a = 0; a < 4; a++) {
        double c = floor(v[a]);
        g->cell[a] = (int64_t)c;
        f[a] = (float)(v[a] - c);
    }
    g->x0 = f[0];
    g->y0 = f[1];
    g->z = f[2];
    g->w = f[3];
    return TN_OK;
}
