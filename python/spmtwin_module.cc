// Python bindings (pybind11, numpy arrays in and out): `import spmtwin`.
//   g = spmtwin.Geometry()                      the default device (docs/CONVENTIONS.md)
//   g = spmtwin.Geometry.from_file("dev.yaml")  a geometry file; an identified one (spmtwin
//                                               calibrate) also corrects fkm's readings and
//                                               reads them through its legs (g.identified)
//   q, status = spmtwin.ikm(g, quaternions)     N x 4 (w, x, y, z) -> N x 11 model angles
//                                               (status: int8 codes, spmtwin.STATUS[code] the name)
//   quat, status = spmtwin.fkm(g, "classic", joints, track=False)   N x 11 -> N x 4
//   quat, cov, status = spmtwin.fkm(g, "fused", joints, covariance=True)   + N x 3 x 3
//   J, dexterity, status = spmtwin.jacobian(g, quaternions)         N x 3 x 3, N
//   summary = spmtwin.run_scenario("sim/scenarios/default.yaml", out="out/x")   (a dict)
//   log = spmtwin.load_log("out/x/log.csv")     {column: numpy array (or list of str)}
//   twin = spmtwin.Twin("sim/scenarios/default.yaml")   step by step, paused at each tick:
//   obs = twin.reset(); obs = twin.step(ctrl)   obs: the tick's log row as a dict (and
//                                               twin.qpos, twin.qvel, twin.ctrl arrays)
// Angles in rad; joint columns in the order of spmtwin.JOINTS (t1A ... t3C). Wrong shapes,
// dtypes, non-finite values or an invalid geometry raise ValueError naming the argument; a
// pose that fails has NaN values with its status beside it (never a NaN alone).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "io/csv_table.h"
#include "io/geometry_file.h"
#include "io/identified_file.h"
#include "io/input_error.h"
#include "io/number_text.h"
#include "io/scenario_file.h"
#include "sim/control_loop.h"
#include "sim/runner/scenario_runner.h"
#include "sim/runner/stepped_twin.h"
#include "src/calibration/joint_correction.h"
#include "src/core/joint_angles.h"
#include "src/fkm/fkm_solver.h"
#include "src/master/master_ikm.h"
#include "src/master/master_jacobian.h"
#include "src/math/rotation.h"
#include "src/sensors/sensor_model.h"

namespace py = pybind11;
using spmtwin::kin::MasterGeometry;

namespace {

// spmtwin.Geometry: the nominal geometry and, from an identified file, the correction of the
// readings and the device with the identified leg errors (what spmtwin fkm --geometry does).
struct PyGeometry {
  MasterGeometry geometry;
  spmtwin::io::IdentifiedCalibration identified;
  std::shared_ptr<const spmtwin::kin::AsBuiltDevice> model;  // nominal, or with the leg errors
};

PyGeometry MakeGeometry(const MasterGeometry& geometry,
                        const spmtwin::io::IdentifiedCalibration& identified = {},
                        const std::string& path = "") {
  return {geometry, identified,
          std::make_shared<const spmtwin::kin::AsBuiltDevice>(
              spmtwin::io::IdentifiedDevice(geometry, identified, path))};
}

using Array = py::array_t<double, py::array::c_style>;

// `array` as a C-contiguous float64 array (a copy when it is not one already). A conversion
// that fails raises numpy's own error in Python (MemoryError for a copy too large, ...), never
// a null array used as if it were one: array_t's converting constructor checks numpy's result
// and throws error_already_set, which carries numpy's exception (array_t::ensure would clear
// it and return a null handle).
Array Converted(const py::array& array) {
  Array converted(array);
  if (!converted) throw py::value_error("the array could not be converted to float64");
  return converted;
}

// A float64 N x columns array from `object`, or ValueError naming `name`.
Array Matrix(const py::object& object, const char* name, py::ssize_t columns) {
  if (!py::isinstance<py::array>(object))
    throw py::value_error(std::string(name) + ": expected a numpy array");
  const py::array array = py::reinterpret_borrow<py::array>(object);
  if (array.dtype().kind() != 'f' && array.dtype().kind() != 'i')
    throw py::value_error(std::string(name) + ": expected a numeric (float) array, got dtype " +
                          std::string(py::str(array.dtype())));
  if (array.ndim() != 2 || array.shape(1) != columns)
    throw py::value_error(std::string(name) + ": expected an N x " + std::to_string(columns) +
                          " array, got shape " + std::string(py::str(array.attr("shape"))));
  const Array a = Converted(array);
  const double* data = a.data();
  for (py::ssize_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(data[i]))
      throw py::value_error(std::string(name) + ": row " + std::to_string(i / columns) +
                            " holds a non-finite value");
  }
  return a;
}

