/* test_render.c - the fog renderer (needs Embree): determinism over thread counts, where fog
 * changes the image, a camera inside the fog, packet shading and whole frames across variants, and
 * teagen render's errors and outputs. Render tests use tiny images so that they stay fast under
 * ASan. The marcher and the parameters are test_march's. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "fog/fog_internal.h"
#include "fog/fog_kern.h"
#include "fog/trace.h"
#include "fog_test.h"
#include "teanoise_render.h"
#include "tn_test.h"

/* ---- renders ----------------------------------------------------------------------------- */

#define W 48
#define H 32
#define N (W * H * 3)

static tn_render_params *small_params(void)
{
    tn_render_params *p;
    ck_assert_int_eq(tn_render_params_create(&p), TN_OK);
    ck_assert_int_eq(tn_render_set_size(p, W, H), TN_OK);
    return p;
}


static void render(tn_render_scene *s, const tn_render_params *p, float *out,
                   tn_render_stats *st)
{
    tn_status r = tn_render_frame(s, p, out, N, st);
    ck_assert_msg(r == TN_OK, "render: %s", tn_strerror(r));
}

START_TEST(render_same_bits_for_any_thread_count)
{
    static float a[N], b[N];
    static const unsigned threads[4] = {2, 3, 7, 0};
    tn_render_params *p = small_params();
    tn_render_scene *s;
    tn_render_stats sa, sb;
    int i;
    ck_assert_int_eq(tn_render_set_spp(p, 2), TN_OK);
    ck_assert_int_eq(tn_render_set_fog(p, 1, 0.1f), TN_OK);
    ck_assert_int_eq(tn_render_set_threads(p, 1), TN_OK);
    ck_assert_int_eq(tn_render_scene_create(&s, p), TN_OK);
    render(s, p, a, &sa);
    ck_assert_uint_gt(sa.fog_steps, 0);
    ck_assert_uint_ge(sa.rays, 2 * W * H);
    for (i = 0; i < 4; i++) {
        ck_assert_int_eq(tn_render_set_threads(p, threads[i]), TN_OK);
        render(s, p, b, &sb);
        ck_assert_msg(memcmp(a, b, sizeof a) == 0, "%u threads changed the image", threads[i]);
        ck_assert_uint_eq(sa.rays, sb.rays);
        ck_assert_uint_eq(sa.fog_steps, sb.fog_steps);
    }
    /* A fresh scene gives the same bits too. */
    tn_render_scene_free(s);
    ck_assert_int_eq(tn_render_scene_create(&s, p), TN_OK);
    render(s, p, b, NULL);
    ck_assert(memcmp(a, b, sizeof a) == 0);
    for (i = 0; i < N; i++)
        ck_assert(isfinite(a[i]) && a[i] >= 0.0f);
    tn_render_scene_free(s);
    tn_render_params_free(p);
}
END_TEST

/* render_bench's two Embree probes cast the same rays: the frame's camera rays and the shadow
 * rays of their hits, in packets or one by one; fewer than the frame, which adds the mirror's
 * and the crystal's. */
START_TEST(probes_cast_the_same_rays)
{
    static float img[N];
    tn_render_params *p = small_params();
    tn_render_scene *s;
    tn_render_stats frame, packets, single;
    ck_assert_int_eq(tn_render_set_spp(p, 2), TN_OK);
    ck_assert_int_eq(tn_render_set_fog(p, 0, 0.1f), TN_OK);
    ck_assert_int_eq(tn_render_set_threads(p, 3), TN_OK);
    ck_assert_int_eq(tn_render_scene_create(&s, p), TN_OK);
    render(s, p, img, &frame);
    ck_assert_int_eq(tn__render_probe(s, p, 0, &packets), TN_OK);
    ck_assert_int_eq(tn__render_probe(s, p, 1, &single), TN_OK);
    ck_assert_uint_eq(packets.rays, single.rays);
    ck_assert_uint_gt(packets.rays, 2 * W * H); /* a camera ray a sample, some shadow rays */
    ck_assert_uint_lt(packets.rays, frame.rays);
    ck_assert_uint_eq(single.fog_steps, 0);
    tn_render_scene_free(s);
    tn_render_params_free(p);
}
END_TEST

typedef struct pixels_seen {
    uint64_t calls, last, total;
    int backwards;
} pixels_seen;

static void on_pixels(void *ctx, uint64_t done, uint64_t total)
{
    pixels_seen *r = ctx;
    if (done < r->last || done > total)
        r->backwards = 1;
    r->calls++;
    r->last = done;
    r->total = total;
}

/* Progress in pixels as tiles finish, ending at width * height, on any thread count; reporting
 * changes no bit of the image. */
