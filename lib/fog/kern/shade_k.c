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

static tn_vf vload(const float *p, int h)
{
    return tn_ldf(p + h * TN_VL);
}

/* tn_core_u32_to_f32 on every lane */
INLINE tn_vf u32_to_f32(tn_vu w)
{
    return tn_cvtf((tn_vi)(w >> 8)) * 0x1p-24f;
}

/* TEA on every lane, tn_core_tea()'s rounds */
INLINE void tea(tn_vu *v0, tn_vu *v1, tn_core_key k, tn_u32 rounds)
{
    tn_u32 sum = 0u, n;
    for (n = 0; n < rounds; n++) {
        sum += TN_CORE_DELTA;
        *v0 += ((*v1 << 4) + k.k0) ^ (*v1 + sum) ^ ((*v1 >> 5) + k.k1);
        *v1 += ((*v0 << 4) + k.k2) ^ (*v0 + sum) ^ ((*v0 >> 5) + k.k3);
    }
}

/* clampf(x, lo, hi): x < lo ? lo : x > hi ? hi : x */
INLINE tn_vf clampv(tn_vf x, float lo, float hi)
{
    return tn_self(x < lo, tn_splatf(lo), tn_self(x > hi, tn_splatf(hi), x));
}

/* smoothstepf(a, b, x), its constant 1 / (b - a) folded as there */
INLINE tn_vf smoothstepv(float a, float b, tn_vf x)
{
    tn_vf t = clampv((x - a) * (1.0f / (b - a)), 0.0f, 1.0f);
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
        tn_vu va0 = tn_ldu(a0 + h * TN_VL), va1 = tn_ldu(a1 + h * TN_VL);
        tn_vu vb0 = tn_ldu(b0 + h * TN_VL), vb1 = tn_ldu(b1 + h * TN_VL);
        tn_vi lane = tn_iotai() + h * TN_VL;
        tn_vf sx = tn_splatf(0.5f), sy = sx, vj = sx, u, v, x, y, z, l, s;
        if (need_jit || c->spp > 1)
            tea(&va0, &va1, c->jkey, c->rounds);
        if (c->spp > 1) {
            tea(&vb0, &vb1, c->jkey, c->rounds);
            sx = u32_to_f32(va1);
            sy = u32_to_f32(vb0);
        }
        if (need_jit)
            vj = u32_to_f32(va0);
        u = ((tn_cvtf(tn_splati((int32_t)bx) + (lane & 3)) + sx) * sxs - 1.0f) * c->half_w;
        v = (1.0f - (tn_cvtf(tn_splati((int32_t)by) + (lane >> 2)) + sy) * sys) * c->half_h;
        /* v3_norm(fwd + (right u + up v)) */
        x = c->fwd.x + (c->right.x * u + c->up.x * v);
        y = c->fwd.y + (c->right.y * u + c->up.y * v);
        z = c->fwd.z + (c->right.z * u + c->up.z * v);
        l = tn_fsqrt(x * x + y * y + z * z);
        s = 1.0f / l;
        tn_stf(jit + h * TN_VL, vj);
        tn_stf(dx + h * TN_VL, tn_self(l > 0.0f, x * s, x));
        tn_stf(dy + h * TN_VL, tn_self(l > 0.0f, y * s, y));
        tn_stf(dz + h * TN_VL, tn_self(l > 0.0f, z * s, z));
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
INLINE tn_vf grout_integral(tn_vf x, float g)
{
    tn_vf fl = tn_ffloor(x), fr = x - fl;
    return fl * g + tn_self(fr < g, fr, tn_splatf(g));
}

/* grout_cover(x, w, inv_w, g), both of its branches */
INLINE tn_vf grout_cover(tn_vf x, tn_vf w, tn_vf inv_w, float g)
{
    tn_vf narrow = tn_self(x - tn_ffloor(x) < g, tn_splatf(1.0f), tn_splatf(0.0f));
    tn_vf wide = (grout_integral(x + 0.5f * w, g) - grout_integral(x - 0.5f * w, g)) * inv_w;
    return tn_self(w < 1e-4f, narrow, wide);
}

/* tn__tile_albedo for one vector of points (|x|, |z| < 2^20), each lane hashing its own tile
 * (what the cache would hold). */
INLINE void albedo(tn_core_key key, tn_u32 rounds, tn_vf x, tn_vf z, tn_vf foot, tn_vf *r,
                   tn_vf *g, tn_vf *b)
{
    const float tile = TN__TILE, gr = TN__GROUT;
    const v3 grout = TILE_GROUT, base = TILE_BASE;
    tn_vf tx = x / tile + 0.5f * gr, tz = z / tile + 0.5f * gr, w = foot / tile;
    tn_vf inv_w = tn_self(w > 0.0f, 1.0f / w, tn_splatf(0.0f));
    tn_vf cx = grout_cover(tx, w, inv_w, gr), cz = grout_cover(tz, w, inv_w, gr);
    tn_vf cover = 1.0f - (1.0f - cx) * (1.0f - cz);
    tn_vf fade = smoothstepv(0.25f, 1.0f, w);
    /* tn_core_cell of a coordinate this small */
    tn_vu h0 = (tn_vu)tn_cvti(tn_ffloor(tx)), h1 = (tn_vu)tn_cvti(tn_ffloor(tz));
    tn_vf bright, warm, cr, cg, cb;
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
        tn_vf vr, vg, vb;
        albedo(key, rounds, vload(x, h), vload(z, h), vload(footprint, h), &vr, &vg, &vb);
        tn_stf(r + h * TN_VL, vr);
        tn_stf(g + h * TN_VL, vg);
        tn_stf(b + h * TN_VL, vb);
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
        const tn_vf th = vload(thv, h), dy = vload(dyv, h), tr = vload(trv, h);
        /* shade_ray's hit, and shade_floor's footprint at path length dist + th */
        const tn_vf x = vload(ox, h) + vload(dxv, h) * th, y = vload(oy, h) + dy * th;
        const tn_vf z = vload(oz, h) + vload(dzv, h) * th;
        const tn_vf cosv = tn_self(tn_absf(dy) > 0.15f, tn_absf(dy), tn_splatf(0.15f));
        const tn_vf foot = (vload(dist, h) + th) * pa / tn_fsqrt(cosv);
        /* light_at with the packet's occlusion (normal (0, 1, 0)), shade_floor, shade_ray's
         * blend: v3_* written out in their order */
        const tn_vf tx = LIGHT_POS.x - x, ty = LIGHT_POS.y - y, tz = LIGHT_POS.z - z;
        const tn_vf dl = tn_fsqrt(tx * tx + ty * ty + tz * tz), inv = 1.0f / dl;
        const tn_vf ndl = 0.0f * (tx * inv) + 1.0f * (ty * inv) + 0.0f * (tz * inv);
        const tn_vi dark = ndl <= 0.0f;
        const tn_vf zero = tn_splatf(0.0f), f = 1.0f - tr;
        const tn_vf lr = tn_self(dark, zero, LIGHT_COL.x * vload(vr, h) * ndl);
        const tn_vf lg = tn_self(dark, zero, LIGHT_COL.y * vload(vg, h) * ndl);
        const tn_vf lb = tn_self(dark, zero, LIGHT_COL.z * vload(vb, h) * ndl);
        const tn_vi hidden = tn_splati(-(t->fog_on != 0)) & (tr * vload(w, h) < TN__CUTOFF);
        tn_vf ar, ag, ab;
        mask |= tn_fbits((tn_absf(x) < 0x1p20f) & (tn_absf(z) < 0x1p20f)) << (h * TN_VL);
        albedo(t->tile_key, t->rounds, x, z, foot, &ar, &ag, &ab);
        tn_stf(cr + h * TN_VL, tn_self(hidden, FOG_COL.x * f,
                                         ar * (AMBIENT.x + lr) * tr + FOG_COL.x * f));
        tn_stf(cg + h * TN_VL, tn_self(hidden, FOG_COL.y * f,
                                         ag * (AMBIENT.y + lg) * tr + FOG_COL.y * f));
        tn_stf(cb + h * TN_VL, tn_self(hidden, FOG_COL.z * f,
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
        const tn_vf dx = vload(dxv, h), dy = vload(dyv, h), dz = vload(dzv, h);
        const tn_vf tr = vload(trv, h), f = 1.0f - tr;
        /* sky(): both branches as selects */
        const tn_vi up = dy >= 0.0f;
        const tn_vf s = tn_fsqrt(tn_self(up, dy, -dy));
        const tn_vf tox = tn_self(up, tn_splatf(zenith.x), tn_splatf(ground.x));
        const tn_vf toy = tn_self(up, tn_splatf(zenith.y), tn_splatf(ground.y));
        const tn_vf toz = tn_self(up, tn_splatf(zenith.z), tn_splatf(ground.z));
        const tn_vf cs = dx * l.x + dy * l.y + dz * l.z;
        const tn_vf c2 = cs * cs, c8 = c2 * c2 * c2 * c2;
        const tn_vf c64 = c8 * c8 * c8 * c8 * c8 * c8 * c8 * c8, g = 0.15f * c8 + 0.6f * c64;
        const tn_vi glow = cs > 0.0f;
        const tn_vi hidden = tn_splati(-(t->fog_on != 0)) & (tr * vload(w, h) < TN__CUTOFF);
        tn_vf x = horizon.x + (tox - horizon.x) * s, y = horizon.y + (toy - horizon.y) * s;
        tn_vf z = horizon.z + (toz - horizon.z) * s;
        x = tn_self(glow, x + 1.0f * g, x);
        y = tn_self(glow, y + 0.9f * g, y);
        z = tn_self(glow, z + 0.7f * g, z);
        tn_stf(cr + h * TN_VL, tn_self(hidden, FOG_COL.x * f, x * tr + FOG_COL.x * f));
        tn_stf(cg + h * TN_VL, tn_self(hidden, FOG_COL.y * f, y * tr + FOG_COL.y * f));
        tn_stf(cb + h * TN_VL, tn_self(hidden, FOG_COL.z * f, z * tr + FOG_COL.z * f));
    }
    put_lanes(mask, cr, cg, cb, out_r, out_g, out_b);
}

/* ---- the rusty mirror --------------------------------------------------------------------- */

/* tn__rust_at for the lanes' points p on faces face[i] (the hidden bottom: 1): the texel
 * coordinates as vectors, the four texels lane by lane. */
INLINE tn_vf rust_at(const struct tn_render_scene *sc, const int32_t *face, int h, tn_vf px,
                     tn_vf py, tn_vf pz)
{
    float u0[TN_VL], v0[TN_VL], wm1[TN_VL], hm1[TN_VL], t00[TN_VL], t01[TN_VL], t10[TN_VL];
    float t11[TN_VL];
    int32_t wi[TN_VL], hi[TN_VL], fa[TN_VL], i0a[TN_VL], i1a[TN_VL], j0a[TN_VL], j1a[TN_VL];
    const float res = (float)sc->tex_res;
    tn_vf u, v, fi, fj, a, b, top, bot;
    tn_vi f, i0, j0, i1, j1;
    int i;
    for (i = 0; i < TN_VL; i++) {
        const int fc = face[h * TN_VL + i] < RUST_FACES ? face[h * TN_VL + i] : 0;
        const tn__tex *tx = &sc->rust[fc];
        fa[i] = face[h * TN_VL + i];
        u0[i] = tx->u0;
        v0[i] = tx->v0;
        wi[i] = tx->w;
        hi[i] = tx->h;
        wm1[i] = (float)(tx->w - 1);
        hm1[i] = (float)(tx->h - 1);
    }
    f = tn_ldi(fa);
    /* face_uv */
    u = tn_self(f < 2, pz, px);
    v = tn_self(f < 4, py, pz);
    fi = (u - tn_ldf(u0)) * res - 0.5f;
    fj = (v - tn_ldf(v0)) * res - 0.5f;
    /* lanes without a hit (NaN) read texel 0; their value is of no use */
    fi = tn_self(fi != fi, tn_splatf(0.0f), fi);
    fj = tn_self(fj != fj, tn_splatf(0.0f), fj);
    fi = tn_self(fi < 0.0f, tn_splatf(0.0f), tn_self(fi > tn_ldf(wm1), tn_ldf(wm1), fi));
    fj = tn_self(fj < 0.0f, tn_splatf(0.0f), tn_self(fj > tn_ldf(hm1), tn_ldf(hm1), fj));
    i0 = tn_cvti(fi);
    j0 = tn_cvti(fj);
    i1 = tn_seli(i0 + 1 < tn_ldi(wi), i0 + 1, i0);
    j1 = tn_seli(j0 + 1 < tn_ldi(hi), j0 + 1, j0);
    a = fi - tn_cvtf(i0);
    b = fj - tn_cvtf(j0);
    tn_sti(i0a, i0);
    tn_sti(i1a, i1);
    tn_sti(j0a, j0);
    tn_sti(j1a, j1);
    for (i = 0; i < TN_VL; i++) {
        const int fc = fa[i] < RUST_FACES ? fa[i] : 0;
        const tn__tex *tx = &sc->rust[fc];
        const float *r0 = tx->v + (size_t)j0a[i] * (size_t)tx->w;
        const float *r1 = tx->v + (size_t)j1a[i] * (size_t)tx->w;
        t00[i] = r0[i0a[i]];
        t01[i] = r0[i1a[i]];
        t10[i] = r1[i0a[i]];
        t11[i] = r1[i1a[i]];
    }
    top = tn_ldf(t00) + a * (tn_ldf(t01) - tn_ldf(t00));
    bot = tn_ldf(t10) + a * (tn_ldf(t11) - tn_ldf(t10));
    return tn_self(f >= RUST_FACES, tn_splatf(1.0f), top + b * (bot - top));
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
        const tn_vf dx = vload(dxv, h), dy = vload(dyv, h), dz = vload(dzv, h);
        const tn_vf th = vload(thv, h), nx = vload(nxa, h), ny = vload(nya, h);
        const tn_vf nz = vload(nza, h), zero = tn_splatf(0.0f);
        /* shade_ray's hit */
        const tn_vf px = eye.x + dx * th, py = eye.y + dy * th, pz = eye.z + dz * th;
        const tn_vf field = rust_at(t->sc, face, h, px, py, pz);
        const tn_vf rust = smoothstepv(0.03f, 0.11f,
                                       field + 0.22f * (1.0f - py * (1.0f / 7.0f)) - 0.12f);
        const tn_vf dn = dx * nx + dy * ny + dz * nz, cosi = -dn, s = -2.0f * dn;
        const tn_vf rx = dx + nx * s, ry = dy + ny * s, rz = dz + nz * s;
        /* light_at: shadow_ray, then the packet's occlusion */
        const tn_vf tx = LIGHT_POS.x - px, ty = LIGHT_POS.y - py, tz = LIGHT_POS.z - pz;
        const tn_vf dl = tn_fsqrt(tx * tx + ty * ty + tz * tz), inv = 1.0f / dl;
        const tn_vf lx = tx * inv, ly = ty * inv, lz = tz * inv;
        const tn_vf ndl = nx * lx + ny * ly + nz * lz;
        const tn_vi dark = ndl <= 0.0f;
        const tn_vf lr = tn_self(dark, zero, LIGHT_COL.x * vload(vr, h) * ndl);
        const tn_vf lg = tn_self(dark, zero, LIGHT_COL.y * vload(vg, h) * ndl);
        const tn_vf lb = tn_self(dark, zero, LIGHT_COL.z * vload(vb, h) * ndl);
        const tn_vf k = clampv(0.5f + 2.0f * (field - 0.1f), 0.0f, 1.0f);
        const tn_vf m = 1.0f - clampv(cosi, 0.0f, 1.0f), m5 = m * m * m * m * m;
        const tn_vf dull = 1.0f - 0.35f * smoothstepv(-0.1f, 0.1f, field);
        const tn_vf fr = (STEEL.x + (1.0f - STEEL.x) * m5) * dull;
        const tn_vf fg = (STEEL.y + (1.0f - STEEL.y) * m5) * dull;
        const tn_vf fb = (STEEL.z + (1.0f - STEEL.z) * m5) * dull;
        const tn_vf w = vload(wv, h) * (1.0f - rust) * fr;
        const int o = h * TN_VL;
        /* the lanes light_at would query the light for itself are not these kernel's */
        mask |= tn_fbits(dark) << o;
        tn_stf(bl->c[0] + o, (RUST_DARK.x + (RUST_BRIGHT.x - RUST_DARK.x) * k) * (AMBIENT.x + lr));
        tn_stf(bl->c[1] + o, (RUST_DARK.y + (RUST_BRIGHT.y - RUST_DARK.y) * k) * (AMBIENT.y + lg));
        tn_stf(bl->c[2] + o, (RUST_DARK.z + (RUST_BRIGHT.z - RUST_DARK.z) * k) * (AMBIENT.z + lb));
        tn_stf(bl->fres[0] + o, fr);
        tn_stf(bl->fres[1] + o, fg);
        tn_stf(bl->fres[2] + o, fb);
        tn_stf(bl->r[0] + o, rx);
        tn_stf(bl->r[1] + o, ry);
        tn_stf(bl->r[2] + o, rz);
        tn_stf(bl->l[0] + o, lx);
        tn_stf(bl->l[1] + o, ly);
        tn_stf(bl->l[2] + o, lz);
        tn_stf(bl->o[0] + o, px + nx * TN__EPS);
        tn_stf(bl->o[1] + o, py + ny * TN__EPS);
        tn_stf(bl->o[2] + o, pz + nz * TN__EPS);
        tn_stf(bl->rust + o, rust);
        tn_stf(bl->w + o, w);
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
        const int o = h * TN_VL;
        const tn_vf zero = tn_splatf(0.0f), tr = vload(trv, h), f = 1.0f - tr;
        const tn_vf fr = vload(bl->fres[0], h), fg = vload(bl->fres[1], h);
        const tn_vf fb = vload(bl->fres[2], h), rust = vload(bl->rust, h);
        const tn_vf spec = vload(bl->r[0], h) * vload(bl->l[0], h) +
                           vload(bl->r[1], h) * vload(bl->l[1], h) +
                           vload(bl->r[2], h) * vload(bl->l[2], h);
        const tn_vf s2 = spec * spec, s8 = s2 * s2 * s2 * s2;
        const tn_vf s64 = s8 * s8 * s8 * s8 * s8 * s8 * s8 * s8, g = 3.0f * s64;
        const tn_vi trace = tn_splati((int32_t)(bl->trace >> o)) & (tn_splati(1) << tn_iotai());
        const tn_vi lit = tn_splati((int32_t)(bl->lit >> o)) & (tn_splati(1) << tn_iotai());
        const tn_vi done = tn_splati((int32_t)(bl->done >> o)) & (tn_splati(1) << tn_iotai());
        const tn_vi glint = (spec > 0.0f) & (lit != 0);
        tn_vf mr = tn_self(trace != 0, fr * vload(refl_r, h), zero);
        tn_vf mg = tn_self(trace != 0, fg * vload(refl_g, h), zero);
        tn_vf mb = tn_self(trace != 0, fb * vload(refl_b, h), zero);
        tn_vf sr, sg, sb;
        mr = tn_self(glint, mr + fr * LIGHT_COL.x * g, mr);
        mg = tn_self(glint, mg + fg * LIGHT_COL.y * g, mg);
        mb = tn_self(glint, mb + fb * LIGHT_COL.z * g, mb);
        sr = vload(bl->c[0], h);
        sg = vload(bl->c[1], h);
        sb = vload(bl->c[2], h);
        sr = tn_self(done != 0, sr, mr + (sr - mr) * rust);
        sg = tn_self(done != 0, sg, mg + (sg - mg) * rust);
        sb = tn_self(done != 0, sb, mb + (sb - mb) * rust);
        tn_stf(cr + o, sr * tr + FOG_COL.x * f);
        tn_stf(cg + o, sg * tr + FOG_COL.y * f);
        tn_stf(cb + o, sb * tr + FOG_COL.z * f);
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
