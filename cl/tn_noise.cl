/* tn_noise.cl - noise images on a grid, one work-item per sample, through the core's
 * tn_core_noise_sample (include/teanoise_core.h is in front of this file). Sample (i, j) is
 * taken where tn_noise_fill() takes it: x = x0 + (float)i * dx, y = y0 + (float)j * dy, each
 * operation rounded to float (contraction is off), so the images are equal bit for bit.
 *
 * A launch covers rows row0 .. row0 + rows - 1 of a grid `width` samples wide and writes them
 * from out[out0] on (0 for the library's own buffers; a caller's buffer may start the image
 * anywhere); the host pads the range to whole work-groups, hence the bounds test, which also
 * keeps every write inside the image. The fractals' norms come from the host (tn__noise_req_of):
 * devices may divide inexactly. */

/* kind: TN_CORE_KIND_*; dims 2..4; deriv 0 value, 1..3 d/dx, d/dy, d/dz; fr: type, octaves,
 * mul; ff: lacunarity, gain, weighted, pingpong; wf: warp amp, freq, norm; wu: warp octaves,
 * pmul, omul; cell: cellular return, metric, jitter's bits. */
__kernel void tn_noise(uint kind, uint dims, uint deriv, uint4 key, uint rounds, uint4 period,
                       uint4 offset, uint4 fr, float4 ff, float norm, float4 wf, uint4 wu,
                       float x0, float y0, float dx, float dy, float z, float w, uint width,
                       uint rows, uint row0, ulong out0, __global float *out, uint4 cell)
{
    uint i = (uint)get_global_id(0), j = (uint)get_global_id(1);
    tn_core_base b;
    tn_core_fractal f;
    tn_core_warp wp;
    float x, y;
    if (i >= width || j >= rows)
        return;
    b.key = tn_core_key_make(key.s0, key.s1, key.s2, key.s3);
    b.rounds = rounds;
    b.period[0] = period.s0;
    b.period[1] = period.s1;
    b.period[2] = period.s2;
    b.period[3] = period.s3;
    b.offset[0] = offset.s0;
    b.offset[1] = offset.s1;
    b.offset[2] = offset.s2;
    b.offset[3] = offset.s3;
    b.cell_ret = cell.s0;
    b.cell_metric = cell.s1;
    b.cell_jitter = as_float(cell.s2);
    f.type = fr.s0;
    f.octaves = fr.s1;
    f.mul = fr.s2;
    f.lacunarity = ff.s0;
    f.gain = ff.s1;
    f.weighted = ff.s2;
    f.pingpong = ff.s3;
    f.norm = norm;
    wp.amp = wf.s0;
    wp.freq = wf.s1;
    wp.fbm = f;
    wp.fbm.type = TN_CORE_FRACTAL_FBM;
    wp.fbm.octaves = wu.s0;
    wp.fbm.weighted = 0.0f;
    wp.fbm.norm = wf.s2;
    wp.pmul = wu.s1;
    wp.omul = wu.s2;
    x = x0 + (float)i * dx;
    y = y0 + (float)(row0 + j) * dy;
    out[out0 + (ulong)j * width + i] =
        tn_core_noise_sample(kind, dims, x, y, z, w, b, f, wp, deriv);
}
