/* noise_fill.c - noise over whole grids: the hot path.
 *
 * The image is cut into tiles of TILE_W x TILE_H samples, dealt to threads. Within a tile each
 * octave hashes every lattice point it touches once: the per-column cell offsets and fades are
 * made once per tile, the corner hashes once per lattice row (a row moving down one lattice row
 * keeps the old lower row as its upper one), and the per-sample work is the vector row kernels
 * of lib/kern/noise_k.c. Every value is computed with the same operations, in the same order, as
 * the point functions of teanoise_core.h, so the batch equals them bit for bit; the scalar variant,
 * white noise, and tiles that do not fit the fast path (irregular grids, exotic wrap-around)
 * use the point functions themselves. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "isa.h"
#include "noise_internal.h"

#define TILE_W 1024
#define TILE_H 32
/* Lattice columns a tile may span before it is cheaper to evaluate samples one by one. */
#define MAX_SPAN (4 * TILE_W + 8)
/* Row arrays have this many spare entries, so a kernel may load two vectors of 16 lanes from any
 * slot of the span (what it loads past the span it never uses). */
#define PAD 32

typedef struct fill_job {
    tn_noise_kind kind;
    tn_grid g;
    tn_core_key key;
    tn_u32 rounds;
    tn_core_fbm fbm;
    tn_core_cellular cell;
    float *out;
    size_t tiles_x, tiles_y;
    const tn__kern *kv;
    tn__prog *prog;
} fill_job;

/* Per-tile scratch: column data for one octave and the lattice-row caches. */
typedef struct scratch {
    float tx[TILE_W], u[TILE_W];
    int32_t slot[TILE_W];
    tn_u32 cellx[MAX_SPAN + 1 + PAD]; /* wrapped lattice column of each slot */
    tn_u32 h[4][MAX_SPAN + 1 + PAD];  /* corner hashes of the cached lattice row(s) */
    float gx[2][MAX_SPAN + 1 + PAD], gy[2][MAX_SPAN + 1 + PAD]; /* 2D: hashes as gradients */
    float c[8][TILE_W]; /* 2D: per-column corner terms of the current lattice row pair */
} scratch;

static float sample_x(const tn_grid *g, size_t i)
{
    return g->x0 + (float)i * g->dx;
}

static float sample_y(const tn_grid *g, size_t j)
{
    return g->y0 + (float)j * g->dy;
}

/* Point evaluation of one sample, exactly as the public point functions do it. */
static float point(const fill_job *j, float x, float y)
{
    int d3 = j->g.dims == 3;
    switch (j->kind) {
    case TN_NOISE_WHITE:
        return d3 ? tn_core_white3(x, y, j->g.z, j->key, j->rounds, j->fbm.period)
                  : tn_core_white2(x, y, j->key, j->rounds, j->fbm.period);
    case TN_NOISE_GRADIENT:
        return d3 ? tn_core_gradient3(x, y, j->g.z, j->key, j->rounds, j->fbm.period)
                  : tn_core_gradient2(x, y, j->key, j->rounds, j->fbm.period);
    case TN_NOISE_SIMPLEX:
        return d3 ? tn_core_simplex3(x, y, j->g.z, j->key, j->rounds)
                  : tn_core_simplex2(x, y, j->key, j->rounds);
    case TN_NOISE_CELLULAR:
        return d3 ? tn_core_cellular3(x, y, j->g.z, j->key, j->rounds, j->fbm.period,
                                      j->fbm.period, j->fbm.period, j->cell)
                  : tn_core_cellular2(x, y, j->key, j->rounds, j->fbm.period, j->fbm.period,
                                      j->cell);
    case TN_NOISE_FBM:
        break;
    }
    return tn_core_fbm_eval(x, y, j->g.z, d3 ? 3u : 2u, j->key, j->rounds, j->fbm);
}

static void tile_points(const fill_job *j, size_t i0, size_t i1, size_t r0, size_t r1)
{
    size_t r, i;
    for (r = r0; r < r1; r++) {
        float *o = j->out + r * (size_t)j->g.width;
        float y = sample_y(&j->g, r);
        for (i = i0; i < i1; i++)
            o[i] = point(j, sample_x(&j->g, i), y);
    }
}

/* Column setup for one octave: offsets, fades and lattice slots. Returns the number of slots
 * (distinct lattice columns + 1 for the right neighbours), or 0 if the tile must use points. */
