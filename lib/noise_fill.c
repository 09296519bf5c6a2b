/* noise_fill.c - noise over whole grids: the tile driver of the hot path.
 *
 * Tiles (noise_fill.h) are dealt to threads. Each tile runs its kind's octave kernel once per
 * octave (the table below) and combines the octaves exactly as tn_core_fractal_eval does; a
 * kind without a kernel, the scalar variant, domain warp and derivatives go sample by sample
 * through teanoise_core.h, so every path gives the point functions' bits. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "noise_fill.h"

/* Per base kind (TN_CORE_KIND_*), its octave kernel or NULL. A new kind adds its entry here. */
static const tn__octave_fn octave_kernels[TN_NOISE_KIND_COUNT] = {
    NULL,                /* white: one hash per sample, nothing to share between samples */
    tn__octave_gradient, /* gradient */
    NULL,                /* 2: TN_NOISE_FBM, not a base kind */
    tn__octave_value,    /* value */
    tn__octave_simplex,  /* simplex */
    tn__octave_cellular, /* cellular */
};

typedef struct fill_job {
    tn__noise_req req;
    tn_grid g;
    float *out;
    size_t row0, rows; /* the grid rows out holds: row0 .. row0 + rows - 1 */
    size_t tiles_x, tiles_y;
    const tn__kern *kv;
    tn__octave_fn octave;
    tn__prog *prog;
} fill_job;

static float sample_x(const tn_grid *g, size_t i)
{
    return g->x0 + (float)i * g->dx;
}

static float sample_y(const tn_grid *g, size_t j)
{
    return g->y0 + (float)j * g->dy;
}

static void tile_points(const fill_job *j, size_t i0, size_t i1, size_t r0, size_t r1)
{
    size_t r, i;
    for (r = r0; r < r1; r++) {
        float *o = j->out + (r - j->row0) * (size_t)j->g.width;
        float y = sample_y(&j->g, r);
        for (i = i0; i < i1; i++)
            o[i] = tn__noise_req_point(&j->req, sample_x(&j->g, i), y, j->g.z, j->g.w);
    }
}

/* The octaves over the tile through the kind's kernel; 0 if the tile must go point by point. */
static int tile_octaves(const fill_job *j, tn__tile *t, float *buf, float *amps)
{
    const tn_core_fractal *f = &j->req.fractal;
    float amp = 1.0f, freq = 1.0f;
    tn_u32 o, mulo = 1u;
    size_t r, i, rows = t->r1 - t->r0;
    if (f->type == TN_CORE_FRACTAL_NONE)
        return j->octave(t, j->req.base, 1.0f, 1.0f, TN__PUT_STORE);
    if (f->type == TN_CORE_FRACTAL_FBM && f->weighted == 0.0f) {
        /* Plain fBm: the octaves sum in the output (the amplitude is the same everywhere). */
        for (o = 0u; o < f->octaves; o++) {
            float wt = 0.0f;
            if (!j->octave(t, tn_core_octave_base(j->req.base, o, mulo), freq, amp,
                           o == 0u ? TN__PUT_FIRST : TN__PUT_ADD))
                return 0;
            amp = tn_core_fractal_amp(amp, wt, *f);
            freq *= f->lacunarity;
            mulo *= f->mul;
        }
    } else {
        /* Other fractals: each octave into buf, then its term and per-sample amplitude. */
        tn__tile tb = *t;
        tb.out = buf;
        tb.stride = t->n;
        for (i = 0; i < rows * t->n; i++)
            amps[i] = 1.0f;
        for (o = 0u; o < f->octaves; o++) {
            if (!j->octave(&tb, tn_core_octave_base(j->req.base, o, mulo), freq, 1.0f,
                           TN__PUT_STORE))
                return 0;
            for (r = 0; r < rows; r++) {
                float *dst = t->out + r * t->stride;
                const float *src = buf + r * t->n;
                float *a = amps + r * t->n;
                for (i = 0; i < t->n; i++) {
                    float wt, v = tn_core_fractal_term(f->type, src[i], f->pingpong, &wt);
                    dst[i] = (o == 0u ? 0.0f : dst[i]) + a[i] * v;
                    a[i] = tn_core_fractal_amp(a[i], wt, *f);
                }
            }
            freq *= f->lacunarity;
            mulo *= f->mul;
        }
    }
    for (r = 0; r < rows; r++) {
        float *dst = t->out + r * t->stride;
        for (i = 0; i < t->n; i++) {
            float v = dst[i] * f->norm;
            v = v < -1.0f ? -1.0f : v;
            dst[i] = v > 1.0f ? 1.0f : v;
        }
    }
    return 1;
}