Eigen::Matrix3d RotationOfRow(const double* q, py::ssize_t row) {
  const Eigen::Quaterniond quaternion(q[0], q[1], q[2], q[3]);
  const double norm = quaternion.norm();
  if (std::abs(norm - 1.0) > 1e-6)
    throw py::value_error("quaternions: row " + std::to_string(row) +
                          " is not a unit quaternion (norm " + std::to_string(norm) + ")");
  return quaternion.normalized().toRotationMatrix();
}

// Statuses as an int8 array of codes: spmtwin.STATUS[code] is the name ("ok", ...).
py::array_t<std::int8_t> Statuses(const std::vector<spmtwin::kin::SolveStatus>& statuses) {
  py::array_t<std::int8_t> out(static_cast<py::ssize_t>(statuses.size()));
  std::int8_t* codes = out.mutable_data();
  for (std::size_t i = 0; i < statuses.size(); ++i)
    codes[i] = static_cast<std::int8_t>(statuses[i]);
  return out;
}

PyGeometry GeometryFromFile(const std::string& path) {
  try {
    return MakeGeometry(spmtwin::io::LoadMasterGeometry(path),
                        spmtwin::io::LoadIdentifiedCalibration(path), path);
  } catch (const std::exception& error) {
    throw py::value_error(error.what());
  }
}

py::tuple Ikm(const PyGeometry& g, const py::object& quaternions) {
  const MasterGeometry& geometry = g.geometry;
  const Array q = Matrix(quaternions, "quaternions", 4);
  const py::ssize_t n = q.shape(0);
  Array joints({n, static_cast<py::ssize_t>(spmtwin::kin::kMasterJointCount)});
  std::vector<spmtwin::kin::SolveStatus> statuses;
  double* out = joints.mutable_data();
  for (py::ssize_t i = 0; i < n; ++i) {
    const spmtwin::kin::IkmResult r =
        spmtwin::kin::InverseKinematics(geometry, RotationOfRow(q.data() + 4 * i, i));
    const spmtwin::kin::MasterJointArray a = spmtwin::kin::ToArray(r.q);
    for (std::size_t j = 0; j < a.size(); ++j)
      out[i * static_cast<py::ssize_t>(a.size()) + static_cast<py::ssize_t>(j)] =
          spmtwin::kin::HasValue(r.status) ? a[j] : NAN;
    statuses.push_back(r.status);
  }
  return py::make_tuple(joints, Statuses(statuses));
}

