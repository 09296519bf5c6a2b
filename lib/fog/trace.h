/* trace.h - the Whitted-style tracer: one camera sample through fog, mirrors and glass. */
#ifndef TN_FOG_TRACE_H
#define TN_FOG_TRACE_H

#include "fog/scene.h"
#include "fog/textures.h"

/* The scene's light and colours (shared by the ray-by-ray shading and the packet kernels). */
static const v3 LIGHT_POS = {-5.0f, 60.0f, -16.0f};
static const v3 LIGHT_COL = {1.05f, 1.0f, 0.92f};
static const v3 AMBIENT = {0.17f, 0.19f, 0.23f};
static const v3 FOG_COL = {0.80f, 0.82f, 0.86f};
#define TN__CUTOFF (1.0f / 256.0f) /* contributions below this weight are not traced */
#define TN__EPS 1e-3f              /* origin offset off surfaces */
/* The box's outward face normals by face (primID / 2). */
static const float TN__BOX_N[BOX_FACES][3] = {{1, 0, 0},  {-1, 0, 0}, {0, 0, 1},
                                              {0, 0, -1}, {0, 1, 0},  {0, -1, 0}};
static const v3 RUST_DARK = {0.17f, 0.06f, 0.025f}, RUST_BRIGHT = {0.52f, 0.23f, 0.07f};
static const v3 STEEL = {0.56f, 0.57f, 0.58f}; /* normal-incidence reflectance of the metal */

/* The light's transmission at a camera ray's hit (p, n), found by a packet of shadow rays. */
typedef struct tn__prelit {
    int valid;
    v3 p, n, vis;
} tn__prelit;

/* Per-tile state: the scene, the fog, and counters that the frame sums in tile order. */
typedef struct tn__tracer {
    const struct tn_render_scene *sc;
    tn__fog fog;
    int fog_on, fog_shadows;
    float step, inv_step;
    float pix_angle;   /* radians per pixel, for texture filtering */
    tn_core_key tile_key;
    tn_u32 rounds;
    struct RTCIntersectContext ictx;
    uint64_t rays, steps;
    const tn__prelit *pre; /* while shading a camera ray's hit */
    tn__tile_cache tiles;
    v3 sun; /* unit vector to the light, for the sky's glow (tn__tracer_prepare) */
    const struct tn__shade_ops *shade; /* the variant's packet kernels; NULL: ray by ray */
    struct tn__wave *wave; /* the ray trees' pool (tn__trace16), made when first needed */
} tn__tracer;

/* The camera of a frame: position, orthonormal basis, the image plane's half extents, and what
 * places a sample in its pixel and its fog samples in their steps. */
typedef struct tn__camera {
    v3 eye, fwd, right, up;
    float half_w, half_h;
    uint32_t width, height, spp, frame;
    tn_core_key jkey; /* the jitter's key */
    tn_u32 rounds;
} tn__camera;

/* The rusty mirror's two halves (trace.c's box_front and box_back) for 16 camera rays that hit
 * the box, side by side: what the front half leaves for the back half, per lane. */
typedef struct tn__box_lanes {
    float c[3][16];    /* the rust's lit colour */
    float fres[3][16]; /* the metal's Fresnel reflectance */
    float r[3][16];    /* the reflected direction */
    float l[3][16];    /* the unit vector to the light */
    float o[3][16];    /* the reflected ray's origin */
    float rust[16], w[16]; /* w: the reflected ray's weight */
    unsigned done;  /* lanes whose colour is c (all rust) */
    unsigned trace; /* lanes whose reflection is traced */
    unsigned lit;   /* lanes whose light is not black */
} tn__box_lanes;

/* One variant's packet kernels (lib/fog/kern/shade_k.c), each equal lane by lane, bit for bit,
 * to the ray-by-ray path (the scalar variant, which has none). */