START_TEST(render_reports_progress)
{
    static float a[N], b[N];
    tn_render_params *p = small_params();
    tn_render_scene *s;
    pixels_seen seen;
    tn_progress pr;
    unsigned t;
    pr.fn = on_pixels;
    pr.ctx = &seen;
    ck_assert_int_eq(tn_render_set_progress(NULL, &pr), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_scene_create(&s, p), TN_OK);
    render(s, p, a, NULL);
    for (t = 1; t <= 3; t += 2) {
        memset(&seen, 0, sizeof seen);
        ck_assert_int_eq(tn_render_set_threads(p, t), TN_OK);
        ck_assert_int_eq(tn_render_set_progress(p, &pr), TN_OK);
        render(s, p, b, NULL);
        ck_assert(memcmp(a, b, sizeof a) == 0);
        ck_assert(!seen.backwards);
        ck_assert_uint_ge(seen.calls, 2); /* more than one tile */
        ck_assert_uint_eq(seen.last, (uint64_t)W * H);
        ck_assert_uint_eq(seen.total, (uint64_t)W * H);
    }
    memset(&seen, 0, sizeof seen);
    ck_assert_int_eq(tn_render_set_progress(p, NULL), TN_OK); /* off again */
    render(s, p, b, NULL);
    ck_assert_uint_eq(seen.calls, 0);
    tn_render_scene_free(s);
    tn_render_params_free(p);
}
END_TEST

static double row_diff(const float *a, const float *b, int row)
{
    double d = 0.0;
    int i;
    for (i = 0; i < W * 3; i++)
        d += fabs((double)a[row * W * 3 + i] - (double)b[row * W * 3 + i]);
    return d / (W * 3);
}

/* Fog changes what is seen through it and nothing that is seen above it. */
static void fog_on_off(const float eye[3], const float at[3])
{
    static float on[N], off[N];
    tn_render_params *p = small_params();
    tn_render_scene *s;
    int r;
    ck_assert_int_eq(tn_render_set_camera(p, eye, at, 60.0f), TN_OK);
    ck_assert_int_eq(tn_render_scene_create(&s, p), TN_OK);
    ck_assert_int_eq(tn_render_set_fog(p, 1, 0.05f), TN_OK);
    render(s, p, on, NULL);
    ck_assert_int_eq(tn_render_set_fog(p, 0, 0.05f), TN_OK);
    render(s, p, off, NULL);
    /* The top rows look up into the sky from above the fog: unchanged, bit for bit. */
    for (r = 0; r < 3; r++)
        ck_assert_msg(memcmp(on + r * W * 3, off + r * W * 3, sizeof(float) * W * 3) == 0,
                      "row %d above the fog changed", r);
    /* The bottom rows look down at the floor through the fog. */
    for (r = H - 3; r < H; r++)
        ck_assert_msg(row_diff(on, off, r) > 0.02, "row %d: fog changed only %g", r,
                      row_diff(on, off, r));
    tn_render_scene_free(s);
    tn_render_params_free(p);
}

START_TEST(fog_changes_only_what_is_behind_it)
{
    const float eye[3] = {7.0f, 9.2f, -6.0f}, at[3] = {0.0f, 4.0f, 0.0f}; /* the paper's */
    const float eye2[3] = {-30.0f, 4.0f, -30.0f}, at2[3] = {-60.0f, 4.0f, -61.0f};
    fog_on_off(eye, at);
    fog_on_off(eye2, at2);
}
END_TEST

START_TEST(camera_inside_the_fog)
{
    static float img[N];
    const float eye[3] = {6.0f, 0.6f, -9.0f}, at[3] = {0.0f, 1.5f, 0.0f};
    tn_render_params *p = small_params();
    tn_render_scene *s;
    tn_render_stats st;
    double mean = 0.0, lo = 1e9, hi = -1e9;
    int i;
    ck_assert_int_eq(tn_render_set_camera(p, eye, at, 60.0f), TN_OK);
    ck_assert_int_eq(tn_render_set_fog(p, 1, 0.05f), TN_OK);
    ck_assert_int_eq(tn_render_scene_create(&s, p), TN_OK);
    render(s, p, img, &st);
    for (i = 0; i < N; i++) {
        ck_assert_msg(isfinite(img[i]), "pixel value %d is not finite", i);
        mean += img[i];
        lo = img[i] < lo ? img[i] : lo;
        hi = img[i] > hi ? img[i] : hi;
    }
    mean /= N;
    ck_assert_msg(mean > 0.2, "inside the fog the image is dark: mean %g", mean);
    ck_assert_msg(hi - lo > 0.05, "inside the fog the image is flat: %g..%g", lo, hi);
    /* Every camera ray starts in the fog, so every pixel marched some. */
    ck_assert_uint_ge(st.fog_steps, (uint64_t)W * H * 10);
    tn_render_scene_free(s);
    tn_render_params_free(p);
}
END_TEST

