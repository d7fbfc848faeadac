// granpack: one program, one subcommand per job (docs/cli.md "Common to every command").
// Exit codes: 0 success, 2 bad usage or input, 1 physics failure.
#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "cli/commands.h"
#include "cli/parse_errors.h"
#include "cli/signals.h"
#include "core/error.h"
#include "workflow/thread_options.h"

std::optional<std::string>& granpack::cli::global_threads() {
  static std::optional<std::string> threads;
  return threads;
}

int main(int argc, char** argv) {
  granpack::cli::stop_with_parent();
  CLI::App app{"granpack: jammed packings of Hertz-Mindlin spheres, their elastic moduli and the theories of "
               "Makse, Gland, Johnson & Schwartz, PRE 70, 061302 (2004)",
               "granpack"};
  app.set_version_flag("--version", std::string("granpack ") + GRANPACK_VERSION);
  app.require_subcommand(1);
  app.fallthrough();  // --threads may follow the subcommand
  granpack::apply_thread_policy(granpack::default_thread_policy());
  app.add_option_function<std::string>(
         "--threads",
         [](const std::string& text) {
           granpack::apply_thread_policy(granpack::parse_thread_policy(text, "--threads"));
           granpack::cli::global_threads() = text;
         },
         "threads of the step loops: auto (default: up to the cores, the count measured fastest, "
         "docs/performance.md \"Threads under load\") or a fixed count")
      ->type_name("auto|N");
  granpack::cli::add_prepare_command(app);
  granpack::cli::add_forces_command(app);
  granpack::cli::add_convert_command(app);
  granpack::cli::add_bench_command(app);
  granpack::cli::add_theory_command(app);
  granpack::cli::add_moduli_command(app);
  granpack::cli::add_sound_command(app);
  granpack::cli::add_modes_command(app);
  granpack::cli::add_sweep_command(app);
  granpack::cli::add_reproduce_command(app);
  granpack::cli::add_analyze_command(app);
  app.failure_message(granpack::cli::parse_error_message);
  if (const auto unknown = granpack::cli::unknown_command(app, argc, argv)) {
    fmt::print(stderr, "{}\n", *unknown);
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const granpack::InputError& e) {
    fmt::print(stderr, "granpack: error: {}\n", e.what());
    return 2;
  } catch (const granpack::PhysicsError& e) {
    fmt::print(stderr, "granpack: physics failure: {}\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "granpack: internal error: {}\n", e.what());
    return 3;
  }
  return 0;
}
