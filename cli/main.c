/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond: the command-line front end.  Subcommands live in a table so that
 * adding one is one file and one line here. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

typedef struct cli_command {
  const char *name;
  const char *summary;
  cli_command_fn run;
} cli_command;

static const cli_command commands[] = {
  {"interp", "interpolate scattered data x y f at query points x y", cli_cmd_interp},
  {"shape", "choose the kernel shape parameter c (rippa, franke, hardy)", cli_cmd_shape},
  {"demo", "a built-in accuracy table (no files needed)", cli_cmd_demo},
  {"compare", "every scheme on one data set: a table of errors and times", cli_cmd_compare},
  {"leaf", "a leaf scan to a measured, pictured C1 surface", cli_cmd_leaf},
  {"synth-leaf", "a synthetic leaf scan with a known true surface", cli_cmd_synth_leaf},
  {"droplet", "droplet paths down a fitted leaf surface", cli_cmd_droplet},
  {"pde", "a Poisson problem on scattered nodes (Kansa, RBF-FD), measured", cli_cmd_pde},
};

enum { NCOMMANDS = (int)(sizeof commands / sizeof commands[0]) };

static const cli_command *find_command(const char *name)
{
  for (int i = 0; i < NCOMMANDS; i++)
    if (strcmp(commands[i].name, name) == 0) return &commands[i];
  return NULL;
}

static void usage(FILE *f)
{
  fprintf(f, "usage: frond SUBCOMMAND [options] ARGS...\n"
             "       frond help SUBCOMMAND | frond --help | frond --version\n"
             "\n"
             "Scattered-data interpolation in the plane, and PDEs on scattered nodes.\n"
             "\n"
             "subcommands:\n");
  for (int i = 0; i < NCOMMANDS; i++)
    fprintf(f, "  %-10s %s\n", commands[i].name, commands[i].summary);
  fprintf(f, "\n"
             "Every subcommand takes --help.  Exit status: 0 success, 1 bad input or a failure\n"
             "at run time, 2 a wrong command line.  Errors are one line on stderr.\n");
}

/* "frond help SUB" is "frond SUB --help", so that each subcommand keeps its
 * help text in one place. */
static int run_help(const char *name)
{
  const cli_command *c = find_command(name);
  if (!c) return cli_usage_error(NULL, "unknown subcommand '%s'", name);
  char *argv[] = {(char *)c->name, (char *)"--help", NULL};
  return c->run(2, argv);
}

static int dispatch(int argc, char **argv)
{
  if (argc < 2) {
    usage(stderr);
    return CLI_EXIT_USAGE;
  }
  const char *first = argv[1];
  if (strcmp(first, "--help") == 0 || strcmp(first, "-h") == 0) {
    usage(stdout);
    return CLI_EXIT_OK;
  }
  if (strcmp(first, "--version") == 0) {
    printf("frond %s\n", frond_version());
    return CLI_EXIT_OK;
  }
  if (strcmp(first, "help") == 0) {
    if (argc == 2) {
      usage(stdout);
      return CLI_EXIT_OK;
    }
    if (argc > 3) return cli_usage_error(NULL, "help takes one subcommand name");
    return run_help(argv[2]);
  }
  if (first[0] == '-') return cli_usage_error(NULL, "unknown option '%s'", first);
  const cli_command *c = find_command(first);
  if (!c) return cli_usage_error(NULL, "unknown subcommand '%s'", first);
  return c->run(argc - 1, argv + 1);
}

int main(int argc, char **argv)
{
  cli_buffer_stdout();
  int rc = dispatch(argc, argv);
  /* A full disk or a closed pipe must not pass for success. */
  int out = cli_close_output(NULL, stdout, "standard output");
  return rc != CLI_EXIT_OK ? rc : out;
}
