/* shade_k.c - the packet kernels of the shading, compiled once per variant (lib/isa.h): the
 * camera rays of 4 x 4 pixels, the floor and the sky for 16 rays, the floor's tiles, and a row
 * of the rust texture.
 *
 * Each lane does, operation for operation, what the ray-by-ray path (trace.c, textures.c,
 * render.c: the scalar variant and the reference) does for one ray, so the results are the
 * same bit for bit: the v3_* helpers written out in their order, the branches made selects of
 * both sides (no side can fault or trap), +, -, *, / and sqrt only (correctly rounded
 * everywhere), no contraction. Only expf stays with the callers, as the scalar libm call, since
 * a vector expf would round differently. */
#include "fog/kern/fog_simd.h"
#include "fog/trace.h"

#define INLINE static inline __attribute__((always_inline))

static tn_fv vload(const float *p, int h)
{
    return tn_fldf(p + h * TN_FL);
}

/* tn_core_u32_to_f32 on every lane */
INLINE tn_fv u32_to_f32(tn_fu w)
{
    return tn_fcvt((tn_fi)(w >> 8)) * 0x1p-24f;
}

/* TEA on every lane, tn_core_tea()'s rounds */
INLINE void tea(tn_fu *v0, tn_fu *v1, tn_core_key k, tn_u32 rounds)
{
    tn_u32 sum = 0u, n;
    for (n = 0; n < rounds; n++) {
        sum += TN_CORE_DELTA;
        *v0 += ((*v1 << 4) + k.k0) ^ (*v1 + sum) ^ ((*v1 >> 5) + k.k1);
        *v1 += ((*v0 << 4) + k.k2) ^ (*v0 + sum) ^ ((*v0 >> 5) + k.k3);
    }
}

/* clampf(x, lo, hi): x < lo ? lo : x > hi ? hi : x */
INLINE tn_fv clampv(tn_fv x, float lo, float hi)
{
    return tn_fself(x < lo, tn_fsplat(lo), tn_fself(x > hi, tn_fsplat(hi), x));
}