typedef struct tn__shade_ops {
    tn__isa isa;
    /* tn__camera_ray for the 4 x 4 pixels from (bx, by), sample k, as a packet (origins the
     * eye, tnear 0, tfar infinity, no hit; lane i is pixel (bx + i % 4, by + i / 4)). */
    void (*camera16)(const tn__camera *c, uint32_t bx, uint32_t by, uint32_t k, int need_jit,
                     float jit[16], v3 dirs[16], struct RTCRayHit16 *rh);
    /* Rays o[i] + t d[i] that hit the floor at th[i] after a path of dist[i], with weight w[i]
     * and the fog's transmittance tr[i] (1 without fog): shade_ray's fog blend of shade_floor,
     * for the lanes of cand whose light the packet query found (pre) and whose hit is not
     * huge; returns those lanes, whose colour goes to out_r/g/b (other lanes untouched). */
    unsigned (*floor_lanes)(const tn__tracer *t, const float *ox, const float *oy,
                            const float *oz, const float *dx, const float *dy, const float *dz,
                            const float *th, const float *dist, const float *w, unsigned cand,
                            const tn__prelit pre[16], const float *tr, float *out_r,
                            float *out_g, float *out_b);
    /* shade_ray of rays in directions d[i] that miss (the sky, then the fog's blend with
     * transmittance tr[i] and weight w[i]), for the lanes of mask (other lanes untouched). */
    void (*sky_lanes)(const tn__tracer *t, const float *dx, const float *dy, const float *dz,
                      const float *tr, const float *w, unsigned mask, float *out_r,
                      float *out_g, float *out_b);
    /* box_front at depth 0 of camera rays from eye in directions d[i] that hit box primitive
     * prim[i] at th[i], with weight w[i], for the lanes of cand whose light the packet query
     * (pre) found or that face away from it: returns those lanes, whose halves go to b (the
     * masks hold only returned lanes). Not for shadow rays that march the fog. */
    unsigned (*box_front_lanes)(const tn__tracer *t, v3 eye, const float *dx, const float *dy,
                                const float *dz, const float *th, const unsigned *prim,
                                const float *w, unsigned cand, const tn__prelit pre[16],
                                tn__box_lanes *b);
    /* box_back at depth 0 with the reflections' radiance refl_r/g/b[i] (used where traced),
     * then shade_ray's fog blend with transmittance tr[i], for the lanes of mask (others of
     * out untouched). */
    void (*box_back_lanes)(const tn__box_lanes *b, unsigned mask, const float *refl_r,
                           const float *refl_g, const float *refl_b, const float *tr,
                           float *out_r, float *out_g, float *out_b);
    /* tn__tile_albedo at 16 points with |x|, |z| < 2^20 (channels in r, g, b). */
    void (*tile_albedo16)(tn_core_key key, tn_u32 rounds, const float *x, const float *z,
                          const float *footprint, float *r, float *g, float *b);
    /* w texels of a rust row: tn__rust_texel(face, u0 + (i + 0.5) / res, v, ...), i < w. */
    void (*rust_row)(float *out, int w, int face, float u0, float v, float res, tn_core_key key,
                     tn_u32 rounds, const tn_core_fbm *fbm);
} tn__shade_ops;

extern const tn__shade_ops tn__shade_ops_baseline, tn__shade_ops_avx2, tn__shade_ops_avx512,
    tn__shade_ops_neon;

/* A variant's kernels: NULL for scalar, and for variants not built in or that this CPU cannot
 * run. */
const tn__shade_ops *tn__shade_ops_for(tn__isa isa);

/* What a tracer made for itself (a copy of one without: wave NULL); t stays usable. */
void tn__tracer_release(tn__tracer *t);
/* t uses from's pool of ray trees (made now if from has none; none if that fails), so that
 * the tracers of one thread's tiles share one: release from, not t. */
void tn__tracer_lend(tn__tracer *t, tn__tracer *from);

/* Values every tracer of a frame shares, computed once: call after setting the fields above. */
void tn__tracer_prepare(tn__tracer *t);

/* What a frame's tiles share, for s and p: the camera, and a tracer to copy per tile, with the
 * active variant's kernels; its fog's kernel arguments go to *kern (f.kern points there).
 * Rebakes the rust and rebuilds the fog's tables when p's key or size asks for it. */
tn_status tn__frame_setup(struct tn_render_scene *s, const struct tn_render_params *p,
                          tn__camera *cam, tn__tracer *proto, struct tn__fog_kern *kern);

/* The Embree work of a frame alone, for the benchmark: the camera rays of p and the shadow rays
 * of their hits, in the frame's packets, tiles and threads, with no shading (fog or not);
 * stats->rays counts them. single: the same rays, each its own Embree query (rtcIntersect1,
 * rtcOccluded1) instead of the frame's packets of 16. */
tn_status tn__render_probe(struct tn_render_scene *s, const struct tn_render_params *p, int single,
                           tn_render_stats *stats);

/* tn__render_probe's single-ray twin of tn__prelight16 for a camera packet: each valid lane's
 * camera ray, and the shadow ray of a hit facing the light, one query each. */
void tn__probe1_16(tn__tracer *t, v3 eye, const v3 dirs[16], const int *valid);

/* Camera sample k of pixel (x, y): the fog jitter in [0, 1) (0.5 unless need_jit) and the
 * unit direction; the reference the packet set-up (camera16) equals. */
void tn__camera_ray(const tn__camera *c, uint32_t x, uint32_t y, uint32_t k, int need_jit,
                    float *jit, v3 *dir);

/* The packet of camera rays of the 4 x 4 pixels from (bx, by), sample k: by the variant's
 * kernel, or (ops NULL) lane by lane with tn__camera_ray. */
void tn__camera16(const tn__shade_ops *ops, const tn__camera *c, uint32_t bx, uint32_t by,
                  uint32_t k, int need_jit, float jit[16], v3 dirs[16], struct RTCRayHit16 *rh);

