// g2dp: grid-guided diffusion motion planning toolkit. `g2dp --help` lists the subcommands.
#include <exception>
#include <iostream>

#include "core/blas_threads.h"
#include "experiments/cli/commands.h"

int main(int argc, char** argv) {
  g2dp::ApplyDefaultBlasThreads();  // one OpenBLAS thread unless OPENBLAS_NUM_THREADS is set
  CLI::App app{"g2dp: guided diffusion motion planning toolkit (github.com/g2dp)"};
  app.require_subcommand(1);
  for (g2dp::CommandAdder add : g2dp::BuiltinCommands()) add(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "g2dp: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
