/* trace.c - shading: fog along every ray segment, tiles, rusty mirror, glass, sky, shadows.
 *
 * Fog model: emission-absorption with a constant source (the fog's colour, lit by the sky). For
 * a constant source the per-step compositing L += T (1 - e^(-sigma dt)) C, T *= e^(-sigma dt)
 * telescopes to C (1 - T_end), so the marcher only sums optical depth and the exponential is
 * taken once per segment. Every segment is clipped to the fog box analytically, so rays that
 * start inside the fog (a camera in it, rays reflected off the box's foot) march from their
 * origin, and rays inside the glass do not march at all. */
#include <stdlib.h>

#include "fog/textures.h"
#include "fog/trace.h"

#define MAX_DEPTH 8
#define CUTOFF TN__CUTOFF
#define TAU_STOP 6.9f          /* transmittance under 1/1000: the rest is hidden */
#define EPS TN__EPS
#define GLASS_IOR 1.4f
#define GOLDEN 0.618034f

static const v3 GLASS_ABSORB = {0.30f, 0.06f, 0.14f}; /* Beer: per unit inside the crystal */
static const v3 GLASS_SHADOW = {0.50f, 0.72f, 0.66f};
#define BOX_N TN__BOX_N

static void to3(v3 a, float f[3])
{
    f[0] = a.x;
    f[1] = a.y;
    f[2] = a.z;
}

/* Optical depth of the fog along o + t d, t in [t0, t1]; 0 outside the fog box. */
static float fog_tau(tn__tracer *t, v3 o, v3 d, float t0, float t1, float jit)
{
    tn__seg s;
    to3(o, s.o);
    to3(d, s.d);
    if (!tn__fog_clip(s.o, s.d, t0, t1, &s.ta, &s.tb))
        return 0.0f;
    s.dt = t->step;
    s.inv_dt = t->inv_step;
    s.jit = jit;
    return tn__fog_depth(&t->fog, &s, TAU_STOP, &t->steps);
}

void tn__tracer_prepare(tn__tracer *t)
{
    t->sun = v3_norm(LIGHT_POS);
}

static v3 sky(const tn__tracer *t, v3 d)
{
    const v3 zenith = {0.20f, 0.38f, 0.74f}, horizon = {0.78f, 0.83f, 0.90f};
    const v3 ground = {0.34f, 0.33f, 0.31f};
    v3 l = t->sun, c;
    float cs, c2, c8, c64;
    if (d.y >= 0.0f)
        c = v3_lerp(horizon, zenith, sqrtf(d.y));
    else
        c = v3_lerp(horizon, ground, sqrtf(-d.y));
    cs = v3_dot(d, l);
    if (cs > 0.0f) { /* sun glow: cheap powers by squaring */
        c2 = cs * cs;
        c8 = c2 * c2 * c2 * c2;
        c64 = c8 * c8 * c8 * c8 * c8 * c8 * c8 * c8;
        c = v3_madd(c, v3_make(1.0f, 0.9f, 0.7f), 0.15f * c8 + 0.6f * c64);
    }
    return c;
}

/* The shadow ray of a point p with normal n: origin o, unit direction l to the light, and the
 * light's distance. Shared by the single and the packet query, so both see the same ray. */
static void shadow_ray(v3 p, v3 n, v3 *o, v3 *l, float *dist)
{
    v3 to = v3_sub(LIGHT_POS, p);
    *dist = sqrtf(v3_dot(to, to));
    *l = v3_scale(to, 1.0f / *dist);
    *o = v3_madd(p, n, EPS);
}

/* Whether the segment o + t l, 0 <= t <= dist, meets the crystal's bounds: only then can the
 * crystal shadow it, so only then is it asked. */
static int near_glass(const struct tn_render_scene *sc, v3 o, v3 l, float dist)
{
    float so[3], sd[3], lo = 0.0f, hi = dist;
    int a;
    to3(o, so);
    to3(l, sd);
    for (a = 0; a < 3; a++) {
        float inv, ta, tb;
        if (sd[a] == 0.0f) {
            if (so[a] < sc->glass_lo[a] || so[a] > sc->glass_hi[a])
                return 0;
            continue;
        }
        inv = 1.0f / sd[a];
        ta = (sc->glass_lo[a] - so[a]) * inv;
        tb = (sc->glass_hi[a] - so[a]) * inv;
        if (ta > tb) {
            float x = ta;
            ta = tb;
            tb = x;
        }
        lo = ta > lo ? ta : lo;
        hi = tb < hi ? tb : hi;
        if (lo > hi)
            return 0;
    }
    return 1;
}

static void prelight(tn__tracer *t, const float *ox, const float *oy, const float *oz,
                     const v3 dirs[16], const unsigned *geomv, const unsigned *primv,
                     const float *th, unsigned want, tn__prelit pre[16]);

static void ray1(struct RTCRay *r, v3 o, v3 d, float tfar)
{
    r->org_x = o.x;
    r->org_y = o.y;
    r->org_z = o.z;
    r->dir_x = d.x;
    r->dir_y = d.y;
    r->dir_z = d.z;
    r->tnear = 0.0f;
    r->tfar = tfar;
    r->time = 0.0f;
    r->mask = 0xFFFFFFFFu;
    r->id = 0;
    r->flags = 0;
}

/* The light's transmission along a shadow ray through the box and the crystal (not the fog). */
static v3 occlusion(tn__tracer *t, v3 o, v3 l, float dist)
{
    struct RTCRay r;
    ray1(&r, o, l, dist);
    rtcOccluded1(t->sc->opaque, &t->ictx, &r);
    t->rays++;
    if (r.tfar < 0.0f)
        return v3_make(0.0f, 0.0f, 0.0f);
    if (near_glass(t->sc, o, l, dist)) {
        ray1(&r, o, l, dist);
        rtcOccluded1(t->sc->glass, &t->ictx, &r);
        t->rays++;
        if (r.tfar < 0.0f)
            return GLASS_SHADOW;
    }
    return v3_make(1.0f, 1.0f, 1.0f);
}

/* light_at in two halves, so that the shadow rays of many points can go in packets: what is
 * asked of the light at p (normal n), then, with vis found, the light. */
typedef struct light_q {
    v3 o, l, vis; /* the shadow ray; vis: the occlusion, when asked or known */
    float dist, ndl;
    int ask; /* the occlusion is to be queried */
    int dark; /* p faces away: black */
} light_q;

static void light_ask(const tn__tracer *t, v3 p, v3 n, light_q *q)
{
    shadow_ray(p, n, &q->o, &q->l, &q->dist);
    q->ndl = v3_dot(n, q->l);
    q->dark = q->ndl <= 0.0f;
    q->ask = 0;
    if (q->dark)
        return;
    if (t->pre && t->pre->p.x == p.x && t->pre->p.y == p.y && t->pre->p.z == p.z &&
        t->pre->n.x == n.x && t->pre->n.y == n.y && t->pre->n.z == n.z)
        q->vis = t->pre->vis;
    else
        q->ask = 1;
}

