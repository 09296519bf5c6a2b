/* render.c - the public renderer: scene lifetime and frames cut into tiles over threads.
 *
 * A pixel's result depends only on the parameters and its own index (its samples' positions
 * and fog jitter come from TEA of the pixel index), and the statistics are summed in tile
 * order, so nothing depends on how many threads ran or which tile each one took. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fog/fog_kern.h"
#include "fog/textures.h"
#include "fog/trace.h"

#define TILE 16

tn_status tn_render_scene_create(tn_render_scene **out, const tn_render_params *p)
{
    tn_render_scene *s;
    tn_status st;
    if (!out)
        return TN_ERR_INVALID_ARGUMENT;
    *out = NULL;
    if (!p)
        return TN_ERR_INVALID_ARGUMENT;
    s = calloc(1, sizeof *s);
    if (!s)
        return TN_ERR_NOMEM;
    s->err = RTC_ERROR_NONE;
    s->err_lock_ok = pthread_mutex_init(&s->err_lock, NULL) == 0;
    if (!s->err_lock_ok) {
        free(s);
        return TN_ERR_THREAD;
    }
    st = tn__scene_build(s);
    if (st == TN_OK)
        st = tn__rust_bake(s, &p->key, p->rounds, tn__rust_res(p->height), p->threads);
    if (st != TN_OK) {
        tn_render_scene_free(s);
        return st;
    }
    *out = s;
    return TN_OK;
}

void tn_render_scene_free(tn_render_scene *s)
{
    if (!s)
        return;
    tn__rust_free(s);
    tn__fog_lut_free(&s->lut);
    tn__scene_release(s);
    if (s->err_lock_ok)
        pthread_mutex_destroy(&s->err_lock);
    free(s);
}

static void camera_make(tn__camera *c, const tn_render_params *p)
{
    float e[3];
    v3 at = v3_make(p->at[0], p->at[1], p->at[2]);
    tn__path_eye(p->eye, p->at, p->frame, p->frames, e);
    c->eye = v3_make(e[0], e[1], e[2]);
    c->fwd = v3_norm(v3_sub(at, c->eye));
    c->right = v3_norm(v3_cross(c->fwd, v3_make(0.0f, 1.0f, 0.0f)));
    c->up = v3_cross(c->right, c->fwd);
    c->half_h = (float)tan(0.5 * p->vfov * 3.14159265358979323846 / 180.0);
    c->half_w = c->half_h * (float)p->width / (float)p->height;
    c->width = p->width;
    c->height = p->height;
    c->spp = p->spp;
    c->frame = p->frame;
    c->jkey = tn__sub_key(&p->key, TN__KEY_JITTER);
    c->rounds = p->rounds;
}

void tn__camera_ray(const tn__camera *c, uint32_t x, uint32_t y, uint32_t k, int need_jit,
                    float *jit, v3 *dir)
{
    const float sxs = 2.0f / (float)c->width, sys = 2.0f / (float)c->height;
    /* Two TEA blocks per sample: fog offset, then its place in the pixel. */
    uint64_t pix = (uint64_t)y * c->width + x, n = ((uint64_t)c->frame << 40) + 2u * (pix * c->spp + k);
    tn_core_pair a = {0, 0}, b = {0, 0};
    float sx = 0.5f, sy = 0.5f, u, v;
    if (need_jit || c->spp > 1)
        a = tn_core_block(n, c->jkey, c->rounds);
    if (c->spp > 1) {
        b = tn_core_block(n + 1u, c->jkey, c->rounds);
        sx = tn_core_u32_to_f32(a.y);
        sy = tn_core_u32_to_f32(b.x);
    }
    *jit = need_jit ? tn_core_u32_to_f32(a.x) : 0.5f;
    u = (((float)x + sx) * sxs - 1.0f) * c->half_w;
    v = (1.0f - ((float)y + sy) * sys) * c->half_h;
    *dir = v3_norm(v3_add(c->fwd, v3_add(v3_scale(c->right, u), v3_scale(c->up, v))));
}

void tn__camera16(const tn__shade_ops *ops, const tn__camera *c, uint32_t bx, uint32_t by,
                  uint32_t k, int need_jit, float jit[16], v3 dirs[16], struct RTCRayHit16 *rh)
{
    unsigned i;
    if (ops) {
        ops->camera16(c, bx, by, k, need_jit, jit, dirs, rh);
        return;
    }
    for (i = 0; i < 16; i++) {
        tn__camera_ray(c, bx + (i & 3u), by + (i >> 2), k, need_jit, &jit[i], &dirs[i]);
        tn__rayhit16_lane(rh, i, c->eye, dirs[i]);
    }
}

