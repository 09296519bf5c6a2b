/* io_none.c - image encoders for a build without libpng (TN_NONE_PNG) or OpenEXR (TN_NONE_EXR):
 * writing that format says TN_ERR_UNSUPPORTED, the other formats work as usual. */
#include "io_internal.h"

#if defined(TN_NONE_PNG)
tn_status tn__write_png(tn__out *o, const tn_image *img, unsigned bits)
{
    (void)o;
    (void)img;
    (void)bits;
    return TN_ERR_UNSUPPORTED;
}
#elif defined(TN_NONE_EXR)
tn_status tn__write_exr(tn__out *o, const tn_image *img)
{
    (void)o;
    (void)img;
    return TN_ERR_UNSUPPORTED;
}
#else
typedef int tn__io_none_empty; /* ISO C wants something in every translation unit */
#endif