static v3 light_value(tn__tracer *t, const light_q *q, float jit)
{
    v3 vis = q->vis;
    if (q->dark)
        return v3_make(0.0f, 0.0f, 0.0f);
    if (vis.x + vis.y + vis.z > 0.0f && t->fog_on && t->fog_shadows)
        vis = v3_scale(vis, expf(-fog_tau(t, q->o, q->l, 0.0f, q->dist, jit)));
    return v3_scale(v3_mul(LIGHT_COL, vis), q->ndl);
}

/* Light reaching p (normal n): shadow rays ignore the fog unless fog_shadows. The occlusion of
 * a camera ray's hit comes from the packet query when it was made for this very point. */
static v3 light_at(tn__tracer *t, v3 p, v3 n, v3 *l_out, float jit)
{
    light_q q;
    light_ask(t, p, n, &q);
    *l_out = q.l;
    if (q.ask)
        q.vis = occlusion(t, q.o, q.l, q.dist);
    return light_value(t, &q, jit);
}

static v3 trace_ray(tn__tracer *t, v3 o, v3 d, int depth, float weight, int inside, float jit,
                    float dist);

static v3 reflect(v3 d, v3 n)
{
    return v3_madd(d, n, -2.0f * v3_dot(d, n));
}

/* The shading normal of a hit: the face's outward normal, turned against the ray for glass
 * (whose inside is lit from inside). */
static v3 hit_normal(const struct tn_render_scene *sc, unsigned geom, unsigned prim, v3 d)
{
    v3 n;
    if (geom == OBJ_FLOOR)
        return v3_make(0.0f, 1.0f, 0.0f);
    if (geom == OBJ_BOX)
        return v3_make(BOX_N[prim / 2u][0], BOX_N[prim / 2u][1], BOX_N[prim / 2u][2]);
    n = v3_make(sc->glass_n[prim][0], sc->glass_n[prim][1], sc->glass_n[prim][2]);
    return v3_dot(d, n) < 0.0f ? n : v3_scale(n, -1.0f);
}

/* The floor's albedo at p, seen from direction d after a path of dist. */
static v3 floor_albedo(tn__tracer *t, v3 p, v3 d, float dist)
{
    float cosv = fabsf(d.y) > 0.15f ? fabsf(d.y) : 0.15f;
    float foot = dist * t->pix_angle / sqrtf(cosv);
    return tn__tile_albedo(t->tile_key, t->rounds, p.x, p.z, foot, &t->tiles);
}

static v3 shade_floor(tn__tracer *t, v3 p, v3 d, float dist, float jit)
{
    v3 n = hit_normal(t->sc, OBJ_FLOOR, 0, d), l;
    v3 alb = floor_albedo(t, p, d, dist);
    return v3_mul(alb, v3_add(AMBIENT, light_at(t, p, n, &l, jit)));
}

/* The rusty mirror in two halves around its reflected ray, so that a packet of camera rays
 * can trace and march the reflections of all its box hits together. */
typedef struct box_hit {
    v3 n, l, lit, c, r, fres;
    float rust, w;  /* w: the reflected ray's weight */
    int done, trace; /* done: c is the colour (all rust); trace: the reflection is traced */
} box_hit;

/* box_front without the light: b->c is the rust's colour, unlit (box_lit lights it). */
static void box_unlit(const tn__tracer *t, v3 p, v3 d, int face, int depth, float weight,
                      box_hit *b)
{
    const v3 rust_dark = RUST_DARK, rust_bright = RUST_BRIGHT;
    float field, cosi, m, m5;
    b->n = hit_normal(t->sc, OBJ_BOX, 2u * (unsigned)face, d);
    field = tn__rust_at(t->sc, face, p);
    b->rust = smoothstepf(0.03f, 0.11f, field + 0.22f * (1.0f - p.y * (1.0f / 7.0f)) - 0.12f);
    cosi = -v3_dot(d, b->n);
    b->r = reflect(d, b->n);
    b->c = v3_lerp(rust_dark, rust_bright, clampf(0.5f + 2.0f * (field - 0.1f), 0.0f, 1.0f));
    b->done = b->rust >= 1.0f;
    b->trace = 0;
    if (b->done)
        return;
    /* Schlick's Fresnel for a metal, a little duller next to rust. */
    m = 1.0f - clampf(cosi, 0.0f, 1.0f);
    m5 = m * m * m * m * m;
    b->fres = v3_add(STEEL, v3_scale(v3_sub(v3_make(1.0f, 1.0f, 1.0f), STEEL), m5));
    b->fres = v3_scale(b->fres, 1.0f - 0.35f * smoothstepf(-0.1f, 0.1f, field));
    b->w = weight * (1.0f - b->rust) * b->fres.x;
    b->trace = depth + 1 < MAX_DEPTH && b->w > CUTOFF;
}

/* The light lit (direction l) at the box hit of b. */
static void box_lit(box_hit *b, v3 lit, v3 l)
{
    b->lit = lit;
    b->l = l;
    b->c = v3_mul(b->c, v3_add(AMBIENT, b->lit));
}

static void box_front(tn__tracer *t, v3 p, v3 d, int face, int depth, float weight, float jit,
                      box_hit *b)
{
    v3 l, lit;
    box_unlit(t, p, d, face, depth, weight, b);
    lit = light_at(t, p, b->n, &l, jit);
    box_lit(b, lit, l);
}

/* refl: the reflected ray's radiance, when b->trace. */
static v3 box_back(const tn__tracer *t, const box_hit *b, int depth, v3 refl)
{
    v3 metal;
    float spec;
    if (b->done)
        return b->c;
    metal = depth + 1 < MAX_DEPTH ? v3_make(0.0f, 0.0f, 0.0f) : v3_mul(b->fres, sky(t, b->r));
    if (b->trace)
        metal = v3_mul(b->fres, refl);
    spec = v3_dot(b->r, b->l);
    if (spec > 0.0f && b->lit.x + b->lit.y + b->lit.z > 0.0f) {
        float s2 = spec * spec, s8 = s2 * s2 * s2 * s2, s64 = s8 * s8 * s8 * s8 * s8 * s8 * s8 * s8;
        metal = v3_madd(metal, v3_mul(b->fres, LIGHT_COL), 3.0f * s64);
    }
    return v3_lerp(metal, b->c, b->rust);
}

static v3 shade_box(tn__tracer *t, v3 p, v3 d, int face, int depth, float weight, float jit,
                    float dist)
{
    box_hit b;
    v3 refl = v3_make(0.0f, 0.0f, 0.0f);
    box_front(t, p, d, face, depth, weight, jit, &b);
    if (b.trace)
        refl = trace_ray(t, v3_madd(p, b.n, EPS), b.r, depth + 1, b.w, 0, jit, dist);
    return box_back(t, &b, depth, refl);
}

/* The crystal at a hit: its shading normal, the Fresnel reflectance f and the reflected and
 * refracted directions (both the reflection under total internal reflection). */
typedef struct glass_hit {
    v3 n, refl, refr;
    float f;
    int entering;
} glass_hit;

