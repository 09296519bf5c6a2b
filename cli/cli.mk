# cli/cli.mk - teagen, the command-line tool.
CLI_SRCS += cli/teagen.c cli/cli_util.c cli/cli_out.c cli/backend.c cli/cmd_raw.c cli/cmd_key.c \
            cli/cmd_noise.c cli/cmd_bench.c cli/bench.c cli/bench_cl.c
CLI_SRCS += cli/cmd_sample.c