typedef struct frame_job {
    const tn_render_params *p;
    const struct tn_render_scene *s;
    tn__camera cam;
    tn__tracer proto; /* copied per tile */
    tn__fog_kern kern; /* the marcher kernel's fixed arguments for this frame */
    float *rgb;
    size_t tiles_x, ntiles;
    uint64_t *rays, *steps; /* per tile */
    pthread_mutex_t next_lock;
    size_t next;    /* the next tile to take */
    tn__prog *prog; /* pixels done; NULL in the probe */
    int single;     /* the probe casts each ray on its own */
} frame_job;

/* The camera rays of sample k of the 4 x 4 pixels from (bx, by): fog jitter, directions and
 * the packet, by the variant's kernel. */
static void camera16(const frame_job *j, uint32_t bx, uint32_t by, uint32_t k, int need_jit,
                     tn_u32 rounds, float jit[16], v3 dirs[16], struct RTCRayHit16 *rh)
{
    (void)rounds; /* the camera's */
    tn__camera16(j->proto.shade, &j->cam, bx, by, k, need_jit, jit, dirs, rh);
}

/* Tile task's pixels: columns [x0, x1), rows [y0, y1). */
static void tile_rect(const frame_job *j, size_t task, uint32_t *x0, uint32_t *y0, uint32_t *x1,
                      uint32_t *y1)
{
    *x0 = (uint32_t)(task % j->tiles_x) * TILE;
    *y0 = (uint32_t)(task / j->tiles_x) * TILE;
    *x1 = *x0 + TILE < j->p->width ? *x0 + TILE : j->p->width;
    *y1 = *y0 + TILE < j->p->height ? *y0 + TILE : j->p->height;
}

/* Camera rays go to Embree 16 at a time (4 x 4 pixels, one sample each), which is faster
 * for coherent rays than one by one; each hit is then shaded on its own. */
static void render_tile(void *ctx, size_t task, tn__tracer *pool)
{
    const frame_job *j = ctx;
    const tn_render_params *p = j->p;
    tn__tracer t = j->proto;
    uint32_t x0, y0, x1, y1;
    const float inv_spp = 1.0f / (float)p->spp;
    const int need_jit = p->fog && p->jitter;
    uint32_t bx, by, k, i;
    float tile[TILE][TILE][3]; /* the tile's pixels */
    v3 acc[TILE * TILE], late[TILE * TILE];
    unsigned char deferred[TILE * TILE];
    tile_rect(j, task, &x0, &y0, &x1, &y1);
    rtcInitIntersectContext(&t.ictx);
    t.rays = t.steps = 0;
    t.tiles.valid = 0;
    tn__tracer_lend(&t, pool);
    for (i = 0; i < TILE * TILE; i++) {
        acc[i] = v3_make(0.0f, 0.0f, 0.0f);
        deferred[i] = 0;
    }
    /* Sample after sample over the whole tile, so that the crystal's trees of all its packets
     * are traced together (each pixel still adds its samples in order). */
    for (k = 0; k < p->spp; k++) {
        for (by = y0; by < y1; by += 4) {
            for (bx = x0; bx < x1; bx += 4) {
                v3 dirs[16];
                float jit[16], tau[16], fr[16], fg[16], fb[16], sr[16], sg[16], sb[16];
                v3 box[16], other[16];
                unsigned on_floor, on_box, on_sky, rest, later = 0, slot[16];
                RTC_ALIGN(64) int valid[16]; /* Embree wants the mask aligned like the packet */
                struct RTCRayHit16 rh;
                tn__prelit pre[16];
                for (i = 0; i < 16; i++) {
                    valid[i] = bx + (i & 3u) < x1 && by + (i >> 2) < y1 ? -1 : 0;
                    slot[i] = (by - y0 + (i >> 2)) * TILE + bx - x0 + (i & 3u);
                }
                camera16(j, bx, by, k, need_jit, t.rounds, jit, dirs, &rh);
                t.ictx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
                rtcIntersect16(valid, j->s->all, &t.ictx, &rh);
                tn__prelight16(&t, j->cam.eye, dirs, &rh, valid, pre);
                if (p->fog)
                    tn__fog16(&t, j->cam.eye, &rh, valid, jit, tau);
                t.ictx.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
                on_floor = tn__floor16(&t, j->cam.eye, &rh, valid, pre, tau, fr, fg, fb);
                on_box = tn__box16(&t, j->cam.eye, &rh, valid, jit, pre, tau, box);
                on_sky = tn__sky16(&t, &rh, valid, tau, sr, sg, sb);
                rest = 0;
                for (i = 0; i < 16; i++)
                    rest |= (unsigned)(valid[i] != 0) << i;
                rest &= ~(on_floor | on_box | on_sky);
                if (rest) { /* the crystal, and all rays of the scalar variant */
                    later = tn__trace_defer(&t, j->cam.eye, dirs, jit, &rh, rest, pre,
                                            p->fog ? tau : NULL, slot);
                    if (rest & ~later)
                        tn__trace16(&t, j->cam.eye, dirs, jit, &rh, rest & ~later, pre,
                                    p->fog ? tau : NULL, other);
                }
                for (i = 0; i < 16; i++) {
                    if (!valid[i])
                        continue;
                    t.rays++;
                    if (later >> i & 1u) {
                        deferred[slot[i]] = 1;
                        continue;
                    }
                    acc[slot[i]] = v3_add(acc[slot[i]],
                                          on_floor >> i & 1u ? v3_make(fr[i], fg[i], fb[i])
                                          : on_sky >> i & 1u ? v3_make(sr[i], sg[i], sb[i])
                                          : on_box >> i & 1u ? box[i]
                                                             : other[i]);
                }
            }
        }
        tn__trace_flush(&t, late);
        for (i = 0; i < TILE * TILE; i++)
            if (deferred[i]) {
                acc[i] = v3_add(acc[i], late[i]);
                deferred[i] = 0;
            }
    }
    for (by = y0; by < y1; by++) { /* whole rows at once: the image is far larger than a cache */
        for (bx = x0; bx < x1; bx++) {
            const v3 a = acc[(by - y0) * TILE + bx - x0];
            tile[by - y0][bx - x0][0] = a.x * inv_spp;
            tile[by - y0][bx - x0][1] = a.y * inv_spp;
            tile[by - y0][bx - x0][2] = a.z * inv_spp;
        }
        memcpy(j->rgb + 3u * ((uint64_t)by * p->width + x0), tile[by - y0],
               sizeof(float) * 3u * (x1 - x0));
    }
    j->rays[task] = t.rays;
    j->steps[task] = t.steps;
    tn__prog_add(j->prog, (uint64_t)(x1 - x0) * (y1 - y0));
}

