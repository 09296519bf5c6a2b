/* params.c - render parameters: the defaults (the one place that holds them), checked setters
 * and their getters. Needs no Embree (the marcher's tests and check-arm64 build it alone). */
#include <math.h>
#include <stdlib.h>

#include "fog/fog_internal.h"

tn_status tn_render_params_create(tn_render_params **out)
{
    tn_render_params *p;
    if (!out)
        return TN_ERR_INVALID_ARGUMENT;
    *out = NULL;
    p = calloc(1, sizeof *p); /* zeroed padding: parameter blocks compare with memcmp */
    if (!p)
        return TN_ERR_NOMEM;
    tn_render_params_default(p);
    *out = p;
    return TN_OK;
}

void tn_render_params_free(tn_render_params *p)
{
    free(p);
}

void tn_render_params_default(tn_render_params *p)
{
    static const float eye[3] = {7.0f, 9.2f, -6.0f}, at[3] = {0.0f, 4.0f, 0.0f};
    int i;
    if (!p)
        return;
    p->width = 1080;
    p->height = 720;
    for (i = 0; i < 3; i++) {
        p->eye[i] = eye[i];
        p->at[i] = at[i];
    }
    p->vfov = 60.0f;
    p->fog = 1;
    p->jitter = 1;
    p->fog_shadows = 0;
    p->step = 0.05f;
    p->noise = TN_NOISE_FBM;
    p->octaves = 4;
    p->density = 0.6f;
    p->key = tn_key_fixed;
    p->rounds = TN_ROUNDS_NOISE_DEFAULT;
    p->spp = 1;
    p->frame = 0;
    p->frames = 0;
    p->threads = 0;
    p->progress.fn = NULL;
    p->progress.ctx = NULL;
}

tn_status tn_render_set_size(tn_render_params *p, uint32_t width, uint32_t height)
{
    if (!p || width == 0 || height == 0)
        return TN_ERR_INVALID_ARGUMENT;
    if (width > TN_RENDER_MAX_SIDE || height > TN_RENDER_MAX_SIDE ||
        (uint64_t)width * height > TN_RENDER_MAX_PIXELS)
        return TN_ERR_OVERFLOW;
    p->width = width;
    p->height = height;
    return TN_OK;
}

void tn_render_get_size(const tn_render_params *p, uint32_t *width, uint32_t *height)
{
    if (width)
        *width = p ? p->width : 0;
    if (height)
        *height = p ? p->height : 0;
}

tn_status tn_render_set_camera(tn_render_params *p, const float eye[3], const float at[3],
                               float vfov_degrees)
{
    int i;
    float hx, hz;
    if (!p || !eye || !at || !(vfov_degrees >= 1.0f && vfov_degrees <= 170.0f))
        return TN_ERR_INVALID_ARGUMENT;
    for (i = 0; i < 3; i++)
        if (!isfinite(eye[i]) || !isfinite(at[i]) || fabsf(eye[i]) > TN_RENDER_COORD_MAX ||
            fabsf(at[i]) > TN_RENDER_COORD_MAX)
            return TN_ERR_INVALID_ARGUMENT;
    /* The floor is the ground: seen from below, it would be lit as from above. */
    if (!(eye[1] > TN_RENDER_FLOOR_Y))
        return TN_ERR_INVALID_ARGUMENT;
    /* The view must have a horizontal component: "up" is +y. */
    hx = at[0] - eye[0];
    hz = at[2] - eye[2];
    if (hx == 0.0f && hz == 0.0f)
        return TN_ERR_INVALID_ARGUMENT;
    for (i = 0; i < 3; i++) {
        p->eye[i] = eye[i];
        p->at[i] = at[i];
    }
    p->vfov = vfov_degrees;
    return TN_OK;
}

tn_status tn_render_set_fog(tn_render_params *p, int enabled, float step)
{
    if (!p || !(step >= TN_RENDER_STEP_MIN && step <= TN_RENDER_STEP_MAX))
        return TN_ERR_INVALID_ARGUMENT;
    p->fog = enabled != 0;
    p->step = step;
    return TN_OK;
}

tn_status tn_render_set_fog_noise(tn_render_params *p, tn_noise_kind kind, unsigned octaves)
{
    if (!p || (kind != TN_NOISE_GRADIENT && kind != TN_NOISE_FBM))
        return TN_ERR_INVALID_ARGUMENT;
    if (kind == TN_NOISE_FBM && (octaves < 1 || octaves > 16))
        return TN_ERR_INVALID_ARGUMENT;
    p->noise = kind;
    if (kind == TN_NOISE_FBM)
        p->octaves = octaves;
    return TN_OK;
}

tn_status tn_render_set_fog_density(tn_render_params *p, float density)
{
    if (!p || !(density > 0.0f && density <= 1000.0f))
        return TN_ERR_INVALID_ARGUMENT;
    p->density = density;
    return TN_OK;
}

tn_status tn_render_set_jitter(tn_render_params *p, int enabled)
{
    if (!p)
        return TN_ERR_INVALID_ARGUMENT;
    p->jitter = enabled != 0;
    return TN_OK;
}

