/* grecosim command-line entry point. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

#define GRECOSIM_VERSION "0.1.0"

static cli_cmd *commands[] = {&cli_cmd_rcs,     &cli_cmd_render, &cli_cmd_targets, &cli_cmd_profile,
                              &cli_cmd_trace,   &cli_cmd_hwbench, &cli_cmd_compare, &cli_cmd_preview,
                              &cli_cmd_info,    &cli_cmd_convert, &cli_cmd_ssi,     &cli_cmd_isar,
                              &cli_cmd_hrrp,    &cli_cmd_optimise};
#define NCMD (sizeof commands / sizeof *commands)

static void usage(FILE *f)
{
    size_t i;
    fprintf(f, "usage: grecosim COMMAND [options]   (grecosim COMMAND --help for its flags)\n\n"
               "Radar cross section by the GRECO method on a model of an early-1990s workstation\n"
               "graphics accelerator.  Units: metres, hertz, degrees on the command line.\n\ncommands:\n");
    for (i = 0; i < NCMD; i++)
        fprintf(f, "  %-10s %s\n", commands[i]->name, commands[i]->brief);
    fprintf(f, "\n  --help     this text\n  --version  print the version\n");
}

const char *cli_version(void) { return GRECOSIM_VERSION; }

static int run_command(int argc, char **argv);

/* Under mpirun (a WITH_MPI build): rcs runs on every rank, split across them; other commands on
 * rank 0 alone.  Ranks other than 0 print nothing; a rank that fails before the sweep reports to
 * rank 0 through gs_ranks_start. */
int main(int argc, char **argv)
{
    int nranks = gs_ranks_init(&argc, &argv), rc;
    cli_set_argv(argc, argv);
    if (nranks > 1 && gs_rank() != 0) {
        cli_quiet_rank = 1;
        if (argc < 2 || strcmp(argv[1], "rcs") != 0) {
            gs_ranks_finish();
            return 0;
        }
    }
    rc = run_command(argc, argv);
    if (nranks > 1 && argc >= 2 && strcmp(argv[1], "rcs") == 0 && !gs_ranks_started()) {
        /* this rank stopped before the sweep: tell the others (rank 0 prints a rank's message) */
        gs_err err = {{0}};
        gs_status st = gs_ranks_start(rc == 0 ? GS_OK : rc == CLI_EXIT_USAGE ? GS_ERR_ARG : GS_ERR_INTERNAL,
                                      gs_rank() == 0 ? "" : cli_last_error, &err);
        (void)st;
    }
    gs_ranks_finish();
    return rc;
}

static int run_command(int argc, char **argv)
{
    size_t i;
    if (argc < 2) {
        usage(stderr);
        return CLI_EXIT_USAGE;
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "help") == 0) {
        usage(stdout);
        return 0;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("grecosim %s\n", GRECOSIM_VERSION);
        return 0;
    }
    for (i = 0; i < NCMD; i++)
        if (strcmp(argv[1], commands[i]->name) == 0) {
            int skip = 2, rc;
            if (commands[i] == &cli_cmd_trace) {
                /* "trace record ...": the one subcommand */
                if (argc > 2 && (strcmp(argv[2], "--help") == 0 || strcmp(argv[2], "-h") == 0)) {
                    cli_help(commands[i]);
                    return 0;
                }
                if (argc < 3 || strcmp(argv[2], "record") != 0)
                    return cli_usage_error("trace: expected 'trace record ...' (see 'grecosim trace --help')");
                skip = 3;
            }
            if (commands[i] == &cli_cmd_info && argc > 2 && argv[2][0] != '-') {
                /* "info FILE ...": the file as --file */
                char *args[64];
                int k, n = 0;
                if (argc > 60)
                    return cli_usage_error("info: too many arguments");
                args[n++] = "--file";
                for (k = 2; k < argc; k++)
                    args[n++] = argv[k];
                rc = cli_parse(commands[i], n, args);
                if (rc == 1)
                    return 0;
                if (rc)
                    return rc;
                return commands[i]->run(commands[i]);
            }
            rc = cli_parse(commands[i], argc - skip, argv + skip);
            if (rc == 1)
                return 0;
            if (rc)
                return rc;
            return commands[i]->run(commands[i]);
        }
    return cli_usage_error("unknown command '%s' (see 'grecosim --help')", argv[1]);
}
