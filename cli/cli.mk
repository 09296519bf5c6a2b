# cli/cli.mk - teagen, the command-line tool.
CLI_SRCS += cli/teagen.c cli/cli_util.c cli/cli_out.c cli/backend.c cli/cmd_raw.c cli/cmd_key.c \
            cli/cmd_noise.c cli/cmd_bench.c cli/bench.c cli/bench_cl.c
CLI_SRCS += cli/cmd_sample.c
# The option parsers and helpers teagen-mpi shares (cli/mpi.mk).
CLI_SHARED_SRCS := cli/cli_util.c cli/cli_out.c cli/cli_main.c cli/cli_extra.c cli/cli_npy.c \
                   cli/opt_raw.c cli/opt_noise.c cli/opt_sample.c
CLI_SRCS += $(filter-out cli/cli_util.c cli/cli_out.c,$(CLI_SHARED_SRCS))
