// cuda_core.cu - teanoise_core.h in CUDA kernels: stream words, derived keys and 2D/3D white,
// gradient and fBm noise floats computed on the GPU for many indices and points, copied back
// and compared with the library (libteanoise, the C core) bit for bit. Build (the library's
// static archive is all it links; -ffp-contract=off for the host side of the file):
//
//     nvcc -std=c++11 --fmad=false -Xcompiler -ffp-contract=off
//          -gencode arch=compute_90,code=[sm_90,compute_90] -I include
//          examples/cuda_core.cu lib/libteanoise.a -o cuda_core          (one line)
//
// --fmad=false keeps nvcc from fusing a * b + c into one rounding, which it does by default and
// which changes noise floats; no --use_fast_math. Integer results need neither. sm_90 is the
// H100/H200; the compute_90 PTX also runs on later GPUs. Prints one line per check and a summary;
// exit status 0 when everything matched, 2 when no CUDA device could be used.
#include <teanoise.h>
#include <teanoise_core.h>

#include <cstdio>
#include <cstring>
#include <vector>

#define CUDA_OK(expr)                                                                         \
    do {                                                                                      \
        cudaError_t e_ = (expr);                                                              \
        if (e_ != cudaSuccess) {                                                              \
            std::fprintf(stderr, "cuda_core: %s: %s\n", #expr, cudaGetErrorString(e_));       \
            std::exit(2);                                                                     \
        }                                                                                     \
    } while (0)

// Word pair and derived key of index i: block c0 + i * 7919, tn_core_generate_key(k, i, rounds).
__global__ void words_kernel(tn_u64 c0, tn_core_key k, tn_u32 rounds, tn_u32 n, tn_u32 *out)
{
    tn_u32 i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= n)
        return;
    tn_core_pair p = tn_core_block(c0 + static_cast<tn_u64>(i) * 7919u, k, rounds);
    tn_core_key g = tn_core_generate_key(k, i, rounds);
    tn_u32 *o = out + 6 * static_cast<size_t>(i);
    o[0] = p.x;
    o[1] = p.y;
    o[2] = g.k0;
    o[3] = g.k1;
    o[4] = g.k2;
    o[5] = g.k3;
}

// The six noise values of point i: white, gradient and fBm, each 2D and 3D.
__global__ void noise_kernel(const float *pts, tn_core_key k, tn_u32 rounds, tn_u32 period,
                             tn_core_fractal f, tn_u32 n, float *out)
{
    tn_u32 i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= n)
        return;
    float x = pts[3 * i], y = pts[3 * i + 1], z = pts[3 * i + 2];
    float *o = out + 6 * static_cast<size_t>(i);
    o[0] = tn_core_white2(x, y, k, rounds, period);
    o[1] = tn_core_white3(x, y, z, k, rounds, period);
    o[2] = tn_core_gradient2(x, y, k, rounds, period);
    o[3] = tn_core_gradient3(x, y, z, k, rounds, period);
    const tn_core_base b = tn_core_base_make(k, rounds, period);
    o[4] = tn_core_fractal_eval(TN_CORE_KIND_GRADIENT, 2u, x, y, z, 0.0f, b, f);
    o[5] = tn_core_fractal_eval(TN_CORE_KIND_GRADIENT, 3u, x, y, z, 0.0f, b, f);
}

namespace {

// fBm as the library computes it (tn_fbm2/3): the fractal block with its norm, the octave
// amplitudes summed in float and one division, on the host (GPUs and OpenCL devices may divide
// differently).
tn_core_fractal fbm_of(const tn_noise_params &p)
{
    return tn_core_fractal_make(TN_CORE_FRACTAL_FBM, p.octaves, p.lacunarity, p.gain, p.weighted,
                                p.pingpong);
}

// Points: a spread over [-300, 300), lattice points, tiny and huge values, infinities and NaN.
std::vector<float> points(std::size_t n)
{
    std::vector<float> p(3 * n);
    tn_u32 r = 12345u;
    for (std::size_t i = 0; i < 3 * n; i++) {
        r = r * 1664525u + 1013904223u;
        p[i] = static_cast<float>(r >> 8) * (600.0f / 16777216.0f) - 300.0f;
    }
    const float inf = 1e30f * 1e30f;
    const float special[] = {0.0f, 1.0f,  -1.0f,       0.5f,  -2.5e-39f, 1e-38f,    1e9f,  -3e10f,
                             1048575.75f, 5e18f, inf, -inf, inf - inf, 2.0f, 3.0f};
    for (std::size_t i = 0; i < sizeof special / sizeof special[0]; i++)
        p[i] = special[i];
    return p;
}

} // namespace

