#pragma once
// Subcommands of `formfind` register themselves: each cli/<name>_command.cpp defines
//   static ff::cli::CommandRegistrar reg("name", "one-line help", setup);
// where setup(CLI::App& sub) declares the options and returns the function run after parsing.
// The run function returns the process exit code; an ff::Error thrown from it is printed as one
// line "formfind <name>: <message>" and exits 1.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace ff::cli {

using CommandRun = std::function<int()>;
using CommandSetup = std::function<CommandRun(CLI::App& sub)>;

struct CommandSpec {
  std::string name;
  std::string help;
  CommandSetup setup;
};

std::vector<CommandSpec>& commandRegistry();

struct CommandRegistrar {
  CommandRegistrar(std::string name, std::string help, CommandSetup setup) {
    commandRegistry().push_back({std::move(name), std::move(help), std::move(setup)});
  }
};

}  // namespace ff::cli
