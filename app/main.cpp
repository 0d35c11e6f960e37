// SPDX-License-Identifier: MIT
// cmglab — the composition root. Registers the device schemes, adds every sub-command, and maps
// errors to the exit-status contract: 0 success, 1 a check failed or the run aborted, 2 bad usage
// or input (one line on stderr naming the culprit). It links no Qt: `cmglab gui` (and `cmglab`
// alone on a display) execs the sibling executable cmglab-gui (app/gui_launch.h), so a headless
// command never loads the GUI's libraries.

#include <cstdlib>
#include <iostream>
#include <vector>

#include "app/cli/command.h"
#include "app/cli/envelope_command.h"
#include "app/cli/ident_command.h"
#ifdef CMGLAB_HAVE_AMBS
#include "app/cli/ambs_size_command.h"
#endif
#include "app/cli/params_command.h"
#include "app/cli/plan_command.h"
#include "app/cli/run_command.h"
#include "app/cli/runs_command.h"
#include "app/cli/steer_command.h"
#include "app/cli/sweep_command.h"
#include "app/gui/qt_arguments.h"
#include "app/gui_launch.h"
#include "core/common/build_info.h"
#include "core/common/errors.h"
#ifdef CMGLAB_HAVE_DEVICES
#include "app/cli/devices_command.h"
#include "devices/register_devices.h"
#endif

int main(int argc, char** argv) {
  // Qt's standard options (-platform, -style, -reverse, ...) are the GUI's: they are taken out
  // before CLI11 sees them (it would refuse them) and reach cmglab-gui with every other argument
  // (app/gui/qt_arguments.h).
  const cmg::app::SplitArguments split = cmg::app::splitQtArguments(argc, argv);
  std::vector<char*> cliArgv;
  for (const auto& a : split.cli) cliArgv.push_back(const_cast<char*>(a.c_str()));
  const int cliArgc = static_cast<int>(cliArgv.size());
  cliArgv.push_back(nullptr);
#ifdef CMGLAB_HAVE_DEVICES
  cmg::devices::registerWireDevices();
#endif
  CLI::App app{
      "cmglab — control-moment-gyroscope laboratory: run ECP 750, gyrobike and picosat rigs "
      "(simulated twin or real device), live plots and tuning in the GUI, headless runs for CI.",
      "cmglab"};
  app.set_version_flag(
      "--version", [] { return cmg::core::versionText("cmglab"); },
      "Print the version, git describe, build type and resource directory");
  app.require_subcommand(0, 1);
  cmg::app::CommandContext context;
  cmg::app::addRunCommand(app, context);
  cmg::app::addParamsCommand(app, context);
  cmg::app::addRunsCommand(app, context);
  cmg::app::addEnvelopeCommand(app, context);
  cmg::app::addSteerCommand(app, context);
  cmg::app::addIdentCommand(app, context);
  cmg::app::addSweepCommand(app, context);
  cmg::app::addPlanCommand(app, context);
#ifdef CMGLAB_HAVE_DEVICES
  cmg::app::addDevicesCommand(app, context);
#endif
#ifdef CMGLAB_HAVE_AMBS
  cmg::app::addAmbsSizeCommand(app, context);
#endif

  // Parsed here too (help, and bad values refused without starting the GUI); cmglab-gui parses
  // the same command line again.
  cmg::app::GuiArgs guiArgs;
  CLI::App* gui = app.add_subcommand(
      "gui", "Open the GUI (the default when cmglab is started without a sub-command)");
  cmg::app::addGuiOptions(*gui, guiArgs);

  try {
    app.parse(cliArgc, cliArgv.data());
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const cmg::core::InputError& e) {
    std::cerr << "cmglab: " << e.what() << "\n";
    return 2;
  } catch (const cmg::core::ConfigError& e) {
    std::cerr << "cmglab: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "cmglab: error: " << e.what() << "\n";
    return 2;
  }

  if (app.get_subcommands().empty() || gui->parsed()) {
    if (!cmg::app::haveDisplay()) {
      std::cerr << cmg::app::noDisplayMessage();
      return 2;
    }
#ifdef CMGLAB_HAVE_GUI
    cmg::app::execGui(argc, argv);  // returns only when the exec failed (it said why)
    return 2;
#else
    std::cerr << "cmglab: this build has no GUI (configure with -DCMGLAB_BUILD_GUI=ON).\n"
                 "  Headless: cmglab run --rig ecp750 --sequence "
                 "resources/sequences/ecp750/single-loop.json --summary -\n";
    return 2;
#endif
  }
  return context.exitCode;
}
