/* private_names.h - forced into every object of the render library (-include, lib/fog/fog.mk).
 *
 * The render library uses libteanoise through its public API alone. The few private helpers it
 * shares with the core (lib/threads.c: the thread pool; lib/progress.c: serialised progress) are
 * compiled into it a second time from the same sources under the names below, so that it never
 * needs a symbol the core does not export, and the two copies never meet (the static archives
 * link together, the shared libraries hide them: -fvisibility=hidden and the version script's
 * local: tn__*). tn_default_threads is renamed with them because threads.c defines it; its copy
 * counts the same cores. The header-only helpers of lib/internal.h (TN_TRY, tn__ckey,
 * tn__rounds_ok) and the kernels' lib/kern/simd.h and lib/isa.h (types, inline functions) are
 * compiled in as they are. */
#ifndef TN_FOG_PRIVATE_NAMES_H
#define TN_FOG_PRIVATE_NAMES_H

#define tn__parallel tn__render_parallel
#define tn__prog_init tn__render_prog_init
#define tn__prog_add tn__render_prog_add
#define tn__prog_end tn__render_prog_end
#define tn_default_threads tn__render_default_threads

#endif
