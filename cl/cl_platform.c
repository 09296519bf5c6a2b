/* cl_platform.c - the device list and each device's identity (and so its key). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cl_internal.h"

/* NVIDIA's PCI queries (cl_nv_device_attribute_query), absent from the Khronos headers. The
 * slot word holds (device << 3) | function, as clinfo decodes it. */
#define TN_CL_PCI_BUS_ID_NV 0x4008
#define TN_CL_PCI_SLOT_ID_NV 0x4009
#define TN_CL_PCI_DOMAIN_ID_NV 0x400A

tn_status tn__cl_enumerate(tn__cl_ref **refs, unsigned *n, cl_int *err, const char **call)
{
    cl_uint np = 0, p, total = 0;
    cl_platform_id *plats = NULL;
    tn__cl_ref *r = NULL;
    cl_int e;
    tn_status st = TN_OK;

    *refs = NULL;
    *n = 0;
    e = clGetPlatformIDs(0, NULL, &np);
    /* The ICD loader reports "no platform" as an error; for us it is an empty list. */
    if (e == CL_PLATFORM_NOT_FOUND_KHR || (e == CL_SUCCESS && np == 0))
        return TN_OK;
    if (e != CL_SUCCESS) {
        *err = e;
        *call = "clGetPlatformIDs";
        return TN_ERR_OPENCL;
    }
    plats = malloc(np * sizeof *plats);
    if (!plats)
        return TN_ERR_NOMEM;
    e = clGetPlatformIDs(np, plats, NULL);
    if (e != CL_SUCCESS) {
        *err = e;
        *call = "clGetPlatformIDs";
        free(plats);
        return TN_ERR_OPENCL;
    }
    for (p = 0; p < np && st == TN_OK; p++) {
        cl_uint nd = 0, d;
        cl_device_id *ids;
        tn__cl_ref *grown;
        e = clGetDeviceIDs(plats[p], CL_DEVICE_TYPE_ALL, 0, NULL, &nd);
        if (e == CL_DEVICE_NOT_FOUND || (e == CL_SUCCESS && nd == 0))
            continue;
        if (e != CL_SUCCESS) {
            *err = e;
            *call = "clGetDeviceIDs";
            st = TN_ERR_OPENCL;
            break;
        }
        ids = malloc(nd * sizeof *ids);
        grown = realloc(r, (total + nd) * sizeof *r);
        if (!ids || !grown) {
            free(ids);
            if (grown)
                r = grown;
            st = TN_ERR_NOMEM;
            break;
        }
        r = grown;
        e = clGetDeviceIDs(plats[p], CL_DEVICE_TYPE_ALL, nd, ids, NULL);
        if (e != CL_SUCCESS) {
            *err = e;
            *call = "clGetDeviceIDs";
            st = TN_ERR_OPENCL;
            free(ids);
            break;
        }
        for (d = 0; d < nd; d++) {
            r[total + d].platform = plats[p];
            r[total + d].device = ids[d];
            r[total + d].platform_index = p;
        }
        total += nd;
        free(ids);
    }
    free(plats);
    if (st != TN_OK) {
        free(r);
        return st;
    }
    *refs = r;
    *n = total;
    return TN_OK;
}

/* A string property into buf (truncated to fit, trailing blanks removed). */
static cl_int text(const tn__cl_ref *r, int platform, cl_uint param, char *buf, size_t cap)
{
    size_t len = 0, end;
    char *tmp;
    cl_int e = platform ? clGetPlatformInfo(r->platform, (cl_platform_info)param, 0, NULL, &len)
                        : clGetDeviceInfo(r->device, (cl_device_info)param, 0, NULL, &len);
    buf[0] = '\0';
    if (e != CL_SUCCESS)
        return e;
    tmp = malloc(len + 1);
    if (!tmp)
        return CL_OUT_OF_HOST_MEMORY;
    e = platform ? clGetPlatformInfo(r->platform, (cl_platform_info)param, len, tmp, NULL)
                 : clGetDeviceInfo(r->device, (cl_device_info)param, len, tmp, NULL);
    if (e == CL_SUCCESS) {
        tmp[len] = '\0';
        end = strlen(tmp);
        while (end > 0 && (tmp[end - 1] == ' ' || tmp[end - 1] == '\n'))
            end--;
        tmp[end] = '\0';
        snprintf(buf, cap, "%s", tmp);
    }
    free(tmp);
    return e;
}

