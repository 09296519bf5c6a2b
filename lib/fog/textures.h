/* textures.h - procedural textures of the scene and the keys they hash with. */
#ifndef TN_FOG_TEXTURES_H
#define TN_FOG_TEXTURES_H

#include "fog/scene.h"

/* The fog hashes with the parameters' key itself (it is the classic fBm, tn_core_fbm_eval, of that key); the textures and
 * the jitter each get a key derived from it, so that all are independent fields. */
enum { TN__KEY_RUST = 2, TN__KEY_TILES = 3, TN__KEY_JITTER = 4 };
tn_core_key tn__sub_key(const tn_key *key, tn_u32 purpose);

/* The baked rust field (about [-1, 1]) at point p of box face `face`, filtered bilinearly. */
float tn__rust_at(const struct tn_render_scene *s, int face, v3 p);

/* The rust field at face coordinates (u, v) of box face `face` (0 .. 4: +x, -x, +z, -z, top):
 * streaky (stretched along y) 3D fBm, baked once per texel. Inline, so that the bake's vector
 * variants compile the same operations. */
static inline float tn__rust_texel(int face, float u, float v, tn_core_key key, tn_u32 rounds,
                                   const tn_core_fbm *fbm)
{
    v3 p;
    switch (face) {
    case 0: p = v3_make(2.0f, v, u); break;
    case 1: p = v3_make(-2.0f, v, u); break;
    case 2: p = v3_make(u, v, 2.0f); break;
    case 3: p = v3_make(u, v, -2.0f); break;
    default: p = v3_make(u, 7.0f, v); break;
    }
    return tn_core_fbm_eval(p.x * 1.7f, p.y * 0.5f, p.z * 1.7f, 3u, key, rounds, *fbm);
}

/* The hash of the tile last shaded (per tracer: the same key and rounds throughout). */
typedef struct tn__tile_cache {
    int valid;
    tn_u32 cx, cz;
    tn_core_pair h;
} tn__tile_cache;

/* Floor tile albedo at (x, z), box-filtered over a footprint of that many world units. */
v3 tn__tile_albedo(tn_core_key key, tn_u32 rounds, float x, float z, float footprint,
                   tn__tile_cache *cache);

/* The tiles' filter pieces, shared with the packet kernels: the integral of the grout indicator
 * (grout on [0, g) of each unit period) from 0 to x, and the tiles' colours. */
#define TN__TILE 2.0f          /* tile size (world units) */
#define TN__GROUT 0.03f        /* grout fraction */
static const v3 TILE_GROUT = {0.16f, 0.15f, 0.14f};
static const v3 TILE_BASE = {0.50f, 0.42f, 0.34f};

#endif