/* smoothstepf(a, b, x), its constant 1 / (b - a) folded as there */
INLINE tn_fv smoothstepv(float a, float b, tn_fv x)
{
    tn_fv t = clampv((x - a) * (1.0f / (b - a)), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}

/* ---- the camera --------------------------------------------------------------------------- */

static void TN_V(camera16)(const tn__camera *c, uint32_t bx, uint32_t by, uint32_t k,
                           int need_jit, float jit[16], v3 dirs[16], struct RTCRayHit16 *rh)
{
    const float sxs = 2.0f / (float)c->width, sys = 2.0f / (float)c->height;
    uint32_t a0[16], a1[16], b0[16], b1[16];
    float dx[16], dy[16], dz[16];
    unsigned i;
    int h;
    for (i = 0; i < 16; i++) {
        /* the counters of tn__camera_ray: 64-bit, lane by lane */
        uint64_t pix = (uint64_t)(by + (i >> 2)) * c->width + bx + (i & 3u);
        uint64_t n = ((uint64_t)c->frame << 40) + 2u * (pix * c->spp + k);
        a0[i] = (uint32_t)n;
        a1[i] = (uint32_t)(n >> 32);
        b0[i] = (uint32_t)(n + 1u);
        b1[i] = (uint32_t)((n + 1u) >> 32);
    }
    for (h = 0; h < TN_FNB; h++) {
        tn_fu va0 = tn_fldu(a0 + h * TN_FL), va1 = tn_fldu(a1 + h * TN_FL);
        tn_fu vb0 = tn_fldu(b0 + h * TN_FL), vb1 = tn_fldu(b1 + h * TN_FL);
        tn_fi lane = tn_fiota() + h * TN_FL;
        tn_fv sx = tn_fsplat(0.5f), sy = sx, vj = sx, u, v, x, y, z, l, s;
        if (need_jit || c->spp > 1)
            tea(&va0, &va1, c->jkey, c->rounds);
        if (c->spp > 1) {
            tea(&vb0, &vb1, c->jkey, c->rounds);
            sx = u32_to_f32(va1);
            sy = u32_to_f32(vb0);
        }
        if (need_jit)
            vj = u32_to_f32(va0);
        u = ((tn_fcvt(tn_fspliti((int32_t)bx) + (lane & 3)) + sx) * sxs - 1.0f) * c->half_w;
        v = (1.0f - (tn_fcvt(tn_fspliti((int32_t)by) + (lane >> 2)) + sy) * sys) * c->half_h;
        /* v3_norm(fwd + (right u + up v)) */
        x = c->fwd.x + (c->right.x * u + c->up.x * v);
        y = c->fwd.y + (c->right.y * u + c->up.y * v);
        z = c->fwd.z + (c->right.z * u + c->up.z * v);
        l = tn_fsqrt(x * x + y * y + z * z);
        s = 1.0f / l;
        tn_fstf(jit + h * TN_FL, vj);
        tn_fstf(dx + h * TN_FL, tn_fself(l > 0.0f, x * s, x));
        tn_fstf(dy + h * TN_FL, tn_fself(l > 0.0f, y * s, y));
        tn_fstf(dz + h * TN_FL, tn_fself(l > 0.0f, z * s, z));
    }
    for (i = 0; i < 16; i++) {
        dirs[i] = v3_make(dx[i], dy[i], dz[i]);
        rh->ray.org_x[i] = c->eye.x;
        rh->ray.org_y[i] = c->eye.y;
        rh->ray.org_z[i] = c->eye.z;
        rh->ray.dir_x[i] = dx[i];
        rh->ray.dir_y[i] = dy[i];
        rh->ray.dir_z[i] = dz[i];
        rh->ray.tnear[i] = 0.0f;
        rh->ray.tfar[i] = INFINITY;
        rh->ray.time[i] = 0.0f;
        rh->ray.mask[i] = 0xFFFFFFFFu;
        rh->ray.id[i] = i;
        rh->ray.flags[i] = 0;
        rh->hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
        rh->hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
}

/* ---- the floor's tiles -------------------------------------------------------------------- */

/* grout_integral(x, g): floor(x) * g + min(x - floor(x), g) */
INLINE tn_fv grout_integral(tn_fv x, float g)
{
    tn_fv fl = tn_ffloor(x), fr = x - fl;
    return fl * g + tn_fself(fr < g, fr, tn_fsplat(g));
}

/* grout_cover(x, w, inv_w, g), both of its branches */
INLINE tn_fv grout_cover(tn_fv x, tn_fv w, tn_fv inv_w, float g)
{
    tn_fv narrow = tn_fself(x - tn_ffloor(x) < g, tn_fsplat(1.0f), tn_fsplat(0.0f));
    tn_fv wide = (grout_integral(x + 0.5f * w, g) - grout_integral(x - 0.5f * w, g)) * inv_w;
    return tn_fself(w < 1e-4f, narrow, wide);
}

/* tn__tile_albedo for one vector of points (|x|, |z| < 2^20), each lane hashing its own tile
 * (what the cache would hold). */
INLINE void albedo(tn_core_key key, tn_u32 rounds, tn_fv x, tn_fv z, tn_fv foot, tn_fv *r,
                   tn_fv *g, tn_fv *b)
{
    const float tile = TN__TILE, gr = TN__GROUT;
    const v3 grout = TILE_GROUT, base = TILE_BASE;
    tn_fv tx = x / tile + 0.5f * gr, tz = z / tile + 0.5f * gr, w = foot / tile;
    tn_fv inv_w = tn_fself(w > 0.0f, 1.0f / w, tn_fsplat(0.0f));
    tn_fv cx = grout_cover(tx, w, inv_w, gr), cz = grout_cover(tz, w, inv_w, gr);
    tn_fv cover = 1.0f - (1.0f - cx) * (1.0f - cz);
    tn_fv fade = smoothstepv(0.25f, 1.0f, w);
    /* tn_core_cell of a coordinate this small */
    tn_fu h0 = (tn_fu)tn_fcvti(tn_ffloor(tx)), h1 = (tn_fu)tn_fcvti(tn_ffloor(tz));
    tn_fv bright, warm, cr, cg, cb;
    tea(&h0, &h1, key, rounds);
    bright = 0.78f + 0.4f * u32_to_f32(h0);
    warm = 0.08f * (u32_to_f32(h1) - 0.5f);
    cr = base.x * bright * (1.0f + warm);
    cg = base.y * bright;
    cb = base.z * bright * (1.0f - warm);
    /* v3_lerp(v3_lerp(tile, base * 0.98, fade), grout, cover) */
    cr = cr + fade * (base.x * 0.98f - cr);
    cg = cg + fade * (base.y * 0.98f - cg);
    cb = cb + fade * (base.z * 0.98f - cb);
    *r = cr + cover * (grout.x - cr);
    *g = cg + cover * (grout.y - cg);
    *b = cb + cover * (grout.z - cb);
}

static void TN_V(tile_albedo16)(tn_core_key key, tn_u32 rounds, const float *x, const float *z,
                                const float *footprint, float *r, float *g, float *b)
{
    int h;
    for (h = 0; h < TN_FNB; h++) {
        tn_fv vr, vg, vb;
        albedo(key, rounds, vload(x, h), vload(z, h), vload(footprint, h), &vr, &vg, &vb);
        tn_fstf(r + h * TN_FL, vr);
        tn_fstf(g + h * TN_FL, vg);
        tn_fstf(b + h * TN_FL, vb);
    }
}

/* ---- the floor ---------------------------------------------------------------------------- */

/* The colours of the lanes of mask to out (the others keep theirs). */
static void put_lanes(unsigned mask, const float *cr, const float *cg, const float *cb,
                      float *out_r, float *out_g, float *out_b)
{
    unsigned i;
    for (i = 0; i < 16; i++)
        if (mask >> i & 1u) {
            out_r[i] = cr[i];
            out_g[i] = cg[i];
            out_b[i] = cb[i];
        }
}

static unsigned TN_V(floor_lanes)(const tn__tracer *t, const float *ox, const float *oy,
                                  const float *oz, const float *dxv, const float *dyv,
                                  const float *dzv, const float *thv, const float *dist,
                                  const float *w, unsigned cand, const tn__prelit pre[16],
                                  const float *trv, float *out_r, float *out_g, float *out_b)
{
    float vr[16], vg[16], vb[16], cr[16], cg[16], cb[16];
    const float pa = t->pix_angle;
    unsigned i, mask = 0, lit = 0;
    int h;
    for (i = 0; i < 16; i++) {
        lit |= (unsigned)(pre[i].valid != 0) << i;
        vr[i] = pre[i].vis.x;
        vg[i] = pre[i].vis.y;
        vb[i] = pre[i].vis.z;
    }
    for (h = 0; h < TN_FNB; h++) {
        const tn_fv th = vload(thv, h), dy = vload(dyv, h), tr = vload(trv, h);
        /* shade_ray's hit, and shade_floor's footprint at path length dist + th */
        const tn_fv x = vload(ox, h) + vload(dxv, h) * th, y = vload(oy, h) + dy * th;
        const tn_fv z = vload(oz, h) + vload(dzv, h) * th;
        const tn_fv cosv = tn_fself(tn_fabs(dy) > 0.15f, tn_fabs(dy), tn_fsplat(0.15f));
        const tn_fv foot = (vload(dist, h) + th) * pa / tn_fsqrt(cosv);
        /* light_at with the packet's occlusion (normal (0, 1, 0)), shade_floor, shade_ray's
         * blend: v3_* written out in their order */
        const tn_fv tx = LIGHT_POS.x - x, ty = LIGHT_POS.y - y, tz = LIGHT_POS.z - z;
        const tn_fv dl = tn_fsqrt(tx * tx + ty * ty + tz * tz), inv = 1.0f / dl;
        const tn_fv ndl = 0.0f * (tx * inv) + 1.0f * (ty * inv) + 0.0f * (tz * inv);
        const tn_fi dark = ndl <= 0.0f;
        const tn_fv zero = tn_fsplat(0.0f), f = 1.0f - tr;
        const tn_fv lr = tn_fself(dark, zero, LIGHT_COL.x * vload(vr, h) * ndl);
        const tn_fv lg = tn_fself(dark, zero, LIGHT_COL.y * vload(vg, h) * ndl);
        const tn_fv lb = tn_fself(dark, zero, LIGHT_COL.z * vload(vb, h) * ndl);
        const tn_fi hidden = tn_fspliti(-(t->fog_on != 0)) & (tr * vload(w, h) < TN__CUTOFF);
        tn_fv ar, ag, ab;
        mask |= tn_fbits((tn_fabs(x) < 0x1p20f) & (tn_fabs(z) < 0x1p20f)) << (h * TN_FL);
        albedo(t->tile_key, t->rounds, x, z, foot, &ar, &ag, &ab);
        tn_fstf(cr + h * TN_FL, tn_fself(hidden, FOG_COL.x * f,
                                         ar * (AMBIENT.x + lr) * tr + FOG_COL.x * f));
        tn_fstf(cg + h * TN_FL, tn_fself(hidden, FOG_COL.y * f,
                                         ag * (AMBIENT.y + lg) * tr + FOG_COL.y * f));
        tn_fstf(cb + h * TN_FL, tn_fself(hidden, FOG_COL.z * f,
                                         ab * (AMBIENT.z + lb) * tr + FOG_COL.z * f));
    }
    mask &= cand & lit;
    put_lanes(mask, cr, cg, cb, out_r, out_g, out_b);
    return mask;
}

/* ---- the sky ------------------------------------------------------------------------------ */

static void TN_V(sky_lanes)(const tn__tracer *t, const float *dxv, const float *dyv,
                            const float *dzv, const float *trv, const float *w, unsigned mask,
                            float *out_r, float *out_g, float *out_b)
{
    const v3 zenith = {0.20f, 0.38f, 0.74f}, horizon = {0.78f, 0.83f, 0.90f};
    const v3 ground = {0.34f, 0.33f, 0.31f};
    const v3 l = t->sun;
    float cr[16], cg[16], cb[16];
    int h;
    for (h = 0; h < TN_FNB; h++) {
        const tn_fv dx = vload(dxv, h), dy = vload(dyv, h), dz = vload(dzv, h);
        const tn_fv tr = vload(trv, h), f = 1.0f - tr;
        /* sky(): both branches as selects */
        const tn_fi up = dy >= 0.0f;
        const tn_fv s = tn_fsqrt(tn_fself(up, dy, -dy));
        const tn_fv tox = tn_fself(up, tn_fsplat(zenith.x), tn_fsplat(ground.x));
        const tn_fv toy = tn_fself(up, tn_fsplat(zenith.y), tn_fsplat(ground.y));
        const tn_fv toz = tn_fself(up, tn_fsplat(zenith.z), tn_fsplat(ground.z));
        const tn_fv cs = dx * l.x + dy * l.y + dz * l.z;
        const tn_fv c2 = cs * cs, c8 = c2 * c2 * c2 * c2;
        const tn_fv c64 = c8 * c8 * c8 * c8 * c8 * c8 * c8 * c8, g = 0.15f * c8 + 0.6f * c64;
        const tn_fi glow = cs > 0.0f;
        const tn_fi hidden = tn_fspliti(-(t->fog_on != 0)) & (tr * vload(w, h) < TN__CUTOFF);
        tn_fv x = horizon.x + (tox - horizon.x) * s, y = horizon.y + (toy - horizon.y) * s;
        tn_fv z = horizon.z + (toz - horizon.z) * s;
        x = tn_fself(glow, x + 1.0f * g, x);
        y = tn_fself(glow, y + 0.9f * g, y);
        z = tn_fself(glow, z + 0.7f * g, z);
        tn_fstf(cr + h * TN_FL, tn_fself(hidden, FOG_COL.x * f, x * tr + FOG_COL.x * f));
        tn_fstf(cg + h * TN_FL, tn_fself(hidden, FOG_COL.y * f, y * tr + FOG_COL.y * f));
        tn_fstf(cb + h * TN_FL, tn_fself(hidden, FOG_COL.z * f, z * tr + FOG_COL.z * f));
    }
    put_lanes(mask, cr, cg, cb, out_r, out_g, out_b);
}

/* ---- the rusty mirror --------------------------------------------------------------------- */

/* tn__rust_at for the lanes' points p on faces face[i] (the hidden bottom: 1): the texel
 * coordinates as vectors, the four texels lane by lane. */
INLINE tn_fv rust_at(const struct tn_render_scene *sc, const int32_t *face, int h, tn_fv px,
                     tn_fv py, tn_fv pz)
{
    float u0[TN_FL], v0[TN_FL], wm1[TN_FL], hm1[TN_FL], t00[TN_FL], t01[TN_FL], t10[TN_FL];
    float t11[TN_FL];
    int32_t wi[TN_FL], hi[TN_FL], fa[TN_FL], i0a[TN_FL], i1a[TN_FL], j0a[TN_FL], j1a[TN_FL];
    const float res = (float)sc->tex_res;
    tn_fv u, v, fi, fj, a, b, top, bot;
    tn_fi f, i0, j0, i1, j1;
    int i;
    for (i = 0; i < TN_FL; i++) {
        const int fc = face[h * TN_FL + i] < RUST_FACES ? face[h * TN_FL + i] : 0;
        const tn__tex *tx = &sc->rust[fc];
        fa[i] = face[h * TN_FL + i];
        u0[i] = tx->u0;
        v0[i] = tx->v0;
        wi[i] = tx->w;
        hi[i] = tx->h;
        wm1[i] = (float)(tx->w - 1);
        hm1[i] = (float)(tx->h - 1);
    }
    f = tn_fldi(fa);
    /* face_uv */
    u = tn_fself(f < 2, pz, px);
    v = tn_fself(f < 4, py, pz);
    fi = (u - tn_fldf(u0)) * res - 0.5f;
    fj = (v - tn_fldf(v0)) * res - 0.5f;
    /* lanes without a hit (NaN) read texel 0; their value is of no use */
    fi = tn_fself(fi != fi, tn_fsplat(0.0f), fi);
    fj = tn_fself(fj != fj, tn_fsplat(0.0f), fj);
    fi = tn_fself(fi < 0.0f, tn_fsplat(0.0f), tn_fself(fi > tn_fldf(wm1), tn_fldf(wm1), fi));
    fj = tn_fself(fj < 0.0f, tn_fsplat(0.0f), tn_fself(fj > tn_fldf(hm1), tn_fldf(hm1), fj));
    i0 = tn_fcvti(fi);
    j0 = tn_fcvti(fj);
    i1 = tn_fseli(i0 + 1 < tn_fldi(wi), i0 + 1, i0);
    j1 = tn_fseli(j0 + 1 < tn_fldi(hi), j0 + 1, j0);
    a = fi - tn_fcvt(i0);
    b = fj - tn_fcvt(j0);
    tn_fsti(i0a, i0);
    tn_fsti(i1a, i1);
    tn_fsti(j0a, j0);
    tn_fsti(j1a, j1);
    for (i = 0; i < TN_FL; i++) {
        const int fc = fa[i] < RUST_FACES ? fa[i] : 0;
        const tn__tex *tx = &sc->rust[fc];
        const float *r0 = tx->v + (size_t)j0a[i] * (size_t)tx->w;
        const float *r1 = tx->v + (size_t)j1a[i] * (size_t)tx->w;
        t00[i] = r0[i0a[i]];
        t01[i] = r0[i1a[i]];
        t10[i] = r1[i0a[i]];
        t11[i] = r1[i1a[i]];
    }
    top = tn_fldf(t00) + a * (tn_fldf(t01) - tn_fldf(t00));
    bot = tn_fldf(t10) + a * (tn_fldf(t11) - tn_fldf(t10));
    return tn_fself(f >= RUST_FACES, tn_fsplat(1.0f), top + b * (bot - top));
}

static unsigned TN_V(box_front_lanes)(const tn__tracer *t, v3 eye, const float *dxv,
                                      const float *dyv, const float *dzv, const float *thv,
                                      const unsigned *prim, const float *wv, unsigned cand,
                                      const tn__prelit pre[16], tn__box_lanes *bl)
{
    float nxa[16], nya[16], nza[16], vr[16], vg[16], vb[16];
    int32_t face[16];
    unsigned i, mask = 0, pok = 0;
    int h;
    bl->done = bl->trace = bl->lit = 0;
    for (i = 0; i < 16; i++) {
        const unsigned fc = cand >> i & 1u ? prim[i] / 2u : 0u;
        face[i] = (int32_t)fc;
        nxa[i] = TN__BOX_N[fc][0];
        nya[i] = TN__BOX_N[fc][1];
        nza[i] = TN__BOX_N[fc][2];
        pok |= (unsigned)(pre[i].valid != 0) << i;
        vr[i] = pre[i].vis.x;
        vg[i] = pre[i].vis.y;
        vb[i] = pre[i].vis.z;
    }
    for (h = 0; h < TN_FNB; h++) {
        const tn_fv dx = vload(dxv, h), dy = vload(dyv, h), dz = vload(dzv, h);
        const tn_fv th = vload(thv, h), nx = vload(nxa, h), ny = vload(nya, h);
        const tn_fv nz = vload(nza, h), zero = tn_fsplat(0.0f);
        /* shade_ray's hit */
        const tn_fv px = eye.x + dx * th, py = eye.y + dy * th, pz = eye.z + dz * th;
        const tn_fv field = rust_at(t->sc, face, h, px, py, pz);
        const tn_fv rust = smoothstepv(0.03f, 0.11f,
                                       field + 0.22f * (1.0f - py * (1.0f / 7.0f)) - 0.12f);
        const tn_fv dn = dx * nx + dy * ny + dz * nz, cosi = -dn, s = -2.0f * dn;
        const tn_fv rx = dx + nx * s, ry = dy + ny * s, rz = dz + nz * s;
        /* light_at: shadow_ray, then the packet's occlusion */
        const tn_fv tx = LIGHT_POS.x - px, ty = LIGHT_POS.y - py, tz = LIGHT_POS.z - pz;
        const tn_fv dl = tn_fsqrt(tx * tx + ty * ty + tz * tz), inv = 1.0f / dl;
        const tn_fv lx = tx * inv, ly = ty * inv, lz = tz * inv;
        const tn_fv ndl = nx * lx + ny * ly + nz * lz;
        const tn_fi dark = ndl <= 0.0f;
        const tn_fv lr = tn_fself(dark, zero, LIGHT_COL.x * vload(vr, h) * ndl);
        const tn_fv lg = tn_fself(dark, zero, LIGHT_COL.y * vload(vg, h) * ndl);
        const tn_fv lb = tn_fself(dark, zero, LIGHT_COL.z * vload(vb, h) * ndl);
        const tn_fv k = clampv(0.5f + 2.0f * (field - 0.1f), 0.0f, 1.0f);
        const tn_fv m = 1.0f - clampv(cosi, 0.0f, 1.0f), m5 = m * m * m * m * m;
        const tn_fv dull = 1.0f - 0.35f * smoothstepv(-0.1f, 0.1f, field);
        const tn_fv fr = (STEEL.x + (1.0f - STEEL.x) * m5) * dull;
        const tn_fv fg = (STEEL.y + (1.0f - STEEL.y) * m5) * dull;
        const tn_fv fb = (STEEL.z + (1.0f - STEEL.z) * m5) * dull;
        const tn_fv w = vload(wv, h) * (1.0f - rust) * fr;
        const int o = h * TN_FL;
        /* the lanes light_at would query the light for itself are not these kernel's */
        mask |= tn_fbits(dark) << o;
        tn_fstf(bl->c[0] + o, (RUST_DARK.x + (RUST_BRIGHT.x - RUST_DARK.x) * k) * (AMBIENT.x + lr));
        tn_fstf(bl->c[1] + o, (RUST_DARK.y + (RUST_BRIGHT.y - RUST_DARK.y) * k) * (AMBIENT.y + lg));
        tn_fstf(bl->c[2] + o, (RUST_DARK.z + (RUST_BRIGHT.z - RUST_DARK.z) * k) * (AMBIENT.z + lb));
        tn_fstf(bl->fres[0] + o, fr);
        tn_fstf(bl->fres[1] + o, fg);
        tn_fstf(bl->fres[2] + o, fb);
        tn_fstf(bl->r[0] + o, rx);
        tn_fstf(bl->r[1] + o, ry);
        tn_fstf(bl->r[2] + o, rz);
        tn_fstf(bl->l[0] + o, lx);
        tn_fstf(bl->l[1] + o, ly);
        tn_fstf(bl->l[2] + o, lz);
        tn_fstf(bl->o[0] + o, px + nx * TN__EPS);
        tn_fstf(bl->o[1] + o, py + ny * TN__EPS);
        tn_fstf(bl->o[2] + o, pz + nz * TN__EPS);
        tn_fstf(bl->rust + o, rust);
        tn_fstf(bl->w + o, w);
        bl->done |= tn_fbits(rust >= 1.0f) << o;
        bl->trace |= tn_fbits(w > TN__CUTOFF) << o;
        bl->lit |= tn_fbits(lr + lg + lb > 0.0f) << o;
    }
    mask = (mask | pok) & cand;
    bl->done &= mask;
    bl->trace &= mask & ~bl->done;
    bl->lit &= mask;
    return mask;
}

static void TN_V(box_back_lanes)(const tn__box_lanes *bl, unsigned mask, const float *refl_r,
                                 const float *refl_g, const float *refl_b, const float *trv,
                                 float *out_r, float *out_g, float *out_b)
{
    float cr[16], cg[16], cb[16];
    int h;
    for (h = 0; h < TN_FNB; h++) {
        const int o = h * TN_FL;
        const tn_fv zero = tn_fsplat(0.0f), tr = vload(trv, h), f = 1.0f - tr;
        const tn_fv fr = vload(bl->fres[0], h), fg = vload(bl->fres[1], h);
        const tn_fv fb = vload(bl->fres[2], h), rust = vload(bl->rust, h);
        const tn_fv spec = vload(bl->r[0], h) * vload(bl->l[0], h) +
                           vload(bl->r[1], h) * vload(bl->l[1], h) +
                           vload(bl->r[2], h) * vload(bl->l[2], h);
        const tn_fv s2 = spec * spec, s8 = s2 * s2 * s2 * s2;
        const tn_fv s64 = s8 * s8 * s8 * s8 * s8 * s8 * s8 * s8, g = 3.0f * s64;
        const tn_fi trace = tn_fspliti((int32_t)(bl->trace >> o)) & (tn_fspliti(1) << tn_fiota());
        const tn_fi lit = tn_fspliti((int32_t)(bl->lit >> o)) & (tn_fspliti(1) << tn_fiota());
        const tn_fi done = tn_fspliti((int32_t)(bl->done >> o)) & (tn_fspliti(1) << tn_fiota());
        const tn_fi glint = (spec > 0.0f) & (lit != 0);
        tn_fv mr = tn_fself(trace != 0, fr * vload(refl_r, h), zero);
        tn_fv mg = tn_fself(trace != 0, fg * vload(refl_g, h), zero);
        tn_fv mb = tn_fself(trace != 0, fb * vload(refl_b, h), zero);
        tn_fv sr, sg, sb;
        mr = tn_fself(glint, mr + fr * LIGHT_COL.x * g, mr);
        mg = tn_fself(glint, mg + fg * LIGHT_COL.y * g, mg);
        mb = tn_fself(glint, mb + fb * LIGHT_COL.z * g, mb);
        sr = vload(bl->c[0], h);
        sg = vload(bl->c[1], h);
        sb = vload(bl->c[2], h);
        sr = tn_fself(done != 0, sr, mr + (sr - mr) * rust);
        sg = tn_fself(done != 0, sg, mg + (sg - mg) * rust);
        sb = tn_fself(done != 0, sb, mb + (sb - mb) * rust);
        tn_fstf(cr + o, sr * tr + FOG_COL.x * f);
        tn_fstf(cg + o, sg * tr + FOG_COL.y * f);
        tn_fstf(cb + o, sb * tr + FOG_COL.z * f);
    }
    put_lanes(mask, cr, cg, cb, out_r, out_g, out_b);
}

/* ---- the rust ----------------------------------------------------------------------------- */

/* Scalar code, compiled for the variant's instruction set (floorf becomes one instruction
 * where there is one). */
static void TN_V(rust_row)(float *out, int w, int face, float u0, float v, float res,
                           tn_core_key key, tn_u32 rounds, const tn_core_fbm *fbm)
{
    int i;
    for (i = 0; i < w; i++)
        out[i] = tn__rust_texel(face, u0 + ((float)i + 0.5f) / res, v, key, rounds, fbm);
}

const tn__shade_ops TN_V(tn__shade_ops) = {
    TN_VARIANT_ISA,        TN_V(camera16),        TN_V(floor_lanes),
    TN_V(sky_lanes),       TN_V(box_front_lanes), TN_V(box_back_lanes),
    TN_V(tile_albedo16),   TN_V(rust_row),
};
