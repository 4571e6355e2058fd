// The single Corridor executable: dispatches to one command per subcommand.
#include <cstdio>
#include <cstdlib>
#include <iostream>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "cli/commands.h"

int main(int argc, char** argv) {
#if defined(__GLIBC__)
  // Every guidance cycle builds a solver whose workspaces are a few MB.
  // glibc serves blocks that large with mmap and returns them with munmap,
  // so each cycle page-faulted its memory in afresh (a tenth of a campaign's
  // time, docs/performance.md, part 6). Keeping them in the heap reuses the
  // pages; a campaign's heap stays near its peak instead of shrinking.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
#endif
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
