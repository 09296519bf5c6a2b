/* scene.c - the paper's scene as Embree 3 triangle meshes.
 *
 * Three Embree scenes share the same shapes: the full one for camera, reflected and refracted
 * rays; an opaque one (floor, box) for shadow rays; and the crystal alone, whose shadow is
 * only partial. Separate scenes, rather than ray masks, work whatever Embree was built with. */
#include <string.h>

#include "fog/scene.h"

/* Embree reports errors here; the first one is kept and turned into TN_ERR_EMBREE. Nothing is
 * printed: the library never prints. */
static void on_error(void *user, enum RTCError code, const char *str)
{
    struct tn_render_scene *s = user;
    (void)str;
    if (s->err_lock_ok)
        pthread_mutex_lock(&s->err_lock);
    if (s->err == RTC_ERROR_NONE)
        s->err = code;
    if (s->err_lock_ok)
        pthread_mutex_unlock(&s->err_lock);
}

tn_status tn__scene_status(struct tn_render_scene *s)
{
    enum RTCError e;
    if (!s->dev)
        return TN_ERR_EMBREE;
    e = rtcGetDeviceError(s->dev);
    if (s->err_lock_ok)
        pthread_mutex_lock(&s->err_lock);
    if (s->err == RTC_ERROR_NONE)
        s->err = e;
    e = s->err;
    if (s->err_lock_ok)
        pthread_mutex_unlock(&s->err_lock);
    if (e == RTC_ERROR_NONE)
        return TN_OK;
    return e == RTC_ERROR_OUT_OF_MEMORY ? TN_ERR_NOMEM : TN_ERR_EMBREE;
}

/* A triangle mesh from vertex and index arrays, attached to sc under id. */
static tn_status add_mesh(struct tn_render_scene *s, RTCScene sc, unsigned id, const float *v,
                          unsigned nv, const unsigned *idx, unsigned nt)
{
    RTCGeometry g = rtcNewGeometry(s->dev, RTC_GEOMETRY_TYPE_TRIANGLE);
    float *vb;
    unsigned *ib;
    if (!g)
        return TN_ERR_EMBREE;
    vb = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                 3 * sizeof(float), nv);
    ib = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                 3 * sizeof(unsigned), nt);
    if (!vb || !ib) {
        rtcReleaseGeometry(g);
        return TN_ERR_EMBREE;
    }
    memcpy(vb, v, 3 * sizeof(float) * nv);
    memcpy(ib, idx, 3 * sizeof(unsigned) * nt);
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(sc, g, id);
    rtcReleaseGeometry(g); /* the scene holds it now */
    return tn__scene_status(s);
}

/* Quads a, b, c, d (counter-clockwise seen from outside) as triangles (a, b, c), (a, c, d). */
static void quad(unsigned *idx, unsigned base)
{
    idx[0] = base;
    idx[1] = base + 1;
    idx[2] = base + 2;
    idx[3] = base;
    idx[4] = base + 2;
    idx[5] = base + 3;
}

static tn_status add_floor(struct tn_render_scene *s, RTCScene sc)
{
    const float h = TN__FLOOR_HALF, y = TN_RENDER_FLOOR_Y;
    const float v[12] = {-h, y, -h, -h, y, h, h, y, h, h, y, -h};
    unsigned idx[6];
    quad(idx, 0);
    return add_mesh(s, sc, OBJ_FLOOR, v, 4, idx, 2);
}

/* The box (-2, 0, -2)..(2, 7, 2), four vertices per face in the face order of scene.h. */
static tn_status add_box(struct tn_render_scene *s, RTCScene sc)
{
    static const float c[BOX_FACES][4][3] = {
        {{2, 0, -2}, {2, 7, -2}, {2, 7, 2}, {2, 0, 2}},         /* +x */
        {{-2, 0, 2}, {-2, 7, 2}, {-2, 7, -2}, {-2, 0, -2}},     /* -x */
        {{2, 0, 2}, {2, 7, 2}, {-2, 7, 2}, {-2, 0, 2}},         /* +z */
        {{-2, 0, -2}, {-2, 7, -2}, {2, 7, -2}, {2, 0, -2}},     /* -z */
        {{-2, 7, -2}, {-2, 7, 2}, {2, 7, 2}, {2, 7, -2}},       /* +y */
        {{-2, 0, -2}, {2, 0, -2}, {2, 0, 2}, {-2, 0, 2}}};      /* -y */
    unsigned idx[BOX_FACES * 6], f;
    for (f = 0; f < BOX_FACES; f++)
        quad(idx + 6 * f, 4 * f);
    return add_mesh(s, sc, OBJ_BOX, &c[0][0][0], 4 * BOX_FACES, idx, 2 * BOX_FACES);
}

