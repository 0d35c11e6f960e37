// SPDX-License-Identifier: MIT
// The Python module `cmglab` (docs/python.md): runs, parameters, sweeps and recorded runs as
// numpy arrays, through the code of the CLI — runHeadless (`cmglab run`), SweepPlan/SweepRunner
// (`cmglab sweep`), the run store (`cmglab runs`) — so a notebook gets the numbers the CLI
// writes without parsing CSV. The API and its types are listed in docs/python.md and in each
// function's docstring below.
//
// Arrays: a run's frames are read from its run log once, block by block, into one
// (frames x (tick, t, signals...)) float64 array; every entry of .signals is a column view into it
// (no copy per signal or per sample).
//
// Threads: a run or sweep goes on a worker thread with the GIL released; the calling thread
// waits and checks Python's signals every 100 ms. Ctrl-C sends the run the software STOP (the
// rig ends in its safe state, as SIGINT does to `cmglab run`) or cancels the sweep's remaining
// cases, and KeyboardInterrupt is raised once the worker is done — nothing keeps running behind
// the interpreter's back.
//
// Errors: bad input (InputError: unknown rig or parameter, bad value, unreadable file) raises
// cmglab.InputError, a configuration the rig refuses cmglab.ConfigError, both ValueErrors
// carrying the CLI's one-line message (without its "cmglab: " prefix).

#include <dlfcn.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <stdlib.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <future>
#include <limits>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "core/common/errors.h"
#include "core/common/resource_paths.h"
#include "core/params/parameter_registry.h"
#include "core/recorder/recorder.h"
#include "core/recorder/run_store.h"
#include "core/rigs/rig_catalog.h"
#include "core/session/headless_run.h"
#include "core/sweep/sweep_plan.h"
#include "core/sweep/sweep_results.h"
#include "core/sweep/sweep_runner.h"

namespace py = pybind11;
namespace fs = std::filesystem;
using namespace cmg::core;

namespace {

py::object toPython(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& e : j) l.append(toPython(e));
      return std::move(l);
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = toPython(*it);
      return std::move(d);
    }
    default:
      return py::none();
  }
}

// A Python value as the CLI's text: bools true/false, floats exactly, the rest str().
std::string valueText(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::float_>(v)) return formatExact(v.cast<double>());
  return py::str(v).cast<std::string>();
}

// {name: value} as the CLI's "NAME=VALUE" arguments, in the dict's order.
std::vector<std::string> assignments(const py::dict& d) {
  std::vector<std::string> out;
  for (const auto& [k, v] : d) out.push_back(py::str(k).cast<std::string>() + "=" + valueText(v));
  return out;
}

std::string pathText(const py::handle& p) {
  return py::str(py::module_::import("os").attr("fspath")(p)).cast<std::string>();
}

// Runs `work` on a worker thread with the GIL released. Every 100 ms the calling thread takes
// the GIL and checks Python's signals; a pending KeyboardInterrupt (or a signal handler's
// exception) calls `interrupt` — once per signal — and is raised when `work` has returned.
template <class Work>
auto withoutGil(Work work, const std::function<void()>& interrupt) -> decltype(work()) {
  auto future = std::async(std::launch::async, std::move(work));
  std::optional<py::error_already_set> pending;
  for (;;) {
    std::future_status state;
    {
      py::gil_scoped_release release;
      state = future.wait_for(std::chrono::milliseconds(100));
    }
    if (state == std::future_status::ready) break;
    if (PyErr_CheckSignals() != 0) {
      py::error_already_set e;  // takes the error out of the interpreter until we raise it
      if (!pending) pending.emplace(std::move(e));
      interrupt();
    }
  }
  if (pending) {
    try {
      future.get();
    } catch (...) {
      // The interruption is what the caller asked about; the run's own error is secondary.
    }
    throw std::move(*pending);
  }
  return future.get();
}

