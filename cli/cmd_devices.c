/* cmd_devices.c - teagen devices: every OpenCL device, its identity and its derived key. */
#include <stdlib.h>

#include "cli.h"

#define MAX_LIST 64

static void help(void)
{
    printf("usage: teagen devices [--seed S] [--index-ids]\n\n"
           "List every OpenCL device (the indices --devices takes), with its identity, its\n"
           "device identifier d0 and the stream key tn_generate_key(fixed key, d0, seed) that\n"
           "teagen raw --per-device uses for it. The identity is the device UUID\n"
           "(cl_khr_device_uuid) where offered, else its PCI address, else vendor id, name and\n"
           "index; d0 is the FNV-1a-32 hash of the identity text (docs/OPENCL.md).\n\n"
           "  --seed S      seed of the keys shown (default 0)\n"
           "  --index-ids   d0 = the device index, as in the paper\n");
}

static const char *source_name(tn_cl_id_source s)
{
    switch (s) {
    case TN_CL_ID_UUID: return "uuid";
    case TN_CL_ID_PCI: return "pci";
    case TN_CL_ID_NAME: return "name";
    case TN_CL_ID_INDEX: return "index";
    }
    return "?";
}

static void show(const tn_cl_device_info *d, uint32_t seed)
{
    tn_key k = tn_device_key(d->d0, seed);
    char hex[33];
    tn_key_format(&k, hex);
    printf("device %u: %s\n", d->index, d->name);
    printf("  platform %u   %s; %s; %s\n", d->platform_index, d->platform, d->version,
           d->driver);
    printf("  type       %s, %u compute units, %.1f GiB (max buffer %.1f GiB)%s\n",
           d->is_gpu ? "GPU" : d->is_cpu ? "CPU" : "other", d->compute_units,
           (double)d->global_mem / 1073741824.0, (double)d->max_alloc / 1073741824.0,
           d->host_unified ? ", host memory" : "");
    if (d->has_uuid) {
        const uint8_t *u = d->uuid;
        printf("  uuid       %02x%02x%02x%02x-%02x%02x-%02x%02x-%02x%02x-%02x%02x%02x%02x%02x%02x\n",
               u[0], u[1], u[2], u[3], u[4], u[5], u[6], u[7], u[8], u[9], u[10], u[11], u[12],
               u[13], u[14], u[15]);
    } else {
        printf("  uuid       -\n");
    }
    if (d->has_pci)
        printf("  pci        %04x:%02x:%02x.%x\n", (unsigned)d->pci_domain, (unsigned)d->pci_bus,
               (unsigned)d->pci_device, (unsigned)d->pci_function);
    else
        printf("  pci        -\n");
    printf("  identity   %s (from %s)\n", d->identity, source_name(d->id_source));
    printf("  d0         0x%08lx\n", (unsigned long)d->d0);
    printf("  key        %s (seed %lu)\n", hex, (unsigned long)seed);
}

int cmd_devices(int argc, char **argv)
{
    enum { O_SEED = 256, O_INDEX };
    static const struct option opts[] = {{"seed", required_argument, 0, O_SEED},
                                          {"index-ids", no_argument, 0, O_INDEX},
                                          {"help", no_argument, 0, 'h'},
                                          {0, 0, 0, 0}};
    tn_cl_device_info *list;
    tn_cl_id_mode mode = TN_CL_IDS_AUTO;
    uint32_t seed = 0;
    unsigned n = 0, i;
    tn_status st;
    int c;
    optind = 1;
    while ((c = cli_getopt(argc, argv, "h", opts)) != -1) {
        switch (c) {
        case O_SEED:
            if (cli_parse_u32(optarg, &seed))
                return cli_usage("--seed: expected an integer 0..4294967295, got '%s'", optarg);
            break;
        case O_INDEX: mode = TN_CL_IDS_INDEX; break;
        case 'h': help(); return CLI_OK;
        default: return CLI_USAGE;
        }
    }
    if (optind < argc)
        return cli_usage("devices: unexpected argument '%s'", argv[optind]);
    list = malloc(MAX_LIST * sizeof *list);
    if (!list)
        return cli_fail("out of memory");
    st = tn_cl_list_devices(mode, list, MAX_LIST, &n);
    if (st == TN_ERR_UNSUPPORTED) {
        free(list);
        return cli_fail("devices: this teagen was built without OpenCL");
    }
    if (st != TN_OK) {
        free(list);
        return cli_status(st, "listing OpenCL devices");
    }
    if (n == 0)
        cli_note("no OpenCL platform or device found");
    for (i = 0; i < n && i < MAX_LIST; i++)
        show(&list[i], seed);
    if (n > MAX_LIST)
        cli_note("%u more devices not shown", n - MAX_LIST);
    free(list);
    return CLI_OK;
}
