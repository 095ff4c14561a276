#include "src/master/as_built.h"

#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <limits>
#include <random>
#include <sstream>
#include <vector>

#include "src/core/text.h"

namespace spmtwin::kin {
namespace {

bool IsZero(const LegErrors& e) {
  if (e.alpha_rad != 0.0 || e.beta_rad != 0.0 || e.gamma_rad != 0.0 || e.beta1_rad != 0.0 ||
      e.eta_rad != 0.0 || e.zeta_rad != 0.0) {
    return false;
  }
  for (const Eigen::Vector3d& offset : e.axis_offset_m) {
    if (!offset.isZero(0.0)) return false;
  }
  return true;
}

// The nominal parameters with leg k's errors: the geometry of leg k as built (its values for
// the other legs are not used).
MasterGeometryParams LegParams(const MasterGeometryParams& nominal, const AsBuiltErrors& errors,
                               Leg k) {
  MasterGeometryParams p = nominal;
  const LegErrors& e = errors[k];
  p.gamma += e.gamma_rad;
  if (k == Leg::kA) {
    p.zeta_A += e.zeta_rad;
    p.leg_A_chain.u_joint_depth_m += errors.leg_A_chain_error_m.u_joint_depth_m;
    p.leg_A_chain.platform_joint_radius_m += errors.leg_A_chain_error_m.platform_joint_radius_m;
    p.leg_A_chain.link2_length_m += errors.leg_A_chain_error_m.link2_length_m;
    p.leg_A_chain.link3_length_m += errors.leg_A_chain_error_m.link3_length_m;
    return p;
  }
  p.alpha += e.alpha_rad;
  p.beta += e.beta_rad;
  p.beta1 += e.beta1_rad;
  (k == Leg::kB ? p.eta_B : p.eta_C) += e.eta_rad;
  (k == Leg::kB ? p.zeta_B : p.zeta_C) += e.zeta_rad;
  return p;
}

MasterGeometry LegGeometry(const MasterGeometry& nominal, const AsBuiltErrors& errors, Leg k) {
  try {
    return MasterGeometry(LegParams(nominal.params(), errors, k));
  } catch (const GeometryError& error) {
    const GeometryProblem& problem = error.problem();
    const std::string field = problem.field.empty() ? std::string("") : "." + problem.field;
    throw GeometryError({Concat("legs.", LegName(k), field), Concat("as built, ", problem.what)});
  }
}

}  // namespace

bool AsBuiltErrors::IsZero() const {
  return kin::IsZero(A) && kin::IsZero(B) && kin::IsZero(C) &&
         leg_A_chain_error_m.u_joint_depth_m == 0.0 &&
         leg_A_chain_error_m.platform_joint_radius_m == 0.0 &&
         leg_A_chain_error_m.link2_length_m == 0.0 && leg_A_chain_error_m.link3_length_m == 0.0;
}

AsBuiltErrors DrawAsBuiltErrors(const AsBuiltTolerances& t, std::uint32_t seed) {
  std::mt19937_64 rng(0x9e3779b97f4a7c15ULL ^ seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  AsBuiltErrors errors;
  for (Leg k : {Leg::kA, Leg::kB, Leg::kC}) {
    LegErrors& e = errors[k];
    for (double* angle :
         {&e.alpha_rad, &e.beta_rad, &e.gamma_rad, &e.beta1_rad, &e.eta_rad, &e.zeta_rad}) {
      *angle = t.angle_std_rad * unit(rng);
    }
    if (k == Leg::kA)
      e.alpha_rad = e.beta_rad = e.beta1_rad = e.eta_rad = 0.0;  // not angles of leg A
    // Across the axis only (a shift along it moves nothing): the joints' axes in their own
    // body frames are z for legs B and C, and z, y, y, y, x for leg A's theta1A .. theta5A.
    const std::size_t joints = k == Leg::kA ? 5 : 3;
    for (std::size_t j = 0; j < joints; ++j) {
      const int along = k != Leg::kA ? 2 : j == 0 ? 2 : j == 4 ? 0 : 1;
      for (int i = 0; i < 3; ++i) {
        const double draw = t.axis_offset_std_m * unit(rng);
        e.axis_offset_m[j][i] = i == along ? 0.0 : draw;
      }
    }
  }
  UruChainDimensions& d = errors.leg_A_chain_error_m;
  for (double* length :
       {&d.u_joint_depth_m, &d.platform_joint_radius_m, &d.link2_length_m, &d.link3_length_m}) {
    *length = t.leg_A_length_std_m * unit(rng);
  }
  return errors;
}

AsBuiltDevice::AsBuiltDevice(const MasterGeometry& nominal, const AsBuiltErrors& errors)
    : nominal_(nominal),
      errors_(errors),
      leg_A_(LegGeometry(nominal, errors, Leg::kA)),
      leg_B_(LegGeometry(nominal, errors, Leg::kB)),
      leg_C_(LegGeometry(nominal, errors, Leg::kC)) {
  home_.leg_A = leg_A_.home_joint_angles().leg_A;
  home_.leg_B = leg_B_.home_joint_angles().leg_B;
  home_.leg_C = leg_C_.home_joint_angles().leg_C;
}

IkmResult AsBuiltDevice::InverseKinematics(const Eigen::Matrix3d& R_0E) const {
  // Each leg through its own geometry alone: another leg's reach in that geometry is no
  // concern of this leg's.
  return InverseKinematicsPerLeg(leg_A_, leg_B_, leg_C_, R_0E);
}

std::string GeometryFingerprint(const MasterGeometryParams& p) {
  std::ostringstream out;
  out << std::setprecision(12);
  out << "alpha=" << p.alpha << " beta=" << p.beta << " gamma=" << p.gamma << " beta1=" << p.beta1
      << " eta_B=" << p.eta_B << " eta_C=" << p.eta_C << " zeta_A=" << p.zeta_A
      << " zeta_B=" << p.zeta_B << " zeta_C=" << p.zeta_C << " working_mode_B=" << p.working_mode_B
      << " working_mode_C=" << p.working_mode_C << " leg_A=" << p.leg_A_chain.u_joint_depth_m << ","
      << p.leg_A_chain.platform_joint_radius_m << "," << p.leg_A_chain.link2_length_m << ","
      << p.leg_A_chain.link3_length_m;
  return out.str();
}

bool SameGeometry(const std::string& a, const std::string& b, double tol) {
  // "name=v name=v,v,v": the names in order, the numbers within tol.
  const auto split = [](const std::string& text, std::vector<std::string>& names,
                        std::vector<double>& numbers) {
    std::string token;
    std::istringstream in(text);
    while (in >> token) {
      const std::size_t eq = token.find('=');
      if (eq == std::string::npos) return false;
      names.push_back(token.substr(0, eq));
      std::istringstream values(token.substr(eq + 1));
      for (std::string v; std::getline(values, v, ',');) {
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        if (end == v.c_str() || *end != '\0') return false;
        numbers.push_back(x);
      }
    }
    return true;
  };
  std::vector<std::string> names_a, names_b;
  std::vector<double> numbers_a, numbers_b;
  if (!split(a, names_a, numbers_a) || !split(b, names_b, numbers_b)) return false;
  if (names_a != names_b || numbers_a.size() != numbers_b.size()) return false;
  for (std::size_t i = 0; i < numbers_a.size(); ++i) {
    if (!(std::abs(numbers_a[i] - numbers_b[i]) <= tol)) return false;
  }
  return true;
}

}  // namespace spmtwin::kin
