// The single Corridor executable: dispatches to one command per subcommand.
#include <cstdio>

#include "cli/commands.h"

int main(int argc, char** argv) { return corridor::cli::Main(argc, argv); }