static void glass_front(const tn__tracer *t, v3 d, unsigned prim, glass_hit *g)
{
    v3 no = v3_make(t->sc->glass_n[prim][0], t->sc->glass_n[prim][1], t->sc->glass_n[prim][2]);
    int entering = v3_dot(d, no) < 0.0f;
    v3 n = hit_normal(t->sc, OBJ_GLASS, prim, d);
    float n1 = entering ? 1.0f : GLASS_IOR, n2 = entering ? GLASS_IOR : 1.0f, eta = n1 / n2;
    float cosi = -v3_dot(d, n), k = 1.0f - eta * eta * (1.0f - cosi * cosi), f = 1.0f;
    v3 refl = reflect(d, n), refr = refl;
    if (k > 0.0f) { /* exact dielectric Fresnel; otherwise total internal reflection */
        float cost = sqrtf(k);
        float rs = (n1 * cosi - n2 * cost) / (n1 * cosi + n2 * cost);
        float rp = (n1 * cost - n2 * cosi) / (n1 * cost + n2 * cosi);
        f = 0.5f * (rs * rs + rp * rp);
        refr = v3_norm(v3_add(v3_scale(d, eta), v3_scale(n, eta * cosi - cost)));
    }
    g->n = n;
    g->refl = refl;
    g->refr = refr;
    g->f = f;
    g->entering = entering;
}

/* The light's glint (light lit from direction l) added to c, for a ray entering the crystal. */
static v3 glass_glint(const glass_hit *g, v3 c, v3 lit, v3 l)
{
    float s = v3_dot(g->refl, l);
    if (s > 0.0f) {
        float s2 = s * s, s8 = s2 * s2 * s2 * s2, s64 = s8 * s8 * s8 * s8 * s8 * s8 * s8 * s8;
        c = v3_madd(c, lit, 4.0f * g->f * s64 * s64);
    }
    return c;
}

static v3 shade_glass(tn__tracer *t, v3 p, v3 d, unsigned prim, int depth, float weight,
                      float jit, float dist)
{
    glass_hit g;
    v3 c = v3_make(0.0f, 0.0f, 0.0f);
    glass_front(t, d, prim, &g);
    if (depth + 1 >= MAX_DEPTH) /* out of bounces (light caught by internal reflection) */
        return sky(t, d);
    if (weight * g.f > CUTOFF)
        c = v3_scale(trace_ray(t, v3_madd(p, g.n, EPS), g.refl, depth + 1, weight * g.f,
                               !g.entering, jit, dist),
                     g.f);
    if (g.f < 1.0f && weight * (1.0f - g.f) > CUTOFF)
        c = v3_madd(c,
                    trace_ray(t, v3_madd(p, g.n, -EPS), g.refr, depth + 1, weight * (1.0f - g.f),
                              g.entering, jit, dist),
                    1.0f - g.f);
    if (g.entering) {
        v3 l, lit = light_at(t, p, g.n, &l, jit);
        c = glass_glint(&g, c, lit, l);
    }
    return c;
}

/* shade_ray up to its surface: the fog's transmittance *tr over the segment (th made infinite
 * for a miss), then 1 with the radiance in *res when the fog hides the rest or the ray misses;
 * else 0 with the hit *p and *jit moved on for the path's later segments. */
static int ray_start(tn__tracer *t, v3 o, v3 d, float weight, int inside, float *jit,
                     unsigned geom, float *th, const float *tau, float *tr, v3 *p, v3 *res)
{
    *tr = 1.0f;
    if (geom == RTC_INVALID_GEOMETRY_ID)
        *th = INFINITY;
    if (t->fog_on && !inside) {
        *tr = expf(-(tau ? *tau : fog_tau(t, o, d, 0.0f, *th, *jit)));
        if (*tr * weight < CUTOFF) {
            *res = v3_scale(FOG_COL, 1.0f - *tr);
            return 1;
        }
    }
    if (geom == RTC_INVALID_GEOMETRY_ID) {
        *res = v3_add(v3_scale(sky(t, d), *tr), v3_scale(FOG_COL, 1.0f - *tr));
        return 1;
    }
    *p = v3_madd(o, d, *th);
    /* Later segments of this path place their fog samples differently. */
    *jit += GOLDEN;
    if (*jit >= 1.0f)
        *jit -= 1.0f;
    return 0;
}

/* shade_ray from the surface's radiance surf on: the crystal's absorption, the fog's blend. */
static v3 ray_end(v3 surf, int inside, float th, float tr)
{
    if (inside) { /* Beer-Lambert absorption over the path inside the crystal */
        surf.x *= expf(-GLASS_ABSORB.x * th);
        surf.y *= expf(-GLASS_ABSORB.y * th);
        surf.z *= expf(-GLASS_ABSORB.z * th);
    }
    return v3_add(v3_scale(surf, tr), v3_scale(FOG_COL, 1.0f - tr));
}

/* A ray whose nearest hit is known (geom RTC_INVALID_GEOMETRY_ID: none): fog over the
 * segment, then the surface, skipped once the fog hides it. inside: the ray travels inside the
 * crystal. dist: path length before o. */
static v3 shade_ray(tn__tracer *t, v3 o, v3 d, int depth, float weight, int inside, float jit,
                    float dist, unsigned geom, unsigned prim, float th, const float *tau)
{
    v3 p, surf;
    float tr;
    if (ray_start(t, o, d, weight, inside, &jit, geom, &th, tau, &tr, &p, &surf))
        return surf;
    switch (geom) {
    case OBJ_FLOOR: surf = shade_floor(t, p, d, dist + th, jit); break;
    case OBJ_BOX:
        surf = shade_box(t, p, d, (int)(prim / 2u), depth, weight * tr, jit, dist + th);
        break;
    default: surf = shade_glass(t, p, d, prim, depth, weight * tr, jit, dist + th); break;
    }
    return ray_end(surf, inside, th, tr);
}

static v3 trace_ray(tn__tracer *t, v3 o, v3 d, int depth, float weight, int inside, float jit,
                    float dist)
{
    struct RTCRayHit rh;
    rh.ray.org_x = o.x;
    rh.ray.org_y = o.y;
    rh.ray.org_z = o.z;
    rh.ray.dir_x = d.x;
    rh.ray.dir_y = d.y;
    rh.ray.dir_z = d.z;
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = INFINITY;
    rh.ray.time = 0.0f;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(t->sc->all, &t->ictx, &rh);
    t->rays++;
    return shade_ray(t, o, d, depth, weight, inside, jit, dist, rh.hit.geomID, rh.hit.primID,
                     rh.ray.tfar, NULL);
}

v3 tn__trace_hit(tn__tracer *t, v3 o, v3 d, float jit, unsigned geom, unsigned prim, float th,
                 const tn__prelit *pre, const float *tau)
{
    v3 c;
    t->pre = pre && pre->valid ? pre : NULL;
    c = shade_ray(t, o, d, 0, 1.0f, 0, jit, 0.0f, geom, prim, th, tau);
    t->pre = NULL;
    return c;
}

/* ---- ray trees in packets --------------------------------------------------------------- */

/* The rays that shade_ray's recursion would trace one by one, traced level by level instead:
 * each node is one shade_ray call; its surface's first half (ray_start and the surface's front)
 * makes its children and its light query; the children of all the trees go to Embree 16 at a
 * time, then all the shadow rays; then every node's second half runs, children before parents
 * (a child comes after its parent in the pool), with exactly the operations of the recursion,
 * so that the radiance is the same bit for bit. */
