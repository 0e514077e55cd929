// The `gait` command-line program.
#include <CLI/CLI.hpp>

#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"gait: one walk cycle, steered anywhere with its feet planted"};
  app.require_subcommand(1);
  auto* demo = app.add_subcommand("demo", "analyze the built-in walker");
  demo->callback([] { std::cout << "demo\n"; });
  CLI11_PARSE(app, argc, argv);
  return 0;
}