/* The next tile of the frame into *task, 0 when none is left. Threads take tiles one at a time,
 * so that a thread that the machine slows (or that gets cheaper tiles) does not leave the others
 * waiting at the end. Which thread renders a tile changes nothing in it. */
static int take_tile(frame_job *j, size_t *task)
{
    pthread_mutex_lock(&j->next_lock);
    *task = j->next++;
    pthread_mutex_unlock(&j->next_lock);
    return *task < j->ntiles;
}

/* A thread's share of a frame. */
static void render_worker(void *ctx, size_t worker)
{
    frame_job *j = ctx;
    tn__tracer pool; /* the ray trees' pool of this thread's tiles */
    size_t task;
    (void)worker;
    pool.wave = NULL;
    while (take_tile(j, &task))
        render_tile(ctx, task, &pool);
    tn__tracer_release(&pool);
}

tn_status tn__frame_setup(struct tn_render_scene *s, const tn_render_params *p, tn__camera *cam,
                          tn__tracer *proto, tn__fog_kern *kern)
{
    if (memcmp(&s->tex_key, &p->key, sizeof p->key) != 0 || s->tex_rounds != p->rounds ||
        s->tex_res != tn__rust_res(p->height))
        TN_TRY(tn__rust_bake(s, &p->key, p->rounds, tn__rust_res(p->height), p->threads));
    memset(proto, 0, sizeof *proto);
    camera_make(cam, p);
    proto->sc = s;
    tn__fog_from_params(&proto->fog, p);
    if (p->fog) {
        TN_TRY(tn__fog_lut_update(&s->lut, &proto->fog));
        proto->fog.lut = &s->lut;
        if (tn__fog_kern_init(kern, &proto->fog, p->step))
            proto->fog.kern = kern;
    }
    proto->fog_on = p->fog;
    proto->fog_shadows = p->fog_shadows;
    proto->step = p->step;
    proto->inv_step = 1.0f / p->step;
    proto->pix_angle = 2.0f * cam->half_h / (float)p->height;
    proto->tile_key = tn__sub_key(&p->key, TN__KEY_TILES);
    proto->rounds = p->rounds;
    proto->shade = tn__shade_ops_for(tn__fog_isa());
    tn__tracer_prepare(proto);
    return TN_OK;
}