enum { W_DONE, W_FLOOR, W_BOX, W_GLASS, W_SKY };

typedef struct wnode {
    v3 o, d, p, res, alb;
    float weight, jit, dist, th, tr;
    int depth, inside, kind, child[2];
    unsigned geom, prim;
    const tn__prelit *pre; /* the tree's packet light (tn__trace_hit's pre) */
    light_q q;
    int lit; /* q is used */
    union {
        box_hit b;
        glass_hit g;
    } u;
} wnode;

#define WAVE_NODES 4096

#define WAVE_ROOTS 256

typedef struct tn__wave {
    /* the roots gathered by tn__trace_defer: camera rays, output slot rslot[i] */
    v3 rd[WAVE_ROOTS];
    float rj[WAVE_ROOTS], rth[WAVE_ROOTS], rtau[WAVE_ROOTS];
    unsigned rgeom[WAVE_ROOTS], rprim[WAVE_ROOTS], rslot[WAVE_ROOTS], nroots;
    tn__prelit rpre[WAVE_ROOTS];
    v3 eye;
    int fog;
    wnode n[WAVE_NODES];
    unsigned queue[WAVE_NODES];  /* nodes whose ray is yet to be traced, in order */
    unsigned shadow[WAVE_NODES]; /* nodes whose light is to be queried */
    unsigned count, head, tail, nshadow;
    int full;
} tn__wave;

void tn__tracer_release(tn__tracer *t)
{
    free(t->wave);
    t->wave = NULL;
}

void tn__tracer_lend(tn__tracer *t, tn__tracer *from)
{
    if (!from->wave) {
        from->wave = malloc(sizeof *from->wave);
        if (from->wave)
            from->wave->nroots = 0;
    }
    t->wave = from->wave;
}

/* A child ray of node `parent` (trace_ray's arguments), queued; -1 when the pool is full. */
static int wave_child(tn__wave *w, const wnode *parent, v3 o, v3 d, int depth, float weight,
                      int inside, float jit, float dist)
{
    wnode *c;
    if (w->count >= WAVE_NODES) {
        w->full = 1;
        return -1;
    }
    c = &w->n[w->count];
    c->o = o;
    c->d = d;
    c->depth = depth;
    c->weight = weight;
    c->inside = inside;
    c->jit = jit;
    c->dist = dist;
    c->pre = parent->pre;
    w->queue[w->tail++] = w->count;
    return (int)w->count++;
}

static void wave_light(tn__tracer *t, tn__wave *w, unsigned i, v3 p, v3 n)
{
    wnode *x = &w->n[i];
    t->pre = x->pre;
    light_ask(t, p, n, &x->q);
    t->pre = NULL;
    x->lit = 1;
    if (x->q.ask)
        w->shadow[w->nshadow++] = i;
}

/* Node i's first half, once its hit is known (tau: the fog's depth, or NULL). */
static void wave_front(tn__tracer *t, tn__wave *w, unsigned i, const float *tau)
{
    wnode *x = &w->n[i];
    float jit = x->jit, th = x->th;
    x->lit = 0;
    x->child[0] = x->child[1] = -1;
    if (ray_start(t, x->o, x->d, x->weight, x->inside, &jit, x->geom, &th, tau, &x->tr, &x->p,
                  &x->res)) {
        x->kind = W_DONE;
        return;
    }
    x->th = th;
    switch (x->geom) {
    case OBJ_FLOOR:
        x->kind = W_FLOOR;
        x->alb = floor_albedo(t, x->p, x->d, x->dist + th);
        wave_light(t, w, i, x->p, hit_normal(t->sc, OBJ_FLOOR, 0, x->d));
        break;
    case OBJ_BOX:
        x->kind = W_BOX;
        box_unlit(t, x->p, x->d, (int)(x->prim / 2u), x->depth, x->weight * x->tr, &x->u.b);
        wave_light(t, w, i, x->p, x->u.b.n);
        if (x->u.b.trace)
            x->child[0] = wave_child(w, x, v3_madd(x->p, x->u.b.n, EPS), x->u.b.r, x->depth + 1,
                                     x->u.b.w, 0, jit, x->dist + th);
        break;
    default: {
        const float wt = x->weight * x->tr;
        glass_front(t, x->d, x->prim, &x->u.g);
        if (x->depth + 1 >= MAX_DEPTH) { /* shade_glass's sky */
            x->kind = W_SKY;
            x->res = sky(t, x->d);
            break;
        }
        x->kind = W_GLASS;
        if (wt * x->u.g.f > CUTOFF)
            x->child[0] = wave_child(w, x, v3_madd(x->p, x->u.g.n, EPS), x->u.g.refl, x->depth + 1,
                                     wt * x->u.g.f, !x->u.g.entering, jit, x->dist + th);
        if (x->u.g.f < 1.0f && wt * (1.0f - x->u.g.f) > CUTOFF)
            x->child[1] = wave_child(w, x, v3_madd(x->p, x->u.g.n, -EPS), x->u.g.refr,
                                     x->depth + 1, wt * (1.0f - x->u.g.f), x->u.g.entering, jit,
                                     x->dist + th);
        if (x->u.g.entering)
            wave_light(t, w, i, x->p, x->u.g.n);
        break;
    }
    }
    w->n[i].jit = jit; /* the light's fog and the children's segments use the moved jitter */
}

/* Node i's second half: its radiance, its children's known. */
static void wave_back(tn__tracer *t, tn__wave *w, unsigned i)
{
    wnode *x = &w->n[i];
    v3 surf, lit = v3_make(0.0f, 0.0f, 0.0f);
    if (x->kind == W_DONE)
        return;
    if (x->lit)
        lit = light_value(t, &x->q, x->jit);
    switch (x->kind) {
    case W_FLOOR: surf = v3_mul(x->alb, v3_add(AMBIENT, lit)); break;
    case W_BOX:
        box_lit(&x->u.b, lit, x->q.l);
        surf = box_back(t, &x->u.b, x->depth,
                        x->child[0] >= 0 ? w->n[x->child[0]].res : v3_make(0.0f, 0.0f, 0.0f));
        break;
    case W_SKY: surf = x->res; break;
    default:
        surf = v3_make(0.0f, 0.0f, 0.0f);
        if (x->child[0] >= 0)
            surf = v3_scale(w->n[x->child[0]].res, x->u.g.f);
        if (x->child[1] >= 0)
            surf = v3_madd(surf, w->n[x->child[1]].res, 1.0f - x->u.g.f);
        if (x->u.g.entering)
            surf = glass_glint(&x->u.g, surf, lit, x->q.l);
        break;
    }
    x->res = ray_end(surf, x->inside, x->th, x->tr);
}

