// trocar: the command-line front end. Subcommands register themselves (command.h).
#include <algorithm>
#include <cstdio>
#include <new>
#include <cstring>
#include <string>
#include <vector>

#include "command.h"

namespace trocar::app {

namespace {
std::vector<Command>& table() {
  static std::vector<Command> t;
  return t;
}
}  // namespace

void register_command(const Command& command) { table().push_back(command); }

const std::vector<Command>& commands() {
  auto& t = table();
  std::sort(t.begin(), t.end(),
            [](const Command& a, const Command& b) { return std::strcmp(a.name, b.name) < 0; });
  return t;
}

}  // namespace trocar::app

namespace {

void print_help() {
  std::printf(
      "trocar %s: scenario-scripted laparoscopic training and assessment\n\n"
      "usage: trocar <command> [options]\n\ncommands:\n",
      TROCAR_VERSION);
  for (const auto& c : trocar::app::commands()) std::printf("  %-10s %s\n", c.name, c.summary);
  std::printf("\n'trocar <command> --help' shows a command's options.\n");
}

}  // namespace

int main(int argc, char** argv) {
  using namespace trocar::app;
  if (argc < 2) {
    print_help();
    return kExitUsage;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    print_help();
    return kExitOk;
  }
  if (name == "--version") {
    std::printf("trocar %s\n", TROCAR_VERSION);
    return kExitOk;
  }
  for (const auto& c : commands()) {
    if (name == c.name) {
      std::vector<std::string> args(argv + 2, argv + argc);
      // `trocar CMD --help` prints the command's usage; flags after other arguments are the
      // command's own business (its Args parser also accepts --help).
      if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
        std::printf("%s\n", c.usage);
        return kExitOk;
      }
      // running out of memory anywhere (a scene too large for this machine) is an error, exit 1,
      // never an abort (docs/security.md)
      try {
        return c.run(args);
      } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "trocar %s: out of memory (a scene or file too large for this machine?)\n",
                     name.c_str());
        return kExitFailure;
      }
    }
  }
  std::fprintf(stderr, "trocar: unknown command '%s'\n(see 'trocar --help' for the list)\n",
               name.c_str());
  return kExitUsage;
}