py::tuple Fkm(const PyGeometry& geometry, const std::string& method_name, const py::object& joints,
              bool track, bool covariance) {
  const std::optional<spmtwin::kin::FkmMethod> method = spmtwin::kin::ParseFkmMethod(method_name);
  if (covariance && method != spmtwin::kin::FkmMethod::kFused)
    throw py::value_error("covariance: only the fused method estimates one");
  if (!method)
    throw py::value_error("method: unknown method '" + method_name + "' (" +
                          spmtwin::kin::FkmMethodNames() + ")");
  const auto columns = static_cast<py::ssize_t>(spmtwin::kin::kMasterJointCount);
  const Array q = Matrix(joints, "joints", columns);
  const py::ssize_t n = q.shape(0);
  spmtwin::kin::FkmSolverOptions options;
  options.tracking = track;
  spmtwin::kin::FkmSolver solver(*geometry.model, *method, options);
  // An identified geometry's correction, the rows read as a time series (the plays'
  // directions from their order; thresholds from the realistic sensors' reading std).
  spmtwin::kin::ReadingCorrector corrector(geometry.identified.correction,
                                           spmtwin::kin::RealisticReadingStds());
  const bool identified = geometry.identified.present;  // else nothing to correct: no cost
  // Only the method's own inputs are read (the other columns may hold anything finite).
  const std::span<const spmtwin::kin::MasterJoint> inputs = spmtwin::kin::FkmInputs(*method);
  Array quaternions({n, py::ssize_t{4}});
  Array covariances({covariance ? n : py::ssize_t{0}, py::ssize_t{3}, py::ssize_t{3}});
  double* cov = covariances.mutable_data();
  py::array_t<std::int8_t> codes(n);
  double* out = quaternions.mutable_data();
  std::int8_t* status = codes.mutable_data();
  const double* in = q.data();
  {
    py::gil_scoped_release release;  // pure C++ from here: other Python threads may run
    spmtwin::kin::MasterJointArray a{};
    for (py::ssize_t i = 0; i < n; ++i) {
      for (spmtwin::kin::MasterJoint joint : inputs) {
        const std::size_t j = spmtwin::kin::Index(joint);
        a[j] = in[i * columns + static_cast<py::ssize_t>(j)];
      }
      const spmtwin::kin::FkmResult r =
          solver.Solve(spmtwin::kin::FromArray(identified ? corrector.Correct(a) : a));
      status[i] = static_cast<std::int8_t>(r.status);
      double* row = out + 4 * i;
      if (spmtwin::kin::HasValue(r.status)) {
        Eigen::Quaterniond c(r.R_0E);
        if (c.w() < 0.0) c.coeffs() = -c.coeffs();  // w >= 0, as in the files
        row[0] = c.w(), row[1] = c.x(), row[2] = c.y(), row[3] = c.z();
      } else {
        row[0] = row[1] = row[2] = row[3] = NAN;
      }
      if (covariance) {  // NaN beside a failed status
        for (int k = 0; k < 9; ++k) cov[9 * i + k] = r.covariance_rad2(k / 3, k % 3);
      }
    }
  }
  if (covariance) return py::make_tuple(quaternions, covariances, codes);
  return py::make_tuple(quaternions, codes);
}

py::tuple Jacobian(const PyGeometry& g, const py::object& quaternions) {
  const MasterGeometry& geometry = g.geometry;
  const Array q = Matrix(quaternions, "quaternions", 4);
  const py::ssize_t n = q.shape(0);
  Array jacobians({n, py::ssize_t{3}, py::ssize_t{3}});
  Array dexterity({n});
  std::vector<spmtwin::kin::SolveStatus> statuses;
  for (py::ssize_t i = 0; i < n; ++i) {
    const Eigen::Matrix3d R = RotationOfRow(q.data() + 4 * i, i);
    const spmtwin::kin::IkmResult ik = spmtwin::kin::InverseKinematics(geometry, R);
    spmtwin::kin::MasterJacobian jac;
    jac.status = ik.status;
    if (spmtwin::kin::HasValue(ik.status))
      jac = spmtwin::kin::ComputeJacobian(geometry, R, spmtwin::kin::BaseAnglesOf(ik.q));
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        jacobians.mutable_at(i, r, c) = spmtwin::kin::HasValue(jac.status) ? jac.J(r, c) : NAN;
    dexterity.mutable_at(i) = spmtwin::kin::HasValue(jac.status) ? jac.dexterity : NAN;
    statuses.push_back(jac.status);
  }
  return py::make_tuple(jacobians, dexterity, Statuses(statuses));
}

