/* cli_npy.c - the byte order of the .npy and .raw files teagen writes value by value (sample,
 * and teagen-mpi's noise and sample, whose ranks write their parts after tn_npy_header()). */
#include <string.h>

#include "cli_opts.h"

/* Values are written little-endian: swap them on a big-endian host. */
void cli_to_le(void *buf, size_t n, size_t size)
{
    const uint32_t one = 1;
    unsigned char b, *p = buf;
    size_t i, k;
    memcpy(&b, &one, 1);
    if (b == 1)
        return;
    for (i = 0; i < n; i++, p += size)
        for (k = 0; k < size / 2; k++) {
            unsigned char t = p[k];
            p[k] = p[size - 1 - k];
            p[size - 1 - k] = t;
        }
}
