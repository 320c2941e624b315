// The shaker Python module (pybind11): scenes, the contact laws, initial states, runs and their summaries,
// and a backend stepped by hand, all through the library the CLI uses (nothing here simulates).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "apps/backend_registry.hpp"
#include "apps/cli_options.hpp"
#include "apps/commands.hpp"
#include "core/build_info.hpp"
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
  for (auto item : given) out.push_back(py::str(item).cast<std::string>());
  return out;
}

py::array_t<double> array_of(const Eigen::ArrayXd& a) {
  return py::array_t<double>(a.size(), a.data());  // a copy: the state moves on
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

State state_from(const py::dict& d) {
  State s;
  auto x = d["x"].cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
  s.resize(static_cast<int>(x.size()));
  const char* names[] = {"x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz"};
  Eigen::ArrayXd* arrays[] = {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.wx, &s.wy, &s.wz};
  for (int k = 0; k < 9; ++k) {
    auto a = d[names[k]].cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
    if (a.size() != x.size())
      throw InputError(std::string("state: ") + names[k] + " has another length than x");
    std::copy(a.data(), a.data() + a.size(), arrays[k]->data());
  }
  s.time = d["time"].cast<double>(), s.box = d["box"].cast<double>(), s.radius = d["radius"].cast<double>();
  return s;
}

py::object json_loads(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

// A backend stepped by hand: advance by cycles, read the state at any point.
class Simulation {
 public:
  Simulation(const Scene& scene, const std::string& backend, const py::object& initial)
      : scene_(scene),
        backend_(
            make_backend(backend, scene,
                         initial.is_none() ? initial_state(scene) : state_from(initial.cast<py::dict>()))) {}
  // The target is counted in cycles from the start and put on the backend's step grid (as the run loop
  // does), so that advancing by 2 and then 3 cycles is advancing by 5.
  void advance(double cycles) {
    if (!(cycles >= 0) || !std::isfinite(cycles)) throw InputError("advance: cycles must be >= 0 and finite");
    cycles_ += cycles;
    const double span = cycles_ / scene_.nu, grid = backend_->stop_grid();
    backend_->advance_to(start_ + (grid > 0 ? std::round(span / grid) * grid : span));
  }
  double time() const { return backend_->time(); }
  py::dict state() { return state_dict(backend_->state(), scene_); }
  py::dict counters() const {
    py::dict d;
    for (const auto& [k, v] : backend_->counters()) d[py::str(k)] = v;
    return d;
  }
  std::string name() const { return backend_->name(); }

 private:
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
        auto b = make_backend(backend, s,
                              initial.is_none() ? initial_state(s) : state_from(initial.cast<py::dict>()));
        RunOptions o;
        o.out_dir = out, o.quiet = true, o.extendable = !out.empty();
        RunSummary r;
        {
          py::gil_scoped_release free;
          r = run_scene(*b, s, o);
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
      .def("counters", &Simulation::counters);
}
