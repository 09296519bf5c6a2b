/* cli_npy.c - NPY v1.0 headers for the files teagen writes value by value (sample, and
 * teagen-mpi's noise and sample, whose ranks write their parts after the header). */
#include <stdio.h>
#include <string.h>

#include "cli_opts.h"

size_t cli_npy_header(unsigned char head[128], const char *descr, const uint64_t *shape,
                      unsigned ndims)
{
    char dict[112];
    int len = ndims == 2 ? snprintf(dict, sizeof dict,
                                    "{'descr': '%s', 'fortran_order': False, 'shape': (%llu, "
                                    "%llu), }",
                                    descr, (unsigned long long)shape[0],
                                    (unsigned long long)shape[1])
                         : snprintf(dict, sizeof dict,
                                    "{'descr': '%s', 'fortran_order': False, 'shape': (%llu,), }",
                                    descr, (unsigned long long)shape[0]);
    size_t total = 10 + (size_t)len + 1, hlen;
    total += (64 - total % 64) % 64;
    hlen = total - 10;
    memcpy(head, "\x93NUMPY\x01\x00", 8);
    head[8] = (unsigned char)(hlen & 0xFF);
    head[9] = (unsigned char)(hlen >> 8);
    memcpy(head + 10, dict, (size_t)len);
    memset(head + 10 + len, ' ', total - 11 - (size_t)len);
    head[total - 1] = '\n';
    return total;
}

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