/* The queued rays, 16 at a time, until no node makes more. */
static void wave_trace(tn__tracer *t, tn__wave *w)
{
    while (w->head < w->tail) {
        RTC_ALIGN(64) int rv[16];
        struct RTCRayHit16 r;
        unsigned n = w->tail - w->head < 16u ? w->tail - w->head : 16u, i;
        for (i = 0; i < 16; i++) {
            const wnode *x = &w->n[w->queue[w->head + (i < n ? i : 0)]];
            rv[i] = i < n ? -1 : 0;
            tn__rayhit16_lane(&r, i, x->o, x->d);
        }
        rtcIntersect16(rv, t->sc->all, &t->ictx, &r);
        for (i = 0; i < n; i++) {
            const unsigned k = w->queue[w->head + i];
            w->n[k].geom = r.hit.geomID[i];
            w->n[k].prim = r.hit.primID[i];
            w->n[k].th = r.ray.tfar[i];
            t->rays++;
        }
        /* the fronts may queue more: the next level's rays come after this one's */
        for (i = 0; i < n; i++)
            wave_front(t, w, w->queue[w->head + i], NULL);
        w->head += n;
    }
}

/* The queued light queries as occlusion() makes them, 16 at a time: the box, then the crystal
 * for the rays that pass near it. */
static void wave_shadows(tn__tracer *t, tn__wave *w)
{
    unsigned s0;
    for (s0 = 0; s0 < w->nshadow; s0 += 16) {
        RTC_ALIGN(64) int sv[16];
        struct RTCRay16 sh;
        unsigned n = w->nshadow - s0 < 16u ? w->nshadow - s0 : 16u, i;
        int any = 0;
        for (i = 0; i < 16; i++) {
            const light_q *q = &w->n[w->shadow[s0 + (i < n ? i : 0)]].q;
            sv[i] = i < n ? -1 : 0;
            tn__ray16_lane(&sh, i, q->o, q->l, q->dist);
        }
        rtcOccluded16(sv, t->sc->opaque, &t->ictx, &sh);
        for (i = 0; i < n; i++) {
            light_q *q = &w->n[w->shadow[s0 + i]].q;
            t->rays++;
            q->vis = v3_make(1.0f, 1.0f, 1.0f);
            if (sh.tfar[i] < 0.0f) {
                q->vis = v3_make(0.0f, 0.0f, 0.0f);
                sv[i] = 0;
                continue;
            }
            sv[i] = near_glass(t->sc, q->o, q->l, q->dist) ? -1 : 0;
            any |= sv[i];
        }
        if (!any)
            continue;
        for (i = 0; i < n; i++)
            sh.tfar[i] = w->n[w->shadow[s0 + i]].q.dist;
        rtcOccluded16(sv, t->sc->glass, &t->ictx, &sh);
        for (i = 0; i < n; i++)
            if (sv[i]) {
                t->rays++;
                if (sh.tfar[i] < 0.0f)
                    w->n[w->shadow[s0 + i]].q.vis = GLASS_SHADOW;
            }
    }
}

/* Roots 0 .. n-1 of the pool set (their shade_ray arguments): their trees, traced together;
 * 0, having changed nothing of t, when they outgrow the pool. */
static int wave_run(tn__tracer *t, tn__wave *w, unsigned n, const float *tau)
{
    const uint64_t rays = t->rays, steps = t->steps;
    unsigned i;
    w->count = n;
    w->head = w->tail = w->nshadow = 0;
    w->full = 0;
    for (i = 0; i < n; i++) /* the roots first: their children come after them all */
        wave_front(t, w, i, tau ? &tau[i] : NULL);
    wave_trace(t, w);
    if (w->full) {
        t->rays = rays;
        t->steps = steps;
        return 0;
    }
    wave_shadows(t, w);
    for (i = w->count; i-- > 0;)
        wave_back(t, w, i);
    return 1;
}

/* shade_ray of n <= 16 rays whose nearest hits are known, their trees traced together: root i
 * is ray (o[i], d[i]) at depth, weight w[i], jitter jit[i], path length dist[i] before o[i],
 * hit geom[i] prim[i] th[i], fog depth tau[i] (tau NULL: marched here), light pre[i] (NULL:
 * none). Returns 0, having changed nothing, when the trees outgrow the pool. */
static int wave_shade(tn__tracer *t, unsigned n, const v3 *o, const v3 *d, int depth,
                      const float *w, const float *jit, const float *dist, const unsigned *geom,
                      const unsigned *prim, const float *th, const float *tau,
                      const tn__prelit *const *pre, v3 *out)
{
    tn__wave *wv = t->wave;
    unsigned i;
    if (!wv)
        return 0;
    for (i = 0; i < n; i++) {
        wnode *x = &wv->n[i];
        x->o = o[i];
        x->d = d[i];
        x->depth = depth;
        x->weight = w[i];
        x->inside = 0;
        x->jit = jit[i];
        x->dist = dist[i];
        x->geom = geom[i];
        x->prim = prim[i];
        x->th = th[i];
        x->pre = pre[i];
    }
    if (!wave_run(t, wv, n, tau))
        return 0;
    for (i = 0; i < n; i++)
        out[i] = wv->n[i].res;
    return 1;
}

/* The deferred camera roots r0 .. r0 + n - 1, as tn__trace_hit would shade them, to out[slot]. */
static int wave_roots(tn__tracer *t, tn__wave *w, unsigned r0, unsigned n, v3 *out)
{
    unsigned i;
    for (i = 0; i < n; i++) {
        wnode *x = &w->n[i];
        const unsigned r = r0 + i;
        x->o = w->eye;
        x->d = w->rd[r];
        x->depth = 0;
        x->weight = 1.0f;
        x->inside = 0;
        x->jit = w->rj[r];
        x->dist = 0.0f;
        x->geom = w->rgeom[r];
        x->prim = w->rprim[r];
        x->th = w->rth[r];
        x->pre = w->rpre[r].valid ? &w->rpre[r] : NULL;
    }
    if (!wave_run(t, w, n, w->fog ? &w->rtau[r0] : NULL))
        return 0;
    for (i = 0; i < n; i++)
        out[w->rslot[r0 + i]] = w->n[i].res;
    return 1;
}

void tn__trace16(tn__tracer *t, v3 eye, const v3 dirs[16], const float jit[16],
                 const struct RTCRayHit16 *rh, unsigned lanes, const tn__prelit pre[16],
                 const float *tau, v3 out[16])
{
    v3 o[16], d[16], c[16];
    float w[16], j[16], dist[16], th[16], ta[16];
    unsigned geom[16], prim[16], lane[16], n = 0, i;
    const tn__prelit *pr[16];
    for (i = 0; i < 16; i++) {
        if (!(lanes >> i & 1u))
            continue;
        lane[n] = i;
        o[n] = eye;
        d[n] = dirs[i];
        w[n] = 1.0f;
        j[n] = jit[i];
        dist[n] = 0.0f;
        geom[n] = rh->hit.geomID[i];
        prim[n] = rh->hit.primID[i];
        th[n] = rh->ray.tfar[i];
        ta[n] = tau ? tau[i] : 0.0f;
        pr[n] = pre[i].valid ? &pre[i] : NULL;
        n++;
    }
    if (n && wave_shade(t, n, o, d, 0, w, j, dist, geom, prim, th, tau ? ta : NULL, pr, c)) {
        for (i = 0; i < n; i++)
            out[lane[i]] = c[i];
        return;
    }
    for (i = 0; i < n; i++) /* too large a tree: ray by ray */
        out[lane[i]] = tn__trace_hit(t, eye, dirs[lane[i]], jit[lane[i]], geom[i], prim[i], th[i],
                                     &pre[lane[i]], tau ? &tau[lane[i]] : NULL);
}

