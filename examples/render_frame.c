/* render_frame.c - the fog renderer as a user's program calls it (teanoise_render.h): the
 * default scene and camera at 64x48, written to each FILE given (.raw, .exr: linear floats, what
 * `teagen render --width 64 --height 48 -o FILE` writes; .png: sRGB), with a line of statistics
 * on stdout. Build with pkg-config teanoise_render, or CMake's teanoise::render.
 *   render_frame [FILE...] */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <teanoise_render.h>

#define W 64
#define H 48

static tn_status write_frame(const char *path, const float *rgb, float *tmp, size_t n)
{
    tn_format f = tn_format_from_path(path);
    tn_image img = {W, H, 3, rgb};
    if (f == TN_FORMAT_PNG) { /* PNG holds sRGB: encode a copy */
        memcpy(tmp, rgb, n * sizeof *tmp);
        tn_render_encode_srgb(tmp, n);
        img.data = tmp;
    }
    return tn_write_image(path, f, &img, 8);
}

int main(int argc, char **argv)
{
    tn_render_params *p = NULL;
    tn_render_scene *s = NULL;
    tn_render_stats stats;
    size_t n = (size_t)W * H * 3;
    float *rgb = malloc(n * sizeof *rgb), *tmp = malloc(n * sizeof *tmp);
    tn_status st = rgb && tmp ? tn_render_params_create(&p) : TN_ERR_NOMEM;
    int i;
    if (st == TN_OK)
        st = tn_render_set_size(p, W, H);
    if (st == TN_OK)
        st = tn_render_scene_create(&s, p);
    if (st == TN_OK)
        st = tn_render_frame(s, p, rgb, n, &stats);
    for (i = 1; st == TN_OK && i < argc; i++)
        st = write_frame(argv[i], rgb, tmp, n);
    if (st == TN_OK)
        printf("render_frame: %ux%u, %llu rays, %llu fog steps\n", W, H,
               (unsigned long long)stats.rays, (unsigned long long)stats.fog_steps);
    else /* i > 1: the file argv[i - 1] failed */
        fprintf(stderr, "render_frame: %s%s%s\n", i > 1 ? argv[i - 1] : "", i > 1 ? ": " : "",
                tn_strerror(st));
    tn_render_scene_free(s);
    tn_render_params_free(p);
    free(rgb);
    free(tmp);
    return st != TN_OK;
}