static int columns(scratch *s, tn__row *row, const tn_grid *g, size_t i0, size_t n, float freq,
                   tn_u32 period)
{
    tn_u32 cell[TILE_W];
    int32_t dmin = 0, dmax = 0;
    size_t i;
    int span, k, up = 1, down = 1;
    if (n == 0)
        return 0;
    for (i = 0; i < n; i++) {
        float x = sample_x(g, i0 + i) * freq;
        float fx = tn_core_floorf(x);
        s->tx[i] = tn_core_frac(x, fx);
        s->u[i] = tn_core_fade(s->tx[i]);
        cell[i] = tn_core_cell(fx);
    }
    for (i = 0; i < n; i++) {
        int32_t d = (int32_t)(cell[i] - cell[0]);
        if (d < dmin)
            dmin = d;
        if (d > dmax)
            dmax = d;
    }
    if ((int64_t)dmax - dmin + 2 > MAX_SPAN)
        return 0;
    span = dmax - dmin + 2;
    for (i = 0; i < n; i++) {
        s->slot[i] = (int32_t)(cell[i] - cell[0]) - dmin;
        if (i > 0) {
            up &= s->slot[i] >= s->slot[i - 1];
            down &= s->slot[i] <= s->slot[i - 1];
        }
    }
    for (k = 0; k < span; k++)
        s->cellx[k] = tn_core_wrap(cell[0] + (tn_u32)(dmin + k), period);
    /* The point code takes a cell's right neighbour as next(wrap(c)); the slots must agree. */
    for (k = 0; k + 1 < span; k++)
        if (s->cellx[k + 1] != tn_core_next(s->cellx[k], period))
            return 0;
    row->n = n;
    row->slot = s->slot;
    row->tx = s->tx;
    row->u = s->u;
    row->mono = up || down;
    return span;
}

/* One octave of gradient noise over rows r0..r1 of the tile, landing in the output as `mode`
 * says (TN__PUT_*). Returns 0 if the tile must be done point by point. */
static int octave(const fill_job *j, scratch *s, size_t i0, size_t n, size_t r0, size_t r1,
                  tn_core_key k, float freq, tn_u32 period, float amp, int mode)
{
    const tn__kern *kv = j->kv;
    const tn_grid *g = &j->g;
    tn__row row;
    int span = columns(s, &row, g, i0, n, freq, period);
    int have = 0, d3 = g->dims == 3;
    int lo = 0, hi = 1; /* which hash rows hold y0 and y1 (at z1: lo + 2, hi + 2) */
    /* Per-column terms pay off when several pixel rows share a lattice row. */
    int direct = !(fabsf(g->dy * freq) < 0.5f);
    tn_u32 cy0 = 0, cy1 = 0, cz0 = 0, cz1 = 0;
    tn_core_key kz1 = k;
    float tz = 0.0f, w = 0.0f;
    float *const c[8] = {s->c[0], s->c[1], s->c[2], s->c[3], s->c[4], s->c[5], s->c[6], s->c[7]};
    size_t r;
    if (span == 0)
        return 0;
    if (d3) {
        float z = g->z * freq;
        float fz = tn_core_floorf(z);
        tz = tn_core_frac(z, fz);
        w = tn_core_fade(tz);
        cz0 = tn_core_wrap(tn_core_cell(fz), period);
        cz1 = tn_core_next(cz0, period);
        /* tn_core_hash3 adds z to the key's third word: fold it in once per slice. */
        kz1.k2 += cz1;
        k.k2 += cz0;
    }
    for (r = r0; r < r1; r++) {
        float y = sample_y(g, r) * freq;
        float fy = tn_core_floorf(y);
        float ty = tn_core_frac(y, fy);
        tn_u32 y0 = tn_core_wrap(tn_core_cell(fy), period), y1 = tn_core_next(y0, period);
        float *dst = j->out + r * (size_t)g->width + i0;
        const float *gr[4];
        if (!have || y0 != cy0 || y1 != cy1) {
            if (have && y0 == cy1) {
                int t = lo;
                lo = hi;
                hi = t;
            } else {
                kv->hash_row(s->h[lo], s->cellx, span, y0, k, j->rounds);
                if (d3)
                    kv->hash_row(s->h[lo + 2], s->cellx, span, y0, kz1, j->rounds);
                else
                    kv->decode_row2(s->gx[lo], s->gy[lo], s->h[lo], span);
            }
            kv->hash_row(s->h[hi], s->cellx, span, y1, k, j->rounds);
            if (d3)
                kv->hash_row(s->h[hi + 2], s->cellx, span, y1, kz1, j->rounds);
            else
                kv->decode_row2(s->gx[hi], s->gy[hi], s->h[hi], span);
            gr[0] = s->gx[lo];
            gr[1] = s->gy[lo];
            gr[2] = s->gx[hi];
            gr[3] = s->gy[hi];
            if (!d3 && !direct)
                kv->coeffs2(&row, gr, c);
            cy0 = y0;
            cy1 = y1;
            have = 1;
        }
        if (d3) {
            const tn_u32 *const h[4] = {s->h[lo], s->h[hi], s->h[lo + 2], s->h[hi + 2]};
            kv->mix3(&row, dst, h, ty, tz, tn_core_fade(ty), w, amp, mode);
        } else if (direct) {
            gr[0] = s->gx[lo];
            gr[1] = s->gy[lo];
            gr[2] = s->gx[hi];
            gr[3] = s->gy[hi];
            kv->mix2(&row, dst, gr, ty, tn_core_fade(ty), amp, mode);
        } else {
            kv->mix2c(&row, dst, (const float *const *)c, ty, tn_core_fade(ty), amp, mode);
        }
    }
    return 1;
}