unsigned tn__trace_defer(tn__tracer *t, v3 eye, const v3 dirs[16], const float jit[16],
                         const struct RTCRayHit16 *rh, unsigned lanes, const tn__prelit pre[16],
                         const float *tau, const unsigned slot[16])
{
    tn__wave *w = t->wave;
    unsigned i;
    if (!w || w->nroots + 16u > WAVE_ROOTS)
        return 0;
    w->eye = eye;
    w->fog = tau != NULL;
    for (i = 0; i < 16; i++) {
        const unsigned r = w->nroots;
        if (!(lanes >> i & 1u))
            continue;
        w->rd[r] = dirs[i];
        w->rj[r] = jit[i];
        w->rgeom[r] = rh->hit.geomID[i];
        w->rprim[r] = rh->hit.primID[i];
        w->rth[r] = rh->ray.tfar[i];
        w->rtau[r] = tau ? tau[i] : 0.0f;
        w->rpre[r] = pre[i];
        w->rslot[r] = slot[i];
        w->nroots++;
    }
    return lanes;
}

void tn__trace_flush(tn__tracer *t, v3 *out)
{
    tn__wave *w = t->wave;
    unsigned n, r0, k;
    if (!w || !w->nroots)
        return;
    n = w->nroots;
    w->nroots = 0;
    /* all the trees at once, else 16 at a time, else ray by ray */
    if (wave_roots(t, w, 0, n, out))
        return;
    for (r0 = 0; r0 < n; r0 += 16) {
        const unsigned m = n - r0 < 16u ? n - r0 : 16u;
        if (wave_roots(t, w, r0, m, out))
            continue;
        for (k = r0; k < r0 + m; k++)
            out[w->rslot[k]] = tn__trace_hit(t, w->eye, w->rd[k], w->rj[k], w->rgeom[k],
                                             w->rprim[k], w->rth[k], &w->rpre[k],
                                             w->fog ? &w->rtau[k] : NULL);
    }
}

#ifndef TN_WITH_VECTORS
#define TN_WITH_VECTORS 0
#endif

const tn__shade_ops *tn__shade_ops_for(tn__isa isa)
{
    if (!tn__fog_isa_runs(isa))
        return NULL;
    switch (isa) {
#if TN_WITH_VECTORS && defined(__x86_64__)
    case TN__ISA_BASELINE: return &tn__shade_ops_baseline;
    case TN__ISA_AVX2: return &tn__shade_ops_avx2;
    case TN__ISA_AVX512: return &tn__shade_ops_avx512;
#endif
#if TN_WITH_VECTORS && defined(__aarch64__)
    case TN__ISA_NEON: return &tn__shade_ops_neon;
#endif
    default: return NULL;
    }
}

void tn__box_lane(tn__tracer *t, v3 p, v3 d, unsigned prim, float w, const tn__prelit *pre,
                  v3 refl, float tr, tn__box_lane_out *out)
{
    box_hit b;
    v3 surf;
    t->pre = pre && pre->valid ? pre : NULL;
    box_front(t, p, d, (int)(prim / 2u), 0, w, 0.5f, &b);
    t->pre = NULL;
    out->trace = b.trace;
    out->o = v3_madd(p, b.n, EPS);
    out->r = b.r;
    out->w = b.w;
    surf = box_back(t, &b, 0, refl);
    out->c = v3_add(v3_scale(surf, tr), v3_scale(FOG_COL, 1.0f - tr));
}

