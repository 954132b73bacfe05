// egompc: nonlinear MPC solved by EGO (Kriging + expected improvement), and views of how it
// works. This file only dispatches commands and turns errors into one line and an exit code:
// 2 for bad input (a bad flag, scene or folder), 1 for an internal failure.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "app/cli.hpp"
#include "app/commands.hpp"
#include "app/interrupt.hpp"
#include "engine/gp/kernels.hpp"
#include "engine/io/error.hpp"
#include "engine/mpc/trace.hpp"

namespace {

const char* kHelp =
    "usage: egompc COMMAND [ARGS] [flags]\n\n"
    "Nonlinear model predictive control solved, at every step, by Kriging-based global\n"
    "optimization (EGO): a Latin-hypercube design, a Gaussian-process model of the cost, then\n"
    "points chosen by maximizing expected improvement, on a fixed budget.\n\n"
    "commands:\n"
    "  run       simulate a scene's closed loop: 'egompc run scenes/fig8.json'\n"
    "  render    draw a saved trace: 'egompc render out/fig8/trace.jsonl --all --video fig8.mp4'\n"
    "  figures   the paper's Figures 2 to 8 and Table 1: 'egompc figures --out out/figures'\n"
    "  gui       the interactive window: 'egompc gui scenes/fig8.json'\n"
    "  sweep     an experiment's runs to tables and figures: 'egompc sweep sweeps/horizon.json'\n"
    "  bench     benchmarks: 'egompc bench ego' (also table1, quality, render)\n"
    "  options   every solver option of a scene, its defaults, range and meaning\n"
    "  tune      every solver's options tuned on tuning seeds, for 'bench quality --tuned'\n\n"
    "Run 'egompc COMMAND --help' for a command's flags; 'egompc --version' for the version.\n";

// A message as one printable line: control characters of the input (a key holding a newline or
// an ESC) shown escaped, never sent to the terminal, and at most kMaxMessage bytes.
std::string printable(const std::string& m) {
  constexpr std::size_t kMaxMessage = 600;
  std::string out;
  for (unsigned char c : m) {
    if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (c < 0x20 || c == 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", c);
      out += b;
    } else out += static_cast<char>(c);
    if (out.size() > kMaxMessage) return out.substr(0, kMaxMessage) + "... (message cut)";
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace egompc;
  // A helper that exits early (ffmpeg) is an error message, not a SIGPIPE that kills us silently.
  std::signal(SIGPIPE, SIG_IGN);
  // Ctrl-C and SIGTERM remove the unfinished temporary files and exit 130 / 143 (app/interrupt.hpp).
  app::install_interrupt_handling();
  try {
    if (argc < 2) {
      std::fputs(kHelp, stderr);
      return 2;
    }
    const std::string cmd = argv[1];
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
      std::fputs(kHelp, stdout);
      return 0;
    }
    if (const char* forced = std::getenv("EGOMPC_KERNELS"); forced && !engine::kernels::by_name(forced))
      throw engine::InputError("EGOMPC_KERNELS", "expected baseline, x86-64-v3 or x86-64-v4 (one this CPU runs), got \"" +
                                                     std::string(forced) + "\"");
    if (cmd == "--version") {
      std::printf("%s, Kriging kernels %s\n", engine::version_string().c_str(), engine::kernels::active().name);
      return 0;
    }
    if (cmd == "run") return app::run_command(argc, argv, 2);
    if (cmd == "render") return app::render_command(argc, argv, 2);
    if (cmd == "figures") return app::figures_command(argc, argv, 2);
    if (cmd == "gui") return app::gui_command(argc, argv, 2);
    if (cmd == "bench") return app::bench_command(argc, argv, 2);
    if (cmd == "sweep") return app::sweep_command(argc, argv, 2);
    if (cmd == "options") return app::options_command(argc, argv, 2);
    if (cmd == "tune") return app::tune_command(argc, argv, 2);
    throw app::UsageError("", "unknown command '" + cmd + "'; see 'egompc --help'");
  } catch (const engine::InputError& e) {
    std::fprintf(stderr, "egompc: error: %s\n", printable(e.what()).c_str());
    return 2;
  } catch (const engine::NumericalError& e) {
    std::fprintf(stderr, "egompc: numerical failure (of ours, not of the input): %s\n", printable(e.what()).c_str());
    return 1;
  } catch (const engine::SystemError& e) {
    std::fprintf(stderr, "egompc: failed: %s\n", printable(e.what()).c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "egompc: internal error: %s\n", printable(e.what()).c_str());
    return 1;
  }
}
