/* cmd_noise.c - teagen noise: noise images of every kind, fractal and warp. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "backend.h"
#include "cli_opts.h"

static void help(void)
{
    printf("usage: teagen noise white|value|gradient|simplex|cellular|fbm [--fractal F]\n"
           "                  [--octaves N] [--lacunarity L] [--gain G] [--weighted W]\n"
           "                  [--pingpong S] [--warp AMP [--warp-scale F] [--warp-octaves N]]\n"
           "                  [--size WxH] [--scale F] [--x0 X] [--y0 Y] [--z Z] [--w W]\n"
           "                  [--period P|PxQ|PxQxR|PxQxRxS] [--derivative x|y|z] [--normalize]\n"
           "                  [--cell-return R] [--distance D] [--jitter J]\n"
           "                  [--rounds N] [--key fixed|derived|HEX] [--seed S] [--device D]\n"
           "                  [--bits 8|16] [--threads T] [--backend B] [--devices L]\n"
           "                  [--format F] [--force] -o FILE|-\n\n"
           "Pixel (i, j) samples the noise at (x0 + i*scale, y0 + j*scale) lattice units (and z,\n"
           "w if given: 3D, 4D noise). The format follows the extension, or --format: png and pgm\n"
           "map [-1, 1] to black..white; exr, npy (float32) and raw (float32 LE) keep values.\n\n"
           "  kinds           white, value, gradient (isotropic), simplex, cellular; fbm is\n"
           "                  gradient --fractal fbm\n"
           "  --fractal F     none, fbm, ridged, billow or pingpong (default none; fbm for the\n"
           "                  kind fbm or when --octaves is given)\n"
           "  --octaves N     fractal octaves 1..32 (default 6); --lacunarity (2), --gain (0.5),\n"
           "                  --weighted 0..1 (weighted strength, 0), --pingpong S (2)\n"
           "  --warp AMP      domain warp by gradient fBm, AMP lattice units; --warp-scale F its\n"
           "                  frequency (1), --warp-octaves N (1)\n"
           "  --size WxH      image size (default 512x512; at most 16777216 a side\n"
           "                  and 2^30 pixels)\n"
           "  --scale F       lattice units per pixel (default 1 for white, 1/32 otherwise)\n"
           "  --x0, --y0      the origin, any size: the integer part shifts the lattice\n"
           "  --z Z, --w W    3D noise at slice z; 4D noise at (z, w) (--w alone: z = 0)\n"
           "  --period P      tile every P lattice cells on every axis; PxQ[xR[xS]] per axis\n"
           "                  (not simplex: its lattice is skewed)\n"
           "                  (seamless when W*scale and H*scale are whole periods)\n"
           "  --derivative A  the analytic d/dA (x, y or z) of gradient or simplex noise (or fBm)\n"
           "  --cell-return R cellular: f1 (default), f2, f2-f1 or value (of the nearest cell)\n"
           "  --distance D    cellular: euclidean (default), manhattan or chebyshev\n"
           "  --jitter J      cellular: feature point spread in its cell, 0..1 (default 1)\n"
           "  --normalize     stretch the image's min..max to [-1, 1] (for viewing)\n"
           "  --rounds N      TEA rounds per lattice hash, 1..64 (default 4, the paper's visual\n"
           "                  quality; 6 for white noise, whose values need 5 to be flat;\n"
           "                  streams default to 8 because statistics need more)\n"
           "  --key K         fixed (default), derived, or 32 hex digits; --seed, --device\n"
           "  --bits B        PNG/PGM grey depth, 8 (default) or 16\n"
           "  --backend B     cpu, opencl or auto (default auto); --devices as for raw\n"
           "  --format F      png, exr, pgm, npy or raw, whatever the extension; needed for -o -\n"
           "  -o FILE|-       the image: written whole, then renamed (links followed); devices,\n"
           "                  FIFOs and /dev/stdout written in place; - is stdout\n"
           "  --force         write to stdout even when it is a terminal\n");
}

/* Stretch min..max linearly onto [-1, 1] (a constant image becomes 0). */
static void cli_normalize(float *v, size_t n)
{
    float lo = v[0], hi = v[0];
    size_t i;
    for (i = 1; i < n; i++) {
        lo = v[i] < lo ? v[i] : lo;
        hi = v[i] > hi ? v[i] : hi;
    }
    for (i = 0; i < n; i++)
        v[i] = hi > lo ? (float)(((double)v[i] - lo) / ((double)hi - lo) * 2.0 - 1.0) : 0.0f;
}

int cmd_noise(int argc, char **argv)
{
    cli_noise_opts no;
    tn_noise_params p;
    uint32_t w, h;
    int rc;
    const char *out;
    tn_format fmt;
    cli_gen *gen = NULL;
    tn_output *o = NULL;
    cli_progress prog;
    tn_progress pr;
    float *data;
    size_t n, i;
    tn_status st;
    tn_image img;

    rc = cli_noise_parse(argc, argv, &no, NULL);
    if (rc == CLI_HELP)
        help();
    if (rc != CLI_OK)
        return rc == CLI_HELP ? CLI_OK : rc;
    p = no.p;
    out = no.out;
    fmt = no.fmt;
    w = no.g.width;
    h = no.g.height;
    if (strcmp(out, "-") == 0 && (rc = cli_refuse_terminal(no.force)) != CLI_OK)
        return rc;
    if ((rc = cli_resolve_key(&no.ko, &p.key)) != CLI_OK)
        return rc;
    n = (size_t)w * h;
    data = malloc(n * sizeof *data);
    if (!data)
        return cli_fail("out of memory for a %lux%lu image", (unsigned long)w, (unsigned long)h);
    /* The target first, so that a wrong path fails before the devices and the work. */
    if ((st = cli_output_open(&o, out)) != TN_OK) {
        free(data);
        return cli_output_fail(out, st);
    }
    if ((rc = cli_gen_open(&gen, no.backend, no.devices, no.threads)) != CLI_OK) {
        cli_output_abort(o);
        free(data);
        return rc;
    }
    cli_announce();
    cli_progress_begin(&prog, "noise: computing");
    pr = cli_progress_fn(&prog);
    st = cli_gen_noise(gen, &p, no.kind, &no.g, data, &pr);
    cli_gen_close(gen);
    if (st != TN_OK) {
        cli_progress_end(&prog);
        cli_output_abort(o);
        free(data);
        return cli_status(st, "generating noise");
    }
    if (no.normalize)
        cli_normalize(data, n);
    if (fmt == TN_FORMAT_PNG || fmt == TN_FORMAT_PGM)
        for (i = 0; i < n; i++)
            data[i] = data[i] * 0.5f + 0.5f;
    img.width = w;
    img.height = h;
    img.channels = 1;
    img.data = data;
    cli_progress_label(&prog, "noise: writing");
    st = tn_output_write_image(o, fmt, &img, no.bits, &pr);
    cli_progress_end(&prog);
    free(data);
    if (st == TN_OK)
        st = cli_output_commit(o);
    else
        cli_output_abort(o);
    if (st == TN_ERR_NO_READER) /* the pipe's or FIFO's reader stopped: a quiet end, as raw */
        return CLI_OK;
    if (st != TN_OK)
        return cli_output_fail(out, st);
    return CLI_OK;
}