static void tile_task(void *ctx, size_t task)
{
    const fill_job *j = ctx;
    size_t tx = task % j->tiles_x, ty = task / j->tiles_x;
    size_t i0 = tx * TILE_W, r0 = ty * TILE_H;
    size_t i1 = i0 + TILE_W < j->g.width ? i0 + TILE_W : j->g.width;
    size_t r1 = r0 + TILE_H < j->g.height ? r0 + TILE_H : j->g.height;
    size_t n = i1 - i0, r, i;
    scratch *s;

    if (j->kind == TN_NOISE_SIMPLEX || j->kind == TN_NOISE_CELLULAR) {
        if (!tn__sc_tile(j->kv, j->kind, &j->g, j->key, j->rounds, j->fbm.period, j->cell,
                         j->out, i0, n, r0, r1))
            tile_points(j, i0, i1, r0, r1);
        tn__prog_add(j->prog, (uint64_t)n * (r1 - r0));
        return;
    }
    if (j->kind == TN_NOISE_WHITE || !j->kv) {
        tile_points(j, i0, i1, r0, r1);
        tn__prog_add(j->prog, (uint64_t)n * (r1 - r0));
        return;
    }
    /* Without scratch memory the tile is still computed, only more slowly. */
    s = malloc(sizeof *s);
    if (!s) {
        tile_points(j, i0, i1, r0, r1);
        tn__prog_add(j->prog, (uint64_t)n * (r1 - r0));
        return;
    }
    if (j->kind == TN_NOISE_GRADIENT) {
        if (!octave(j, s, i0, n, r0, r1, j->key, 1.0f, j->fbm.period, 1.0f, TN__PUT_STORE))
            tile_points(j, i0, i1, r0, r1);
    } else {
        float amp = 1.0f, freq = 1.0f;
        tn_u32 period = j->fbm.period, o;
        int ok = 1;
        for (o = 0; o < j->fbm.octaves && ok; o++) {
            ok = octave(j, s, i0, n, r0, r1, tn_core_octave_key(j->key, o), freq, period, amp,
                        o == 0 ? TN__PUT_FIRST : TN__PUT_ADD);
            amp *= j->fbm.gain;
            freq *= j->fbm.lacunarity;
            period *= j->fbm.period_mul;
        }
        if (ok) {
            for (r = r0; r < r1; r++) {
                float *o2 = j->out + r * (size_t)j->g.width + i0;
                for (i = 0; i < n; i++)
                    o2[i] *= j->fbm.norm;
            }
        } else {
            tile_points(j, i0, i1, r0, r1);
        }
    }
    free(s);
    tn__prog_add(j->prog, (uint64_t)n * (r1 - r0));
}

tn_status tn_noise_fill(const tn_noise_params *p, tn_noise_kind kind, const tn_grid *g,
                        float *out, unsigned threads)
{
    return tn_noise_fill_progress(p, kind, g, out, threads, 0);
}

tn_status tn_noise_fill_progress(const tn_noise_params *p, tn_noise_kind kind, const tn_grid *g,
                                 float *out, unsigned threads, const tn_progress *progress)
{
    fill_job j;
    tn__prog prog;
    TN_TRY(tn__noise_request_check(p, kind, g, out));
    j.kind = kind;
    j.g = *g;
    j.key = tn__ckey(&p->key);
    j.rounds = p->rounds;
    j.fbm = tn__fbm_of(p);
    j.cell = tn__cellular_of(p);
    j.out = out;
    j.tiles_x = (g->width + TILE_W - 1) / TILE_W;
    j.tiles_y = (g->height + TILE_H - 1) / TILE_H;
    j.kv = tn__kern_active();
    tn__prog_init(&prog, progress, (uint64_t)g->width * g->height);
    j.prog = &prog;
    tn__parallel(threads, j.tiles_x * j.tiles_y, tile_task, &j);
    tn__prog_end(&prog);
    return TN_OK;
}
