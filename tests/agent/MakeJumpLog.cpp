// make_jump_log OUT [--no-jumps]: the test fixture behind the fit-jumps CLI tests (JumpLogSim.h).
#include <cstdio>
#include <cstring>
#include <string>

#include "JumpLogSim.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: make_jump_log OUT [--no-jumps]\n");
    return 2;
  }
  saccade::tests::JumpLogSimOptions o;
  if (argc > 2 && std::strcmp(argv[2], "--no-jumps") == 0) o.jumpsPerArena = 0, o.arenas = 1;
  std::string err;
  const int n = saccade::tests::writeJumpLog(argv[1], o, &err);
  if (n < 0) {
    std::fprintf(stderr, "make_jump_log: %s\n", err.c_str());
    return 2;
  }
  std::printf("wrote %s with %d presses\n", argv[1], n);
  return 0;
}
