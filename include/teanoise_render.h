/*
 * teanoise_render.h - the fog renderer of teanoise, a library of its own: libteanoise_render
 * (pkg-config teanoise_render, CMake teanoise::render), which links libteanoise and Embree 3.
 * It is built only where Embree is found (make WITH_EMBREE=0 leaves it out); a program that uses
 * only streams and noise links libteanoise alone, without Embree.
 *
 * The paper's scene (Sebald, after the OptiX SDK tutorial), ray traced on CPUs with Embree 3: a
 * tiled floor, a reflective rusty box, a glass crystal, a point light with shadows and a
 * procedural sky. Fog fills the floor's extent from y = 0 to 2; its density is 2D TEA gradient
 * noise or fBm in XZ (teanoise 0.1's, which teanoise_core.h keeps as tn_core_fbm_eval(), so
 * frames stay as they were; not tn_fbm2()) times a linear falloff in y, ray marched
 * (emission-absorption) with a given step. Output is linear RGB; the same parameters give the
 * same bits for any thread count and any vector variant (tn_isa_select() picks the variant of
 * both libraries). docs/RENDER.md has the details; man teanoise_render is the manual.
 *
 * Thread safety: parameter blocks and scenes are used by one thread at a time.
 */
#ifndef TEANOISE_RENDER_H
#define TEANOISE_RENDER_H

#include <stddef.h>
#include <stdint.h>

#include "teanoise.h"

/* As in teanoise.h (whichever header comes first defines it). */
#ifndef TN_API
#if defined(__GNUC__) || defined(__clang__)
#define TN_API __attribute__((visibility("default")))
#else
#define TN_API
#endif
#endif

