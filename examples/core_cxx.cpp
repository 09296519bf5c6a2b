// core_cxx.cpp - teanoise_core.h compiled as C++11: its stream words, derived keys and noise
// floats equal the library's (libteanoise, the C core), bit for bit. Build and run:
//
//     c++ -std=c++11 -Wall -Wextra -pedantic -ffp-contract=off core_cxx.cpp
//         $(pkg-config --cflags --libs teanoise) -o core_cxx && ./core_cxx     (one line)
//
// -ffp-contract=off keeps the compiler from fusing a * b + c into one rounding (GCC's default
// outside ISO mode is to fuse where the target has FMA); without it the noise floats may differ.
// Prints one summary line; exit status 0 when everything matched.
#include <teanoise.h>
#include <teanoise_core.h>

#include <cstdio>
#include <cstring>
#include <vector>

namespace {

// fBm as the library computes it (tn_fbm2/3): the fractal block, its norm the octave amplitudes
// summed in float and one division, made on the host.
tn_core_fractal fbm_of(const tn_noise_params &p)
{
    return tn_core_fractal_make(TN_CORE_FRACTAL_FBM, p.octaves, p.lacunarity, p.gain, p.weighted,
                                p.pingpong);
}

tn_core_key core_key(const tn_key &k)
{
    return tn_core_key_make(k.k[0], k.k[1], k.k[2], k.k[3]);
}

bool same(float a, float b)
{
    return std::memcmp(&a, &b, sizeof a) == 0;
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
    const float special[] = {0.0f,  1.0f,    -1.0f,        0.5f,   -2.5e-39f, 1e-38f,
                             1e9f,  -3e10f,  1048575.75f,  5e18f,  inf,       -inf,
                             inf - inf, 2.0f, 3.0f};
    for (std::size_t i = 0; i < sizeof special / sizeof special[0] && i < 3 * n; i++)
        p[i] = special[i];
    return p;
}

} // namespace

int main()
{
    const std::size_t nwords = 100000, npoints = 20000;
    std::vector<float> pts = points(npoints);
    unsigned long words = 0, values = 0, bad = 0;
    for (int set = 0; set < 3; set++) {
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
        const tn_core_key k = core_key(np.key);
        const tn_core_fractal f = fbm_of(np);
        const tn_core_base b = tn_core_base_make(k, np.rounds, np.period);
        tn_stream s;
        s.key = np.key;
        s.rounds = np.rounds;
        s.counter = c0;
        for (std::size_t i = 0; i < nwords; i++) {
            tn_core_pair p = tn_core_block(c0 + i * 7919u, k, np.rounds);
            tn_core_key g = tn_core_generate_key(k, static_cast<tn_u32>(i), np.rounds);
            tn_key want = tn_generate_key(np.key, static_cast<uint32_t>(i), np.rounds);
            tn_u64 w = 2 * static_cast<tn_u64>(i) * 7919u;
            bad += p.x != tn_stream_word(&s, w) || p.y != tn_stream_word(&s, w + 1);
            bad += g.k0 != want.k[0] || g.k1 != want.k[1] || g.k2 != want.k[2] ||
                   g.k3 != want.k[3];
            words += 6;
        }
        for (std::size_t i = 0; i < npoints; i++) {
            const float x = pts[3 * i], y = pts[3 * i + 1], z = pts[3 * i + 2];
            const float got[6] = {tn_core_white2(x, y, k, np.rounds, np.period),
                                  tn_core_white3(x, y, z, k, np.rounds, np.period),
                                  tn_core_gradient2(x, y, k, np.rounds, np.period),
                                  tn_core_gradient3(x, y, z, k, np.rounds, np.period),
                                  tn_core_fractal_eval(TN_CORE_KIND_GRADIENT, 2u, x, y, z,
                                                       0.0f, b, f),
                                  tn_core_fractal_eval(TN_CORE_KIND_GRADIENT, 3u, x, y, z,
                                                       0.0f, b, f)};
            const float want[6] = {tn_white2(&np, x, y),    tn_white3(&np, x, y, z),
                                   tn_gradient2(&np, x, y), tn_gradient3(&np, x, y, z),
                                   tn_fbm2(&np, x, y),      tn_fbm3(&np, x, y, z)};
            for (int v = 0; v < 6; v++) {
                if (!same(got[v], want[v])) {
                    if (bad < 10)
                        std::printf("core_cxx: set %d point %zu (%g, %g, %g) value %d: %a, "
                                    "library %a\n",
                                    set, i, static_cast<double>(x), static_cast<double>(y),
                                    static_cast<double>(z), v, static_cast<double>(got[v]),
                                    static_cast<double>(want[v]));
                    bad++;
                }
                values++;
            }
        }
    }
    std::printf("core_cxx: teanoise_core.h as C++%ld: %lu words and keys, %lu noise values: %s\n",
                static_cast<long>(__cplusplus / 100 % 100), words, values,
                bad ? "DIFFERENT from the library" : "equal to the library");
    return bad ? 1 : 0;
}
