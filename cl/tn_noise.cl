/* tn_noise.cl - noise images on a grid, one work-item per sample, through the core's point
 * functions (include/teanoise_core.h is in front of this file). Sample (i, j) is taken where
 * tn_noise_fill() takes it: x = x0 + (float)i * dx, y = y0 + (float)j * dy, each operation
 * rounded to float (contraction is off), so the images are equal bit for bit.
 *
 * A launch covers rows row0 .. row0 + rows - 1 of a grid `width` samples wide and writes them
 * from out[out0] on (0 for the library's own buffers; a caller's buffer may start the image
 * anywhere); the host pads the range to whole work-groups, hence the bounds test, which also
 * keeps every write inside the image. fBm's norm comes from the host (tn__fbm_of): devices may
 * divide inexactly. */

/* kind: 0 white, 1 gradient, 2 fBm, 4 simplex, 5 cellular (tn_noise_kind); dims: 2 or 3;
 * cell_ret, metric, jitter: cellular noise's tn_core_cellular. */
__kernel void tn_noise(uint kind, uint dims, uint4 key, uint rounds, uint octaves,
                       float lacunarity, float gain, float norm, uint period, uint period_mul,
                       float x0, float y0, float dx, float dy, float z, uint width, uint rows,
                       uint row0, ulong out0, __global float *out, uint cell_ret, uint metric,
                       float jitter)
{
    uint i = (uint)get_global_id(0), j = (uint)get_global_id(1);
    tn_core_key k = tn_core_key_make(key.s0, key.s1, key.s2, key.s3);
    float x, y, v;
    if (i >= width || j >= rows)
        return;
    x = x0 + (float)i * dx;
    y = y0 + (float)(row0 + j) * dy;
    if (kind == 0u) {
        v = (dims == 3u) ? tn_core_white3(x, y, z, k, rounds, period)
                         : tn_core_white2(x, y, k, rounds, period);
    } else if (kind == 1u) {
        v = (dims == 3u) ? tn_core_gradient3(x, y, z, k, rounds, period)
                         : tn_core_gradient2(x, y, k, rounds, period);
    } else if (kind == 4u) {
        v = (dims == 3u) ? tn_core_simplex3(x, y, z, k, rounds) : tn_core_simplex2(x, y, k, rounds);
    } else if (kind == 5u) {
        tn_core_cellular c;
        c.ret = cell_ret;
        c.metric = metric;
        c.jitter = jitter;
        v = (dims == 3u) ? tn_core_cellular3(x, y, z, k, rounds, period, period, period, c)
                         : tn_core_cellular2(x, y, k, rounds, period, period, c);
    } else {
        tn_core_fbm f;
        f.octaves = octaves;
        f.lacunarity = lacunarity;
        f.gain = gain;
        f.norm = norm;
        f.period = period;
        f.period_mul = period_mul;
        v = tn_core_fbm_eval(x, y, z, dims, k, rounds, f);
    }
    out[out0 + (ulong)j * width + i] = v;
}