/* The crystal: a hexagonal prism of radius 1 about (-1.4, -3.7), y 0..3.5. Sides first (two
 * triangles each), then the top fan, then the bottom fan; outward normals go to glass_n. */
static tn_status add_glass(struct tn_render_scene *s, RTCScene sc)
{
    const double cx = -1.4, cz = -3.7, r = 1.0, top = 3.5, pi = 3.14159265358979323846;
    float v[4 * GLASS_SIDES * 3];
    unsigned idx[GLASS_PRIMS * 3], k, t = 0;
    for (k = 0; k < GLASS_SIDES; k++) {
        double a = 2.0 * pi * k / GLASS_SIDES;
        float x = (float)(cx + r * cos(a)), z = (float)(cz + r * sin(a));
        float *b = v + 3 * k, *u = v + 3 * (k + GLASS_SIDES);
        b[0] = u[0] = x;
        b[2] = u[2] = z;
        b[1] = 0.0f;
        u[1] = (float)top;
    }
    for (k = 0; k < GLASS_SIDES; k++) {
        unsigned k1 = (k + 1) % GLASS_SIDES, j;
        double a = 2.0 * pi * (k + 0.5) / GLASS_SIDES;
        unsigned tri[6] = {k, k + GLASS_SIDES, k1 + GLASS_SIDES, k, k1 + GLASS_SIDES, k1};
        for (j = 0; j < 6; j++)
            idx[3 * t + j] = tri[j];
        for (j = 0; j < 2; j++) {
            s->glass_n[t + j][0] = (float)cos(a);
            s->glass_n[t + j][1] = 0.0f;
            s->glass_n[t + j][2] = (float)sin(a);
        }
        t += 2;
    }
    for (k = 1; k + 1 < GLASS_SIDES; k++, t++) { /* top */
        idx[3 * t] = GLASS_SIDES;
        idx[3 * t + 1] = GLASS_SIDES + k + 1;
        idx[3 * t + 2] = GLASS_SIDES + k;
        s->glass_n[t][0] = s->glass_n[t][2] = 0.0f;
        s->glass_n[t][1] = 1.0f;
    }
    for (k = 1; k + 1 < GLASS_SIDES; k++, t++) { /* bottom */
        idx[3 * t] = 0;
        idx[3 * t + 1] = k;
        idx[3 * t + 2] = k + 1;
        s->glass_n[t][0] = s->glass_n[t][2] = 0.0f;
        s->glass_n[t][1] = -1.0f;
    }
    s->glass_lo[0] = (float)(cx - r) - 1e-3f;
    s->glass_lo[1] = -1e-3f;
    s->glass_lo[2] = (float)(cz - r) - 1e-3f;
    s->glass_hi[0] = (float)(cx + r) + 1e-3f;
    s->glass_hi[1] = (float)top + 1e-3f;
    s->glass_hi[2] = (float)(cz + r) + 1e-3f;
    return add_mesh(s, sc, OBJ_GLASS, v, 2 * GLASS_SIDES, idx, GLASS_PRIMS);
}

static tn_status new_scene(struct tn_render_scene *s, RTCScene *out)
{
    *out = rtcNewScene(s->dev);
    if (!*out)
        return TN_ERR_EMBREE;
    rtcSetSceneBuildQuality(*out, RTC_BUILD_QUALITY_HIGH);
    return tn__scene_status(s);
}

tn_status tn__scene_build(struct tn_render_scene *s)
{
    /* One build thread: the scene is tiny, and rendering uses the library's own threads. */
    s->dev = rtcNewDevice("threads=1");
    if (!s->dev)
        return rtcGetDeviceError(NULL) == RTC_ERROR_OUT_OF_MEMORY ? TN_ERR_NOMEM : TN_ERR_EMBREE;
    rtcSetDeviceErrorFunction(s->dev, on_error, s);
    TN_TRY(new_scene(s, &s->all));
    TN_TRY(new_scene(s, &s->opaque));
    TN_TRY(new_scene(s, &s->glass));
    TN_TRY(add_floor(s, s->all));
    TN_TRY(add_box(s, s->all));
    TN_TRY(add_glass(s, s->all));
    TN_TRY(add_floor(s, s->opaque));
    TN_TRY(add_box(s, s->opaque));
    TN_TRY(add_glass(s, s->glass));
    rtcCommitScene(s->all);
    rtcCommitScene(s->opaque);
    rtcCommitScene(s->glass);
    return tn__scene_status(s);
}

void tn__scene_release(struct tn_render_scene *s)
{
    if (s->all)
        rtcReleaseScene(s->all);
    if (s->opaque)
        rtcReleaseScene(s->opaque);
    if (s->glass)
        rtcReleaseScene(s->glass);
    if (s->dev)
        rtcReleaseDevice(s->dev);
    s->all = s->opaque = s->glass = NULL;
    s->dev = NULL;
}