unsigned tn__box16(tn__tracer *t, v3 eye, const struct RTCRayHit16 *rh, const int *valid,
                   const float *jit, const tn__prelit pre[16], const float *tau, v3 out[16])
{
    box_hit b[16];
    tn__box_lanes bl; /* the lanes of `fast`: the halves by the variant's kernels */
    tn__prelit rpre[16];
    float rw[16], fr[16], fg[16], fb[16], cr[16], cg[16], cb[16], wt[16];
    unsigned on_floor = 0, on_sky = 0, fast = 0, hidden = 0, waved = 0;
    float tr[16], j2[16], ro[3][16], rd[3][16], rth[16], rtau[16];
    v3 rc[16];
    unsigned rgeom[16], rprim[16], i, mask = 0, refl = 0;
    for (i = 0; i < 16; i++) {
        /* shade_ray of the camera ray up to the box's reflected ray, as tn__trace_hit runs it */
        tr[i] = 1.0f;
        wt[i] = 1.0f;
        j2[i] = 0.0f;
        if (!valid[i] || rh->hit.geomID[i] != OBJ_BOX)
            continue;
        mask |= 1u << i;
        if (t->fog_on) {
            tr[i] = expf(-tau[i]);
            if (tr[i] * 1.0f < CUTOFF) {
                hidden |= 1u << i; /* hidden by the fog */
                continue;
            }
        }
        wt[i] = 1.0f * tr[i];
        j2[i] = jit[i] + GOLDEN;
        if (j2[i] >= 1.0f)
            j2[i] -= 1.0f;
    }
    if (!mask)
        return 0;
    if (t->shade && !(t->fog_on && t->fog_shadows) && mask & ~hidden)
        fast = t->shade->box_front_lanes(t, eye, rh->ray.dir_x, rh->ray.dir_y, rh->ray.dir_z,
                                         rh->ray.tfar, rh->hit.primID, wt, mask & ~hidden, pre,
                                         &bl);
    for (i = 0; i < 16; i++) {
        if (!((mask & ~hidden) >> i & 1u))
            continue;
        if (fast >> i & 1u) {
            if (bl.trace >> i & 1u) { /* trace_ray's ray, queried below with the packet's others */
                ro[0][i] = bl.o[0][i], ro[1][i] = bl.o[1][i], ro[2][i] = bl.o[2][i];
                rd[0][i] = bl.r[0][i], rd[1][i] = bl.r[1][i], rd[2][i] = bl.r[2][i];
                rw[i] = bl.w[i];
                refl |= 1u << i;
            }
        } else {
            const v3 d = v3_make(rh->ray.dir_x[i], rh->ray.dir_y[i], rh->ray.dir_z[i]);
            const v3 p = v3_madd(eye, d, rh->ray.tfar[i]);
            t->pre = pre[i].valid ? &pre[i] : NULL;
            box_front(t, p, d, (int)(rh->hit.primID[i] / 2u), 0, wt[i], j2[i], &b[i]);
            t->pre = NULL;
            if (b[i].trace) {
                v3 o = v3_madd(p, b[i].n, EPS);
                ro[0][i] = o.x, ro[1][i] = o.y, ro[2][i] = o.z;
                rd[0][i] = b[i].r.x, rd[1][i] = b[i].r.y, rd[2][i] = b[i].r.z;
                rw[i] = b[i].w;
                refl |= 1u << i;
            }
        }
    }
    if (refl) {
        RTC_ALIGN(64) int rv[16];
        struct RTCRayHit16 r;
        for (i = 0; i < 16; i++) {
            const int on = refl >> i & 1u;
            rv[i] = on ? -1 : 0;
            tn__rayhit16_lane(&r, i,
                              on ? v3_make(ro[0][i], ro[1][i], ro[2][i]) : v3_make(0.0f, 0.0f, 0.0f),
                              on ? v3_make(rd[0][i], rd[1][i], rd[2][i]) : v3_make(0.0f, 0.0f, 1.0f));
        }
        rtcIntersect16(rv, t->sc->all, &t->ictx, &r);
        for (i = 0; i < 16; i++)
            if (refl >> i & 1u) {
                rgeom[i] = r.hit.geomID[i];
                rprim[i] = r.hit.primID[i];
                rth[i] = r.ray.tfar[i];
                t->rays++;
            }
    }
    for (i = 0; i < 16; i++) /* what the unused lanes hold does not matter, but is defined */
        if (!(refl >> i & 1u)) {
            ro[0][i] = ro[1][i] = ro[2][i] = rd[0][i] = rd[1][i] = rth[i] = 0.0f;
            rd[2][i] = rw[i] = 1.0f;
            rgeom[i] = RTC_INVALID_GEOMETRY_ID;
            rprim[i] = 0;
        }
    if (refl && t->fog_on) {
        /* the reflections' fog segments, as their shade_ray's fog_tau() would march them */
        float th[16];
        for (i = 0; i < 16; i++)
            th[i] = (refl >> i & 1u) && rgeom[i] == RTC_INVALID_GEOMETRY_ID ? INFINITY : rth[i];
        tn__fog_rays16(&t->fog, ro[0], ro[1], ro[2], rd[0], rd[1], rd[2], th, refl, j2, t->step,
                       t->inv_step, TAU_STOP, rtau, &t->steps);
    }
    if (refl) {
        /* The light at the reflections' hits by one packet query: for the lanes whose
         * shade_ray reaches a light_at() there (not hidden by the fog; glass when entering). */
        v3 rdir[16];
        float rtr[16]; /* shade_ray's transmittance (expf stays the scalar libm one) */
        unsigned want = 0, miss = 0;
        for (i = 0; i < 16; i++) {
            rdir[i] = v3_make(rd[0][i], rd[1][i], rd[2][i]);
            rtr[i] = refl >> i & 1u && t->fog_on ? expf(-rtau[i]) : 1.0f;
            if (!(refl >> i & 1u))
                continue;
            if (rgeom[i] == RTC_INVALID_GEOMETRY_ID) {
                miss |= 1u << i;
                continue;
            }
            if (t->fog_on && rtr[i] * rw[i] < CUTOFF)
                continue;
            if (rgeom[i] == OBJ_GLASS &&
                !(v3_dot(rdir[i], v3_make(t->sc->glass_n[rprim[i]][0], t->sc->glass_n[rprim[i]][1],
                                          t->sc->glass_n[rprim[i]][2])) < 0.0f))
                continue;
            want |= 1u << i;
        }
        prelight(t, ro[0], ro[1], ro[2], rdir, rgeom, rprim, rth, want, rpre);
        if (miss && t->shade) {
            /* the reflections that miss: their shade_ray 16 at a time */
            t->shade->sky_lanes(t, rd[0], rd[1], rd[2], rtr, rw, miss, fr, fg, fb);
            on_sky = miss;
        }
        if (!(t->fog_on && t->fog_shadows)) {
            /* the reflections that hit the floor: their shade_ray 16 at a time */
            float dist[16];
            unsigned cand = 0;
            for (i = 0; i < 16; i++) {
                dist[i] = 0.0f + rh->ray.tfar[i];
                if (want >> i & 1u && rgeom[i] == OBJ_FLOOR)
                    cand |= 1u << i;
            }
            if (cand && t->shade)
                on_floor = t->shade->floor_lanes(t, ro[0], ro[1], ro[2], rd[0], rd[1], rd[2], rth,
                                                 dist, rw, cand, rpre, rtr, fr, fg, fb);
        }
    }
    {
        /* the other reflections' shade_ray (the crystal's trees), traced together */
        v3 o[16], d[16];
        float w[16], j[16], dist[16], th[16], ta[16];
        unsigned geom[16], prim[16], lane[16], n = 0;
        const tn__prelit *pr[16];
        for (i = 0; i < 16; i++) {
            if (!(refl >> i & 1u) || (on_floor | on_sky) >> i & 1u)
                continue;
            lane[n] = i;
            o[n] = v3_make(ro[0][i], ro[1][i], ro[2][i]);
            d[n] = v3_make(rd[0][i], rd[1][i], rd[2][i]);
            w[n] = rw[i];
            j[n] = j2[i];
            dist[n] = 0.0f + rh->ray.tfar[i];
            geom[n] = rgeom[i];
            prim[n] = rprim[i];
            th[n] = rth[i];
            ta[n] = t->fog_on ? rtau[i] : 0.0f;
            pr[n] = rpre[i].valid ? &rpre[i] : NULL;
            n++;
        }
        if (n && wave_shade(t, n, o, d, 1, w, j, dist, geom, prim, th, t->fog_on ? ta : NULL, pr,
                            rc))
            for (i = 0; i < n; i++) {
                const unsigned l = lane[i];
                fr[l] = rc[i].x, fg[l] = rc[i].y, fb[l] = rc[i].z;
                waved |= 1u << l;
            }
    }
    for (i = 0; i < 16; i++) {
        v3 c = v3_make(0.0f, 0.0f, 0.0f), surf;
        if (!(mask >> i & 1u))
            continue;
        if (hidden >> i & 1u) {
            out[i] = v3_scale(FOG_COL, 1.0f - tr[i]);
            continue;
        }
        if ((on_floor | on_sky | waved) >> i & 1u)
            c = v3_make(fr[i], fg[i], fb[i]);
        else if (refl >> i & 1u) {
            t->pre = rpre[i].valid ? &rpre[i] : NULL;
            c = shade_ray(t, v3_make(ro[0][i], ro[1][i], ro[2][i]),
                          v3_make(rd[0][i], rd[1][i], rd[2][i]), 1, rw[i], 0, j2[i],
                          0.0f + rh->ray.tfar[i], rgeom[i], rprim[i], rth[i],
                          t->fog_on ? &rtau[i] : NULL);
            t->pre = NULL;
        }
        if (fast >> i & 1u) {
            cr[i] = c.x, cg[i] = c.y, cb[i] = c.z;
            continue;
        }
        surf = box_back(t, &b[i], 0, c);
        out[i] = v3_add(v3_scale(surf, tr[i]), v3_scale(FOG_COL, 1.0f - tr[i]));
    }
    if (fast) {
        for (i = 0; i < 16; i++)
            if (!(fast >> i & 1u))
                cr[i] = cg[i] = cb[i] = 0.0f;
        t->shade->box_back_lanes(&bl, fast, cr, cg, cb, tr, fr, fg, fb);
        for (i = 0; i < 16; i++)
            if (fast >> i & 1u)
                out[i] = v3_make(fr[i], fg[i], fb[i]);
    }
    return mask;
}