/* tn__tile_albedo at 16 points with |x|, |z| < 2^20: by the variant's kernel, or (ops NULL)
 * point by point. */
void tn__tile_albedo16(const tn__shade_ops *ops, tn_core_key key, tn_u32 rounds, const float *x,
                       const float *z, const float *footprint, float *r, float *g, float *b);

/* Radiance (linear RGB) arriving at o from direction d (unit length) along a camera ray whose
 * nearest hit a packet query found (geom RTC_INVALID_GEOMETRY_ID: none; th its distance); jit
 * in [0, 1) places the fog samples in their steps; pre (may be NULL) is the light at the hit;
 * tau (may be NULL) the fog's optical depth up to it, from tn__fog16. */
v3 tn__trace_hit(tn__tracer *t, v3 o, v3 d, float jit, unsigned geom, unsigned prim, float th,
                 const tn__prelit *pre, const float *tau);

/* tn__trace_hit for the camera rays of a packet's lanes (bit i: lane i), bit for bit, with the
 * rays of all their trees (the crystal's, the mirror's, their shadow rays) traced 16 at a time,
 * level by level, instead of one by one; out[i] for those lanes. tau: as for tn__trace_hit
 * (NULL: no fog), per lane. */
void tn__trace16(tn__tracer *t, v3 eye, const v3 dirs[16], const float jit[16],
                 const struct RTCRayHit16 *rh, unsigned lanes, const tn__prelit pre[16],
                 const float *tau, v3 out[16]);

/* tn__trace16 for many packets together: the lanes' rays join the trees gathered since the last
 * tn__trace_flush, which shades them all at once (lane i's radiance to out[slot[i]]). Returns
 * the lanes taken: none when t has no pool or it holds too many (then tn__trace16 them). */
unsigned tn__trace_defer(tn__tracer *t, v3 eye, const v3 dirs[16], const float jit[16],
                         const struct RTCRayHit16 *rh, unsigned lanes, const tn__prelit pre[16],
                         const float *tau, const unsigned slot[16]);
void tn__trace_flush(tn__tracer *t, v3 *out);

/* The fog's optical depth along a packet of 16 camera rays (0 for invalid lanes), marched
 * together: tau[i] is what tn__trace_hit would find, for its tau argument. The rays are the
 * packet's (Embree leaves their origins and directions as they were). */
void tn__fog16(tn__tracer *t, v3 eye, const struct RTCRayHit16 *rh, const int *valid,
               const float jit[16], float tau[16]);

/* The camera rays of a packet that hit the floor (with the light's occlusion in pre), shaded
 * 16 at a time by the variant's kernel: (out_r, out_g, out_b)[i] is what tn__trace_hit gives
 * for lane i, bit for bit, for the lanes of the returned mask (bit i: lane i; none for the
 * scalar variant); tau as for tn__fog16 (unused without fog). */
unsigned tn__floor16(tn__tracer *t, v3 eye, const struct RTCRayHit16 *rh, const int *valid,
                     const tn__prelit pre[16], const float *tau, float *out_r, float *out_g,
                     float *out_b);

/* The camera rays of a packet that hit the box: out[i] is what tn__trace_hit gives for lane i,
 * bit for bit, for the lanes of the returned mask; the reflected rays' fog is marched for all
 * of them together (tn__fog_rays16), and those that hit the floor or miss are shaded by the
 * variant's kernels. */
unsigned tn__box16(tn__tracer *t, v3 eye, const struct RTCRayHit16 *rh, const int *valid,
                   const float *jit, const tn__prelit pre[16], const float *tau, v3 out[16]);

/* The scalar halves that box_front_lanes and box_back_lanes equal, for one camera ray's box hit
 * p (primitive prim, direction d, weight w, light pre as for tn__trace_hit): whether its
 * reflection is traced, its origin, direction and weight, and the colour with the reflection's
 * radiance refl, blended with the fog's transmittance tr. For the tests. */
typedef struct tn__box_lane_out {
    int trace;
    v3 o, r, c;
    float w;
} tn__box_lane_out;
void tn__box_lane(tn__tracer *t, v3 p, v3 d, unsigned prim, float w, const tn__prelit *pre,
                  v3 refl, float tr, tn__box_lane_out *out);

/* The camera rays of a packet that miss: (out_r, out_g, out_b)[i] is what tn__trace_hit gives
 * for lane i, bit for bit, for the lanes of the returned mask (none for the scalar variant);
 * tau as for tn__floor16. */
unsigned tn__sky16(tn__tracer *t, const struct RTCRayHit16 *rh, const int *valid,
                   const float *tau, float *out_r, float *out_g, float *out_b);

/* The occlusion of the light at the hits of a packet of 16 camera rays (valid lanes with a hit
 * that faces the light), by two packet queries: the box, then the crystal. */
void tn__prelight16(tn__tracer *t, v3 eye, const v3 dirs[16], const struct RTCRayHit16 *rh,
                    const int *valid, tn__prelit pre[16]);

#endif