// A run's frames as one (frames x width) array, and {name: column view}; `problems` gets one
// line per damaged block (whose frames are left out).
struct Frames {
  py::array_t<double> frames;
  py::dict signals;
  std::vector<std::string> problems;
};

Frames readAll(const RunLog& run) {
  const auto width = static_cast<py::ssize_t>(run.width);
  py::array_t<double> a({static_cast<py::ssize_t>(run.frames), width});
  double* out = a.mutable_data();
  std::uint64_t k = 0;
  FrameReadReport report;
  {
    py::gil_scoped_release release;  // `a` is not visible to Python yet
    report = readFrames(run, [&](const double* f) {
      if (k < run.frames) std::memcpy(out + k * run.width, f, run.width * sizeof(double));
      ++k;
    });
  }
  Frames f;
  if (k < run.frames) {  // damaged blocks skipped: keep the frames read
    py::array_t<double> kept({static_cast<py::ssize_t>(k), width});
    if (k > 0) std::memcpy(kept.mutable_data(), out, k * run.width * sizeof(double));
    a = kept;
  }
  for (const auto& d : report.damaged) f.problems.push_back(d.describe());
  f.frames = a;
  auto column = [&](py::ssize_t c) {
    return py::array(py::dtype::of<double>(), {a.shape(0)}, {a.strides(0)}, a.data() + c, a);
  };
  f.signals["tick"] = column(0);
  f.signals["t"] = column(1);
  for (std::size_t i = 0; i < run.signals.size(); ++i)
    f.signals[py::str(run.signals[i])] = column(static_cast<py::ssize_t>(i + 2));
  return f;
}

struct RunResult {
  std::string status;
  int exitCode = 0;
  py::object checks, summary, signals, frames, runDir;
};

struct Run {
  py::object meta, signals, frames, events, parameters, status, id, dir, problems;
};

RunResult run(const std::string& rig, const py::object& sequence, const py::dict& set,
              const py::dict& initial, const py::object& duration, double rate,
              const py::object& runsDir) {
  RunOptions o;
  o.rig = rig;
  // As `cmglab run --sequence`: a path, or the name of one of the rig's presets.
  if (!sequence.is_none()) o.sequenceFile = resolveSequenceArgument(rig, pathText(sequence));
  o.sets = assignments(set);
  o.initial = assignments(initial);
  if (!duration.is_none()) o.duration_s = duration.cast<double>();
  o.rateHz = rate;
  o.handleStopSignals = false;  // Python owns SIGINT (withoutGil turns it into a STOP)
  // The frames come back through the run log, as `--record` exports them: kept in runs_dir when
  // given, otherwise in a scratch directory removed after reading.
  o.log = true;
  const bool keep = !runsDir.is_none();
  std::string scratch;
  if (keep) {
    o.runsDir = pathText(runsDir);
    if (o.runsDir.empty()) throw InputError("runs_dir '': empty path (give a directory, or None)");
  } else {
    std::string pattern = (fs::temp_directory_path() / "cmglab-py-XXXXXX").string();
    if (!mkdtemp(pattern.data()))
      throw InputError(pattern + ": cannot create a temporary directory (" + std::strerror(errno) +
                       ")");
    scratch = o.runsDir = pattern;
  }
  struct Scratch {
    std::string dir;
    ~Scratch() {
      std::error_code ec;
      if (!dir.empty()) fs::remove_all(dir, ec);
    }
  } cleanup{scratch};

  std::atomic<int> stops{0};
  o.stopRequests = &stops;
  RunOutcome out = withoutGil([&o] { return runHeadless(o); }, [&stops] { stops.fetch_add(1); });
  const RunLog log = openRun(out.summary["run_dir"].get<std::string>());
  Frames f = readAll(log);
  RunResult r;
  r.status = out.summary["status"].get<std::string>();
  r.exitCode = out.exitCode;
  if (!keep) {  // the scratch run is gone when this returns
    out.summary.erase("run_dir");
    out.summary.erase("run_id");
  }
  r.summary = toPython(out.summary);
  r.checks = toPython(out.summary["checks"]);
  r.signals = f.signals;
  r.frames = f.frames;
  r.runDir = keep ? py::object(py::str(log.dir)) : py::object(py::none());
  return r;
}

