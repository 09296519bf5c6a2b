/* textures.c - the box's rusty metal (3D TEA fBm, baked per face) and the floor's tiles.
 *
 * The rust field is 3D fBm of the library's gradient noise, evaluated once per texel on each
 * visible box face when the scene is made (up to 60 texels per unit, about 460 000 in all, fewer
 * for small images) and filtered bilinearly when shading: evaluating it per hit would cost more
 * than the camera ray itself. */
#include <stdlib.h>

#include "fog/scene.h"
#include "fog/textures.h"
#include "fog/trace.h"

#define RUST_OCTAVES 5

/* Face coordinates (u, v) of a point on box face f (tn__rust_texel maps them back). */
static void face_uv(int f, v3 p, float *u, float *v)
{
    switch (f) {
    case 0: case 1: *u = p.z; *v = p.y; break;
    case 2: case 3: *u = p.x; *v = p.y; break;
    default: *u = p.x; *v = p.z; break;
    }
}

typedef struct bake_job {
    struct tn_render_scene *s;
    float res;
    tn_core_key key;
    tn_u32 rounds;
    tn_core_fbm fbm;
    const tn__shade_ops *ops;
} bake_job;

/* One texel row of a face, by the active variant's kernel (compiled for its instruction set,
 * floorf is then one instruction) or here. */
static void bake_row(void *ctx, size_t task)
{
    const bake_job *j = ctx;
    int f = 0, i;
    size_t row = task;
    tn__tex *t;
    float v;
    while (row >= (size_t)j->s->rust[f].h) {
        row -= (size_t)j->s->rust[f].h;
        f++;
    }
    t = &j->s->rust[f];
    v = t->v0 + ((float)row + 0.5f) / j->res;
    if (j->ops) {
        j->ops->rust_row(t->v + row * (size_t)t->w, t->w, f, t->u0, v, j->res, j->key, j->rounds,
                         &j->fbm);
        return;
    }
    for (i = 0; i < t->w; i++)
        t->v[row * (size_t)t->w + (size_t)i] =
            tn__rust_texel(f, t->u0 + ((float)i + 0.5f) / j->res, v, j->key, j->rounds, &j->fbm);
}

tn_core_key tn__sub_key(const tn_key *key, tn_u32 purpose)
{
    return tn_core_generate_key(tn__ckey(key), purpose, 0x666f6731u /* "fog1" */);
}

int tn__rust_res(uint32_t height)
{
    int r = (int)(height / 12u);
    return r < 8 ? 8 : r > 60 ? 60 : r;
}

tn_status tn__rust_bake(struct tn_render_scene *s, const tn_key *key, unsigned rounds, int res,
                        unsigned threads)
{
    bake_job j;
    tn_noise_params np;
    size_t rows = 0;
    int f;
    tn__rust_free(s);
    for (f = 0; f < RUST_FACES; f++) {
        tn__tex *t = &s->rust[f];
        int side = f < 4;
        t->w = 4 * res;
        t->h = (side ? 7 : 4) * res;
        t->u0 = -2.0f;
        t->v0 = side ? 0.0f : -2.0f;
        t->v = malloc(sizeof(float) * (size_t)t->w * (size_t)t->h);
        if (!t->v) {
            tn__rust_free(s);
            return TN_ERR_NOMEM;
        }
        rows += (size_t)t->h;
    }
    tn_noise_params_default(&np);
    np.octaves = RUST_OCTAVES;
    j.s = s;
    j.ops = tn__shade_ops_for(tn__fog_isa());
    j.res = (float)res;
    j.key = tn__sub_key(key, TN__KEY_RUST);
    j.rounds = rounds;
    j.fbm = tn_core_fbm_make(RUST_OCTAVES, np.lacunarity, np.gain, 0u);
    tn__parallel(threads, rows, bake_row, &j);
    s->tex_key = *key;
    s->tex_rounds = rounds;
    s->tex_res = res;
    return TN_OK;
}

void tn__rust_free(struct tn_render_scene *s)
{
    int f;
    for (f = 0; f < RUST_FACES; f++) {
        free(s->rust[f].v);
        s->rust[f].v = NULL;
    }
}

