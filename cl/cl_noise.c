/* cl_noise.c - noise images on the devices, in bands of rows: tn_noise_fill() bit for bit. */
#include <string.h>

#include "cl_internal.h"
#include "noise_internal.h"

/* The limits of tn_noise_fill(): 2^24 per side, 2^34 samples. */

typedef struct noise_job {
    tn_noise_kind kind;
    tn_grid g;
    tn_noise_params p;
    size_t rows_per_chunk;
} noise_job;

tn_status tn__cl_enqueue_noise(tn__cl_err *err, tn__cl_kern *k, cl_command_queue q,
                               const tn_noise_params *p, tn_noise_kind kind, const tn_grid *g,
                               uint32_t row0, uint32_t rows, cl_mem buf, uint64_t out0,
                               cl_uint nwait, const cl_event *wait, cl_event *done)
{
    tn__noise_req r = tn__noise_req_of(p, kind, g->dims, g->cell);
    cl_uint ckind = r.kind, dims = r.dims, deriv = r.derivative, width = g->width;
    cl_uint rounds = r.base.rounds, crows = rows, crow0 = row0;
    cl_float norm = r.fractal.norm;
    cl_float x0 = g->x0, y0 = g->y0, dx = g->dx, dy = g->dy, z = g->z, w = g->w;
    cl_ulong cout0 = out0;
    cl_uint4 key, period, offset, fr, wu, cell;
    cl_float4 ff, wf;
    size_t local[2], global[2];
    cl_uint a = 0;
    int i;
    cl_kernel kern = k->k_noise;
    cell.s[0] = r.base.cell_ret;
    cell.s[1] = r.base.cell_metric;
    memcpy(&cell.s[2], &r.base.cell_jitter, sizeof cell.s[2]);
    cell.s[3] = 0;
    key.s[0] = r.base.key.k0;
    key.s[1] = r.base.key.k1;
    key.s[2] = r.base.key.k2;
    key.s[3] = r.base.key.k3;
    for (i = 0; i < 4; i++) {
        period.s[i] = r.base.period[i];
        offset.s[i] = r.base.offset[i];
    }
    fr.s[0] = r.fractal.type;
    fr.s[1] = r.fractal.octaves;
    fr.s[2] = r.fractal.mul;
    fr.s[3] = 0;
    ff.s[0] = r.fractal.lacunarity;
    ff.s[1] = r.fractal.gain;
    ff.s[2] = r.fractal.weighted;
    ff.s[3] = r.fractal.pingpong;
    wf.s[0] = r.warp.amp;
    wf.s[1] = r.warp.freq;
    wf.s[2] = r.warp.fbm.norm;
    wf.s[3] = 0.0f;
    wu.s[0] = r.warp.fbm.octaves;
    wu.s[1] = r.warp.pmul;
    wu.s[2] = r.warp.omul;
    wu.s[3] = 0;
    local[0] = k->noise_local;
    local[1] = 1;
    global[0] = (g->width + local[0] - 1) / local[0] * local[0];
    global[1] = rows;
#define TN_CL_ARG(v) TN_CL_TRY(err, "clSetKernelArg", clSetKernelArg(kern, a++, sizeof(v), &(v)))
    TN_CL_ARG(ckind);
    TN_CL_ARG(dims);
    TN_CL_ARG(deriv);
    TN_CL_ARG(key);
    TN_CL_ARG(rounds);
    TN_CL_ARG(period);
    TN_CL_ARG(offset);
    TN_CL_ARG(fr);
    TN_CL_ARG(ff);
    TN_CL_ARG(norm);
    TN_CL_ARG(wf);
    TN_CL_ARG(wu);
    TN_CL_ARG(x0);
    TN_CL_ARG(y0);
    TN_CL_ARG(dx);
    TN_CL_ARG(dy);
    TN_CL_ARG(z);
    TN_CL_ARG(w);
    TN_CL_ARG(width);
    TN_CL_ARG(crows);
    TN_CL_ARG(crow0);
    TN_CL_ARG(cout0);
    TN_CL_ARG(buf);
    TN_CL_ARG(cell);
#undef TN_CL_ARG
    TN_CL_TRY(err, "clEnqueueNDRangeKernel",
              clEnqueueNDRangeKernel(q, kern, 2, NULL, global, local, nwait, wait, done));
    k->launches++;
    return TN_OK;
}

static tn_status launch(tn_cl_context *ctx, tn__cl_dev *d, const tn__cl_job *job, size_t c,
                        cl_mem buf, cl_uint nwait, const cl_event *wait, cl_event *done)
{
    const noise_job *j = job->data;
    uint32_t row0 = (uint32_t)(c * j->rows_per_chunk);
    uint32_t rows = (uint32_t)(j->g.height - row0 < j->rows_per_chunk ? j->g.height - row0
                                                                        : j->rows_per_chunk);
    return tn__cl_enqueue_noise(&ctx->err, &d->k, d->qk, &j->p, j->kind, &j->g, row0, rows, buf,
                                0, nwait, wait, done);
}

static void span(const tn__cl_job *job, size_t c, size_t *src, size_t *len, size_t *dst)
{
    const noise_job *j = job->data;
    size_t row0 = c * j->rows_per_chunk;
    size_t rows = j->g.height - row0 < j->rows_per_chunk ? j->g.height - row0 : j->rows_per_chunk;
    *src = 0;
    *len = rows * j->g.width * sizeof(float);
    *dst = row0 * j->g.width * sizeof(float);
}

tn_status tn_cl_noise_fill(tn_cl_context *ctx, unsigned device, const tn_noise_params *p,
                           tn_noise_kind kind, const tn_grid *g, float *out)
{
    noise_job j;
    tn__cl_job job;
    size_t row_bytes, limit;
    unsigned first, count;

    /* tn_noise_fill()'s checks (the same function), then the device. */
    if (!ctx)
        return TN_ERR_INVALID_ARGUMENT;
    TN_TRY(tn__noise_request_check(p, kind, g, out));
    TN_TRY(tn__cl_range(ctx, device, &first, &count));
    TN_TRY(tn__cl_ready(ctx));

    j.kind = kind;
    j.g = *g;
    j.p = *p;
    row_bytes = (size_t)g->width * sizeof(float);
    limit = tn__cl_chunk_limit(ctx, first, count);
    j.rows_per_chunk = limit / row_bytes;
    if (j.rows_per_chunk == 0)
        j.rows_per_chunk = 1; /* one row is at most 64 MiB */
    /* Several devices: at most an equal share of the rows each, so every device takes part. */
    if (j.rows_per_chunk > (g->height + count - 1) / count)
        j.rows_per_chunk = (g->height + count - 1) / count;

    memset(&job, 0, sizeof job);
    job.nchunks = (g->height + j.rows_per_chunk - 1) / j.rows_per_chunk;
    job.buf_bytes = j.rows_per_chunk * row_bytes;
    job.launch = launch;
    job.span = span;
    job.data = &j;
    job.out = (unsigned char *)out;
    job.first = first;
    job.count = count;
    return tn__cl_run(ctx, &job);
}
