/* scene.h - the Embree scene, its textures and the small vector maths of the tracer. */
#ifndef TN_FOG_SCENE_H
#define TN_FOG_SCENE_H

#include <embree3/rtcore.h>
#include <math.h>
#include <pthread.h>

#include "fog/fog_internal.h"

/* Objects; their geometry IDs in the full scene are these values. */
enum { OBJ_FLOOR = 0, OBJ_BOX = 1, OBJ_GLASS = 2, OBJ_COUNT = 3 };

/* Box faces (two triangles each, primID / 2): +x, -x, +z, -z, +y, -y. */
enum { BOX_FACES = 6, RUST_FACES = 5 /* the bottom one lies under the floor */ };
#define GLASS_SIDES 6
#define GLASS_PRIMS (2 * GLASS_SIDES + 2 * (GLASS_SIDES - 2))

/* A baked texture of one box face: the rust field at texel centres. */
typedef struct tn__tex {
    float *v;
    int w, h;
    float u0, v0; /* face coordinates of the texture's corner */
} tn__tex;

struct tn_render_scene {
    RTCDevice dev;
    RTCScene all;    /* everything: camera, reflected and refracted rays */
    RTCScene opaque; /* floor and box: shadow rays */
    RTCScene glass;  /* the crystal alone: its softer shadow */
    float glass_n[GLASS_PRIMS][3]; /* outward face normals by primID */
    float glass_lo[3], glass_hi[3]; /* its bounds, to skip needless shadow queries */
    tn__tex rust[RUST_FACES];
    tn_key tex_key;
    unsigned tex_rounds;
    int tex_res; /* texels per world unit */
    tn__fog_lut lut; /* the fog's lattice table, rebuilt when the fog's key changes */
    pthread_mutex_t err_lock;
    int err_lock_ok;
    enum RTCError err; /* first error the Embree callback reported */
};

/* Build the Embree part of a scene (s zeroed apart from the error lock). */
tn_status tn__scene_build(struct tn_render_scene *s);
void tn__scene_release(struct tn_render_scene *s);
/* TN_OK, or TN_ERR_EMBREE when Embree has reported an error since the scene was made. */
tn_status tn__scene_status(struct tn_render_scene *s);

/* Texels per world unit of the rust for images of this height (8..60). */
int tn__rust_res(uint32_t height);
/* Bake the box's rust field for a key, rounds and resolution (threads as in tn__parallel). */
tn_status tn__rust_bake(struct tn_render_scene *s, const tn_key *key, unsigned rounds, int res,
                        unsigned threads);
void tn__rust_free(struct tn_render_scene *s);

/* ---- vectors ------------------------------------------------------------------------------ */

typedef struct v3 {
    float x, y, z;
} v3;

static inline v3 v3_make(float x, float y, float z)
{
    v3 r;
    r.x = x;
    r.y = y;
    r.z = z;
    return r;
}
static inline v3 v3_add(v3 a, v3 b) { return v3_make(a.x + b.x, a.y + b.y, a.z + b.z); }
static inline v3 v3_sub(v3 a, v3 b) { return v3_make(a.x - b.x, a.y - b.y, a.z - b.z); }
static inline v3 v3_mul(v3 a, v3 b) { return v3_make(a.x * b.x, a.y * b.y, a.z * b.z); }
static inline v3 v3_scale(v3 a, float s) { return v3_make(a.x * s, a.y * s, a.z * s); }
static inline float v3_dot(v3 a, v3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static inline v3 v3_cross(v3 a, v3 b)
{
    return v3_make(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
static inline v3 v3_norm(v3 a)
{
    float l = sqrtf(v3_dot(a, a));
    return l > 0.0f ? v3_scale(a, 1.0f / l) : a;
}
static inline v3 v3_lerp(v3 a, v3 b, float t) { return v3_add(a, v3_scale(v3_sub(b, a), t)); }
/* a + b * s */
static inline v3 v3_madd(v3 a, v3 b, float s) { return v3_add(a, v3_scale(b, s)); }

/* ---- Embree packets ---------------------------------------------------------------------- */

/* Lane i of a packet: the ray o + t d for t in [0, tfar], time 0, every mask bit, id i. */
static inline void tn__ray16_lane(struct RTCRay16 *r, unsigned i, v3 o, v3 d, float tfar)
{
    r->org_x[i] = o.x;
    r->org_y[i] = o.y;
    r->org_z[i] = o.z;
    r->dir_x[i] = d.x;
    r->dir_y[i] = d.y;
    r->dir_z[i] = d.z;
    r->tnear[i] = 0.0f;
    r->tfar[i] = tfar;
    r->time[i] = 0.0f;
    r->mask[i] = 0xFFFFFFFFu;
    r->id[i] = i;
    r->flags[i] = 0;
}

/* Lane i of an intersection packet: the ray o + t d, t >= 0, and no hit yet. */
static inline void tn__rayhit16_lane(struct RTCRayHit16 *r, unsigned i, v3 o, v3 d)
{
    tn__ray16_lane(&r->ray, i, o, d, INFINITY);
    r->hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    r->hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
}

static inline float clampf(float x, float lo, float hi) { return x < lo ? lo : x > hi ? hi : x; }
static inline float smoothstepf(float a, float b, float x)
{
    float t = clampf((x - a) * (1.0f / (b - a)), 0.0f, 1.0f); /* constants fold: no division */
    return t * t * (3.0f - 2.0f * t);
}

#endif