tn_status tn_render_set_fog_shadows(tn_render_params *p, int enabled)
{
    if (!p)
        return TN_ERR_INVALID_ARGUMENT;
    p->fog_shadows = enabled != 0;
    return TN_OK;
}

tn_status tn_render_set_key(tn_render_params *p, const tn_key *key, unsigned rounds)
{
    if (!p || !key)
        return TN_ERR_INVALID_ARGUMENT;
    if (!tn__rounds_ok(rounds))
        return TN_ERR_ROUNDS;
    p->key = *key;
    p->rounds = rounds;
    return TN_OK;
}

tn_status tn_render_set_spp(tn_render_params *p, unsigned spp)
{
    if (!p || spp < 1 || spp > TN_RENDER_MAX_SPP)
        return TN_ERR_INVALID_ARGUMENT;
    p->spp = spp;
    return TN_OK;
}

tn_status tn_render_set_path(tn_render_params *p, uint32_t frame, uint32_t frames)
{
    if (!p || frame > TN_RENDER_MAX_FRAME || (frames != 0 && frame >= frames))
        return TN_ERR_INVALID_ARGUMENT;
    p->frame = frame;
    p->frames = frames;
    return TN_OK;
}

tn_status tn_render_set_threads(tn_render_params *p, unsigned threads)
{
    if (!p || threads > 256)
        return TN_ERR_INVALID_ARGUMENT;
    p->threads = threads;
    return TN_OK;
}

tn_status tn_render_set_progress(tn_render_params *p, const tn_progress *progress)
{
    if (!p)
        return TN_ERR_INVALID_ARGUMENT;
    p->progress.fn = progress ? progress->fn : NULL;
    p->progress.ctx = progress ? progress->ctx : NULL;
    return TN_OK;
}

/* ---- getters ------------------------------------------------------------------------------ */

void tn_render_get_camera(const tn_render_params *p, float eye[3], float at[3],
                          float *vfov_degrees)
{
    int i;
    for (i = 0; i < 3; i++) {
        if (eye)
            eye[i] = p ? p->eye[i] : 0.0f;
        if (at)
            at[i] = p ? p->at[i] : 0.0f;
    }
    if (vfov_degrees)
        *vfov_degrees = p ? p->vfov : 0.0f;
}

void tn_render_get_fog(const tn_render_params *p, int *enabled, float *step)
{
    if (enabled)
        *enabled = p ? p->fog : 0;
    if (step)
        *step = p ? p->step : 0.0f;
}

void tn_render_get_fog_noise(const tn_render_params *p, tn_noise_kind *kind, unsigned *octaves)
{
    if (kind)
        *kind = p ? p->noise : TN_NOISE_WHITE;
    if (octaves)
        *octaves = p ? p->octaves : 0;
}

float tn_render_get_fog_density(const tn_render_params *p)
{
    return p ? p->density : 0.0f;
}

int tn_render_get_jitter(const tn_render_params *p)
{
    return p ? p->jitter : 0;
}

int tn_render_get_fog_shadows(const tn_render_params *p)
{
    return p ? p->fog_shadows : 0;
}

void tn_render_get_key(const tn_render_params *p, tn_key *key, unsigned *rounds)
{
    int i;
    if (key)
        for (i = 0; i < 4; i++)
            key->k[i] = p ? p->key.k[i] : 0;
    if (rounds)
        *rounds = p ? p->rounds : 0;
}

unsigned tn_render_get_spp(const tn_render_params *p)
{
    return p ? p->spp : 0;
}

void tn_render_get_path(const tn_render_params *p, uint32_t *frame, uint32_t *frames)
{
    if (frame)
        *frame = p ? p->frame : 0;
    if (frames)
        *frames = p ? p->frames : 0;
}

unsigned tn_render_get_threads(const tn_render_params *p)
{
    return p ? p->threads : 0;
}

void tn__path_eye(const float eye[3], const float at[3], uint32_t frame, uint32_t frames,
                  float out[3])
{
    double a, c, s, dx, dz;
    if (frames == 0) {
        out[0] = eye[0];
        out[1] = eye[1];
        out[2] = eye[2];
        return;
    }
    /* Double precision and libm here only place the camera; no noise bit depends on them
     * beyond the eye position itself, which is then fixed for the frame. */
    a = 6.283185307179586 * (double)frame / (double)frames;
    c = cos(a);
    s = sin(a);
    dx = (double)eye[0] - at[0];
    dz = (double)eye[2] - at[2];
    out[0] = (float)(at[0] + c * dx - s * dz);
    out[1] = eye[1];
    out[2] = (float)(at[2] + s * dx + c * dz);
}

void tn_render_encode_srgb(float *rgb, size_t nfloats)
{
    size_t i;
    if (!rgb)
        return;
    for (i = 0; i < nfloats; i++) {
        float v = rgb[i];
        if (!(v > 0.0f))
            v = 0.0f; /* also NaN */
        else if (v > 1.0f)
            v = 1.0f;
        rgb[i] = v <= 0.0031308f ? 12.92f * v : 1.055f * powf(v, 1.0f / 2.4f) - 0.055f;
    }
}