float tn__rust_at(const struct tn_render_scene *s, int face, v3 p)
{
    const tn__tex *t;
    float u, v, fi, fj, a, b;
    int i0, j0, i1, j1;
    if (face >= RUST_FACES)
        return 1.0f; /* the hidden bottom: plain rust */
    t = &s->rust[face];
    face_uv(face, p, &u, &v);
    fi = clampf((u - t->u0) * (float)s->tex_res - 0.5f, 0.0f, (float)(t->w - 1));
    fj = clampf((v - t->v0) * (float)s->tex_res - 0.5f, 0.0f, (float)(t->h - 1));
    i0 = (int)fi;
    j0 = (int)fj;
    i1 = i0 + 1 < t->w ? i0 + 1 : i0;
    j1 = j0 + 1 < t->h ? j0 + 1 : j0;
    a = fi - (float)i0;
    b = fj - (float)j0;
    {
        const float *r0 = t->v + (size_t)j0 * (size_t)t->w, *r1 = t->v + (size_t)j1 * (size_t)t->w;
        float top = r0[i0] + a * (r0[i1] - r0[i0]);
        float bot = r1[i0] + a * (r1[i1] - r1[i0]);
        return top + b * (bot - top);
    }
}

/* Integral of the grout indicator (grout on [0, g) of each unit period) from 0 to x. */
static float grout_integral(float x, float g)
{
    float fl = floorf(x), fr = x - fl;
    return fl * g + (fr < g ? fr : g);
}

/* Fraction of [x - w/2, x + w/2] covered by grout: a box-filtered pulse train, so distant tiles
 * fade to their average instead of aliasing. */
static float grout_cover(float x, float w, float inv_w, float g)
{
    if (w < 1e-4f)
        return x - floorf(x) < g ? 1.0f : 0.0f;
    return (grout_integral(x + 0.5f * w, g) - grout_integral(x - 0.5f * w, g)) * inv_w;
}

v3 tn__tile_albedo(tn_core_key key, tn_u32 rounds, float x, float z, float footprint,
                   tn__tile_cache *cache)
{
    const float tile = TN__TILE, g = TN__GROUT;
    const v3 grout = TILE_GROUT, base = TILE_BASE;
    float tx = x / tile + 0.5f * g, tz = z / tile + 0.5f * g, w = footprint / tile;
    float inv_w = w > 0.0f ? 1.0f / w : 0.0f;
    float cx = grout_cover(tx, w, inv_w, g), cz = grout_cover(tz, w, inv_w, g);
    float cover = 1.0f - (1.0f - cx) * (1.0f - cz);
    float fade = smoothstepf(0.25f, 1.0f, w); /* per-tile variation averages out far away */
    tn_u32 ix = tn_core_cell(floorf(tx)), iz = tn_core_cell(floorf(tz));
    tn_core_pair h;
    if (!cache->valid || cache->cx != ix || cache->cz != iz) {
        /* neighbouring pixels mostly see the same tile: hash it once */
        cache->h = tn_core_tea(ix, iz, key, rounds);
        cache->cx = ix;
        cache->cz = iz;
        cache->valid = 1;
    }
    h = cache->h;
    float bright = 0.78f + 0.4f * tn_core_u32_to_f32(h.x);
    float warm = 0.08f * (tn_core_u32_to_f32(h.y) - 0.5f);
    v3 tilec = v3_make(base.x * bright * (1.0f + warm), base.y * bright,
                       base.z * bright * (1.0f - warm));
    tilec = v3_lerp(tilec, v3_scale(base, 0.98f), fade);
    return v3_lerp(tilec, grout, cover);
}

void tn__tile_albedo16(const tn__shade_ops *ops, tn_core_key key, tn_u32 rounds, const float *x,
                       const float *z, const float *footprint, float *r, float *g, float *b)
{
    unsigned i;
    if (ops) {
        ops->tile_albedo16(key, rounds, x, z, footprint, r, g, b);
        return;
    }
    for (i = 0; i < 16; i++) {
        tn__tile_cache none;
        v3 c;
        none.valid = 0;
        c = tn__tile_albedo(key, rounds, x[i], z[i], footprint[i], &none);
        r[i] = c.x;
        g[i] = c.y;
        b[i] = c.z;
    }
}
