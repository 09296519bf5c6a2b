/* status.c - version and error messages. */
#include "internal.h"

#define TN_STR2(x) #x
#define TN_STR(x) TN_STR2(x)

unsigned tn_version_number(void)
{
    return TN_VERSION_NUMBER;
}

const char *tn_version_string(void)
{
    return TN_STR(TN_VERSION_MAJOR) "." TN_STR(TN_VERSION_MINOR) "." TN_STR(TN_VERSION_PATCH);
}

const char *tn_strerror(tn_status status)
{
    switch (status) {
    case TN_OK: return "success";
    case TN_ERR_INVALID_ARGUMENT: return "invalid argument";
    case TN_ERR_ROUNDS: return "rounds must be between 1 and 64";
    case TN_ERR_OVERFLOW: return "size too large";
    case TN_ERR_NOMEM: return "out of memory";
    case TN_ERR_IO: return "input/output error";
    case TN_ERR_FORMAT: return "unknown or unsupported file format";
    case TN_ERR_THREAD: return "could not start a thread";
    case TN_ERR_UNSUPPORTED: return "not supported by this build or for these parameters";
    case TN_ERR_OPENCL: return "OpenCL call failed";
    case TN_ERR_CL_BUILD: return "OpenCL program build failed";
    case TN_ERR_NO_DEVICE: return "no OpenCL device found";
    case TN_ERR_EMBREE: return "Embree call failed";
    case TN_ERR_LIBPNG: return "libpng error";
    case TN_ERR_OPENEXR: return "OpenEXR error";
    case TN_ERR_DISK_FULL: return "no space left on device";
    case TN_ERR_NOT_FOUND: return "no such file or directory";
    case TN_ERR_PERMISSION: return "permission denied";
    case TN_ERR_IS_DIRECTORY: return "is a directory";
    case TN_ERR_NOT_DIRECTORY: return "not a directory";
    case TN_ERR_READ_ONLY: return "read-only file system";
    case TN_ERR_NAME_TOO_LONG: return "file name too long";
    case TN_ERR_NO_READER: return "no reader on the pipe or FIFO";
    case TN_ERR_BAD_DESCRIPTOR: return "bad file descriptor (not open for writing)";
    case TN_ERR_SYMLINK_LOOP: return "too many levels of symbolic links";
    case TN_ERR_FILE_TOO_LARGE: return "file too large";
    }
    return "unknown status";
}