START_TEST(step_scales_the_work_and_key_changes_the_fog)
{
    static float a[N], b[N];
    tn_render_params *p = small_params();
    tn_render_scene *s;
    tn_render_stats s1, s2;
    tn_key k2 = tn_device_key(0, 1234);
    double ratio;
    ck_assert_int_eq(tn_render_scene_create(&s, p), TN_OK);
    ck_assert_int_eq(tn_render_set_fog(p, 1, 0.1f), TN_OK);
    render(s, p, a, &s1);
    ck_assert_int_eq(tn_render_set_fog(p, 1, 0.05f), TN_OK);
    render(s, p, b, &s2);
    ratio = (double)s2.fog_steps / (double)s1.fog_steps;
    ck_assert_msg(ratio > 1.7 && ratio < 2.3, "halving the step did %g times the work", ratio);
    /* No fog: the step does not matter. */
    ck_assert_int_eq(tn_render_set_fog(p, 0, 0.1f), TN_OK);
    render(s, p, a, &s1);
    ck_assert_int_eq(tn_render_set_fog(p, 0, 0.01f), TN_OK);
    render(s, p, b, &s2);
    ck_assert(memcmp(a, b, sizeof a) == 0);
    ck_assert_uint_eq(s1.fog_steps, 0);
    /* Another key is other fog and textures; back to the first key, the first image. */
    ck_assert_int_eq(tn_render_set_fog(p, 1, 0.1f), TN_OK);
    render(s, p, a, NULL);
    ck_assert_int_eq(tn_render_set_key(p, &k2, 4), TN_OK);
    render(s, p, b, NULL);
    ck_assert(memcmp(a, b, sizeof a) != 0);
    ck_assert_int_eq(tn_render_set_key(p, &tn_key_fixed, 4), TN_OK);
    render(s, p, b, NULL);
    ck_assert(memcmp(a, b, sizeof a) == 0);
    ck_assert_int_eq(tn_render_frame(s, p, a, N - 1, NULL), TN_ERR_INVALID_ARGUMENT);
    ck_assert_int_eq(tn_render_frame(s, p, NULL, N, NULL), TN_ERR_INVALID_ARGUMENT);
    tn_render_scene_free(s);
    tn_render_params_free(p);
}
END_TEST

/* ---- every variant against the scalar one --------------------------------------------- */

/* The settings the variant tests run: fog off and on at several steps, samples per pixel, a
 * camera in the fog and one low over it, fog in the shadow rays, other noise, another key. */
#define NSETTINGS 9
static tn_render_params *setting_params(int c, uint32_t w, uint32_t h)
{
    const float eye_in[3] = {6.0f, 0.6f, -9.0f}, at_in[3] = {0.0f, 1.5f, 0.0f};
    const float eye_low[3] = {-20.0f, 3.0f, 12.0f}, at_low[3] = {0.0f, 2.0f, 0.0f};
    tn_key k2 = tn_device_key(3, 99);
    tn_render_params *p;
    ck_assert_int_eq(tn_render_params_create(&p), TN_OK);
    ck_assert_int_eq(tn_render_set_size(p, w, h), TN_OK);
    switch (c) {
    case 0: ck_assert_int_eq(tn_render_set_fog(p, 0, 0.05f), TN_OK); break;
    case 1: ck_assert_int_eq(tn_render_set_fog(p, 1, 0.1f), TN_OK); break;
    case 2:
        ck_assert_int_eq(tn_render_set_fog(p, 1, 0.01f), TN_OK);
        ck_assert_int_eq(tn_render_set_spp(p, 2), TN_OK);
        break;
    case 3:
        ck_assert_int_eq(tn_render_set_camera(p, eye_in, at_in, 60.0f), TN_OK);
        break;
    case 4:
        ck_assert_int_eq(tn_render_set_camera(p, eye_low, at_low, 75.0f), TN_OK);
        ck_assert_int_eq(tn_render_set_fog(p, 1, 0.3f), TN_OK);
        break;
    case 5: ck_assert_int_eq(tn_render_set_fog_shadows(p, 1), TN_OK); break;
    case 6: ck_assert_int_eq(tn_render_set_fog_noise(p, TN_NOISE_FBM, 7), TN_OK); break;
    case 7:
        ck_assert_int_eq(tn_render_set_fog_noise(p, TN_NOISE_GRADIENT, 1), TN_OK);
        ck_assert_int_eq(tn_render_set_jitter(p, 0), TN_OK);
        break;
    default:
        ck_assert_int_eq(tn_render_set_key(p, &k2, 8), TN_OK);
        ck_assert_int_eq(tn_render_set_fog(p, 1, 0.07f), TN_OK);
        ck_assert_int_eq(tn_render_set_path(p, 17, 24), TN_OK);
        break;
    }
    return p;
}

static int same_v3(v3 a, v3 b)
{
    return memcmp(&a.x, &b.x, sizeof a.x) == 0 && memcmp(&a.y, &b.y, sizeof a.y) == 0 &&
           memcmp(&a.z, &b.z, sizeof a.z) == 0;
}

