/* cl_buffer.c - teanoise_cl.h on your own OpenCL context: a stream and a noise image written
 * straight into your buffers, then read back once here only to compare them with the C core.
 * Build: cc -std=c99 cl_buffer.c $(pkg-config --cflags --libs teanoise) -lOpenCL -o cl_buffer
 * Runs on the first OpenCL device; prints what it checked. Exit status 0 when the device's
 * bytes and floats equal the C core's, or when there is no OpenCL device (nothing to check). */
#define CL_TARGET_OPENCL_VERSION 120
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <teanoise_cl.h>

#define NBYTES 1000003
#define W 300
#define H 200

static int check(const char *what, tn_status st, const tn_cl_program *tp)
{
    const char *call = "";
    int code;
    if (st == TN_OK)
        return 0;
    code = tn_cl_program_last_error(tp, &call);
    fprintf(stderr, "cl_buffer: %s: %s %s %s\n%s", what, tn_strerror(st), call,
            code ? tn_cl_error_name(code) : "", tn_cl_program_build_log(tp));
    return 1;
}

int main(void)
{
    cl_platform_id platform;
    cl_device_id device;
    cl_context context;
    cl_command_queue queue;
    cl_mem bytes, image;
    cl_event done[2];
    cl_uint np = 0;
    cl_int e;
    tn_cl_program *tp = NULL;
    tn_stream s = {tn_device_key(1, 2010), 8, 0};
    tn_noise_params p;
    tn_grid g = tn_grid_make(W, H, 1.0f / 16);
    unsigned char *got = malloc(NBYTES), *want = malloc(NBYTES);
    float *img = malloc(W * H * sizeof *img), *ref = malloc(W * H * sizeof *ref);
    int bad = 0;

    if (!got || !want || !img || !ref)
        return 1;
    if (clGetPlatformIDs(1, &platform, &np) != CL_SUCCESS || np == 0 ||
        clGetDeviceIDs(platform, CL_DEVICE_TYPE_ALL, 1, &device, NULL) != CL_SUCCESS) {
        printf("cl_buffer: no OpenCL device, nothing checked\n");
        return 0;
    }
    context = clCreateContext(NULL, 1, &device, NULL, NULL, &e);
    queue = e == CL_SUCCESS ? clCreateCommandQueue(context, device, 0, &e) : NULL;
    bytes = e == CL_SUCCESS ? clCreateBuffer(context, CL_MEM_READ_WRITE, NBYTES, NULL, &e) : NULL;
    image = e == CL_SUCCESS ? clCreateBuffer(context, CL_MEM_READ_WRITE, W * H * 4, NULL, &e)
                            : NULL;
    if (e != CL_SUCCESS) {
        fprintf(stderr, "cl_buffer: OpenCL set-up: %s\n", tn_cl_error_name(e));
        return 1;
    }

    /* Build teanoise's kernels once for this context and device, then enqueue on your queue:
     * stream bytes 5 .. 5 + NBYTES into `bytes` from its byte 5 on, and fBm into `image`. */
    tn_noise_params_default(&p);
    if (check("tn_cl_program_create", tn_cl_program_create(&tp, context, device, NULL), tp) ||
        check("tn_cl_enqueue_stream",
              tn_cl_enqueue_stream(tp, queue, bytes, 5, &s, 5, NBYTES - 5, 0, NULL, &done[0]),
              tp) ||
        check("tn_cl_enqueue_noise",
              tn_cl_enqueue_noise(tp, queue, image, 0, &p, TN_NOISE_FBM, &g, 0, NULL, &done[1]),
              tp)) {
        tn_cl_program_free(tp);
        return 1;
    }
    /* Your kernels would wait for done[] here; this example reads the results back. */
    if (clEnqueueReadBuffer(queue, bytes, CL_TRUE, 5, NBYTES - 5, got, 1, &done[0], NULL) !=
            CL_SUCCESS ||
        clEnqueueReadBuffer(queue, image, CL_TRUE, 0, W * H * 4, img, 1, &done[1], NULL) !=
            CL_SUCCESS) {
        fprintf(stderr, "cl_buffer: reading back failed\n");
        return 1;
    }
    if (tn_fill_bytes(&s, 5, want, NBYTES - 5, 0) != TN_OK ||
        tn_noise_fill(&p, TN_NOISE_FBM, &g, ref, 0) != TN_OK)
        return 1;
    bad = memcmp(got, want, NBYTES - 5) != 0 || memcmp(img, ref, W * H * sizeof *img) != 0;
    printf("cl_buffer: %d stream bytes and a %dx%d fBm image on the device: %s\n", NBYTES - 5, W,
           H, bad ? "DIFFERENT from the C core" : "equal to the C core");
    clReleaseEvent(done[0]);
    clReleaseEvent(done[1]);
    tn_cl_program_free(tp);
    clReleaseMemObject(bytes);
    clReleaseMemObject(image);
    clReleaseCommandQueue(queue);
    clReleaseContext(context);
    free(got);
    free(want);
    free(img);
    free(ref);
    return bad;
}