// What `cmglab params --rig R --json [--set ...]` prints.
py::object params(const std::string& rigName, const py::dict& set) {
  auto rig = makeRig(rigName);
  ParameterRegistry registry = loadRigParameters(rigName);
  for (const auto& a : assignments(set)) {
    const auto [name, value] = splitAssignment(a, "--set");
    registry.setFromText(name, value);
  }
  nlohmann::json out;
  out["rig"] = rigName;
  out["title"] = registry.title();
  out["parameters"] = registry.describeJson();
  nlohmann::json signals = nlohmann::json::array();
  for (const auto& s : rig->signals().specs())
    signals.push_back({{"name", s.name}, {"unit", s.unit}, {"description", s.description}});
  out["signals"] = signals;
  nlohmann::json modes = nlohmann::json::array();
  for (const auto& m : rig->modes())
    modes.push_back({{"name", m.name}, {"description", m.description}, {"setpoints", m.setpoints}});
  out["modes"] = modes;
  return toPython(out);
}

bool isNumber(const std::string& cell, bool integer) {
  if (cell.empty()) return false;
  char* end = nullptr;
  if (integer)
    std::strtoll(cell.c_str(), &end, 10);
  else
    std::strtod(cell.c_str(), &end);
  return *end == '\0';
}

// results.csv's cells as typed columns: pass:* bool; case and a complete seed column int64;
// a column whose every non-empty cell is a number float64 (empty: NaN); the rest str.
py::dict sweepTable(const SweepPlan& plan, const std::vector<SweepRow>& rows) {
  const auto header = sweepHeader(plan);
  const auto n = static_cast<py::ssize_t>(rows.size());
  py::dict table;
  for (std::size_t c = 0; c < header.size(); ++c) {
    const std::string& name = header[c];
    auto all = [&](auto pred) {
      for (const auto& row : rows)
        if (!pred(row.cells[c])) return false;
      return true;
    };
    if (name.rfind("pass:", 0) == 0) {
      py::array_t<bool> a(n);
      for (py::ssize_t i = 0; i < n; ++i) a.mutable_at(i) = rows[i].cells[c] == "true";
      table[py::str(name)] = a;
    } else if ((name == "case" || name == "seed") && n > 0 &&
               all([](const std::string& s) { return isNumber(s, true); })) {
      py::array_t<std::int64_t> a(n);
      for (py::ssize_t i = 0; i < n; ++i)
        a.mutable_at(i) = std::strtoll(rows[i].cells[c].c_str(), nullptr, 10);
      table[py::str(name)] = a;
    } else if (name != "status" && name != "error" &&
               all([](const std::string& s) { return s.empty() || isNumber(s, false); })) {
      py::array_t<double> a(n);
      for (py::ssize_t i = 0; i < n; ++i) {
        const std::string& cell = rows[i].cells[c];
        a.mutable_at(i) = cell.empty() ? std::numeric_limits<double>::quiet_NaN()
                                       : std::strtod(cell.c_str(), nullptr);
      }
      table[py::str(name)] = a;
    } else {
      py::list l;
      for (const auto& row : rows) l.append(py::str(row.cells[c]));
      table[py::str(name)] = py::module_::import("numpy").attr("array")(l, "str");
    }
  }
  return table;
}

