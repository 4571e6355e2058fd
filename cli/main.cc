// The single Corridor executable: dispatches to one command per subcommand.
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "cli/commands.h"

int main(int argc, char** argv) {
  const int code = corridor::cli::Main(argc, argv);
  if (code != corridor::cli::kExitOk) {
    // After a failed write (a full disk) HDF5 keeps a file whose close
    // failed, and its exit handler then crashes (SIGSEGV) closing it again.
    // Every file Corridor wrote is closed or removed by now, so a failed
    // command ends without the library exit handlers.
    std::cout.flush();
    std::cerr.flush();
    std::fflush(nullptr);
    std::_Exit(code);
  }
  return code;
}