py::object RunScenario(const std::string& path, const std::string& out, const py::dict& settings) {
  // Each KEY: VALUE as `spmtwin run --set KEY=VALUE`, the value written as JSON (which is YAML).
  std::vector<std::string> lines;
  const py::object dumps = py::module_::import("json").attr("dumps");
  for (const auto& [key, value] : settings)
    lines.push_back(py::str(key).cast<std::string>() + "=" + dumps(value).cast<std::string>());
  // One twin build, the check's, kept for the run (as `spmtwin run`); with plugins the check
  // loads none of their code and the run builds the twin after claiming its folder.
  spmtwin::io::Scenario scenario;
  spmtwin::sim::BuiltTwin built;
  try {
    scenario = spmtwin::io::LoadScenarioFile(path, lines);
    const bool plugins = spmtwin::sim::HasPlugins(scenario);
    built = spmtwin::sim::CheckTwinBuilds(
        scenario, nullptr,
        plugins ? spmtwin::sim::Plugins::kCheckFilesOnly : spmtwin::sim::Plugins::kLoad);
    if (plugins) built.twin.reset();
  } catch (const spmtwin::io::InputError& error) {
    throw py::value_error(error.what());
  }
  spmtwin::sim::RunSummary summary;
  {
    py::gil_scoped_release release;
    const std::string folder = out.empty() ? scenario.output_dir : out;
    summary = built.twin ? spmtwin::sim::RunScenario(std::move(built), folder, nullptr)
                         : spmtwin::sim::RunScenario(scenario, folder, nullptr);
  }
  return py::module_::import("json").attr("loads")(summary.json.dump());
}

// log.csv as a dict of columns: numbers as float64 arrays (NaN where the log says nan),
// text columns (statuses) as lists of str. ValueError for a missing or malformed file.
py::dict LoadLog(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw py::value_error(path + ": cannot open the file");
  std::vector<std::vector<std::string>> cells;
  std::vector<std::string> header;
  try {
    spmtwin::io::CsvReader csv(in, path);
    header = csv.header();
    cells.resize(header.size());
    while (csv.Next()) {
      for (std::size_t c = 0; c < header.size(); ++c)
        cells[c].push_back(csv.Text(static_cast<int>(c)));
    }
  } catch (const spmtwin::io::InputError& error) {
    throw py::value_error(error.what());
  }
  py::dict columns;
  for (std::size_t c = 0; c < header.size(); ++c) {
    std::vector<double> numbers;
    bool numeric = true;
    for (const std::string& text : cells[c]) {
      // The files' one number reader: "nan" for a missing value, else a plain number.
      const std::optional<double> value = spmtwin::io::ParseNumberOrNan(text);
      if (!value) {
        numeric = false;
        break;
      }
      numbers.push_back(*value);
    }
    if (numeric) {
      Array array(static_cast<py::ssize_t>(numbers.size()));
      std::copy(numbers.begin(), numbers.end(), array.mutable_data());
      columns[py::str(header[c])] = array;
    } else {
      columns[py::str(header[c])] = py::cast(cells[c]);
    }
  }
  return columns;
}

// An mjData vector as a float64 array (a copy).
Array Copy(const mjtNum* values, int size) {
  Array out(static_cast<py::ssize_t>(size));
  std::copy(values, values + size, out.mutable_data());
  return out;
}

// The paused tick's observation: every log column (numbers as float, statuses as str), and
// "tick".
py::dict Observation(const spmtwin::sim::SteppedTwin& twin) {
  py::dict obs;
  const spmtwin::sim::LogTable& row = twin.row();
  obs["tick"] = twin.tick();
  for (std::size_t i = 0; i < row.columns().size(); ++i) {
    if (row.IsText(i)) {
      obs[py::str(row.columns()[i])] = py::str(row.TextAt(i));
    } else {
      obs[py::str(row.columns()[i])] = row.NumberAt(i);
    }
  }
  return obs;
}