py::dict sweep(const std::string& rig, const py::object& sequence, const py::dict& grid,
               const py::dict& random, std::size_t samples, std::size_t seeds, const py::dict& set,
               const py::dict& initial, const py::dict& metrics, const py::object& duration,
               double rate, unsigned jobs) {
  SweepSpec s;
  s.rig = rig;
  // A path (made absolute, as `cmglab sweep` does) or, as for run(), a preset's name.
  if (!sequence.is_none())
    s.sequenceFile = fs::absolute(resolveSequenceArgument(rig, pathText(sequence))).string();
  for (const auto& [k, v] : grid) {
    std::string values;
    if (py::isinstance<py::str>(v)) {
      values = v.cast<std::string>();  // "START:STOP:N" or "a,b,c"
    } else {
      for (const auto& e : v) values += (values.empty() ? "" : ",") + valueText(e);
    }
    s.grid.push_back(py::str(k).cast<std::string>() + "=" + values);
  }
  for (const auto& [k, v] : random)
    s.random.push_back(py::str(k).cast<std::string>() + "=" + py::str(v).cast<std::string>());
  s.samples = samples;
  s.seeds = seeds;
  s.sets = assignments(set);
  s.initial = assignments(initial);
  for (const auto& [k, v] : metrics)
    s.metrics.push_back(py::str(k).cast<std::string>() + "=" + py::str(v).cast<std::string>());
  if (!duration.is_none()) s.duration_s = duration.cast<double>();
  s.rateHz = rate;
  const SweepPlan plan = SweepPlan::build(s);  // every case validated before the first runs
  SweepRunner runner(plan, plan.shard(0, 1),
                     jobs > 0 ? jobs : std::max(1u, std::thread::hardware_concurrency()));
  const SweepRunResult result =
      withoutGil([&runner] { return runner.run(); }, [&runner] { runner.cancel(); });
  return sweepTable(plan, result.rows);
}

std::string runsDirOf(const py::object& runsDir) {
  return runsDir.is_none() ? defaultRunsDir() : pathText(runsDir);
}

Run openRunPy(const py::object& ref, const py::object& runsDir) {
  // As `cmglab runs show REF`: a directory, a run id, a unique prefix of one, or "latest".
  const RunLog log = openRun(resolveRun(runsDirOf(runsDir), pathText(ref)));
  Frames f = readAll(log);
  Run r;
  r.meta = toPython(log.meta);
  r.status = py::str(log.status);
  r.id = py::str(log.id);
  r.dir = py::str(log.dir);
  r.signals = f.signals;
  r.frames = f.frames;
  r.events = toPython(readEvents(log));
  r.parameters = toPython(log.meta.value("parameters", nlohmann::json::object()));
  py::list problems;
  for (const auto& p : log.problems) problems.append(py::str(p));
  for (const auto& p : f.problems) problems.append(py::str(p));
  r.problems = problems;
  return r;
}

// What `cmglab runs list --json` prints: readable runs oldest first, then the damaged ones.
py::object runs(const py::object& runsDir) {
  const RunScan scan = scanRuns(runsDirOf(runsDir));
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : scan.runs) out.push_back(describeRun(r));
  for (const auto& r : scan.damaged) out.push_back(describeDamaged(r));
  return toPython(out);
}

// The directory of this shared library (not of python3): where its resources are looked for.
const int moduleAnchor = 0;  // an address inside this shared library, for dladdr

std::string moduleDir() {
  Dl_info info{};
  if (dladdr(&moduleAnchor, &info) == 0 || !info.dli_fname) return {};
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(info.dli_fname, ec);
  return ec ? std::string() : p.parent_path().string();
}

}  // namespace

