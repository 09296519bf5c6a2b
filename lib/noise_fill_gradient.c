/* noise_fill_gradient.c - the batch fill's octave kernel of gradient noise (noise_fill.h). */
#include "noise_fill.h"

int tn__octave_gradient(const tn__tile *t, tn_core_base b, float freq, float amp, int mode)
{
    (void)t;
    (void)b;
    (void)freq;
    (void)amp;
    (void)mode;
    return 0;
}