// The stepping twin, with ValueError for bad input and the GIL released while it steps.
class PyTwin {
 public:
  explicit PyTwin(const std::string& path) {
    try {
      twin_ = std::make_unique<spmtwin::sim::SteppedTwin>(path);
    } catch (const spmtwin::io::InputError& error) {
      throw py::value_error(error.what());
    }
  }
  py::dict Reset() {
    {
      py::gil_scoped_release release;
      twin_->Reset();
    }
    return Observation(*twin_);
  }
  py::dict Step(const py::object& ctrl) {
    const int nu = twin_->model()->nu;
    std::vector<double> values(static_cast<std::size_t>(nu), 0.0);
    if (!ctrl.is_none()) {
      if (!py::isinstance<py::array>(ctrl) && !py::isinstance<py::sequence>(ctrl))
        throw py::value_error("ctrl: expected a numpy array of " + std::to_string(nu) + " values");
      const py::array array = py::array::ensure(ctrl);
      if (!array || (array.dtype().kind() != 'f' && array.dtype().kind() != 'i'))
        throw py::value_error("ctrl: expected numbers (a float array)");
      if (array.ndim() != 1 || array.shape(0) != nu) {
        throw py::value_error("ctrl: expected " + std::to_string(nu) +
                              " values (one per actuator, twin.actuators), got shape " +
                              std::string(py::str(array.attr("shape"))));
      }
      const Array a = Converted(array);
      for (int i = 0; i < nu; ++i) {
        values[static_cast<std::size_t>(i)] = a.at(i);
        if (!std::isfinite(a.at(i)))
          throw py::value_error("ctrl[" + std::to_string(i) + "] is not finite");
      }
    }
    if (twin_->done()) {
      throw std::runtime_error("the run has ended (" + twin_->status() +
                               (twin_->message().empty() ? "" : ": " + twin_->message()) +
                               "): reset() starts it again");
    }
    try {
      py::gil_scoped_release release;
      twin_->Step(values);
    } catch (const spmtwin::sim::ControllerFailure& error) {
      throw std::runtime_error(error.what());
    }
    return Observation(*twin_);
  }
  py::list Actuators() const {
    py::list names;
    const mjModel* m = twin_->model();
    for (int i = 0; i < m->nu; ++i) names.append(std::string(mj_id2name(m, mjOBJ_ACTUATOR, i)));
    return names;
  }
  const spmtwin::sim::SteppedTwin& twin() const { return *twin_; }

 private:
  std::unique_ptr<spmtwin::sim::SteppedTwin> twin_;
};

// spmtwin.JOINTS and spmtwin.STATUS: the joint columns' names and every solve status's name,
// in the order of the codes the calls return (the library's own list, kAllSolveStatuses).
void AddNames(py::module_& m) {
  py::list joints;
  for (const char* name : spmtwin::kin::kMasterJointColumns) joints.append(name);
  m.attr("JOINTS") = joints;
  py::list names;
  for (spmtwin::kin::SolveStatus status : spmtwin::kin::kAllSolveStatuses) {
    if (static_cast<py::ssize_t>(status) != py::len(names))
      throw std::logic_error("spmtwin: the status codes are not 0, 1, 2, ...");
    names.append(std::string(spmtwin::kin::ToString(status)));
  }
  m.attr("STATUS") = names;
}

// spmtwin.Geometry and the kinematics over arrays: ikm, fkm, jacobian.
void AddKinematics(py::module_& m) {
  py::class_<PyGeometry>(m, "Geometry", "The master's geometry (validated)")
      .def(py::init([] { return MakeGeometry(MasterGeometry::Default()); }), "The default device")
      .def_static("from_file", &GeometryFromFile, py::arg("path"),
                  "A geometry YAML file (ValueError naming the file, line and key if bad); an "
                  "identified one (spmtwin calibrate) also corrects fkm's readings (offsets, "
                  "harmonics, plays: rows in time order) and reads them through its legs")
      .def_property_readonly(
          "identified", [](const PyGeometry& g) { return g.identified.present; },
          "The file had an `identified` section")
      .def_property_readonly("home_joints", [](const PyGeometry& pg) {
        const MasterGeometry& g = pg.geometry;
        const spmtwin::kin::MasterJointArray a = spmtwin::kin::ToArray(g.home_joint_angles());
        Array out({static_cast<py::ssize_t>(a.size())});
        for (std::size_t i = 0; i < a.size(); ++i)
          out.mutable_at(static_cast<py::ssize_t>(i)) = a[i];
        return out;
      });
  m.def(
      "ikm", &Ikm, py::arg("geometry"), py::arg("quaternions"),
      "Inverse kinematics: N x 4 unit quaternions (w, x, y, z) -> (N x 11 joint angles, statuses)");
  m.def("fkm", &Fkm, py::arg("geometry"), py::arg("method"), py::arg("joints"),
        py::arg("track") = false, py::arg("covariance") = false,
        "A forward model (classic, improved, serial, fused) over N x 11 joint angles (the method "
        "reads its own inputs) -> (N x 4 quaternions with w >= 0, statuses); track: rows seeded by "
        "the previous; covariance (fused): (quaternions, N x 3 x 3 covariances in rad^2 of the "
        "rotation vector in the base frame, statuses)");
  m.def("jacobian", &Jacobian, py::arg("geometry"), py::arg("quaternions"),
        "J = A^-1 B (omega = J thetadot) and the dexterity at N orientations -> (N x 3 x 3, N, "
        "statuses)");
}

