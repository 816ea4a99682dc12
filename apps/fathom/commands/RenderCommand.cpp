// Placeholder until the render command lands: it says so plainly and exits 2.
#include <iostream>

#include "commands/Commands.h"

namespace fathom::app {

void addRenderCommand(CLI::App& app, Action& action) {
  CLI::App* command = app.add_subcommand("render", "(not built yet)");
  command->allow_extras();
  command->callback([&action] {
    action = [] {
      std::cerr << "fathom: 'render' is not implemented yet\n";
      return 2;
    };
  });
}

}  // namespace fathom::app