static int same_f(float a, float b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

/* A tracer of the frame p asks for, with the kernels of variant isa (scalar: none). */
static void tracer_for(tn_render_scene *s, const tn_render_params *p, tn__isa isa,
                       tn__camera *cam, tn__tracer *t, tn__fog_kern *kern)
{
    ck_assert_int_eq(tn__frame_setup(s, p, cam, t, kern), TN_OK);
    t->shade = tn__shade_ops_for(isa);
    t->fog.ops = tn__march_ops_for(isa);
    t->fog.kern = p->fog && tn__fog_kern_init(kern, &t->fog, p->step) ? kern : NULL;
    rtcInitIntersectContext(&t->ictx);
    t->tiles.valid = 0;
    t->wave = NULL;
    tn__tracer_lend(t, t); /* the ray trees' pool (release it) */
    ck_assert_ptr_nonnull(t->wave);
}

/* Lanes shaded by the packet kernels, over all settings and variants (each must be > 0 for a
 * vector variant, so that the comparisons below compare something). */
typedef struct lane_counts {
    unsigned camera, floor, box, sky, lit, glass;
} lane_counts;

/* The packet paths of one frame's setting for variant isa, packet by packet, lane by lane,
 * against the ray-by-ray reference: the camera set-up (tn__camera16 against tn__camera_ray),
 * the light at the hits (tn__prelight16 against light_at's own shadow rays), the fog
 * (tn__fog16 against the marcher ray by ray), the floor, box and sky kernels (tn__floor16,
 * tn__box16, tn__sky16) and the other rays' trees traced in packets (tn__trace16), against
 * tn__trace_hit. */
static void packets_agree(int c, tn__isa isa, lane_counts *n)
{
    const uint32_t w = 40, h = 28;
    tn_render_params *p = setting_params(c, w, h);
    tn_render_scene *s;
    tn__camera cam;
    tn__tracer t, ref;
    tn__fog_kern kern, kref;
    uint32_t bx, by, k, i;
    ck_assert_int_eq(tn_render_scene_create(&s, p), TN_OK);
    tracer_for(s, p, isa, &cam, &t, &kern);
    tracer_for(s, p, TN__ISA_SCALAR, &cam, &ref, &kref);
    for (by = 0; by < h; by += 4)
        for (bx = 0; bx < w; bx += 4)
            for (k = 0; k < p->spp; k++) {
                const int need_jit = p->fog && p->jitter;
                RTC_ALIGN(64) int valid[16];
                struct RTCRayHit16 rh;
                float jit[16], tau[16], fr[16], fg[16], fb[16], sr[16], sg[16], sb[16];
                v3 dirs[16], box[16], other[16], late[16];
                tn__prelit pre[16];
                unsigned on_floor, on_box, on_sky, rest, slot[16];
                tn__camera16(t.shade, &cam, bx, by, k, need_jit, jit, dirs, &rh);
                for (i = 0; i < 16; i++) {
                    float j1;
                    v3 d1;
                    tn__camera_ray(&cam, bx + (i & 3u), by + (i >> 2), k, need_jit, &j1, &d1);
                    ck_assert_msg(same_f(j1, jit[i]) && same_v3(d1, dirs[i]) &&
                                      same_f(d1.x, rh.ray.dir_x[i]) &&
                                      same_f(d1.y, rh.ray.dir_y[i]) &&
                                      same_f(d1.z, rh.ray.dir_z[i]) &&
                                      same_f(cam.eye.x, rh.ray.org_x[i]) &&
                                      rh.ray.tnear[i] == 0.0f && rh.ray.tfar[i] == INFINITY &&
                                      rh.ray.mask[i] == 0xFFFFFFFFu &&
                                      rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID,
                                  "%s: setting %d: camera ray %u of (%u, %u) differs",
                                  tn__isa_name(isa), c, i, bx, by);
                    valid[i] = -1;
                    n->camera++;
                }
                rtcIntersect16(valid, s->all, &t.ictx, &rh);
                tn__prelight16(&t, cam.eye, dirs, &rh, valid, pre);
                if (p->fog)
                    tn__fog16(&t, cam.eye, &rh, valid, jit, tau);
                on_floor = tn__floor16(&t, cam.eye, &rh, valid, pre, tau, fr, fg, fb);
                on_box = tn__box16(&t, cam.eye, &rh, valid, jit, pre, tau, box);
                on_sky = tn__sky16(&t, &rh, valid, tau, sr, sg, sb);
                rest = 0xFFFFu & ~(on_floor | on_box | on_sky);
                tn__trace16(&t, cam.eye, dirs, jit, &rh, rest, pre, p->fog ? tau : NULL, other);
                /* and as a frame's tile gathers them: deferred, then flushed */
                for (i = 0; i < 16; i++)
                    slot[i] = 15u - i;
                ck_assert_uint_eq(tn__trace_defer(&t, cam.eye, dirs, jit, &rh, rest, pre,
                                                  p->fog ? tau : NULL, slot),
                                  rest);
                tn__trace_flush(&t, late);
                for (i = 0; i < 16; i++) {
                    const unsigned g = rh.hit.geomID[i], pr = rh.hit.primID[i];
                    const float th = rh.ray.tfar[i];
                    /* the reference: the marcher, the shadow rays and the shading ray by ray */
                    v3 want = tn__trace_hit(&ref, cam.eye, dirs[i], jit[i], g, pr, th, NULL, NULL);
                    v3 with_pre = tn__trace_hit(&ref, cam.eye, dirs[i], jit[i], g, pr, th, &pre[i],
                                                p->fog ? &tau[i] : NULL);
                    v3 got = on_floor >> i & 1u ? v3_make(fr[i], fg[i], fb[i])
                             : on_sky >> i & 1u ? v3_make(sr[i], sg[i], sb[i])
                             : on_box >> i & 1u ? box[i]
                                                : other[i];
                    ck_assert_msg(same_v3(want, with_pre),
                                  "%s: setting %d: packet light or fog of ray %u of (%u, %u) "
                                  "changed it: %.9g %.9g %.9g, ray by ray %.9g %.9g %.9g",
                                  tn__isa_name(isa), c, i, bx, by, (double)with_pre.x,
                                  (double)with_pre.y, (double)with_pre.z, (double)want.x,
                                  (double)want.y, (double)want.z);
                    ck_assert_msg(same_v3(want, got),
                                  "%s: setting %d: ray %u of (%u, %u) (floor %u box %u sky %u): "
                                  "%.9g %.9g %.9g, ray by ray %.9g %.9g %.9g",
                                  tn__isa_name(isa), c, i, bx, by, on_floor >> i & 1u,
                                  on_box >> i & 1u, on_sky >> i & 1u, (double)got.x,
                                  (double)got.y, (double)got.z, (double)want.x, (double)want.y,
                                  (double)want.z);
                    if (rest >> i & 1u)
                        ck_assert_msg(same_v3(want, late[15u - i]),
                                      "%s: setting %d: deferred ray %u of (%u, %u): %.9g %.9g "
                                      "%.9g, ray by ray %.9g %.9g %.9g", tn__isa_name(isa), c, i,
                                      bx, by, (double)late[15u - i].x, (double)late[15u - i].y,
                                      (double)late[15u - i].z, (double)want.x, (double)want.y,
                                      (double)want.z);
                    n->lit += pre[i].valid != 0;
                }
                for (i = 0; i < 16; i++) {
                    n->floor += on_floor >> i & 1u;
                    n->box += on_box >> i & 1u;
                    n->sky += on_sky >> i & 1u;
                    n->glass += rh.hit.geomID[i] == OBJ_GLASS;
                }
            }
    tn__tracer_release(&t);
    tn__tracer_release(&ref);
    tn_render_scene_free(s);
    tn_render_params_free(p);
}

START_TEST(packets_equal_ray_by_ray)
{
    tn__isa run[TN__ISA_COUNT], notrun[TN__ISA_COUNT];
    int nnot, nv = fog_variants(run, notrun, &nnot), v, c;
    for (v = 0; v < nv; v++) {
        lane_counts n;
        memset(&n, 0, sizeof n);
        for (c = 0; c < NSETTINGS; c++)
            packets_agree(c, run[v], &n);
        ck_assert_uint_gt(n.camera, 0);
        ck_assert_uint_gt(n.lit, 0);
        ck_assert_uint_gt(n.glass, 100); /* the crystal's trees (tn__trace16) */
        if (run[v] == TN__ISA_SCALAR) {
            /* no packet kernels: every floor and sky ray is shaded ray by ray */
            ck_assert_uint_eq(n.floor + n.sky, 0);
        } else {
            ck_assert_msg(n.floor > 1000 && n.box > 100 && n.sky > 100,
                          "%s: too few lanes compared: floor %u box %u sky %u",
                          tn__isa_name(run[v]), n.floor, n.box, n.sky);
        }
    }
    report_variants("packet shading");
}
END_TEST

/* The box kernels (box_front_lanes, box_back_lanes) against the scalar halves lane by lane:
 * camera rays from all around the box at every face, weights from the cutoff up, the light
 * from the packet query, reflections of any radiance and fog of any transmittance. */
START_TEST(box_lanes_equal_scalar)
{
    tn__isa run[TN__ISA_COUNT], notrun[TN__ISA_COUNT];
    int nnot, nv = fog_variants(run, notrun, &nnot), v;
    tn_render_params *p = small_params();
    tn_render_scene *s;
    unsigned compared = 0, traced = 0, done = 0, rep, i;
    ck_assert_int_eq(tn_render_scene_create(&s, p), TN_OK);
    for (v = 0; v < nv; v++) {
        tn__camera cam;
        tn__tracer t;
        tn__fog_kern kern;
        if (run[v] == TN__ISA_SCALAR)
            continue;
        tracer_for(s, p, run[v], &cam, &t, &kern);
        for (rep = 0; rep < 400; rep++) {
            RTC_ALIGN(64) int valid[16];
            struct RTCRayHit16 rh;
            tn__prelit pre[16];
            tn__box_lanes bl;
            v3 eye, dirs[16];
            float w[16], tr[16], rr[16], rg[16], rb[16], cr[16], cg[16], cb[16];
            unsigned cand = 0, got;
            /* an eye outside the box (sometimes below its top, sometimes high above) */
            do
                eye = v3_make(frand(-14.0f, 14.0f), frand(0.2f, 16.0f), frand(-14.0f, 14.0f));
            while (fabsf(eye.x) < 2.5f && fabsf(eye.z) < 2.5f);
            for (i = 0; i < 16; i++) {
                v3 at = v3_make(frand(-2.2f, 2.2f), frand(-0.2f, 7.2f), frand(-2.2f, 2.2f));
                dirs[i] = v3_norm(v3_sub(at, eye));
                valid[i] = -1;
                tn__rayhit16_lane(&rh, i, eye, dirs[i]);
                w[i] = i % 4 == 0 ? 1.0f : frand(0.0f, 1.0f);
                tr[i] = i % 3 == 0 ? 1.0f : frand(0.004f, 1.0f);
                rr[i] = frand(0.0f, 2.0f);
                rg[i] = frand(0.0f, 2.0f);
                rb[i] = frand(0.0f, 2.0f);
            }
            rtcIntersect16(valid, s->all, &t.ictx, &rh);
            tn__prelight16(&t, eye, dirs, &rh, valid, pre);
            for (i = 0; i < 16; i++)
                if (rh.hit.geomID[i] == OBJ_BOX)
                    cand |= 1u << i;
            got = t.shade->box_front_lanes(&t, eye, rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z,
                                           rh.ray.tfar, rh.hit.primID, w, cand, pre, &bl);
            /* every box lane is the kernel's: lit ones have the packet's light */
            ck_assert_uint_eq(got, cand);
            t.shade->box_back_lanes(&bl, got, rr, rg, rb, tr, cr, cg, cb);
            for (i = 0; i < 16; i++) {
                tn__box_lane_out want;
                v3 ph;
                if (!(got >> i & 1u))
                    continue;
                ph = v3_madd(eye, dirs[i], rh.ray.tfar[i]);
                tn__box_lane(&t, ph, dirs[i], rh.hit.primID[i], w[i], &pre[i],
                             v3_make(rr[i], rg[i], rb[i]), tr[i], &want);
                ck_assert_msg(want.trace == (int)(bl.trace >> i & 1u),
                              "%s: box lane %u: traced %u, scalar %d", tn__isa_name(run[v]), i,
                              bl.trace >> i & 1u, want.trace);
                if (want.trace) {
                    ck_assert_msg(same_v3(want.o, v3_make(bl.o[0][i], bl.o[1][i], bl.o[2][i])) &&
                                      same_v3(want.r, v3_make(bl.r[0][i], bl.r[1][i], bl.r[2][i])) &&
                                      same_f(want.w, bl.w[i]),
                                  "%s: box lane %u: the reflected ray differs",
                                  tn__isa_name(run[v]), i);
                    traced++;
                }
                done += bl.done >> i & 1u;
                ck_assert_msg(same_v3(want.c, v3_make(cr[i], cg[i], cb[i])),
                              "%s: box lane %u (face %u): %.9g %.9g %.9g, scalar %.9g %.9g %.9g",
                              tn__isa_name(run[v]), i, rh.hit.primID[i] / 2u, (double)cr[i],
                              (double)cg[i], (double)cb[i], (double)want.c.x, (double)want.c.y,
                              (double)want.c.z);
                compared++;
            }
        }
        tn__tracer_release(&t);
    }
    if (nv > 1)
        ck_assert_msg(compared > 1000 && traced > 100 && done > 10,
                      "too few box lanes compared: %u (traced %u, all rust %u)", compared, traced,
                      done);
    tn_render_scene_free(s);
    tn_render_params_free(p);
    report_variants("box kernels");
}
END_TEST

/* tn__tile_albedo16 against tn__tile_albedo point by point: footprints from none (the sharp
 * grout test) to many tiles, points on and near tile edges and far out. */
START_TEST(tile_albedo16_equals_points)
{
    tn__isa run[TN__ISA_COUNT], notrun[TN__ISA_COUNT];
    int nnot, nv = fog_variants(run, notrun, &nnot), v;
    tn_key key = TN_KEY_FIXED;
    tn_core_key k = tn__sub_key(&key, TN__KEY_TILES);
    unsigned rep, i, rounds;
    for (v = 0; v < nv; v++) {
        const tn__shade_ops *ops = tn__shade_ops_for(run[v]);
        for (rounds = 1; rounds <= 8; rounds *= 2)
            for (rep = 0; rep < 200; rep++) {
                float x[16], z[16], foot[16], r[16], g[16], b[16];
                for (i = 0; i < 16; i++) {
                    float span = rep % 4 == 0 ? 1e6f : rep % 4 == 1 ? 70.0f : 4.0f;
                    x[i] = frand(-span, span);
                    z[i] = frand(-span, span);
                    if (i % 5 == 2) /* on a tile's edge and its grout */
                        x[i] = 2.0f * floorf(x[i] / 2.0f) - 0.03f;
                    foot[i] = i % 4 == 0 ? 0.0f : i % 4 == 1 ? frand(0.0f, 2e-4f)
                              : i % 4 == 2 ? frand(0.0f, 3.0f) : frand(0.0f, 80.0f);
                }
                tn__tile_albedo16(ops, k, rounds, x, z, foot, r, g, b);
                for (i = 0; i < 16; i++) {
                    tn__tile_cache none;
                    v3 want;
                    none.valid = 0;
                    want = tn__tile_albedo(k, rounds, x[i], z[i], foot[i], &none);
                    ck_assert_msg(same_v3(want, v3_make(r[i], g[i], b[i])),
                                  "%s: tile at (%.9g, %.9g) footprint %.9g: %.9g %.9g %.9g, "
                                  "want %.9g %.9g %.9g", tn__isa_name(run[v]), (double)x[i],
                                  (double)z[i], (double)foot[i], (double)r[i], (double)g[i],
                                  (double)b[i], (double)want.x, (double)want.y, (double)want.z);
                }
            }
    }
}
END_TEST

/* The rust each variant bakes (its kernel's rows) equals the scalar bake texel for texel. */
START_TEST(rust_bake_equal_across_variants)
{
    tn__isa run[TN__ISA_COUNT], notrun[TN__ISA_COUNT];
    int nnot, nv = fog_variants(run, notrun, &nnot), v, f;
    tn_render_params *p = small_params();
    tn_render_scene *ref, *s;
    ck_assert_int_eq(tn_isa_select("scalar"), TN_OK);
    ck_assert_int_eq(tn_render_scene_create(&ref, p), TN_OK);
    for (v = 0; v < nv; v++) {
        ck_assert_int_eq(tn_isa_select(tn__isa_name(run[v])), TN_OK);
        ck_assert_int_eq(tn_render_scene_create(&s, p), TN_OK);
        for (f = 0; f < RUST_FACES; f++) {
            const tn__tex *a = &ref->rust[f], *b = &s->rust[f];
            ck_assert(a->w == b->w && a->h == b->h);
            ck_assert_msg(memcmp(a->v, b->v, sizeof(float) * (size_t)a->w * (size_t)a->h) == 0,
                          "%s: face %d's rust differs", tn__isa_name(run[v]), f);
        }
        tn_render_scene_free(s);
    }
    ck_assert_int_eq(tn_isa_select(NULL), TN_OK);
    tn_render_scene_free(ref);
    tn_render_params_free(p);
}
END_TEST

/* Whole frames: every variant, on 1, 2 and 3 threads, renders the scalar variant's frame on one
 * thread, bit for bit, with the same ray and fog sample counts. */
START_TEST(frames_equal_across_variants_and_threads)
{
    static const unsigned threads[3] = {1, 2, 3};
    tn__isa run[TN__ISA_COUNT], notrun[TN__ISA_COUNT];
    int nnot, nv = fog_variants(run, notrun, &nnot), v, c, ti;
    const uint32_t w = 72, h = 44;
    const size_t n = (size_t)w * h * 3;
    float *a = malloc(sizeof(float) * n), *b = malloc(sizeof(float) * n);
    ck_assert(a && b);
    for (c = 0; c < NSETTINGS; c++) {
        tn_render_params *p = setting_params(c, w, h);
        tn_render_scene *s;
        tn_render_stats sa, sb;
        ck_assert_int_eq(tn_isa_select("scalar"), TN_OK);
        ck_assert_int_eq(tn_render_set_threads(p, 1), TN_OK);
        ck_assert_int_eq(tn_render_scene_create(&s, p), TN_OK);
        ck_assert_int_eq(tn_render_frame(s, p, a, n, &sa), TN_OK);
        for (v = 0; v < nv; v++)
            for (ti = 0; ti < 3; ti++) {
                ck_assert_int_eq(tn_isa_select(tn__isa_name(run[v])), TN_OK);
                ck_assert_int_eq(tn_render_set_threads(p, threads[ti]), TN_OK);
                ck_assert_int_eq(tn_render_frame(s, p, b, n, &sb), TN_OK);
                ck_assert_msg(memcmp(a, b, sizeof(float) * n) == 0,
                              "%s on %u threads: setting %d's frame differs from scalar's",
                              tn__isa_name(run[v]), threads[ti], c);
                ck_assert_uint_eq(sa.rays, sb.rays);
                ck_assert_uint_eq(sa.fog_steps, sb.fog_steps);
            }
        tn_render_scene_free(s);
        tn_render_params_free(p);
    }
    ck_assert_int_eq(tn_isa_select(NULL), TN_OK);
    free(a);
    free(b);
    report_variants("fog");
}
END_TEST


/* ---- teagen render ----------------------------------------------------------------------- */

static char err[4096];

static int teagen(const char *args)
{
    char cmd[8192];
    snprintf(cmd, sizeof cmd, "cd '%s' && %s render %s", tn_test_dir, tn_test_teagen(), args);
    return tn_test_sh(cmd, err, sizeof err);
}

static void expect_usage(const char *args, const char *needle)
{
    int rc = teagen(args);
    tn_test_assert_rejected(args, rc, 2, err, needle, tn_test_dir);
}


START_TEST(cli_rejects_bad_parameters)
{
    expect_usage("--step 0 -o a.png", "--step");
    expect_usage("--step -0.1 -o a.png", "--step");
    expect_usage("--step 1e-9 -o a.png", "--step");
    expect_usage("--step x -o a.png", "--step");
    expect_usage("--width 0 -o a.png", "--width");
    expect_usage("--height 100000 -o a.png", "--height");
    expect_usage("--width 16384 --height 16384 -o a.png", "too large");
    expect_usage("-o a.xyz", "a.xyz");
    expect_usage("-o a.pgm", "RGB as .png, .exr, .npy or .raw");
    expect_usage("-o noext", "RGB as .png, .exr, .npy or .raw");
    expect_usage("-o -", "-o - (stdout) needs --format");
    expect_usage("--format pgm -o a.png", "--format");
    expect_usage("--eye 2000000,1,1 -o a.png", "--eye: each coordinate must lie within +-1000000");
    expect_usage("--at 0,-1e7,3 -o a.png", "--at: each coordinate");
    expect_usage("--width 8 --height 8", "-o");
    expect_usage("--no-fog --step 0.1 -o a.png", "exclude");
    expect_usage("--frames 0 -o a.png", "--frames");
    expect_usage("--spp 0 -o a.png", "--spp");
    expect_usage("--rounds 65 -o a.png", "--rounds");
    expect_usage("--eye 1,2 -o a.png", "--eye");
    expect_usage("--eye 0,5,0 --at 0,1,0 -o a.png", "--eye");
    expect_usage("--fov 0 -o a.png", "--fov");
    expect_usage("--noise white -o a.png", "--noise");
    expect_usage("--density 0 -o a.png", "--density");
    expect_usage("--frobnicate -o a.png", "frobnicate");
    expect_usage("-o a.png extra", "extra");
}
END_TEST

static int file_starts_with(const char *path, const char *magic, size_t n)
{
    char buf[16];
    FILE *f = fopen(path, "rb");
    size_t got;
    if (!f)
        return 0;
    got = fread(buf, 1, n, f);
    fclose(f);
    return got == n && memcmp(buf, magic, n) == 0;
}

START_TEST(cli_writes_images)
{
    char path[4200];
    int rc;
    ck_assert_int_eq(teagen("--help >/dev/null"), 0);
    rc = teagen("--width 24 --height 16 --step 0.1 -o a.png");
    ck_assert_msg(rc == 0, "render failed: %s", err);
    ck_assert_msg(err[0] == '\0', "stderr is no terminal, yet: %s", err);
    snprintf(path, sizeof path, "%s/a.png", tn_test_dir);
    ck_assert(file_starts_with(path, "\x89PNG", 4));
    rc = teagen("--width 24 --height 16 --no-fog --frames 2 --stats -o f.exr");
    ck_assert_msg(rc == 0, "frames failed: %s", err);
    ck_assert(strstr(err, "fog steps") != NULL);
    snprintf(path, sizeof path, "%s/f_0000.exr", tn_test_dir);
    ck_assert(file_starts_with(path, "\x76\x2f\x31\x01", 4));
    snprintf(path, sizeof path, "%s/f_0001.exr", tn_test_dir);
    ck_assert(file_starts_with(path, "\x76\x2f\x31\x01", 4));
    ck_assert_int_eq(tn_test_count_entries(tn_test_dir), 3);
    /* A folder that does not exist: a runtime error naming the cause, nothing written. */
    rc = teagen("--width 8 --height 8 -o nowhere/a.png");
    ck_assert_msg(rc == 1, "missing folder exited %d: %s", rc, err);
    ck_assert_str_eq(err, "teagen: nowhere/a.png: no such file or directory\n");
    ck_assert_int_eq(tn_test_count_entries(tn_test_dir), 3);
    /* To stdout with --format; an extension-less file with --format. */
    rc = teagen("--width 24 --height 16 --no-fog --format png -o - > s.png");
    ck_assert_msg(rc == 0 && err[0] == '\0', "-o - failed: %s", err);
    snprintf(path, sizeof path, "%s/s.png", tn_test_dir);
    ck_assert(file_starts_with(path, "\x89PNG", 4));
    rc = teagen("--width 24 --height 16 --no-fog --format exr -o image");
    ck_assert_msg(rc == 0, "--format exr failed: %s", err);
    snprintf(path, sizeof path, "%s/image", tn_test_dir);
    ck_assert(file_starts_with(path, "\x76\x2f\x31\x01", 4));
    ck_assert_int_eq(tn_test_count_entries(tn_test_dir), 5);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("render");
    TCase *r = tcase_create("render"), *c = tcase_create("cli");
    tcase_set_timeout(r, 300);
    tcase_set_timeout(c, 300);
    tcase_add_test(r, render_same_bits_for_any_thread_count);
    tcase_add_test(r, fog_changes_only_what_is_behind_it);
    tcase_add_test(r, camera_inside_the_fog);
    tcase_add_test(r, step_scales_the_work_and_key_changes_the_fog);
    tcase_add_test(r, render_reports_progress);
    tcase_add_test(r, probes_cast_the_same_rays);
    tcase_add_test(r, packets_equal_ray_by_ray);
    tcase_add_test(r, box_lanes_equal_scalar);
    tcase_add_test(r, tile_albedo16_equals_points);
    tcase_add_test(r, rust_bake_equal_across_variants);
    tcase_add_test(r, frames_equal_across_variants_and_threads);
    tcase_add_checked_fixture(c, tn_test_dir_setup, tn_test_dir_teardown);
    tcase_add_test(c, cli_rejects_bad_parameters);
    tcase_add_test(c, cli_writes_images);
    suite_add_tcase(s, r);
    suite_add_tcase(s, c);
    return s;
}

int main(void)
{
    return tn_test_run(suite());
}