// spmtwin.Twin: a scenario's twin stepped from Python.
void AddTwin(py::module_& m) {
  py::class_<PyTwin>(m, "Twin",
                     "A scenario's twin one control tick at a time, for controllers written in "
                     "Python. It pauses at each control tick after the scenario's own "
                     "controllers: step(ctrl) adds ctrl (one value per actuator, N m for the "
                     "master's motors) to theirs for this tick's control period and returns the "
                     "next tick's observation, a dict of that tick's log columns (the ground "
                     "truth gt_*, the sensor readings t1A..t3C the controllers got, every "
                     "controller's columns).")
      .def(py::init<const std::string&>(), py::arg("path"),
           "Loads the scenario file (ValueError naming file, line and key if bad); paused at "
           "tick 0")
      .def("reset", &PyTwin::Reset, "Back to the start (same seed); the observation of tick 0")
      .def("step", &PyTwin::Step, py::arg("ctrl") = py::none(),
           "Adds ctrl (array of len(actuators), or None for zeros) at this tick, steps to the "
           "next; its observation")
      .def(
          "observation", [](const PyTwin& t) { return Observation(t.twin()); },
          "The paused tick's observation")
      .def_property_readonly("actuators", &PyTwin::Actuators, "The model's actuator names")
      .def_property_readonly("time_s", [](const PyTwin& t) { return t.twin().time_s(); })
      .def_property_readonly("tick", [](const PyTwin& t) { return t.twin().tick(); })
      .def_property_readonly(
          "done", [](const PyTwin& t) { return t.twin().done(); },
          "The run has ended (its duration, a divergence or an error)")
      .def_property_readonly(
          "status", [](const PyTwin& t) { return t.twin().status(); },
          "running, ok, diverged or error")
      .def_property_readonly("message", [](const PyTwin& t) { return t.twin().message(); })
      .def_property_readonly(
          "control_period_s",
          [](const PyTwin& t) { return 1.0 / t.twin().scenario().control_rate_hz; })
      .def_property_readonly(
          "qpos", [](const PyTwin& t) { return Copy(t.twin().data()->qpos, t.twin().model()->nq); },
          "MuJoCo's qpos at the tick (a copy)")
      .def_property_readonly(
          "qvel", [](const PyTwin& t) { return Copy(t.twin().data()->qvel, t.twin().model()->nv); },
          "MuJoCo's qvel at the tick (a copy)")
      .def_property_readonly(
          "ctrl", [](const PyTwin& t) { return Copy(t.twin().data()->ctrl, t.twin().model()->nu); },
          "What the scenario's controllers set at this tick (before step adds yours)");
}

// Whole runs and their files: run_scenario, load_log.
void AddRuns(py::module_& m) {
  m.def("run_scenario", &RunScenario, py::arg("path"), py::arg("out") = "",
        py::arg("settings") = py::dict(),
        "Runs a scenario file (outputs in `out`, default the scenario's); returns summary.json as "
        "a dict. `settings`: {key path: value} on top of the file, as `spmtwin run --set` (e.g. "
        "{'tissue.stiffness_N_per_m': 2000, 'controllers[1].params.passivity': {'method': "
        "'wave'}}); ValueError for a bad one");
  m.def(
      "load_log", &LoadLog, py::arg("path"),
      "A run's log.csv as a dict: each numeric column a float64 array, text columns lists of str");
}

}  // namespace

PYBIND11_MODULE(spmtwin, m) {
  m.doc() = "spmtwin: the special SPM master's kinematics and the MuJoCo twin (angles in rad)";
  AddNames(m);
  AddKinematics(m);
  AddTwin(m);
  AddRuns(m);
}