unsigned tn__sky16(tn__tracer *t, const struct RTCRayHit16 *rh, const int *valid,
                   const float *tau, float *out_r, float *out_g, float *out_b)
{
    float tr[16], w[16];
    unsigned i, mask = 0;
    if (!t->shade)
        return 0; /* the scalar variant: ray by ray */
    for (i = 0; i < 16; i++) {
        tr[i] = 1.0f;
        w[i] = 1.0f;
        if (valid[i] && rh->hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) {
            mask |= 1u << i;
            if (t->fog_on)
                tr[i] = expf(-tau[i]);
        }
    }
    if (mask)
        t->shade->sky_lanes(t, rh->ray.dir_x, rh->ray.dir_y, rh->ray.dir_z, tr, w, mask, out_r,
                            out_g, out_b);
    return mask;
}

void tn__fog16(tn__tracer *t, v3 eye, const struct RTCRayHit16 *rh, const int *valid,
               const float jit[16], float tau[16])
{
    float th[16];
    unsigned i, mask = 0;
    (void)eye; /* the packet's origins */
    for (i = 0; i < 16; i++) {
        /* the segment fog_tau() would march for this camera ray */
        th[i] = rh->hit.geomID[i] == RTC_INVALID_GEOMETRY_ID ? INFINITY : rh->ray.tfar[i];
        mask |= (valid[i] != 0) << i;
    }
    tn__fog_rays16(&t->fog, rh->ray.org_x, rh->ray.org_y, rh->ray.org_z, rh->ray.dir_x,
                   rh->ray.dir_y, rh->ray.dir_z, th, mask, jit, t->step, t->inv_step, TAU_STOP,
                   tau, &t->steps);
}

unsigned tn__floor16(tn__tracer *t, v3 eye, const struct RTCRayHit16 *rh, const int *valid,
                     const tn__prelit pre[16], const float *tau, float *out_r, float *out_g,
                     float *out_b)
{
    float ox[16], oy[16], oz[16], dist[16], w[16], tr[16];
    unsigned i, cand = 0;
    if (!t->shade || (t->fog_on && t->fog_shadows))
        return 0; /* the scalar variant, or shadow rays that march the fog: shade_ray does it */
    for (i = 0; i < 16; i++) {
        ox[i] = eye.x;
        oy[i] = eye.y;
        oz[i] = eye.z;
        dist[i] = 0.0f;
        w[i] = 1.0f;
        tr[i] = 1.0f;
        if (valid[i] && rh->hit.geomID[i] == OBJ_FLOOR)
            cand |= 1u << i;
    }
    if (!cand)
        return 0;
    if (t->fog_on)
        for (i = 0; i < 16; i++) /* expf stays the scalar libm one */
            if (cand >> i & 1u)
                tr[i] = expf(-tau[i]);
    return t->shade->floor_lanes(t, ox, oy, oz, rh->ray.dir_x, rh->ray.dir_y, rh->ray.dir_z,
                                 rh->ray.tfar, dist, w, cand, pre, tr, out_r, out_g, out_b);
}

/* The packet shadow query of tn__prelight16 for hits o[i] + d[i] th[i] of rays from any
 * origins; lanes of `want` (bit i: lane i) only. */
static void prelight(tn__tracer *t, const float *ox, const float *oy, const float *oz,
                     const v3 dirs[16], const unsigned *geomv, const unsigned *primv,
                     const float *th, unsigned want, tn__prelit pre[16])
{
    struct RTCRay16 sh;
    RTC_ALIGN(64) int sv[16];
    unsigned i;
    int any = 0;
    for (i = 0; i < 16; i++) {
        unsigned geom = geomv[i];
        v3 o = v3_make(ox[i], oy[i], oz[i]), l = dirs[i];
        float dist = 0.0f;
        sv[i] = 0;
        pre[i].valid = 0;
        if (want >> i & 1u && geom != RTC_INVALID_GEOMETRY_ID) {
            v3 p = v3_madd(o, dirs[i], th[i]);
            v3 n = hit_normal(t->sc, geom, primv[i], dirs[i]);
            shadow_ray(p, n, &o, &l, &dist);
            if (v3_dot(n, l) > 0.0f) {
                sv[i] = -1;
                any = 1;
                pre[i].valid = 1;
                pre[i].p = p;
                pre[i].n = n;
                pre[i].vis = v3_make(1.0f, 1.0f, 1.0f);
                t->rays++;
            }
        }
        tn__ray16_lane(&sh, i, o, l, dist);
    }
    if (!any)
        return;
    rtcOccluded16(sv, t->sc->opaque, &t->ictx, &sh);
    any = 0;
    for (i = 0; i < 16; i++) {
        if (!sv[i])
            continue;
        if (sh.tfar[i] < 0.0f) {
            pre[i].vis = v3_make(0.0f, 0.0f, 0.0f);
            sv[i] = 0;
            continue;
        }
        {
            v3 o = v3_make(sh.org_x[i], sh.org_y[i], sh.org_z[i]);
            v3 l = v3_make(sh.dir_x[i], sh.dir_y[i], sh.dir_z[i]);
            sv[i] = near_glass(t->sc, o, l, sh.tfar[i]) ? -1 : 0;
            any |= sv[i];
            t->rays += sv[i] != 0;
        }
    }
    if (!any)
        return;
    rtcOccluded16(sv, t->sc->glass, &t->ictx, &sh);
    for (i = 0; i < 16; i++)
        if (sv[i] && sh.tfar[i] < 0.0f)
            pre[i].vis = GLASS_SHADOW;
}

/* The single-ray probe of a camera packet: each valid lane's camera ray alone
 * (rtcIntersect1), then the shadow ray of a hit facing the light alone, as occlusion() asks it
 * for the scalar variant: the same rays as tn__prelight16's, one Embree query each. */
void tn__probe1_16(tn__tracer *t, v3 eye, const v3 dirs[16], const int *valid)
{
    unsigned i;
    for (i = 0; i < 16; i++) {
        struct RTCRayHit rh;
        v3 p, n, o, l;
        float dist;
        if (!valid[i])
            continue;
        ray1(&rh.ray, eye, dirs[i], INFINITY);
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(t->sc->all, &t->ictx, &rh);
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID)
            continue;
        p = v3_madd(eye, dirs[i], rh.ray.tfar);
        n = hit_normal(t->sc, rh.hit.geomID, rh.hit.primID, dirs[i]);
        shadow_ray(p, n, &o, &l, &dist);
        if (v3_dot(n, l) > 0.0f)
            (void)occlusion(t, o, l, dist);
    }
}

void tn__prelight16(tn__tracer *t, v3 eye, const v3 dirs[16], const struct RTCRayHit16 *rh,
                    const int *valid, tn__prelit pre[16])
{
    float ox[16], oy[16], oz[16];
    unsigned i, want = 0;
    for (i = 0; i < 16; i++) {
        ox[i] = eye.x;
        oy[i] = eye.y;
        oz[i] = eye.z;
        want |= (valid[i] != 0) << i;
    }
    prelight(t, ox, oy, oz, dirs, rh->hit.geomID, rh->hit.primID, rh->ray.tfar, want, pre);
}
