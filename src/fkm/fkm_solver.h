// The one entry point to the forward kinematic models: the list of methods, their names and
// inputs, and a solver object that runs any of them on the master's joint readings (keeping
// the classic method's tracking state). Adding a method: its own files, a value in
// FkmMethod and a row in the table of fkm_solver.cc.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "src/core/joint_angles.h"
#include "src/fkm/fkm_result.h"
#include "src/fkm/fused_fkm.h"
#include "src/master/as_built.h"
#include "src/master/master_geometry.h"

namespace spmtwin::kin {

// The paper's three methods (section 4; docs/CONVENTIONS.md, "The paper's three forward
// models, and a fourth") and the
// fused one (src/fkm/fused_fkm.h): every sensor in one weighted least-squares fit.
enum class FkmMethod { kClassic, kImproved, kSerial, kFused };

// Every method, in the order of the enum.
std::span<const FkmMethod> AllFkmMethods();
// "classic", "improved", "serial", "fused": the names in files, logs and on the command line.
std::string_view MethodName(FkmMethod method);
// The method of that name, or nothing.
std::optional<FkmMethod> ParseFkmMethod(std::string_view name);
// "classic, improved, serial, fused", for messages that list the choices.
std::string FkmMethodNames();
// The joints whose readings the method uses (the serial method on `serial_leg`; the fused
// method with its default options: FusedInputs gives them for others).
std::span<const MasterJoint> FkmInputs(FkmMethod method, Leg serial_leg = Leg::kB);

struct FkmSolverOptions {
  // Classic: Newton from the previous answer of this solver, falling back to the polynomial
  // (ClassicFkmTrack); false solves the polynomial every time.
  bool tracking = true;
  Leg serial_leg = Leg::kB;  // serial: the RRR leg carrying the sensors (B or C)
  FkmOptions fkm{};
  // Fused: the joints it fuses and their readings' std; from the previous answer when
  // `tracking`, else from leg B's serial chain.
  FusedFkmOptions fused{};
};

// Runs one method on successive joint readings. Keeps a pointer to `geometry` (or `model`),
// which must outlive the solver.
class FkmSolver {
 public:
  FkmSolver(const MasterGeometry& geometry, FkmMethod method, const FkmSolverOptions& options = {});
  // Reads the joints through a device model with one geometry per leg (an identified device:
  // the nominal one with the leg errors calibration identified). Serial: leg k's own chain;
  // fused: each leg's joints through its own geometry. Classic and improved, whose closed
  // forms assume the nominal device, are solved on it first; then classic (three readings)
  // by Newton on the model's three equations to 1e-12 rad, and improved (four, which its
  // closed form reconciles its own way) by the readings moved by what the model's legs
  // change at its answer, q - (h_model(R) - h_nominal(R)), solved again until the answer
  // moves less than 1e-10 rad (the fixed point: the orientation whose readings through the
  // model are q; ~3-5 passes for leg errors of 1e-3 rad, each one more solve). kNoRealRoot
  // if 12 steps or passes do not converge, kUnreachable if the model's legs cannot reach.
  FkmSolver(const AsBuiltDevice& model, FkmMethod method, const FkmSolverOptions& options = {});

  // The platform orientation from the joint readings (model angles, rad); only the method's
  // inputs (FkmInputs) are read. Never throws; failures are statuses with NaN values.
  FkmResult Solve(const MasterJointAngles& q);
  // Forgets the previous answer: the next classic solve is a full polynomial solve.
  void Reset();

  FkmMethod method() const { return method_; }
  const FkmSolverOptions& options() const { return options_; }
  // Classic (fused) with tracking: whether the last Solve solved the polynomial (started
  // from a closed form) because Newton (Gauss-Newton) from the previous answer failed,
  // jumped branch, or had no previous answer. False otherwise.
  bool fell_back() const { return fell_back_; }

 private:
  const MasterGeometry* geometry_;
  const AsBuiltDevice* model_ = nullptr;  // null, or a device that is not the nominal one
  FkmMethod method_;
  FkmSolverOptions options_;
  FkmResult previous_, before_previous_;
  bool fell_back_ = false;
};

}  // namespace spmtwin::kin
