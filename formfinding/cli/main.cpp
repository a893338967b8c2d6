// formfind: the command line of the form-finding library. Subcommands live in *_command.cpp.
#include <algorithm>
#include <iostream>
#include <memory>

#include "formfinding/cli/command_registry.h"
#include "formfinding/base/error.h"

namespace ff::cli {
std::vector<CommandSpec>& commandRegistry() {
  static std::vector<CommandSpec> registry;
  return registry;
}
}  // namespace ff::cli

int main(int argc, char** argv) {
  using namespace ff::cli;
  CLI::App app{"formfind: self-supporting shells and sphere packings from weighted triangulations"};
  app.require_subcommand(1);
  auto& registry = commandRegistry();
  std::sort(registry.begin(), registry.end(), [](const CommandSpec& a, const CommandSpec& b) { return a.name < b.name; });
  std::vector<std::pair<CLI::App*, CommandRun>> runs;
  for (auto& spec : registry) {
    CLI::App* sub = app.add_subcommand(spec.name, spec.help);
    runs.emplace_back(sub, spec.setup(*sub));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  for (auto& [sub, run] : runs) {
    if (!sub->parsed()) continue;
    try {
      return run();
    } catch (const ff::Error& e) {
      std::cerr << "formfind " << sub->get_name() << ": " << e.what() << "\n";
      return 1;
    } catch (const std::bad_alloc&) {
      std::cerr << "formfind " << sub->get_name() << ": out of memory (try a coarser mesh)\n";
      return 1;
    } catch (const std::exception& e) {
      std::cerr << "formfind " << sub->get_name() << ": " << e.what() << "\n";
      return 1;
    }
  }
  return 1;
}