#ifdef __cplusplus
extern "C" {
#endif

#define TN_RENDER_MAX_SIDE 16384u       /* pixels per side */
#define TN_RENDER_MAX_PIXELS 67108864u  /* width * height, 2^26 */
#define TN_RENDER_MAX_SPP 256u
#define TN_RENDER_MAX_FRAME 16777215u  /* the last frame index: jitter counters hold 24 bits */
#define TN_RENDER_STEP_MIN 1e-4f        /* fog step limits, world units */
#define TN_RENDER_STEP_MAX 100.0f
#define TN_RENDER_COORD_MAX 1e6f        /* |eye|, |at| per coordinate, world units */
#define TN_RENDER_FLOOR_Y 0.01f         /* the floor's height: the eye must be above it */

typedef struct tn_render_params tn_render_params; /* what to render (opaque) */
typedef struct tn_render_scene tn_render_scene;   /* the built scene (opaque) */

/* Parameters, created with the defaults, which tn_render_params_default() also restores. The
 * defaults live there alone; read them back with the getters below (teagen render and its help
 * text do): 1080x720, the paper's camera (eye (7, 9.2, -6), at (0, 4, 0), 60 degrees vertical),
 * fog on with fBm of 4 octaves, step 0.05, density 0.6, jitter on, fog-free shadow rays, key
 * TN_KEY_FIXED, 4 rounds, 1 sample per pixel, no camera path, every core, no progress. */
TN_API tn_status tn_render_params_create(tn_render_params **out);
TN_API void tn_render_params_free(tn_render_params *p);
TN_API void tn_render_params_default(tn_render_params *p);

/* Setters check their values and leave p unchanged when they fail. Each has a getter, which
 * stores through the pointers that are not NULL (zeros for a NULL p). Sizes
 * 1..TN_RENDER_MAX_SIDE per side and at most TN_RENDER_MAX_PIXELS (TN_ERR_INVALID_ARGUMENT for
 * 0, TN_ERR_OVERFLOW beyond). */
TN_API tn_status tn_render_set_size(tn_render_params *p, uint32_t width, uint32_t height);
TN_API void tn_render_get_size(const tn_render_params *p, uint32_t *width, uint32_t *height);
/* Finite eye and target, each coordinate within +-TN_RENDER_COORD_MAX, not equal and not
 * straight above one another; vfov in [1, 170]. */
TN_API tn_status tn_render_set_camera(tn_render_params *p, const float eye[3], const float at[3],
                                      float vfov_degrees);
TN_API void tn_render_get_camera(const tn_render_params *p, float eye[3], float at[3],
                                 float *vfov_degrees);
/* Fog on or off; step in [TN_RENDER_STEP_MIN, TN_RENDER_STEP_MAX] world units (checked either
 * way). */
TN_API tn_status tn_render_set_fog(tn_render_params *p, int enabled, float step);
TN_API void tn_render_get_fog(const tn_render_params *p, int *enabled, float *step);
/* TN_NOISE_GRADIENT or TN_NOISE_FBM with 1..16 octaves (ignored for gradient, which keeps the
 * octaves set before: the getter returns them). */
TN_API tn_status tn_render_set_fog_noise(tn_render_params *p, tn_noise_kind kind, unsigned octaves);
TN_API void tn_render_get_fog_noise(const tn_render_params *p, tn_noise_kind *kind,
                                    unsigned *octaves);
/* Extinction per world unit where the noise density is 1, in (0, 1000]. */
TN_API tn_status tn_render_set_fog_density(tn_render_params *p, float density);
TN_API float tn_render_get_fog_density(const tn_render_params *p);
/* Jittered march start per pixel (from TEA) instead of mid-step samples. */
TN_API tn_status tn_render_set_jitter(tn_render_params *p, int enabled);
TN_API int tn_render_get_jitter(const tn_render_params *p);
/* Let shadow rays through the fog attenuate the light (the paper's shadows ignore the fog). */
TN_API tn_status tn_render_set_fog_shadows(tn_render_params *p, int enabled);
TN_API int tn_render_get_fog_shadows(const tn_render_params *p);
/* Key and TEA rounds (1..64) of every hash: fog, textures and jitter. */
TN_API tn_status tn_render_set_key(tn_render_params *p, const tn_key *key, unsigned rounds);
TN_API void tn_render_get_key(const tn_render_params *p, tn_key *key, unsigned *rounds);
/* Samples per pixel, 1..TN_RENDER_MAX_SPP; beyond 1 they are TEA-jittered in the pixel. */
TN_API tn_status tn_render_set_spp(tn_render_params *p, unsigned spp);
TN_API unsigned tn_render_get_spp(const tn_render_params *p);
/* A moving camera: frame `frame` of `frames` orbits the eye about the vertical axis through the
 * target, a full turn over `frames` (0 = the camera as set); the frame also picks the jitter.
 * frame is at most TN_RENDER_MAX_FRAME, and below frames unless frames is 0. */
TN_API tn_status tn_render_set_path(tn_render_params *p, uint32_t frame, uint32_t frames);
TN_API void tn_render_get_path(const tn_render_params *p, uint32_t *frame, uint32_t *frames);
/* Threads, 0 (every core) .. 256. */
TN_API tn_status tn_render_set_threads(tn_render_params *p, unsigned threads);
TN_API unsigned tn_render_get_threads(const tn_render_params *p);
/* Report the progress of each tn_render_frame() in pixels (done of width * height) as its
 * tiles finish; the callback and its context are copied. NULL (the default) reports nothing. */
TN_API tn_status tn_render_set_progress(tn_render_params *p, const tn_progress *progress);

/* Build the scene (Embree device, geometry, textures from the parameters' key and rounds).
 * TN_ERR_EMBREE when Embree fails. */
TN_API tn_status tn_render_scene_create(tn_render_scene **out, const tn_render_params *p);
TN_API void tn_render_scene_free(tn_render_scene *s);

typedef struct tn_render_stats {
    uint64_t rays;      /* Embree queries: camera, reflected, refracted and shadow rays */
    uint64_t fog_steps; /* fog samples marched */
} tn_render_stats;

/* Render into rgb: width * height pixels, row 0 at the top, 3 linear floats each; nfloats is
 * the buffer's length and must be at least width * height * 3. stats may be NULL. A scene is
 * used by one call at a time (a key or rounds unlike the scene's rebuild its textures). */
TN_API tn_status tn_render_frame(tn_render_scene *s, const tn_render_params *p, float *rgb,
                                 size_t nfloats, tn_render_stats *stats);

/* Clamp linear values to [0, 1] and apply the sRGB transfer curve, in place (for PNG). */
TN_API void tn_render_encode_srgb(float *rgb, size_t nfloats);

#ifdef __cplusplus
}
#endif

#endif /* TEANOISE_RENDER_H */
