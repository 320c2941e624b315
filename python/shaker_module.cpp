// The shaker Python module (pybind11): scenes, the contact laws, initial states, runs and their summaries,
// and a backend stepped by hand, all through the library the CLI uses (nothing here simulates).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <csignal>
#include <memory>
#include <string>
#include <vector>

#include "apps/backend_registry.hpp"
#include "apps/cli_options.hpp"
#include "apps/commands.hpp"
#include "core/build_info.hpp"
#include "core/directory_lock.hpp"
#include "core/drive.hpp"
#include "core/error.hpp"
#include "core/initial_state.hpp"
#include "core/json_records.hpp"
#include "core/run.hpp"
#include "core/scene.hpp"
#include "core/xyz_io.hpp"

namespace py = pybind11;
using namespace shaker;

namespace {

// Overrides from a dict {key: value} or a list of "KEY=VALUE" strings, as --set gives them.
std::vector<std::string> overrides_from(const py::object& given) {
  std::vector<std::string> out;
  if (given.is_none()) return out;
  if (py::isinstance<py::dict>(given)) {
    for (auto item : given.cast<py::dict>()) {
      py::object value = py::reinterpret_borrow<py::object>(item.second);
      std::string text = py::isinstance<py::bool_>(value)    ? (value.cast<bool>() ? "true" : "false")
                         : py::isinstance<py::float_>(value) ? exact_value(value.cast<double>())
                                                             : py::str(value).cast<std::string>();
      out.push_back(py::str(item.first).cast<std::string>() + "=" + text);
    }
    return out;
  }
  if (py::isinstance<py::str>(given)) return {given.cast<std::string>()};  // one "KEY=VALUE"
  if (!py::isinstance<py::list>(given) && !py::isinstance<py::tuple>(given))
    throw InputError("overrides: a dict {key: value} or a list of \"KEY=VALUE\" strings, not " +
                     py::str(py::type::of(given)).cast<std::string>());
  for (auto item : given) out.push_back(py::str(item).cast<std::string>());
  return out;
}

py::array_t<double> array_of(const Eigen::ArrayXd& a) {
  return py::array_t<double>(a.size(), a.data());  // a copy: the state moves on
}

template <class Value>
py::dict named(const std::map<std::string, Value>& values) {
  py::dict d;
  for (const auto& [name, value] : values) d[py::str(name)] = value;
  return d;
}

py::dict state_dict(const State& s, const Scene& scene) {
  py::dict d;
  const char* names[] = {"x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz"};
  const Eigen::ArrayXd* arrays[] = {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.wx, &s.wy, &s.wz};
  for (int k = 0; k < 9; ++k) d[names[k]] = array_of(*arrays[k]);
  d["time"] = s.time, d["box"] = s.box, d["radius"] = s.radius;
  const Drive drive(scene);
  d["plate_height"] = scene.plate ? drive.plate_height(s.time) : 0.0;
  d["plate_phase"] = std::fmod(scene.nu * s.time, 1.0);  // cycles since the plate's top, in [0, 1)
  return d;
}

// An initial state given to run() or Simulation: a state dict (as state() returns) or a state file's path,
// checked against the scene as `--initial` checks a file.
State state_from(const py::object& given, const Scene& scene) {
  if (given.is_none()) return initial_state(scene);
  State s;
  if (py::isinstance<py::str>(given)) {
    const std::string path = given.cast<std::string>();
    s = read_xyz_file(path);
    validate_state(s, scene, path);
    return s;
  }
  if (!py::isinstance<py::dict>(given))
    throw InputError(
        "initial: a state dict (x, y, z, vx, vy, vz, wx, wy, wz, time, box, radius) or a state "
        "file's path, not " +
        py::str(py::type::of(given)).cast<std::string>());
  const py::dict d = given.cast<py::dict>();
  const char* names[] = {"x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "time", "box", "radius"};
  for (const char* name : names)
    if (!d.contains(name)) throw InputError(std::string("initial: the state dict has no '") + name + "'");
  using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
  const Array x = d["x"].cast<Array>();
  if (x.ndim() != 1) throw InputError("initial: x must be a one-dimensional array");
  s.resize(static_cast<int>(x.size()));
  Eigen::ArrayXd* arrays[] = {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.wx, &s.wy, &s.wz};
  for (int k = 0; k < 9; ++k) {
    const Array a = d[names[k]].cast<Array>();
    if (a.ndim() != 1 || a.size() != x.size())
      throw InputError(std::string("initial: ") + names[k] + " has another shape than x");
    std::copy(a.data(), a.data() + a.size(), arrays[k]->data());
  }
  s.time = d["time"].cast<double>(), s.box = d["box"].cast<double>(), s.radius = d["radius"].cast<double>();
  validate_state(s, scene, "initial", false);
  return s;
}

// SIGINT, SIGTERM and SIGHUP as the CLI takes them (a run stops at a slot's end, after its checkpoint), for
// the length of one call that runs without the interpreter; Python's handlers come back after it.
class CliSignals {
 public:
  CliSignals() {
    for (int k = 0; k < 3; ++k) previous_[k] = std::signal(kSignals[k], request_stop);
  }
  ~CliSignals() {
    for (int k = 0; k < 3; ++k) std::signal(kSignals[k], previous_[k]);
    request_stop(0);
  }

 private:
  static constexpr int kSignals[3] = {SIGINT, SIGTERM, SIGHUP};
  void (*previous_[3])(int);
};

py::object json_loads(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

// A backend stepped by hand: advance by cycles, read the state at any point.
class Simulation {
 public:
  Simulation(const Scene& scene, const std::string& backend, const py::object& initial)
      : scene_(scene), backend_(make_backend(backend, scene, state_from(initial, scene))) {}
  // The target is counted in cycles from the start and put on the backend's step grid (as the run loop
  // does), so that advancing by 2 and then 3 cycles is advancing by 5. It goes whole cycle by whole cycle
  // (counted from the start, so any split gives the same stops), asking Python for Ctrl-C between them.
  void advance(double cycles) {
    if (!(cycles >= 0) || !std::isfinite(cycles) || cycles_ + cycles > kMaxCycles)
      throw InputError("advance: " + exact_value(cycles) + " cycles; allowed: >= 0 and at most 1e9 in all (" +
                       exact_value(cycles_) + " so far)");
    const double target = cycles_ + cycles;
    for (double next = std::floor(cycles_) + 1; next < target; next += 1) {
      {
        py::gil_scoped_release free;  // other Python threads run meanwhile
        advance_to_cycle(next);
      }
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // KeyboardInterrupt at a cycle's end
    }
    py::gil_scoped_release free;
    advance_to_cycle(target);
  }
  double time() const { return backend_->time(); }
  static constexpr double kMaxCycles = 1e9;  // as a run's cycles (core/scene.cpp)
  py::dict state() { return state_dict(backend_->state(), scene_); }
  py::dict counters() const { return named(backend_->counters()); }
  py::dict diagnostics() const { return named(backend_->diagnostics()); }
  py::dict law() const { return named(backend_->law_parameters()); }
  std::string name() const { return backend_->name(); }

 private:
  void advance_to_cycle(double cycle) {
    cycles_ = cycle;
    const double span = cycles_ / scene_.nu, grid = backend_->stop_grid();
    backend_->advance_to(start_ + (grid > 0 ? std::round(span / grid) * grid : span));
  }

  Scene scene_;
  std::unique_ptr<Backend> backend_;
  double start_ = backend_->time(), cycles_ = 0;
};

}  // namespace

PYBIND11_MODULE(_shaker, m) {
  m.doc() = "shaker: vibrated granular monolayers, soft-sphere MD and event-driven hard spheres (SI units)";
  m.attr("__version__") = program_version();
  // InputError (bad input, exit 2 on the CLI) as ValueError; IntegrityError (a watchdog) as RuntimeError.
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<IntegrityError>(m, "IntegrityError", PyExc_RuntimeError);

  py::class_<Scene>(m, "Scene", "A scene: 'default' (the paper's) or an INI file, with overrides")
      .def(py::init([](const std::string& path, const py::object& overrides) {
             return scene_from_argument(path, overrides_from(overrides));
           }),
           py::arg("path") = "default", py::arg("overrides") = py::none())
      .def(
          "with_keys", [](const Scene& s, const py::object& o) { return with_keys(s, overrides_from(o)); },
          "the same scene with more overrides")
      .def_property_readonly(
          "keys", [](const Scene& s) { return s.raw; }, "the keys as given, KEY: VALUE")
      .def_readonly("N", &Scene::N)
      .def_readonly("R", &Scene::R)
      .def_readonly("nu", &Scene::nu)
      .def_readonly("Gamma", &Scene::Gamma)
      .def_readonly("seed", &Scene::seed)
      .def_property_readonly("box", &Scene::box_side, "periodic side L, m")
      .def("__repr__", [](const Scene& s) {
        return "<shaker.Scene N=" + std::to_string(s.N) + " Gamma=" + exact_value(s.Gamma) + ">";
      });

  m.def(
      "keys", [] { return scene_keys(); }, "every scene key and its meaning, unit and default");
  m.def(
      "laws", [](const Scene& s, bool measure) { return json_loads(laws_json(s, measure)); },
      py::arg("scene"), py::arg("measure") = false, "what `shaker laws --json` prints, as a dict");
  m.def(
      "initial_state", [](const Scene& s) { return state_dict(initial_state(s), s); }, py::arg("scene"),
      "the seeded initial layer (what `shaker init` writes) as numpy arrays");
  m.def(
      "read_state",
      [](const std::string& path, const Scene& s) { return state_dict(read_xyz_file(path), s); },
      py::arg("path"), py::arg("scene"), "a state file (extended XYZ) as numpy arrays");
  m.def(
      "run",
      [](const Scene& s, const std::string& backend, const std::string& out, const py::object& initial) {
        RunOptions o;
        o.out_dir = run_output_dir("out", out), o.quiet = true, o.extendable = !out.empty();
        auto b = make_backend(backend, s, state_from(initial, s));
        DirectoryLock lock;
        if (!o.out_dir.empty()) lock = DirectoryLock(o.out_dir, "out");
        RunSummary r;
        try {
          CliSignals signals;
          py::gil_scoped_release free;
          r = run_scene(*b, s, o);
        } catch (const RunInterrupted& stopped) {
          // As the CLI stops: at a slot's end, after the checkpoint of a run with out (shaker resume OUT).
          PyErr_SetString(PyExc_KeyboardInterrupt, stopped.what());
          throw py::error_already_set();
        }
        return json_loads(run_summary_json(r, b->name()));
      },
      py::arg("scene"), py::arg("backend") = "soft", py::arg("out") = "", py::arg("initial") = py::none(),
      "equilibrate and average as `shaker run` does; the summary as `shaker run --json` prints it (with out, "
      "the run directory too)");

  py::class_<Simulation>(m, "Simulation", "a backend stepped by hand")
      .def(py::init<const Scene&, const std::string&, const py::object&>(), py::arg("scene"),
           py::arg("backend") = "soft", py::arg("initial") = py::none())
      .def("advance", &Simulation::advance, py::arg("cycles"), "run on by this many plate cycles")
      .def_property_readonly("time", &Simulation::time, "s")
      .def_property_readonly("backend", &Simulation::name)
      .def("state", &Simulation::state, "positions, velocities, spins, the plate's height and phase now")
      .def("counters", &Simulation::counters, "work done so far: whole numbers (steps, events by kind, ...)")
      .def("diagnostics", &Simulation::diagnostics, "each remedy's share, the deepest overlap, ...")
      .def("law", &Simulation::law, "the collision law the backend resolved (restitutions, dt, ...)");
}