/* Whether the space-separated extension list names ext exactly. */
static int has_ext(const char *list, const char *ext)
{
    size_t n = strlen(ext);
    const char *p = list;
    while ((p = strstr(p, ext)) != NULL) {
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0'))
            return 1;
        p += n;
    }
    return 0;
}

/* The extension list (heap; "" when the query fails, NULL without memory). */
static char *extensions(const tn__cl_ref *r)
{
    size_t len = 0;
    char *s;
    if (clGetDeviceInfo(r->device, CL_DEVICE_EXTENSIONS, 0, NULL, &len) != CL_SUCCESS)
        len = 0;
    s = malloc(len + 1);
    if (!s)
        return NULL;
    s[0] = '\0';
    if (len > 0 && clGetDeviceInfo(r->device, CL_DEVICE_EXTENSIONS, len, s, NULL) != CL_SUCCESS)
        len = 0;
    s[len] = '\0';
    return s;
}

/* PCI location: the Khronos query, else NVIDIA's. Optional: failures only leave has_pci 0. */
static void pci(const tn__cl_ref *r, const char *ext, tn_cl_device_info *info)
{
    if (has_ext(ext, "cl_khr_pci_bus_info")) {
        cl_device_pci_bus_info_khr b;
        if (clGetDeviceInfo(r->device, CL_DEVICE_PCI_BUS_INFO_KHR, sizeof b, &b, NULL) ==
            CL_SUCCESS) {
            info->has_pci = 1;
            info->pci_domain = b.pci_domain;
            info->pci_bus = b.pci_bus;
            info->pci_device = b.pci_device;
            info->pci_function = b.pci_function;
            return;
        }
    }
    if (has_ext(ext, "cl_nv_device_attribute_query")) {
        cl_uint bus, slot, domain = 0;
        if (clGetDeviceInfo(r->device, TN_CL_PCI_BUS_ID_NV, sizeof bus, &bus, NULL) ==
                CL_SUCCESS &&
            clGetDeviceInfo(r->device, TN_CL_PCI_SLOT_ID_NV, sizeof slot, &slot, NULL) ==
                CL_SUCCESS) {
            /* Older drivers lack the domain query; the domain is then 0. */
            if (clGetDeviceInfo(r->device, TN_CL_PCI_DOMAIN_ID_NV, sizeof domain, &domain,
                                NULL) != CL_SUCCESS)
                domain = 0;
            info->has_pci = 1;
            info->pci_domain = domain;
            info->pci_bus = bus & 0xffu;
            info->pci_device = (slot >> 3) & 0xffu;
            info->pci_function = slot & 7u;
        }
    }
}

static void identity(tn_cl_device_info *info, tn_cl_id_mode mode)
{
    char *s = info->identity;
    size_t cap = sizeof info->identity;
    if (mode == TN_CL_IDS_INDEX) {
        info->id_source = TN_CL_ID_INDEX;
        snprintf(s, cap, "index:%u", info->index);
        info->d0 = info->index;
        return;
    }
    if (info->has_uuid) {
        const uint8_t *u = info->uuid;
        info->id_source = TN_CL_ID_UUID;
        snprintf(s, cap,
                 "uuid:%02x%02x%02x%02x-%02x%02x-%02x%02x-%02x%02x-%02x%02x%02x%02x%02x%02x",
                 u[0], u[1], u[2], u[3], u[4], u[5], u[6], u[7], u[8], u[9], u[10], u[11], u[12],
                 u[13], u[14], u[15]);
    } else if (info->has_pci) {
        info->id_source = TN_CL_ID_PCI;
        snprintf(s, cap, "pci:%04x:%02x:%02x.%x", (unsigned)info->pci_domain,
                 (unsigned)info->pci_bus, (unsigned)info->pci_device,
                 (unsigned)info->pci_function);
    } else {
        /* Identical hardware (PoCL's two "pthread" devices) differs only in the index. */
        info->id_source = TN_CL_ID_NAME;
        snprintf(s, cap, "name:%04x:%s:#%u", (unsigned)info->vendor_id, info->name, info->index);
    }
    info->d0 = tn_device_id(s);
}