tn_status tn_render_frame(tn_render_scene *s, const tn_render_params *p, float *rgb,
                          size_t nfloats, tn_render_stats *stats)
{
    frame_job j;
    tn__prog prog;
    size_t ntiles, i;
    unsigned workers;
    uint64_t rays = 0, steps = 0;
    if (!s || !p || !rgb)
        return TN_ERR_INVALID_ARGUMENT;
    if (nfloats / 3u / p->width < p->height)
        return TN_ERR_INVALID_ARGUMENT;
    memset(&j, 0, sizeof j);
    j.p = p;
    j.s = s;
    TN_TRY(tn__frame_setup(s, p, &j.cam, &j.proto, &j.kern));
    j.rgb = rgb;
    j.tiles_x = (p->width + TILE - 1) / TILE;
    ntiles = j.tiles_x * ((p->height + TILE - 1) / TILE);
    j.ntiles = ntiles;
    j.rays = calloc(ntiles, sizeof *j.rays);
    j.steps = calloc(ntiles, sizeof *j.steps);
    if (!j.rays || !j.steps) {
        free(j.rays);
        free(j.steps);
        return TN_ERR_NOMEM;
    }
    if (pthread_mutex_init(&j.next_lock, NULL) != 0) {
        free(j.rays);
        free(j.steps);
        return TN_ERR_THREAD;
    }
    workers = p->threads ? p->threads : tn_default_threads();
    if (tn__prog_init(&prog, &p->progress, (uint64_t)p->width * p->height) != TN_OK) {
        pthread_mutex_destroy(&j.next_lock);
        free(j.rays);
        free(j.steps);
        return TN_ERR_THREAD;
    }
    j.prog = &prog;
    tn__parallel(workers, (size_t)workers < ntiles ? (size_t)workers : ntiles, render_worker, &j);
    tn__prog_end(&prog);
    pthread_mutex_destroy(&j.next_lock);
    for (i = 0; i < ntiles; i++) {
        rays += j.rays[i];
        steps += j.steps[i];
    }
    free(j.rays);
    free(j.steps);
    if (stats) {
        stats->rays = rays;
        stats->fog_steps = steps;
    }
    return tn__scene_status(s);
}

/* ---- the Embree probe --------------------------------------------------------------------- */

/* One tile of the probe: render_tile's camera rays and the shadow rays of their hits, the same
 * packets on the same rays, and nothing else. */
static void probe_tile(void *ctx, size_t task)
{
    const frame_job *j = ctx;
    const tn_render_params *p = j->p;
    tn__tracer t = j->proto;
    uint32_t x0, y0, x1, y1;
    uint32_t bx, by, k, i;
    tile_rect(j, task, &x0, &y0, &x1, &y1);
    rtcInitIntersectContext(&t.ictx);
    t.rays = 0;
    for (by = y0; by < y1; by += 4)
        for (bx = x0; bx < x1; bx += 4) {
            RTC_ALIGN(64) int valid[16];
            struct RTCRayHit16 rh;
            tn__prelit pre[16];
            float jit[16];
            v3 dirs[16];
            unsigned lanes = 0;
            for (i = 0; i < 16; i++) {
                valid[i] = bx + (i & 3u) < x1 && by + (i >> 2) < y1 ? -1 : 0;
                lanes += valid[i] != 0;
            }
            for (k = 0; k < p->spp; k++) {
                camera16(j, bx, by, k, 0, t.rounds, jit, dirs, &rh);
                t.rays += lanes; /* a camera ray a sample, as the frame counts them */
                if (j->single) {
                    t.ictx.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
                    tn__probe1_16(&t, j->cam.eye, dirs, valid);
                    continue;
                }
                t.ictx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
                rtcIntersect16(valid, j->s->all, &t.ictx, &rh);
                tn__prelight16(&t, j->cam.eye, dirs, &rh, valid, pre);
            }
        }
    j->rays[task] = t.rays;
}

/* A thread's share of tn__render_probe's tiles. */
static void probe_worker(void *ctx, size_t worker)
{
    size_t task;
    (void)worker;
    while (take_tile(ctx, &task))
        probe_tile(ctx, task);
}

tn_status tn__render_probe(tn_render_scene *s, const tn_render_params *p, int single,
                           tn_render_stats *stats)
{
    frame_job j;
    size_t i;
    unsigned workers;
    uint64_t rays = 0;
    if (!s || !p)
        return TN_ERR_INVALID_ARGUMENT;
    memset(&j, 0, sizeof j);
    j.p = p;
    j.s = s;
    j.single = single;
    TN_TRY(tn__frame_setup(s, p, &j.cam, &j.proto, &j.kern));
    j.tiles_x = (p->width + TILE - 1) / TILE;
    j.ntiles = j.tiles_x * ((p->height + TILE - 1) / TILE);
    j.rays = calloc(j.ntiles, sizeof *j.rays);
    if (!j.rays)
        return TN_ERR_NOMEM;
    if (pthread_mutex_init(&j.next_lock, NULL) != 0) {
        free(j.rays);
        return TN_ERR_THREAD;
    }
    workers = p->threads ? p->threads : tn_default_threads();
    tn__parallel(workers, (size_t)workers < j.ntiles ? (size_t)workers : j.ntiles, probe_worker,
                 &j);
    pthread_mutex_destroy(&j.next_lock);
    for (i = 0; i < j.ntiles; i++)
        rays += j.rays[i];
    free(j.rays);
    if (stats) {
        stats->rays = rays;
        stats->fog_steps = 0;
    }
    return tn__scene_status(s);
}