PYBIND11_MODULE(cmglab, m) {
  m.doc() =
      "cmglab: control-moment-gyroscope lab rigs (ECP 750, gyrobike, picosat) from Python — "
      "headless runs, parameters, sweeps and recorded runs as numpy arrays, through the code of "
      "the cmglab CLI (docs/python.md).";
  m.attr("__version__") = CMGLAB_VERSION;
  py::module_::import("numpy");  // fail at import, naming numpy, not at the first array
  setLibraryDir(moduleDir());

  // Owned references kept for the life of the process: a static py::object would be released
  // after the interpreter has gone.
  static PyObject* const inputError =
      py::exception<InputError>(m, "InputError", PyExc_ValueError).release().ptr();
  static PyObject* const configError =
      py::exception<ConfigError>(m, "ConfigError", PyExc_ValueError).release().ptr();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(inputError, e.what());
    } catch (const ConfigError& e) {
      PyErr_SetString(configError, e.what());
    }
  });

  py::class_<RunResult>(m, "RunResult", "The result of cmglab.run()")
      .def_readonly("status", &RunResult::status, "completed | failed | aborted")
      .def_readonly("exit_code", &RunResult::exitCode, "what cmglab run would exit with (0, 1)")
      .def_readonly("checks", &RunResult::checks, "the acceptance checks (list of dicts)")
      .def_readonly("summary", &RunResult::summary, "the dict of cmglab run --summary")
      .def_readonly("signals", &RunResult::signals, "{name: float64 array}, with t and tick")
      .def_readonly("frames", &RunResult::frames, "ticks x (tick, t, signals...) float64 array")
      .def_readonly("run_dir", &RunResult::runDir, "the recorded run (None: runs_dir not given)")
      .def("__repr__", [](const RunResult& r) {
        return "<cmglab.RunResult " + r.status + ", " + std::to_string(py::len(r.frames)) +
               " ticks>";
      });
  py::class_<Run>(m, "Run", "A recorded run read by cmglab.open_run()")
      .def_readonly("id", &Run::id)
      .def_readonly("dir", &Run::dir)
      .def_readonly("status", &Run::status, "completed | failed | aborted | interrupted | ...")
      .def_readonly("meta", &Run::meta, "meta.json as a dict")
      .def_readonly("signals", &Run::signals, "{name: float64 array}, with t and tick")
      .def_readonly("frames", &Run::frames, "frames x (tick, t, signals...) float64 array")
      .def_readonly("events", &Run::events, "events.jsonl as a list of dicts")
      .def_readonly("parameters", &Run::parameters, "parameters at the start {name: value}")
      .def_readonly("problems", &Run::problems,
                    "what could not be read (damaged blocks are left out of frames), one line each")
      .def("__repr__", [](const Run& r) {
        return "<cmglab.Run " + r.id.cast<std::string>() + " " + r.status.cast<std::string>() +
               ", " + std::to_string(py::len(r.frames)) + " frames>";
      });

  m.def("run", &run, py::arg("rig"), py::arg("sequence") = py::none(), py::arg("set") = py::dict(),
        py::arg("initial") = py::dict(), py::arg("duration") = py::none(), py::arg("rate") = 1000.0,
        py::arg("runs_dir") = py::none(),
        "Run a sequence (a file, or the name of a preset of the rig) headless on the simulated "
        "rig, as fast as possible, exactly as `cmglab run` does. set/initial: {name: value} as "
        "--set/--initial; runs_dir: keep the run log there (cmglab.open_run reads it back).");
  m.def("params", &params, py::arg("rig"), py::arg("set") = py::dict(),
        "The rig's parameters, signals and modes: the dict `cmglab params --json` prints.");
  m.def("sweep", &sweep, py::arg("rig"), py::arg("sequence") = py::none(),
        py::arg("grid") = py::dict(), py::arg("random") = py::dict(), py::arg("samples") = 0,
        py::arg("seeds") = 1, py::arg("set") = py::dict(), py::arg("initial") = py::dict(),
        py::arg("metrics") = py::dict(), py::arg("duration") = py::none(), py::arg("rate") = 1000.0,
        py::arg("jobs") = 0,
        "Run a parameter sweep in this process (as `cmglab sweep`, jobs=0: every core); returns "
        "{column: numpy array} with the columns of results.csv.");
  m.def("open_run", &openRunPy, py::arg("path_or_id"), py::arg("runs_dir") = py::none(),
        "Read a recorded run (a directory, a run id, a unique prefix or 'latest') into numpy.");
  m.def("runs", &runs, py::arg("runs_dir") = py::none(),
        "The recorded runs, as `cmglab runs list --json` lists them.");
  m.def(
      "resource_dir", [] { return resourceDir(); },
      "The resources directory this module uses (rig files, presets).");
}
