/* mpi_render.c - teagen-mpi render: the frames of a camera path spread over the ranks, each
 * frame the file teagen render writes. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mpi_util.h"

static void help(void)
{
    printf("usage: mpirun [-n R] teagen-mpi render --frames K -o FILE.{png,exr,npy,raw}\n"
           "                                       [teagen render's options]\n\n"
           "The frames of `teagen render --frames K` with the same options, each file byte for\n"
           "byte: frame f is rendered by rank f mod R, with that rank's share of the node's\n"
           "cores, and written whole, then renamed. Without --frames, rank 0 renders the one\n"
           "image. --stats reports rank 0's frames.\n");
}

/* Frame f (the one image when the path has no frames) into its file, or nothing. */
static int one_frame(const cli_render_opts *o, tn_render_params *p, tn_render_scene **sc,
                     unsigned f, float *rgb, float *tmp, size_t n)
{
    tn_render_stats stats;
    tn_output *out = NULL;
    char *path = o->frames ? cli_frame_path(o->out, f) : NULL;
    const char *target = o->frames ? path : o->out;
    tn_status st;
    int rc = CLI_OK;
    double t0 = mpi_now();
    if (!target)
        return cli_fail("out of memory");
    if ((st = cli_output_open(&out, target)) != TN_OK) {
        rc = cli_output_fail(target, st);
        goto done;
    }
    if (!*sc && (st = tn_render_scene_create(sc, p)) != TN_OK) {
        rc = st == TN_ERR_UNSUPPORTED
                 ? cli_fail("render: this teagen-mpi was built without Embree (WITH_EMBREE=0)")
                 : cli_status(st, "render: building the scene");
        goto done;
    }
    if ((st = tn_render_set_path(p, f, o->frames)) == TN_OK)
        st = tn_render_frame(*sc, p, rgb, n, &stats);
    if (st == TN_OK)
        st = cli_render_write(out, o->format, rgb, tmp, o->w, o->h, NULL);
    if (st == TN_OK) {
        st = cli_output_commit(out);
        out = NULL;
    }
    if (st != TN_OK) {
        rc = cli_output_fail(target, st);
        goto done;
    }
    if (o->stats)
        cli_note("%s: %.3f s, %llu rays, %llu fog steps", target, mpi_now() - t0,
                 (unsigned long long)stats.rays, (unsigned long long)stats.fog_steps);
done:
    cli_output_abort(out);
    free(path);
    return rc;
}

int mpi_cmd_render(mpi_ctx *m, int argc, char **argv)
{
    cli_render_opts o;
    tn_render_params *p = NULL;
    tn_render_scene *sc = NULL;
    tn_key key;
    tn_status st;
    float *rgb = NULL, *tmp = NULL;
    size_t n = 0;
    unsigned f, frames;
    int rc, os_seed = 0;
    /* The options start from the library's defaults. */
    if ((st = tn_render_params_create(&p)) != TN_OK)
        rc = cli_status(st, "render");
    else
        rc = cli_render_parse(argc, argv, &o, NULL, p);
    if (rc == CLI_HELP) {
        if (m->rank == 0)
            help();
        tn_render_params_free(p);
        return CLI_OK;
    }
    if (rc == CLI_OK && strcmp(o.out, "-") == 0)
        rc = cli_usage("render: the ranks write files, not stdout: -o FILE.png");
    /* Nor into a target written in place (a device, a FIFO, /dev/stdout), whose frames would
     * be FILE_0000 beside it (in /dev, say). The trial output is thrown away unwritten. */
    if (rc == CLI_OK && o.frames) {
        tn_output *out = NULL;
        if (cli_output_open(&out, o.out) == TN_OK && !tn_output_temp_path(out))
            rc = cli_usage("render: the ranks write files, not %s: -o FILE.png", o.out);
        cli_output_abort(out);
    }
    if ((rc = mpi_agree(m, rc)) != CLI_OK || (rc = mpi_seed(m, &o.ko, 0, &os_seed)) != CLI_OK) {
        tn_render_params_free(p);
        return rc;
    }
    if ((rc = cli_resolve_key(&o.ko, &key)) == CLI_OK &&
        (rc = cli_render_params(&o, &key, p)) == CLI_OK && !o.threads &&
        (st = tn_render_set_threads(p, m->threads)) != TN_OK)
        rc = cli_status(st, "render parameters");
    if (rc == CLI_OK) {
        n = (size_t)o.w * o.h * 3u;
        rgb = malloc(n * sizeof *rgb);
        tmp = o.format == TN_FORMAT_PNG ? malloc(n * sizeof *tmp) : NULL;
        if (!rgb || (o.format == TN_FORMAT_PNG && !tmp))
            rc = cli_fail("out of memory for a %ux%u image", (unsigned)o.w, (unsigned)o.h);
    }
    if ((rc = mpi_agree(m, rc)) == CLI_OK) {
        mpi_announce(m, &o.ko, os_seed);
        frames = o.frames ? o.frames : 1;
        /* Round robin: neighbouring frames cost alike, so the ranks finish together. */
        for (f = (unsigned)m->rank; f < frames && rc == CLI_OK; f += (unsigned)m->size)
            rc = one_frame(&o, p, &sc, f, rgb, tmp, n);
        rc = mpi_agree(m, rc);
    }
    tn_render_scene_free(sc);
    tn_render_params_free(p);
    free(rgb);
    free(tmp);
    return rc;
}