tn_status tn__cl_describe(const tn__cl_ref *r, unsigned index, tn_cl_id_mode mode,
                          tn_cl_device_info *info, cl_int *err, const char **call)
{
    cl_device_type type;
    cl_ulong gmem, amax;
    cl_uint vid, cu;
    cl_bool unified;
    cl_int e;
    char *ext;

    memset(info, 0, sizeof *info);
    info->index = index;
    info->platform_index = r->platform_index;
#define TN_CL_Q(what, expr)                                                                   \
    if ((e = (expr)) != CL_SUCCESS) {                                                         \
        *err = e;                                                                             \
        *call = what;                                                                         \
        return tn__cl_fail(NULL, what, e);                                                    \
    }
    TN_CL_Q("clGetPlatformInfo", text(r, 1, CL_PLATFORM_NAME, info->platform, TN_CL_TEXT_MAX));
    TN_CL_Q("clGetDeviceInfo", text(r, 0, CL_DEVICE_NAME, info->name, TN_CL_TEXT_MAX));
    TN_CL_Q("clGetDeviceInfo", text(r, 0, CL_DEVICE_VENDOR, info->vendor, TN_CL_TEXT_MAX));
    TN_CL_Q("clGetDeviceInfo", text(r, 0, CL_DEVICE_VERSION, info->version, TN_CL_TEXT_MAX));
    TN_CL_Q("clGetDeviceInfo", text(r, 0, CL_DRIVER_VERSION, info->driver, TN_CL_TEXT_MAX));
    TN_CL_Q("clGetDeviceInfo", clGetDeviceInfo(r->device, CL_DEVICE_VENDOR_ID, sizeof vid, &vid,
                                               NULL));
    TN_CL_Q("clGetDeviceInfo", clGetDeviceInfo(r->device, CL_DEVICE_TYPE, sizeof type, &type,
                                               NULL));
    TN_CL_Q("clGetDeviceInfo", clGetDeviceInfo(r->device, CL_DEVICE_GLOBAL_MEM_SIZE, sizeof gmem,
                                               &gmem, NULL));
    TN_CL_Q("clGetDeviceInfo", clGetDeviceInfo(r->device, CL_DEVICE_MAX_MEM_ALLOC_SIZE,
                                               sizeof amax, &amax, NULL));
    TN_CL_Q("clGetDeviceInfo", clGetDeviceInfo(r->device, CL_DEVICE_MAX_COMPUTE_UNITS, sizeof cu,
                                               &cu, NULL));
    TN_CL_Q("clGetDeviceInfo", clGetDeviceInfo(r->device, CL_DEVICE_HOST_UNIFIED_MEMORY,
                                               sizeof unified, &unified, NULL));
#undef TN_CL_Q
    info->vendor_id = vid;
    info->is_gpu = (type & CL_DEVICE_TYPE_GPU) != 0;
    info->is_cpu = (type & CL_DEVICE_TYPE_CPU) != 0;
    info->host_unified = unified == CL_TRUE;
    info->global_mem = gmem;
    info->max_alloc = amax;
    info->compute_units = cu;

    ext = extensions(r);
    if (!ext)
        return TN_ERR_NOMEM;
    if (has_ext(ext, "cl_khr_device_uuid") &&
        clGetDeviceInfo(r->device, CL_DEVICE_UUID_KHR, sizeof info->uuid, info->uuid, NULL) ==
            CL_SUCCESS)
        info->has_uuid = 1;
    pci(r, ext, info);
    free(ext);
    identity(info, mode);
    return TN_OK;
}

tn_status tn_cl_list_devices(tn_cl_id_mode mode, tn_cl_device_info *out, unsigned cap,
                             unsigned *count)
{
    tn__cl_ref *refs;
    unsigned n, i;
    cl_int err = CL_SUCCESS;
    const char *call = NULL;
    if (!count || (cap > 0 && !out) || (mode != TN_CL_IDS_AUTO && mode != TN_CL_IDS_INDEX))
        return TN_ERR_INVALID_ARGUMENT;
    TN_TRY(tn__cl_enumerate(&refs, &n, &err, &call));
    for (i = 0; i < n && i < cap; i++) {
        tn_status st = tn__cl_describe(&refs[i], i, mode, &out[i], &err, &call);
        if (st != TN_OK) {
            free(refs);
            return st;
        }
    }
    free(refs);
    *count = n;
    return TN_OK;
}

int tn_cl_available(void)
{
    return 1;
}
