/* variant.c - which vector variant the renderer's kernels run: the one the core library runs
 * (tn_isa_name(), which TEANOISE_ISA and tn_isa_select() set), through its public API, so that
 * one choice covers both libraries. */
#include <string.h>

#include "fog/fog_internal.h"

tn__isa tn__fog_isa(void)
{
    const char *active = tn_isa_name();
    unsigned i;
    for (i = 0; i < TN__ISA_COUNT; i++) {
        const char *v = tn_isa_variant(i);
        if (v && active && strcmp(v, active) == 0)
            return (tn__isa)i;
    }
    return TN__ISA_SCALAR;
}

int tn__fog_isa_runs(tn__isa isa)
{
    const char *name = tn_isa_variant((unsigned)isa);
    return name && tn_isa_available(name) == 1;
}