/* Scratch of one tile: the kernel's block, then the fractal buffers. */
#define BUF_FLOATS ((size_t)TN__TILE_W * TN__TILE_H)

static void tile_task(void *ctx, size_t task)
{
    const fill_job *j = ctx;
    size_t tx = task % j->tiles_x, ty = task / j->tiles_x;
    size_t i0 = tx * TN__TILE_W, r0 = j->row0 + ty * TN__TILE_H, end = j->row0 + j->rows;
    size_t i1 = i0 + TN__TILE_W < j->g.width ? i0 + TN__TILE_W : j->g.width;
    size_t r1 = r0 + TN__TILE_H < end ? r0 + TN__TILE_H : end;
    size_t n = i1 - i0;
    unsigned char *mem = NULL;
    tn__tile t;
    int ok = 0;

    if (j->octave)
        mem = malloc(TN__TILE_SCRATCH + 2 * BUF_FLOATS * sizeof(float));
    /* Without scratch memory the tile is still computed, only more slowly. */
    if (mem) {
        t.g = &j->g;
        t.dims = j->req.dims;
        t.kv = j->kv;
        t.i0 = i0;
        t.n = n;
        t.r0 = r0;
        t.r1 = r1;
        t.out = j->out + (r0 - j->row0) * (size_t)j->g.width + i0;
        t.stride = j->g.width;
        t.scratch = mem;
        ok = tile_octaves(j, &t, (float *)(mem + TN__TILE_SCRATCH),
                          (float *)(mem + TN__TILE_SCRATCH) + BUF_FLOATS);
        free(mem);
    }
    if (!ok)
        tile_points(j, i0, i1, r0, r1);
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
    return tn_noise_fill_rows(p, kind, g, 0, g ? g->height : 0u, out, threads, progress);
}

tn_status tn_noise_fill_rows(const tn_noise_params *p, tn_noise_kind kind, const tn_grid *g,
                             uint32_t row0, uint32_t rows, float *out, unsigned threads,
                             const tn_progress *progress)
{
    fill_job j;
    tn__prog prog;
    TN_TRY(tn__noise_request_check(p, kind, g, out));
    if (rows == 0 || row0 > g->height || rows > g->height - row0)
        return TN_ERR_INVALID_ARGUMENT;
    j.req = tn__noise_req_of(p, kind, g->dims, g->cell);
    j.g = *g;
    j.out = out;
    j.row0 = row0;
    j.rows = rows;
    j.tiles_x = (g->width + TN__TILE_W - 1) / TN__TILE_W;
    j.tiles_y = (rows + TN__TILE_H - 1) / TN__TILE_H;
    j.kv = tn__kern_active();
    j.octave = NULL;
    if (j.kv && j.req.derivative == 0 && j.req.warp.amp == 0.0f)
        j.octave = octave_kernels[j.req.kind];
    TN_TRY(tn__prog_init(&prog, progress, (uint64_t)g->width * rows));
    j.prog = &prog;
    tn__parallel(threads, j.tiles_x * j.tiles_y, tile_task, &j);
    tn__prog_end(&prog);
    return TN_OK;
}