int main()
{
    const tn_u32 nwords = 1u << 20, npoints = 1u << 18, block = 256;
    int ndev = 0;
    if (cudaGetDeviceCount(&ndev) != cudaSuccess || ndev == 0) {
        std::fprintf(stderr, "cuda_core: no CUDA device\n");
        return 2;
    }
    cudaDeviceProp prop;
    CUDA_OK(cudaGetDeviceProperties(&prop, 0));
    std::printf("cuda_core: device 0: %s (sm_%d%d)\n", prop.name, prop.major, prop.minor);

    std::vector<float> pts = points(npoints);
    std::vector<tn_u32> words(6 * static_cast<size_t>(nwords));
    std::vector<float> vals(6 * static_cast<size_t>(npoints));
    tn_u32 *d_words = nullptr;
    float *d_pts = nullptr, *d_vals = nullptr;
    CUDA_OK(cudaMalloc(&d_words, words.size() * sizeof(tn_u32)));
    CUDA_OK(cudaMalloc(&d_pts, pts.size() * sizeof(float)));
    CUDA_OK(cudaMalloc(&d_vals, vals.size() * sizeof(float)));
    CUDA_OK(cudaMemcpy(d_pts, pts.data(), pts.size() * sizeof(float), cudaMemcpyHostToDevice));

    unsigned long bad_words = 0, bad_vals = 0, nw = 0, nv = 0;
    for (int set = 0; set < 3; set++) {
        // The defaults; tiling with a derived key and 7 rounds; odd lacunarity at 32 rounds.
        tn_noise_params np;
        tn_noise_params_default(&np);
        tn_u64 c0 = 0;
        if (set == 1) {
            np.key = tn_device_key(7, 8);
            np.rounds = 7;
            np.octaves = 4;
            np.period = 16;
            c0 = 0xFFFFFFFFull - 5000;
        } else if (set == 2) {
            np.rounds = 32;
            np.octaves = 3;
            np.lacunarity = 2.7f;
            np.gain = 0.45f;
            c0 = 0xFFFFFFFFFFFF0000ull;
        }
        const tn_core_key k = tn_core_key_make(np.key.k[0], np.key.k[1], np.key.k[2], np.key.k[3]);
        const tn_core_fractal f = fbm_of(np);
        words_kernel<<<(nwords + block - 1) / block, block>>>(c0, k, np.rounds, nwords, d_words);
        CUDA_OK(cudaGetLastError());
        noise_kernel<<<(npoints + block - 1) / block, block>>>(d_pts, k, np.rounds, np.period, f,
                                                              npoints, d_vals);
        CUDA_OK(cudaGetLastError());
        CUDA_OK(cudaMemcpy(words.data(), d_words, words.size() * sizeof(tn_u32),
                           cudaMemcpyDeviceToHost));
        CUDA_OK(cudaMemcpy(vals.data(), d_vals, vals.size() * sizeof(float),
                           cudaMemcpyDeviceToHost));

        tn_stream s;
        s.key = np.key;
        s.rounds = np.rounds;
        s.counter = c0;
        unsigned long bw = 0, bv = 0;
        for (tn_u32 i = 0; i < nwords; i++) {
            const tn_u32 *o = &words[6 * static_cast<size_t>(i)];
            tn_u64 w = 2 * static_cast<tn_u64>(i) * 7919u;
            tn_key g = tn_generate_key(np.key, i, np.rounds);
            bw += o[0] != tn_stream_word(&s, w) || o[1] != tn_stream_word(&s, w + 1) ||
                  std::memcmp(o + 2, g.k, sizeof g.k) != 0;
        }
        for (tn_u32 i = 0; i < npoints; i++) {
            const float x = pts[3 * i], y = pts[3 * i + 1], z = pts[3 * i + 2];
            const float want[6] = {tn_white2(&np, x, y),    tn_white3(&np, x, y, z),
                                   tn_gradient2(&np, x, y), tn_gradient3(&np, x, y, z),
                                   tn_fbm2(&np, x, y),      tn_fbm3(&np, x, y, z)};
            for (int v = 0; v < 6; v++)
                if (std::memcmp(&vals[6 * static_cast<size_t>(i) + v], &want[v], 4) != 0) {
                    if (bad_vals + bv < 10)
                        std::printf("cuda_core: set %d point %u (%g, %g, %g) value %d: GPU %a, "
                                    "library %a\n",
                                    set, i, static_cast<double>(x), static_cast<double>(y),
                                    static_cast<double>(z), v,
                                    static_cast<double>(vals[6 * static_cast<size_t>(i) + v]),
                                    static_cast<double>(want[v]));
                    bv++;
                }
        }
        std::printf("cuda_core: set %d (rounds %u, octaves %u, period %u): %u word pairs and keys "
                    "%s, %u points x 6 noise values %s\n",
                    set, np.rounds, np.octaves, np.period, nwords, bw ? "DIFFER" : "equal",
                    npoints, bv ? "DIFFER" : "equal");
        bad_words += bw;
        bad_vals += bv;
        nw += nwords;
        nv += 6ul * npoints;
    }
    CUDA_OK(cudaFree(d_words));
    CUDA_OK(cudaFree(d_pts));
    CUDA_OK(cudaFree(d_vals));
    std::printf("cuda_core: %s: %lu of %lu word pairs and keys, %lu of %lu noise floats equal to "
                "the library's\n",
                bad_words || bad_vals ? "FAIL" : "PASS", nw - bad_words, nw, nv - bad_vals, nv);
    return bad_words || bad_vals ? 1 : 0;
}
